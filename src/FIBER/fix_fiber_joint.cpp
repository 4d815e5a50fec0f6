/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fix_fiber_joint.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "special.h"
#include "fiber_hinge.h"
#include "fiber_quaternion.h"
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
using FiberNumerics::LatticeImage;

namespace {
const double INF = std::numeric_limits<double>::infinity();
// a joint open by more than this (relative to the half-length) at the start
// of a run is an input error, not drift
const double GAP_TOL = 1.0e-6;

Eigen::Vector3d unwrapped(const double *x, const double *h, const LatticeImage &n)
{
  return Eigen::Map<const Eigen::Vector3d>(x) + FiberNumerics::lattice_vector(h, n);
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixFiberJoint::FixFiberJoint(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), stiff_mode(-1), stiff_value(0.0), twist_ratio(0.67), shape_explicit(false),
    implicit(true), theta_eq(0.0), phi_eq(0.0), max_segments(1), shear_rate(0.0), integrator_eta0(0.0),
    offsets(nullptr), nmax_offsets(0), offsets_stamp(-1), last_gap(0.0),
    last_residual(0.0), last_psi(0.0), diag_stamp(-1)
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

  comm_forward = 4;
  comm_reverse = 3;
  vector_flag = 1;
  size_vector = NOUTPUT;
  global_freq = 1;
  extvector = 0;
  for (double &d : global_diag) d = 0.0;
}

FixFiberJoint::~FixFiberJoint()
{
  memory->destroy(offsets);
}

int FixFiberJoint::setmask()
{
  return POST_NEIGHBOR;    // the rows are solved inside fix fiber/inertialess
}

/* ---------------------------------------------------------------------- */

void FixFiberJoint::init()
{
  if (modify->find_fix_by_style("^fiber/inertialess$") < 0)
    error->all(FLERR, "Fix fiber/joint needs fix fiber/inertialess (the joints are rows of its velocity solve)");
  if (force->newton_bond == 0)
    error->all(FLERR, "Fix fiber/joint needs newton_bond on (the bond direction i -> j gives the "
                      "order of the segments)");
  // delete_atoms (bond yes) leaves the 1-2 lists of the partners of deleted
  // segments as they were (this LAMMPS version does not rebuild them). The
  // lists name both ends of every bond, so they hold twice the bonds; where
  // they do not, they are built again, as special_bonds does
  bigint n12 = 0;
  for (int i = 0; i < atom->nlocal; i++) n12 += atom->nspecial[i][0];
  MPI_Allreduce(MPI_IN_PLACE, &n12, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (n12 != 2 * atom->nbonds) {
    Special special(lmp);
    special.build();
  }
  build_topology();
  fiber_tables();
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

/* per fiber ID: length, segments, jointed segments; and the ghost cutoff
   the solve needs: every segment of a fiber within reach of its middle one */

void FixFiberJoint::fiber_tables()
{
  const int nlocal = atom->nlocal;
  const tagint *mol = atom->molecule;
  const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  tagint mymax = 0, maxmol;
  for (int i = 0; i < nlocal; i++) mymax = std::max(mymax, mol[i]);
  MPI_Allreduce(&mymax, &maxmol, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  const int nf = static_cast<int>(maxmol) + 1;
  std::vector<double> len(nf, 0.0), lmax(nf, 0.0), lmax_all(nf);
  std::vector<int> cnt(nf, 0), jnt(nf, 0);
  for (int i = 0; i < nlocal; i++) {
    len[mol[i]] += 2.0 * halflen[i];
    lmax[mol[i]] = std::max(lmax[mol[i]], halflen[i]);
    cnt[mol[i]]++;
    if (prev[i] || next[i]) jnt[mol[i]]++;
  }
  fiber_length.assign(nf, 0.0);
  fiber_count.assign(nf, 0);
  fiber_joints.assign(nf, 0);
  MPI_Allreduce(len.data(), fiber_length.data(), nf, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(lmax.data(), lmax_all.data(), nf, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(cnt.data(), fiber_count.data(), nf, MPI_INT, MPI_SUM, world);
  MPI_Allreduce(jnt.data(), fiber_joints.data(), nf, MPI_INT, MPI_SUM, world);
  max_segments = 1;
  double reach = 0.0;
  for (int m = 0; m < nf; m++) {
    max_segments = std::max(max_segments, fiber_count[m]);
    if (fiber_joints[m] < 2) continue;
    // centres along the chain are 2 l apart at most: the farthest one is
    // n - 1 - (n-1)/2 joints from the middle segment
    const int n = fiber_count[m];
    reach = std::max(reach, 2.0 * lmax_all[m] * (n - 1 - anchor_position(n)));
  }
  if (comm->nprocs == 1 || reach == 0.0) return;    // one rank owns every segment
  // the rank that owns a fiber's middle segment solves the fiber from copies
  // of all its segments: they must be ghosts there (1 % for round-off)
  const double need = 1.01 * reach;
  const double cut = std::max(comm->cutghostuser, neighbor->cutneighmax);
  if (cut >= need) return;
  if (comm->cutghostuser > 0.0)
    error->all(FLERR, fmt::format("Fix fiber/joint: the communication cutoff {} is shorter than the reach of "
                                  "the longest fiber from its middle segment ({:.6g}); set comm_modify cutoff "
                                  "{:.6g} or more, or leave it unset", cut, reach, need));
  comm->cutghostuser = need;
  if (comm->me == 0)
    utils::logmesg(lmp, "fix {} (fiber/joint): communication cutoff set to {:.6g}, the reach of the longest "
                        "fiber from its middle segment\n", id, need);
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

void FixFiberJoint::setup_run(double eta0, double gdot, int integrator_groupbit, const char *integrator_id)
{
  integrator_eta0 = eta0;
  shear_rate = gdot;
  if (stiff_mode == SEFF && !(shear_rate > 0.0))
    error->all(FLERR, "Fix fiber/joint seff needs the shear rate of a fix deform, and the box is not "
                      "deforming (no fix deform, or 'run 0', for which fix deform sets no rate); give the "
                      "stiffness as kappa or ei instead");
  const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  for (int i = 0; i < atom->nlocal; i++)
    if ((prev[i] || next[i]) && (!(atom->mask[i] & groupbit) || !(atom->mask[i] & integrator_groupbit)))
      error->one(FLERR, fmt::format("Fix fiber/joint: jointed segment {} is not in the group of fix {} "
                                    "or of fix {}; both must hold every segment of every jointed fiber",
                                    atom->tag[i], id, integrator_id));
  set_rest_rotations();
  build_chains();    // again: the stiffness is known now

  // every jointed fiber has its middle segment on some rank (else its joints
  // form a loop), and its joints are closed
  const int nf = static_cast<int>(fiber_count.size());
  std::vector<int> mine(nf, 0), all(nf);
  for (int c = 0; c < list.size(); c++) mine[list.fiber[c]] = 1;
  MPI_Allreduce(mine.data(), all.data(), nf, MPI_INT, MPI_MAX, world);
  for (int m = 0; m < nf; m++)
    if (fiber_joints[m] > 0 && !all[m])
      error->all(FLERR, fmt::format("Fix fiber/joint: the joints of fiber {} form a loop; a fiber is an open chain", m));
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  for (int c = 0; c < list.size(); c++)
    for (int e = list.first[c]; e + 1 < list.first[c + 1]; e++) {
      const int i = list.atom[e], j = list.atom[e + 1];
      const double gap = joint_gap(e);
      if (gap > GAP_TOL * std::max(halflen[i], halflen[j]))
        error->one(FLERR, fmt::format("Fix fiber/joint: joint {} -> {} is open by {} (the + end of {} must meet "
                                      "the - end of {})", atom->tag[i], atom->tag[j], gap, atom->tag[i],
                                      atom->tag[j]));
    }
}

/* the gap of the joint between the entries e and e + 1 of a chain of the
   list, at the current positions of the atoms and their ghosts */

double FixFiberJoint::joint_gap(int e) const
{
  double **x = atom->x, **quat = AtomVecFiberSeg::quat_of(atom);
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  const int i = list.atom[e], j = list.atom[e + 1];
  return ((unwrapped(x[i], domain->h, list.image[e]) + halflen[i] * FiberNumerics::quat_axis(quat[i])) -
          (unwrapped(x[j], domain->h, list.image[e + 1]) - halflen[j] * FiberNumerics::quat_axis(quat[j])))
      .norm();
}

/* the largest joint gap of this rank's chains relative to the half-length
   (ghosts must be current): the drift the next projection will close */

double FixFiberJoint::local_max_gap() const
{
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  double gmax = 0.0;
  for (int c = 0; c < list.size(); c++)
    for (int e = list.first[c]; e + 1 < list.first[c + 1]; e++)
      gmax = std::max(gmax, joint_gap(e) / std::max(halflen[list.atom[e]], halflen[list.atom[e + 1]]));
  return gmax;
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
    else {
      const int j = atom->map(prev[i]);
      if (j < 0)
        error->one(FLERR, fmt::format("Fix fiber/joint: segment {} joined to {}, which is not within the "
                                      "communication cutoff (comm_modify cutoff)", prev[i], atom->tag[i]));
      Q = FiberNumerics::relative_rotation(quat[j], quat[i]);
    }
    if (Q.w() < 0) Q.coeffs() *= -1.0;
    r[0] = Q.w();
    r[1] = Q.x();
    r[2] = Q.y();
    r[3] = Q.z();
  }
  comm->forward_comm_fix(this, 4);    // ghosts need the rest rotations of this run now
}

/* ----------------------------------------------------------------------
   the fibers whose middle segment this rank owns (MODEL.md 7.6: one
   unwrapped frame per fiber, that of the middle segment): head to tail,
   local copies and their lattice images; checks the topology on the way
------------------------------------------------------------------------- */

void FixFiberJoint::setup_post_neighbor()
{
  build_chains();
}

void FixFiberJoint::post_neighbor()
{
  build_chains();
}

void FixFiberJoint::build_chains()
{
  list.clear();
  const tagint *prev = AtomVecFiberSeg::prev_of(atom), *next = AtomVecFiberSeg::next_of(atom);
  const tagint *tag = atom->tag, *mol = atom->molecule;
  double **x = atom->x, **quat = AtomVecFiberSeg::quat_of(atom);
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  const double *h = domain->h, *h_inv = domain->h_inv;
  const int *periodic = domain->periodicity;
  const int nlocal = atom->nlocal;
  // the nearest image is the joint partner unless a fiber spans half the box
  const double image_tol = 0.25 * std::min(domain->xprd, std::min(domain->yprd, domain->zprd));
  auto copy_of = [&](tagint t, tagint fib) {
    const int j = atom->map(t);
    if (j < 0)
      error->one(FLERR, fmt::format("Fix fiber/joint: segment {} of fiber {} is not within the communication "
                                    "cutoff of the rank that solves the fiber (set comm_modify cutoff to at "
                                    "least half the fiber length)", t, fib));
    return j;
  };
  // the partner j of a segment at u (a copy with axis p): its image, with
  // the joint offset sign * (l p + l_j p_j)
  auto step = [&](const Eigen::Vector3d &u, int i, int j, double sign, LatticeImage &n) {
    const Eigen::Vector3d off = sign * (halflen[i] * FiberNumerics::quat_axis(quat[i]) + halflen[j] * FiberNumerics::quat_axis(quat[j]));
    const Eigen::Vector3d d = Eigen::Map<const Eigen::Vector3d>(x[j]) - (u + off);
    n = FiberNumerics::nearest_image(h_inv, periodic, d);
    for (int k = 0; k < 3; k++) n[k] = -n[k];
    const Eigen::Vector3d uj = unwrapped(x[j], h, n);
    if ((uj - u - off).norm() > image_tol)
      error->one(FLERR, fmt::format("Fix fiber/joint: segments {} and {} are joined but {} apart (the joint is "
                                    "broken, or the box is too small for the fiber)", tag[i], tag[j], (uj - u).norm()));
    return uj;
  };
  std::vector<LatticeImage> back_image;
  for (int i = 0; i < nlocal; i++) {
    if (!(prev[i] || next[i])) continue;
    const tagint fib = mol[i];
    const int n = fiber_count[fib], pos = anchor_position(n);
    // i is the anchor if the head is exactly pos joints back
    int cur = i, k = 0;
    walk.clear();
    back_image.clear();
    Eigen::Vector3d u = Eigen::Map<const Eigen::Vector3d>(x[i]);
    walk.push_back(i);
    back_image.push_back({0, 0, 0});
    while (prev[cur] && k < pos) {
      const int j = copy_of(prev[cur], fib);
      LatticeImage img;
      u = step(u, cur, j, -1.0, img);
      cur = j;
      walk.push_back(cur);
      back_image.push_back(img);
      k++;
    }
    if (prev[cur] || k != pos) continue;    // not the middle segment
    // head to anchor, then on to the tail
    const int c = list.size();
    for (int w = static_cast<int>(walk.size()) - 1; w >= 0; w--) {
      list.atom.push_back(walk[w]);
      list.image.push_back(back_image[w]);
    }
    cur = i;
    u = Eigen::Map<const Eigen::Vector3d>(x[i]);
    int length = static_cast<int>(walk.size());
    while (next[cur]) {
      const int j = copy_of(next[cur], fib);
      if (mol[j] != fib)
        error->one(FLERR, fmt::format("Fix fiber/joint: the joint {} -> {} joins fiber {} to fiber {}; joints "
                                      "join consecutive segments of one fiber", tag[cur], next[cur], fib, mol[j]));
      if (prev[j] != tag[cur])
        error->one(FLERR, fmt::format("Fix fiber/joint: segments {} and {} are joined twice or inconsistently",
                                      tag[cur], next[cur]));
      if (++length > max_segments)
        error->one(FLERR, fmt::format("Fix fiber/joint: the joints of fiber {} form a loop; a fiber is an "
                                      "open chain", fib));
      LatticeImage img;
      u = step(u, cur, j, 1.0, img);
      cur = j;
      list.atom.push_back(cur);
      list.image.push_back(img);
    }
    if (length != n)
      error->one(FLERR, fmt::format("Fix fiber/joint: fiber {} has {} segments but only {} of them are "
                                    "joined into one chain with segment {}", fib, n, length, tag[i]));
    list.first.push_back(static_cast<int>(list.atom.size()));
    list.fiber.push_back(fib);
    list.head.push_back(tag[list.atom[list.first[c]]]);
    for (int e = list.first[c]; e < list.first[c + 1]; e++) {
      const bool last = e + 1 == list.first[c + 1];
      const double kb = last ? 0.0 : kappa_bend(fib, 0.5 * (halflen[list.atom[e]] + halflen[list.atom[e + 1]]));
      list.kb.push_back(kb);
      list.kt.push_back(twist_ratio * kb);
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixFiberJoint::record_solve(double gap_before, double residual, double psi, bool projected)
{
  if (projected) last_gap = gap_before;
  last_residual = residual;
  last_psi = psi;
  diag_stamp = -1;
}

/* ----------------------------------------------------------------------
   1 mean |theta - theta_eq|, 2 mean |phi - phi_eq| over joints (rad), from
   the current orientations; 3 max joint gap before the last projection,
   4 max residual of the solved rows, 5 number of joints, 6 max |psi|
   (largest hinge deviation, rad) of the last solve
------------------------------------------------------------------------- */

double FixFiberJoint::compute_vector(int n)
{
  // thermo and dump check the index; the library interface (extract_fix) does not
  if (n < 0 || n >= NOUTPUT)
    error->all(FLERR, fmt::format("Fix {} {} has outputs 1-{}; {} is out of range", id, style, NOUTPUT, n + 1));
  if (diag_stamp != update->ntimestep) {
    double **quat = AtomVecFiberSeg::quat_of(atom), **rest = AtomVecFiberSeg::rest_of(atom);
    double sums[3] = {0.0, 0.0, 0.0}, gs[3];
    for (int c = 0; c < list.size(); c++)
      for (int e = list.first[c]; e + 1 < list.first[c + 1]; e++) {
        const int a = list.atom[e], b = list.atom[e + 1];
        double th, ph, th0, ph0;
        FiberNumerics::bend_twist(FiberNumerics::relative_rotation(quat[a], quat[b]), th, ph);
        FiberNumerics::bend_twist(FiberNumerics::to_eigen(rest[b]), th0, ph0);
        double dph = ph - ph0;
        if (dph > M_PI) dph -= 2 * M_PI;
        if (dph < -M_PI) dph += 2 * M_PI;
        sums[0] += std::fabs(th - th0);
        sums[1] += std::fabs(dph);
        sums[2] += 1.0;
      }
    double maxs[3] = {last_gap, last_residual, last_psi}, gm[3];
    MPI_Allreduce(sums, gs, 3, MPI_DOUBLE, MPI_SUM, world);
    MPI_Allreduce(maxs, gm, 3, MPI_DOUBLE, MPI_MAX, world);
    global_diag[MEAN_BEND - 1] = gs[2] > 0 ? gs[0] / gs[2] : 0.0;
    global_diag[MEAN_TWIST - 1] = gs[2] > 0 ? gs[1] / gs[2] : 0.0;
    global_diag[GAP - 1] = gm[0];
    global_diag[RESIDUAL - 1] = gm[1];
    global_diag[JOINTS - 1] = gs[2];
    global_diag[HINGE_PSI - 1] = gm[2];
    diag_stamp = update->ntimestep;
  }
  return global_diag[n];
}

/* ---------------------------------------------------------------------- */

double **FixFiberJoint::centroid_offsets()
{
  if (offsets_stamp == update->ntimestep && nmax_offsets >= atom->nmax) return offsets;
  if (atom->nmax > nmax_offsets) {
    nmax_offsets = atom->nmax;
    memory->grow(offsets, nmax_offsets, 3, "fiber/joint:offsets");
  }
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) offsets[i][0] = offsets[i][1] = offsets[i][2] = 0.0;
  double **x = atom->x;
  for (int c = 0; c < list.size(); c++) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int e = list.first[c]; e < list.first[c + 1]; e++) centroid += unwrapped(x[list.atom[e]], domain->h, list.image[e]);
    centroid /= list.length(c);
    for (int e = list.first[c]; e < list.first[c + 1]; e++) {
      const Eigen::Vector3d dr = unwrapped(x[list.atom[e]], domain->h, list.image[e]) - centroid;
      for (int k = 0; k < 3; k++) offsets[list.atom[e]][k] = dr[k];
    }
  }
  if (comm->nprocs > 1) comm->reverse_comm_fix(this, 3);
  offsets_stamp = update->ntimestep;
  return offsets;
}

/* ---------------------------------------------------------------------- */

int FixFiberJoint::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  double **rest = AtomVecFiberSeg::rest_of(atom);
  int m = 0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 4; k++) buf[m++] = rest[list_[i]][k];
  return m;
}

void FixFiberJoint::unpack_forward_comm(int n, int first, double *buf)
{
  double **rest = AtomVecFiberSeg::rest_of(atom);
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < 4; k++) rest[i][k] = buf[m++];
}

int FixFiberJoint::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < 3; k++) buf[m++] = offsets[i][k];
  return m;
}

void FixFiberJoint::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) offsets[list_[i]][k] += buf[m++];
}
