/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fix_fiber_joint.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fiber_hinge.h"
#include "fiber_quaternion.h"
#include "fix_fiber_inertialess.h"
#include "fmt/format.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;
using FiberNumerics::ChainJoint;
using FiberNumerics::ChainLink;

namespace {
const double INF = std::numeric_limits<double>::infinity();
// a joint open by more than this (relative to the half-length) at the start
// of a run is an input error, not drift
const double GAP_TOL = 1.0e-6;
}    // namespace

/* ---------------------------------------------------------------------- */

FixFiberJoint::FixFiberJoint(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), fcon(nullptr), tcon(nullptr), stiff_mode(-1), stiff_value(0.0),
    twist_ratio(0.67), shape_explicit(false), implicit(true), theta_eq(0.0), phi_eq(0.0),
    nmax_con(0), max_segments(1), shear_rate(0.0), integrator_eta0(0.0), comm_mode(0),
    diag_stamp(-1)
{
  const std::string usage = "; usage: fix ID group fiber/joint seff <S> | kappa <kb> | ei <EI> | "
                            "rigid [twist <ratio>] [shape data | shape <theta> <phi>] "
                            "[hinges implicit|explicit]";
  int iarg = 3;
  auto need = [&](int n, const std::string &key) {
    if (iarg + n >= narg)
      error->all(FLERR, fmt::format("Fix fiber/joint keyword {} needs {} value(s){}", key, n, usage));
  };
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "seff" || key == "kappa" || key == "ei") {
      need(1, key);
      if (stiff_mode >= 0) error->all(FLERR, "Fix fiber/joint: give the stiffness once (seff, kappa, ei or rigid)" + usage);
      stiff_mode = key == "seff" ? SEFF : key == "kappa" ? KAPPA : EI;
      stiff_value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(stiff_value > 0.0) || !std::isfinite(stiff_value))
        error->all(FLERR, fmt::format("Fix fiber/joint {} = {} is not allowed; the stiffness must be "
                                      "> 0 (use 'rigid' for rigid joints)", key, arg[iarg + 1]));
      iarg += 2;
    } else if (key == "rigid") {
      if (stiff_mode >= 0) error->all(FLERR, "Fix fiber/joint: give the stiffness once (seff, kappa, ei or rigid)" + usage);
      stiff_mode = RIGID;
      iarg += 1;
    } else if (key == "twist") {
      need(1, key);
      twist_ratio = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(twist_ratio > 0.0) || !std::isfinite(twist_ratio))
        error->all(FLERR, fmt::format("Fix fiber/joint twist = {} is not allowed; kappa_t/kappa_b must "
                                      "be > 0 (default 0.67)", arg[iarg + 1]));
      iarg += 2;
    } else if (key == "shape") {
      need(1, key);
      if (strcmp(arg[iarg + 1], "data") == 0) {
        shape_explicit = false;
        iarg += 2;
      } else {
        need(2, key);
        theta_eq = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        phi_eq = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        if (!(theta_eq >= 0.0 && theta_eq < M_PI) || !(std::fabs(phi_eq) <= M_PI))
          error->all(FLERR, fmt::format("Fix fiber/joint shape {} {} is not allowed; need 0 <= theta_eq "
                                        "< pi and |phi_eq| <= pi (radians)", arg[iarg + 1], arg[iarg + 2]));
        shape_explicit = true;
        iarg += 3;
      }
    } else if (key == "hinges") {
      need(1, key);
      if (strcmp(arg[iarg + 1], "implicit") == 0) implicit = true;
      else if (strcmp(arg[iarg + 1], "explicit") == 0) implicit = false;
      else
        error->all(FLERR, fmt::format("Fix fiber/joint hinges {} is unknown; allowed: implicit, explicit",
                                      arg[iarg + 1]));
      iarg += 2;
    } else {
      error->all(FLERR, "Fix fiber/joint keyword " + key + " is unknown" + usage);
    }
  }
  if (stiff_mode < 0) error->all(FLERR, "Fix fiber/joint needs a stiffness: seff, kappa, ei or rigid" + usage);
  if (stiff_mode == RIGID && !implicit)
    error->all(FLERR, "Fix fiber/joint rigid needs hinges implicit (rigid hinges have no explicit torque)");
  if (stiff_mode == RIGID && shape_explicit)
    error->all(FLERR, "Fix fiber/joint rigid keeps each joint as it is at the start of the run; a shape "
                      "theta phi needs a finite stiffness (seff, kappa or ei)");
  if (!atom->molecular || !AtomVecFiberSeg::halflen_of(atom))
    error->all(FLERR, "Fix fiber/joint requires atom_style fiberseg");

  comm_forward = 6;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
  for (double &d : local_diag) d = 0.0;
  for (double &d : global_diag) d = 0.0;
}

FixFiberJoint::~FixFiberJoint()
{
  memory->destroy(fcon);
  memory->destroy(tcon);
}

int FixFiberJoint::setmask()
{
  return 0;    // works inside fix fiber/inertialess's solve
}

/* ---------------------------------------------------------------------- */

void FixFiberJoint::init()
{
  FixFiberInertialess *integ = nullptr;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "fiber/inertialess") == 0)
      integ = static_cast<FixFiberInertialess *>(modify->fix[i]);
  if (!integ) error->all(FLERR, "Fix fiber/joint needs fix fiber/inertialess (the joints are rows of its velocity solve)");
  if (implicit && integ->scheme_is_ab2())
    error->all(FLERR, "Fix fiber/joint hinges implicit needs fix fiber/inertialess scheme heun or euler: AB2 "
                      "does not damp the stiff implicit hinge modes (use scheme heun or euler, or hinges "
                      "explicit with a time step below the hinge limit)");
  if (force->newton_bond == 0)
    error->all(FLERR, "Fix fiber/joint needs newton_bond on (the bond direction i -> j gives the "
                      "order of the segments)");
  build_topology();
}

/* prev/next of every owned segment from its bonds (stored with atom 1 of the
   bond, newton_bond on) and its 1-2 special neighbours */

void FixFiberJoint::build_topology()
{
  tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    const tagint id = atom->tag[i];
    if (atom->num_bond[i] > 1)
      error->one(FLERR, fmt::format("Fix fiber/joint: segment {} has {} joints to following segments; "
                                    "a fiber is an unbranched chain (one bond i -> i+1 per joint)",
                                    id, atom->num_bond[i]));
    next[i] = atom->num_bond[i] == 1 ? atom->bond_atom[i][0] : 0;
    prev[i] = 0;
    const int n12 = atom->nspecial[i][0];
    int others = 0;
    for (int k = 0; k < n12; k++) {
      const tagint j = atom->special[i][k];
      if (j == next[i]) continue;
      prev[i] = j;
      others++;
    }
    if (n12 > 2)
      error->one(FLERR, fmt::format("Fix fiber/joint: segment {} is joined to {} segments; a fiber is "
                                    "an unbranched chain (at most one joint at each end)", id, n12));
    if (others > 1)
      error->one(FLERR, fmt::format("Fix fiber/joint: segment {} has joints from 2 segments and none to a "
                                    "following one; each bond i -> j must point along the fiber (the + "
                                    "end of i meets the - end of j)", id));
  }
}

/* ---------------------------------------------------------------------- */

void FixFiberJoint::fiber_tables()
{
  const int nlocal = atom->nlocal;
  const tagint *mol = atom->molecule;
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  tagint mymax = 0, maxmol;
  for (int i = 0; i < nlocal; i++) mymax = std::max(mymax, mol[i]);
  MPI_Allreduce(&mymax, &maxmol, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  const int nf = static_cast<int>(maxmol) + 1;
  std::vector<double> len(nf, 0.0);
  std::vector<int> cnt(nf, 0);
  for (int i = 0; i < nlocal; i++) {
    len[mol[i]] += 2.0 * halflen[i];
    cnt[mol[i]]++;
  }
  fiber_length.assign(nf, 0.0);
  fiber_count.assign(nf, 0);
  MPI_Allreduce(len.data(), fiber_length.data(), nf, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(cnt.data(), fiber_count.data(), nf, MPI_INT, MPI_SUM, world);
  max_segments = 1;
  double longest = 0.0;
  for (int m = 0; m < nf; m++) {
    max_segments = std::max(max_segments, fiber_count[m]);
    if (fiber_count[m] > 1) longest = std::max(longest, fiber_length[m]);
  }
  // the whole fiber must be in the ghost shell of each of its segments
  const double cut = std::max(comm->cutghostuser, neighbor->cutneighmax);
  if (longest > 0.0 && cut < longest)
    error->all(FLERR, fmt::format("Fix fiber/joint: the communication cutoff {} is shorter than the "
                                  "longest fiber ({}); set comm_modify cutoff {} or more", cut, longest,
                                  longest));
}

double FixFiberJoint::kappa_bend(int fiber, double l) const
{
  // kappa_b = E I / (2 l) (MODEL.md 1.3); E I = S_eff eta0 gdot L^4
  switch (stiff_mode) {
    case KAPPA: return stiff_value;
    case EI: return stiff_value / (2.0 * l);
    case RIGID: return INF;
    default: {
      const double L = fiber_length[fiber];
      return stiff_value * integrator_eta0 * shear_rate * L * L * L * L / (2.0 * l);
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixFiberJoint::setup(int /*vflag*/) {}

void FixFiberJoint::setup_run(FixFiberInertialess *integ)
{
  integrator_eta0 = integ->viscosity();
  const FiberNumerics::AmbientFlow flow = integ->current_flow();
  shear_rate = std::sqrt(2.0 * (flow.E.array() * flow.E.array()).sum());    // sqrt(2 E:E)
  if (stiff_mode == SEFF && !(shear_rate > 0.0))
    error->all(FLERR, "Fix fiber/joint seff needs the shear rate of a fix deform, and the box is not "
                      "deforming (no fix deform, or 'run 0', for which fix deform sets no rate); give the "
                      "stiffness as kappa or ei instead");
  fiber_tables();
  check_topology();
  const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  for (int i = 0; i < atom->nlocal; i++)
    if ((prev[i] || next[i]) && (!(atom->mask[i] & groupbit) || !(atom->mask[i] & integ->groupbit)))
      error->one(FLERR, fmt::format("Fix fiber/joint: jointed segment {} is not in the group of fix {} "
                                    "or of fix {}; both must hold every segment of every jointed fiber",
                                    atom->tag[i], id, integ->id));
  set_rest_rotations();
}

/* every joint joins consecutive segments of one fiber and is closed */

void FixFiberJoint::check_topology()
{
  const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  const tagint *mol = atom->molecule, *tag = atom->tag;
  double **x = atom->x, **quat = AtomVecFiberSeg::quat_of(atom);
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  for (int i = 0; i < atom->nlocal; i++) {
    if (!next[i]) continue;
    const int jm = atom->map(next[i]);
    if (jm < 0)
      error->one(FLERR, fmt::format("Fix fiber/joint: segment {} joined to {}, which is not within the "
                                    "communication cutoff (comm_modify cutoff)", tag[i], next[i]));
    const int j = domain->closest_image(i, jm);
    if (mol[j] != mol[i])
      error->one(FLERR, fmt::format("Fix fiber/joint: the joint {} -> {} joins fiber {} to fiber {}; joints "
                                    "join consecutive segments of one fiber", tag[i], next[i], mol[i], mol[j]));
    if (prev[j] != tag[i])
      error->one(FLERR, fmt::format("Fix fiber/joint: segments {} and {} are joined twice or inconsistently",
                                    tag[i], next[i]));
    const Eigen::Vector3d pi = FiberNumerics::quat_axis(quat[i]), pj = FiberNumerics::quat_axis(quat[j]);
    const Eigen::Vector3d gap = (Eigen::Map<const Eigen::Vector3d>(x[i]) + halflen[i] * pi) -
        (Eigen::Map<const Eigen::Vector3d>(x[j]) - halflen[j] * pj);
    if (gap.norm() > GAP_TOL * std::max(halflen[i], halflen[j]))
      error->one(FLERR, fmt::format("Fix fiber/joint: joint {} -> {} is open by {} (the + end of {} must "
                                    "meet the - end of {})", tag[i], next[i], gap.norm(), tag[i], next[i]));
  }
  // loops and broken chains are found by walking every chain once
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (prev[i] || next[i]) walk_chain(i, prev, next);
}

/* the rest rotation q_prev^* q of every joint: from the configuration where
   the data file gave none (default), or Q_eq(theta_eq, phi_eq) (MODEL.md 4.2) */

void FixFiberJoint::set_rest_rotations()
{
  const tagint *prev = AtomVecFiberSeg::prev_of(atom);
  double **quat = AtomVecFiberSeg::quat_of(atom), **rest = AtomVecFiberSeg::rest_of(atom);
  const Eigen::Quaterniond Qeq = FiberNumerics::rest_rotation(theta_eq, phi_eq);
  for (int i = 0; i < atom->nlocal; i++) {
    double *r = rest[i];
    if (!prev[i]) {
      r[0] = r[1] = r[2] = r[3] = 0.0;
      continue;
    }
    const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    Eigen::Quaterniond Q;
    if (shape_explicit) Q = Qeq;
    else if (n > 0.0) Q = Eigen::Quaterniond(r[0] / n, r[1] / n, r[2] / n, r[3] / n);
    else Q = FiberNumerics::relative_rotation(quat[atom->map(prev[i])], quat[i]);
    if (Q.w() < 0) Q.coeffs() *= -1.0;
    r[0] = Q.w();
    r[1] = Q.x();
    r[2] = Q.y();
    r[3] = Q.z();
  }
  comm_mode = 1;    // ghosts need the rest rotations of this run now
  comm->forward_comm_fix(this, 4);
  comm_mode = 0;
}

/* ----------------------------------------------------------------------
   the chain through local atom i, head first, as indices of images in one
   unwrapped frame (closest image of each neighbour), into 'chain'
------------------------------------------------------------------------- */

void FixFiberJoint::walk_chain(int i, const tagint *prev, const tagint *next)
{
  const tagint fib = atom->molecule[i];
  int cur = i, steps = 0;
  auto neighbour = [&](int from, tagint id) {
    const int j = atom->map(id);
    if (j < 0)
      error->one(FLERR, fmt::format("Fix fiber/joint: segment {} of fiber {} is not within the "
                                    "communication cutoff; set comm_modify cutoff to the fiber length",
                                    id, fib));
    return domain->closest_image(from, j);
  };
  while (prev[cur]) {
    cur = neighbour(cur, prev[cur]);
    if (++steps > max_segments)
      error->one(FLERR, fmt::format("Fix fiber/joint: the joints of fiber {} form a loop; a fiber is an "
                                    "open chain", fib));
  }
  chain.clear();
  chain.push_back(cur);
  while (next[cur]) {
    cur = neighbour(cur, next[cur]);
    chain.push_back(cur);
    if (static_cast<int>(chain.size()) > max_segments)
      error->one(FLERR, fmt::format("Fix fiber/joint: the joints of fiber {} form a loop; a fiber is an "
                                    "open chain", fib));
  }
  if (static_cast<int>(chain.size()) != fiber_count[fib])
    error->one(FLERR, fmt::format("Fix fiber/joint: fiber {} has {} segments but only {} of them are "
                                  "joined into one chain with segment {}", fib, fiber_count[fib],
                                  chain.size(), atom->tag[i]));
}

/* ---------------------------------------------------------------------- */

void FixFiberJoint::constrain(const FiberNumerics::AmbientFlow &flow, FixFiberInertialess *integ, bool project,
                              const std::vector<char> *skip)
{
  if (atom->nmax > nmax_con) {
    nmax_con = atom->nmax;
    memory->grow(fcon, nmax_con, 3, "fiber/joint:fcon");
    memory->grow(tcon, nmax_con, 3, "fiber/joint:tcon");
  }
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) fcon[i][0] = fcon[i][1] = fcon[i][2] = tcon[i][0] = tcon[i][1] = tcon[i][2] = 0.0;
  comm_mode = 0;
  comm->forward_comm_fix(this, 6);    // ghosts carry the total force and torque

  const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  const tagint *tag = atom->tag, *mol = atom->molecule;
  double **x = atom->x, **f = atom->f, **torque = atom->torque;
  double **quat = AtomVecFiberSeg::quat_of(atom), **rest = AtomVecFiberSeg::rest_of(atom);
  const double *radius = atom->radius, *halflen = AtomVecFiberSeg::halflen_of(atom);
  const FiberNumerics::HingeMode mode = implicit ? FiberNumerics::HingeMode::Implicit
                                                 : FiberNumerics::HingeMode::Explicit;
  const double dt = update->dt;
  done.assign(nlocal, 0);
  double sum_th = 0, sum_ph = 0, max_gap = 0, max_res = 0, njoint = 0, max_psi = 0;
  FiberNumerics::ChainDiagnostics diag;

  for (int i = 0; i < nlocal; i++) {
    if (done[i] || (!prev[i] && !next[i])) continue;
    walk_chain(i, prev, next);
    const int n = static_cast<int>(chain.size());
    links.resize(n);
    joints.resize(n - 1);
    for (int s = 0; s < n; s++) {
      const int c = chain[s];
      ChainLink &L = links[s];
      L.x = Eigen::Map<const Eigen::Vector3d>(x[c]);
      L.q = FiberNumerics::to_eigen(quat[c]);
      L.p = FiberNumerics::quat_axis(quat[c]);
      L.l = halflen[c];
      L.m = integ->mobility(radius[c], halflen[c]);
      L.F = Eigen::Map<const Eigen::Vector3d>(f[c]);
      L.T = Eigen::Map<const Eigen::Vector3d>(torque[c]);
      if (s > 0) {
        const double kb = kappa_bend(mol[c], 0.5 * (halflen[c] + halflen[chain[s - 1]]));
        joints[s - 1] = {FiberNumerics::to_eigen(rest[c]), kb, twist_ratio * kb};
      }
    }
    // joint gaps before the projection closes them (output 3)
    gaps.resize(n - 1);
    for (int s = 0; s + 1 < n; s++)
      gaps[s] = ((links[s].x + links[s].l * links[s].p) - (links[s + 1].x - links[s + 1].l * links[s + 1].p)).norm();
    if (project) {
      FiberNumerics::project_chain(links, dx);
      for (int s = 0; s < n; s++) {
        const int c = chain[s], o = atom->map(tag[c]);
        for (int k = 0; k < 3; k++) {
          x[c][k] += dx[s][k];
          if (o != c && o >= 0 && o < nlocal) x[o][k] += dx[s][k];
        }
        links[s].x += dx[s];
      }
    }
    const tagint fib = mol[i];
    const bool clustered = skip && fib > 0 && static_cast<size_t>(fib) < skip->size() && (*skip)[fib];
    if (clustered) solver.measure(links, joints, diag);
    else solver.solve(flow, links, joints, mode, dt, Fc, Tc, diag);
    if (!diag.ok)
      error->one(FLERR, fmt::format("Fix fiber/joint: the joint system of fiber {} is not positive "
                                    "definite (degenerate segments?)", mol[i]));
    const auto &rep = solver.report();
    for (int s = 0; s < n; s++) {
      const int o = atom->map(tag[chain[s]]);
      if (o < 0 || o >= nlocal) continue;
      done[o] = 1;
      for (int k = 0; k < 3 && !clustered; k++) {
        fcon[o][k] = Fc[s][k];
        tcon[o][k] = Tc[s][k];
      }
      if (s > 0) {    // joint s-1 is counted by the owner of its second segment
        const auto &r = rep[s - 1];
        sum_th += r.dtheta;
        sum_ph += r.dphi;
        max_gap = std::max(max_gap, gaps[s - 1]);
        max_res = std::max(max_res, r.residual);
        max_psi = std::max(max_psi, r.psi);
        njoint += 1.0;
      }
    }
  }
  // the projection moved owned segments and this rank's chain images; other
  // ghost images (and other ranks' copies) follow now, so that everything
  // after the solve (computes, output) sees one configuration
  if (project) comm->forward_comm();
  local_diag[0] = sum_th;
  local_diag[1] = sum_ph;
  local_diag[2] = max_gap;
  local_diag[3] = max_res;
  local_diag[4] = njoint;
  local_diag[5] = max_psi;
  diag_stamp = -1;
}

/* ----------------------------------------------------------------------
   1 mean |theta - theta_eq|, 2 mean |phi - phi_eq| over joints (rad),
   3 max joint gap before projection, 4 max residual of the solved rows,
   5 number of joints, 6 max |psi| (largest hinge deviation, rad)
------------------------------------------------------------------------- */

double FixFiberJoint::compute_vector(int n)
{
  if (diag_stamp != update->ntimestep) {
    double sums[3] = {local_diag[0], local_diag[1], local_diag[4]}, gs[3];
    double maxs[3] = {local_diag[2], local_diag[3], local_diag[5]}, gm[3];
    MPI_Allreduce(sums, gs, 3, MPI_DOUBLE, MPI_SUM, world);
    MPI_Allreduce(maxs, gm, 3, MPI_DOUBLE, MPI_MAX, world);
    global_diag[0] = gs[2] > 0 ? gs[0] / gs[2] : 0.0;
    global_diag[1] = gs[2] > 0 ? gs[1] / gs[2] : 0.0;
    global_diag[2] = gm[0];
    global_diag[3] = gm[1];
    global_diag[4] = gs[2];
    global_diag[5] = gm[2];
    diag_stamp = update->ntimestep;
  }
  return global_diag[n];
}

/* ---------------------------------------------------------------------- */

int FixFiberJoint::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  if (comm_mode == 0) {
    double **f = atom->f, **torque = atom->torque;
    for (int i = 0; i < n; i++) {
      const int j = list[i];
      for (int k = 0; k < 3; k++) buf[m++] = f[j][k];
      for (int k = 0; k < 3; k++) buf[m++] = torque[j][k];
    }
  } else {
    double **rest = AtomVecFiberSeg::rest_of(atom);
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 4; k++) buf[m++] = rest[list[i]][k];
  }
  return m;
}

void FixFiberJoint::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  if (comm_mode == 0) {
    double **f = atom->f, **torque = atom->torque;
    for (int i = first; i < first + n; i++) {
      for (int k = 0; k < 3; k++) f[i][k] = buf[m++];
      for (int k = 0; k < 3; k++) torque[i][k] = buf[m++];
    }
  } else {
    double **rest = AtomVecFiberSeg::rest_of(atom);
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 4; k++) rest[i][k] = buf[m++];
  }
}
