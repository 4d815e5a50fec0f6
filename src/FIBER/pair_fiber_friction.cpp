/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "pair_fiber_friction.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "error.h"
#include "fiber_quaternion.h"
#include "domain.h"
#include "fiber_flow.h"
#include "fiber_segment_contact.h"
#include "fiber_segment_velocity.h"
#include "fix.h"
#include "fmt/format.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_fiber_friction_file.h"
#include "update.h"

#include <cmath>
#include <limits>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

namespace {
constexpr double MY_PI = 3.14159265358979323846;
enum { CONSTANT = 0, SCALED = 1 };
// default gap cutoff: a h_c = 20, force below e^-20 = 2e-9 of F (MODEL.md 2.6)
constexpr double DEFAULT_AHC = 20.0;
// friction rows by default where a h < 5, F_N > e^-5 F = 0.0067 F: the
// contacts the flow loads (a h ~ 3-5). The weak tail beyond (surfaces apart
// by fluid) would stick at mu_s = 20 and give straight rigid rods a friction
// effect the paper does not find (pair doc, "Friction range")
constexpr double DEFAULT_AHF = 5.0;
// normal implicit: by default contacts whose gap relaxation rate times dt
// exceeds 1 get the implicit row. Below it the explicit step of the contact
// is stable with a margin of 2 (euler, heun) and damps it to at most half per
// step; eta_sp of the base scene has the same error for thresholds 0 to 2 at
// dt gdot = 0.004 and 0.01 (bench_friction, bench/README.md), and fewer
// implicit rows mean fewer and smaller clusters in the velocity solve
// (0.05 before: most loaded contacts had rows, at a quarter more step cost)
constexpr double DEFAULT_IMPLICIT_RATE_DT = 1.0;
}    // namespace

/* ---------------------------------------------------------------------- */

PairFiberFriction::PairFiberFriction(LAMMPS *lmp) :
    Pair(lmp), law(nullptr), Fcoef(nullptr), acoef(nullptr), hcut(nullptr), mu_s(nullptr),
    mu_k(nullptr), hcut_global(-1.0), exclude_fiber(0), normal_implicit(0), implicit_rate_dt(DEFAULT_IMPLICIT_RATE_DT), friction_gap(-1.0), scaled(false), gdot(0.0), maxl(0.0), maxb(0.0),
    have_mobility(false), fcontact(nullptr), fcontact_summed(true), nmax_contact(0), recording(false), axis(nullptr)
{
  for (double &w : contact_virial) w = 0.0;
  for (double &w : normal_virial) w = 0.0;
  comm_reverse = 5;
  single_enable = 0;
  restartinfo = 1;
  no_virial_fdotr_compute = 1;    // forces act at contact points: tally per pair
  writedata = 0;
  nextra = 2;    // compute pair: number of contacts, sum of normal forces
  pvector = new double[nextra];
}

PairFiberFriction::~PairFiberFriction()
{
  delete[] pvector;
  memory->destroy(fcontact);
  memory->destroy(axis);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(law);
    memory->destroy(Fcoef);
    memory->destroy(acoef);
    memory->destroy(hcut);
    memory->destroy(mu_s);
    memory->destroy(mu_k);
  }
}

void PairFiberFriction::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(law, n + 1, n + 1, "pair:law");
  memory->create(Fcoef, n + 1, n + 1, "pair:F");
  memory->create(acoef, n + 1, n + 1, "pair:a");
  memory->create(hcut, n + 1, n + 1, "pair:hcut");
  memory->create(mu_s, n + 1, n + 1, "pair:mu_s");
  memory->create(mu_k, n + 1, n + 1, "pair:mu_k");
}

/* ----------------------------------------------------------------------
   pair_style fiber/friction [cutoff h_c] [exclude none|fiber]
------------------------------------------------------------------------- */

void PairFiberFriction::settings(int narg, char **arg)
{
  const std::string usage = "; usage: pair_style fiber/friction [cutoff <h_c>] [exclude none|fiber] "
                            "[normal explicit|implicit] [implicit_rate <rate*dt>] [friction_cutoff <h_f>]";
  for (int iarg = 0; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "Pair style fiber/friction keyword " + key + " needs a value" + usage);
    if (key == "cutoff") {
      hcut_global = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(hcut_global > 0.0))
        error->all(FLERR, fmt::format("Pair style fiber/friction cutoff = {} is not allowed; the gap "
                                      "cutoff must be > 0", arg[iarg + 1]));
    } else if (key == "exclude") {
      if (strcmp(arg[iarg + 1], "none") == 0) exclude_fiber = 0;
      else if (strcmp(arg[iarg + 1], "fiber") == 0) exclude_fiber = 1;
      else
        error->all(FLERR, fmt::format("Pair style fiber/friction exclude {} is unknown; allowed: none "
                                      "(default: only joined segments are excluded), fiber", arg[iarg + 1]));
    } else if (key == "friction_cutoff") {
      friction_gap = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(friction_gap > 0.0))
        error->all(FLERR, fmt::format("Pair style fiber/friction friction_cutoff = {} is not allowed; the gap "
                                      "below which contacts have friction must be > 0 (default: 5/a)",
                                      arg[iarg + 1]));
    } else if (key == "implicit_rate") {
      implicit_rate_dt = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(implicit_rate_dt >= 0.0))
        error->all(FLERR, fmt::format("Pair style fiber/friction implicit_rate = {} is not allowed; it must be "
                                      ">= 0 (default 1; 0: every contact in the cutoff)", arg[iarg + 1]));
    } else if (key == "normal") {
      if (strcmp(arg[iarg + 1], "explicit") == 0) normal_implicit = 0;
      else if (strcmp(arg[iarg + 1], "implicit") == 0) normal_implicit = 1;
      else
        error->all(FLERR, fmt::format("Pair style fiber/friction normal {} is unknown; allowed: explicit "
                                      "(default), implicit", arg[iarg + 1]));
    } else {
      error->all(FLERR, "Pair style fiber/friction keyword " + key + " is unknown" + usage);
    }
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J F a [mu_s [mu_k]]
   pair_coeff I J scaled F* a* [mu_s [mu_k]]   F = F* pi eta0 l b gdot, a = a* / b
   (the paper's law, Switzer & Klingenberg 2003: scaled 900 20)
------------------------------------------------------------------------- */

void PairFiberFriction::coeff(int narg, char **arg)
{
  const std::string usage = "; usage: pair_coeff I J <F> <a> [mu_s [mu_k]] or pair_coeff I J scaled "
                            "<F*> <a*> [mu_s [mu_k]]";
  if (narg >= 3 && strcmp(arg[2], "file") == 0) {    // a set of a potential file
    auto words = fiber_friction_file_args(lmp, narg, arg);
    std::vector<char *> args;
    for (auto &w : words) args.push_back(&w[0]);
    coeff(static_cast<int>(args.size()), args.data());
    return;
  }
  if (narg < 4) error->all(FLERR, "Incorrect args for pair coefficients of fiber/friction" + usage);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  int iarg = 2, mode = CONSTANT;
  if (strcmp(arg[2], "scaled") == 0) {
    mode = SCALED;
    iarg = 3;
  }
  if (narg < iarg + 2 || narg > iarg + 4)
    error->all(FLERR, "Incorrect args for pair coefficients of fiber/friction" + usage);
  const double F = utils::numeric(FLERR, arg[iarg], false, lmp);
  const double a = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
  const double ms = narg > iarg + 2 ? utils::numeric(FLERR, arg[iarg + 2], false, lmp) : 0.0;
  const double mk = narg > iarg + 3 ? utils::numeric(FLERR, arg[iarg + 3], false, lmp) : 0.0;
  if (!(F >= 0.0))
    error->all(FLERR, fmt::format("Pair fiber/friction force coefficient {} is not allowed; it must be >= 0", arg[iarg]));
  if (!(a > 0.0))
    error->all(FLERR, fmt::format("Pair fiber/friction decay coefficient {} is not allowed; it must be > 0", arg[iarg + 1]));
  if (!(ms >= 0.0) || !(mk >= 0.0) || mk > ms)
    error->all(FLERR, fmt::format("Pair fiber/friction mu_s = {}, mu_k = {} are not allowed; need "
                                  "0 <= mu_k <= mu_s", ms, mk));
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      law[i][j] = mode;
      Fcoef[i][j] = F;
      acoef[i][j] = a;
      mu_s[i][j] = ms;
      mu_k[i][j] = mk;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients of fiber/friction" + usage);
}

/* ---------------------------------------------------------------------- */

void PairFiberFriction::init_style()
{
  const double *halflen = AtomVecFiberSeg::halflen_of(atom);
  if (!halflen) error->all(FLERR, "Pair style fiber/friction requires atom_style fiberseg");
  if (force->special_lj[1] != 0.0 || force->special_lj[2] != 1.0 || force->special_lj[3] != 1.0)
    error->all(FLERR, "Pair style fiber/friction needs special_bonds lj 0.0 1.0 1.0: joined segments "
                      "(1-2) are excluded from contacts, all others interact");
  neighbor->request(this, instance_me);

  // static friction rows only if some type pair has mu_s > 0 (MODEL.md 2.7)
  bool fric = false;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j] && mu_s[i][j] > 0.0) fric = true;
  if ((fric || normal_implicit) && !force->newton_pair)
    error->all(FLERR, fmt::format("Pair style fiber/friction with {} needs newton_pair on (each contact "
                                  "is recorded once, by the owner of its first segment)",
                                  fric ? "static friction (mu_s > 0)" : "normal implicit"));
  recording = fric || normal_implicit;
  records.clear();

  // the scaled law needs eta0 and the shear rate (MODEL.md 1.4): at setup()
  scaled = false;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j] && law[i][j] == SCALED) scaled = true;

  // largest segment, for the neighbor cutoff on centre distances
  double mine[2] = {0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++) {
    mine[0] = std::max(mine[0], halflen[i]);
    mine[1] = std::max(mine[1], atom->radius[i]);
  }
  double all[2];
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MAX, world);
  maxl = all[0];
  maxb = all[1];
}

/* the rate of fix deform is set in its init(), after the pair styles';
   the mobility (eta0, r_e) is that of fix fiber/inertialess */

void PairFiberFriction::setup()
{
  have_mobility = false;
  const int ifix = modify->find_fix_by_style("^fiber/inertialess$");
  if (ifix >= 0) {
    int dim;
    const auto *m = static_cast<const FiberNumerics::MobilityModel *>(modify->fix[ifix]->extract("mobility", dim));
    if (m) {
      mobility = *m;
      mobility.forget();
      have_mobility = true;
    }
  }
  const double hbox[6] = {domain->xprd, domain->yprd, domain->zprd, domain->yz, domain->xz, domain->xy};
  const FiberNumerics::AmbientFlow flow = FiberNumerics::ambient_flow(hbox, domain->h_rate, domain->h_ratelo, domain->boxlo);
  gdot = std::sqrt(2.0 * (flow.E.array() * flow.E.array()).sum());
  if (!scaled) return;
  if (!have_mobility)
    error->all(FLERR, "Pair fiber/friction 'scaled' coefficients need fix fiber/inertialess (eta0)");
  if (!(gdot > 0.0))
    error->all(FLERR, "Pair fiber/friction 'scaled' coefficients scale with the shear rate of fix "
                      "deform, and the box is not deforming (or 'run 0'); give F and a instead");
}

/* gap cutoff of the type pair (scaled law: a = a* / b with the largest b) */

double PairFiberFriction::gap_cutoff(int i, int j) const
{
  if (hcut_global > 0.0) return hcut_global;
  const double a = law[i][j] == SCALED ? acoef[i][j] / std::max(maxb, 1e-300) : acoef[i][j];
  return DEFAULT_AHC / a;
}

double PairFiberFriction::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, fmt::format("Pair fiber/friction: no pair_coeff for types {} {}", i, j));
  hcut[i][j] = gap_cutoff(i, j);
  law[j][i] = law[i][j];
  Fcoef[j][i] = Fcoef[i][j];
  acoef[j][i] = acoef[i][j];
  mu_s[j][i] = mu_s[i][j];
  mu_k[j][i] = mu_k[i][j];
  hcut[j][i] = hcut[i][j];
  // centres closer than l_i + l_j + b_i + b_j + h_c can be in contact
  return 2.0 * (maxl + maxb) + hcut[i][j];
}

/* ----------------------------------------------------------------------
   relative normal mobility m_n of two segments at a contact (MODEL.md 7.1):
   the gap relaxes at a F e^(-a h) m_n
------------------------------------------------------------------------- */

double PairFiberFriction::relative_normal_mobility(int i, int j, const Eigen::Vector3d &pi, const Eigen::Vector3d &pj,
                                                   double si, double tj, const Eigen::Vector3d &n)
{
  const double *radius = atom->radius, *halflen = AtomVecFiberSeg::halflen_of(atom);
  const FiberNumerics::SegmentMobility mi = mobility.of(radius[i], halflen[i]);
  const FiberNumerics::SegmentMobility &mj = mobility.of(radius[j], halflen[j]);
  const double ci = pi.dot(n), cj = pj.dot(n);
  return mi.mu_t_perp + (mi.mu_t_par - mi.mu_t_perp) * ci * ci + mi.mu_r_perp * si * si * (1.0 - ci * ci) +
      mj.mu_t_perp + (mj.mu_t_par - mj.mu_t_perp) * cj * cj + mj.mu_r_perp * tj * tj * (1.0 - cj * cj);
}

/* ----------------------------------------------------------------------
   normal force on i from j: -F exp(-a h) n at the closest axis points,
   torques (c - r) x F, equal and opposite on j (MODEL.md 1.4, 2.6); the
   contacts with rows in the velocity solve are recorded
------------------------------------------------------------------------- */

void PairFiberFriction::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  prepare_atoms();
  double **x = atom->x, **f = atom->f, **torque = atom->torque;
  const double *halflen = AtomVecFiberSeg::halflen_of(atom), *radius = atom->radius;
  const int *type = atom->type;
  const tagint *mol = atom->molecule;
  const int nlocal = atom->nlocal, newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const double dt = step_dt > 0.0 ? step_dt : update->dt;
  double ncontact = 0.0, fsum = 0.0;
  double W[6] = {0, 0, 0, 0, 0, 0};
  records.clear();
  explicit_rate_max = 0.0;
  deepest_ah = std::numeric_limits<double>::infinity();

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii], itype = type[i];
    const Eigen::Map<const Eigen::Vector3d> ri(x[i]), pi(axis[i]);
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      // joined segments (1-2) never touch, whatever the special factors
      // kept them in the list for (e.g. a non-zero coul factor)
      if (sbmask(jlist[jj]) == 1) continue;
      const int j = jlist[jj] & NEIGHMASK, jtype = type[j];
      if (exclude_fiber && mol[i] == mol[j]) continue;
      const Eigen::Map<const Eigen::Vector3d> rj(x[j]), pj(axis[j]);
      // no contact if the centres are farther apart than both reaches
      const double reach = halflen[i] + halflen[j] + radius[i] + radius[j] + hcut[itype][jtype];
      if ((ri - rj).squaredNorm() >= reach * reach) continue;
      const FiberNumerics::SegmentContact c = FiberNumerics::segment_contact(ri, pi, halflen[i], rj, pj, halflen[j]);
      const double h = c.d - radius[i] - radius[j];
      if (h >= hcut[itype][jtype]) continue;
      double a;
      const double fn = normal_force(itype, jtype, 0.5 * (halflen[i] + halflen[j]), 0.5 * (radius[i] + radius[j]), h, a);
      deepest_ah = std::min(deepest_ah, a * h);
      const Eigen::Vector3d Fi = -fn * c.n;    // on i, pointing away from j
      const Eigen::Vector3d Ti = (c.s * pi).cross(Fi);
      const bool both = j < nlocal || newton_pair;
      for (int k = 0; k < 3; k++) {
        f[i][k] += Fi[k];
        torque[i][k] += Ti[k];
        fcontact[i][k] += Fi[k];
      }
      if (both) {
        const Eigen::Vector3d Tj = (c.t * pj).cross(-Fi);
        for (int k = 0; k < 3; k++) {
          f[j][k] -= Fi[k];
          torque[j][k] += Tj[k];
          fcontact[j][k] -= Fi[k];
        }
      }
      // contact virial (x_i - x_j) F_ij, j the image of the neighbor list
      const double share = both ? 1.0 : 0.5;
      const Eigen::Vector3d rij = ri - rj;
      W[0] += share * rij[0] * Fi[0];
      W[1] += share * rij[1] * Fi[1];
      W[2] += share * rij[2] * Fi[2];
      W[3] += share * 0.5 * (rij[0] * Fi[1] + rij[1] * Fi[0]);
      W[4] += share * 0.5 * (rij[0] * Fi[2] + rij[2] * Fi[0]);
      W[5] += share * 0.5 * (rij[1] * Fi[2] + rij[2] * Fi[1]);
      ncontact += share;
      fsum += share * fn;
      // relaxation rate of the gap times dt (MODEL.md 7.1): an explicit step
      // needs rate * dt < 2 (euler, heun), < 1 (ab2)
      // (over the run's timestep: in the sub-steps of fix fiber/inertialess
      // the contacts keep the rows of a whole step, set up for the sub-step)
      const double rate = have_mobility ? a * fn * relative_normal_mobility(i, j, pi, pj, c.s, c.t, c.n) : 0.0;
      const double rate_dt = rate * update->dt;
      fcontact[i][3] += 1.0;
      fcontact[i][4] = std::max(fcontact[i][4], rate_dt);
      if (both) {
        fcontact[j][3] += 1.0;
        fcontact[j][4] = std::max(fcontact[j][4], rate_dt);
      }
      // rows of the velocity solve: friction (mu_s > 0), and the linearly
      // implicit normal force of stiff contacts, compliance 1/(a dt F_N)
      const bool implicit_row = normal_implicit && rate_dt > implicit_rate_dt;
      const bool friction_row =
          mu_s[itype][jtype] > 0.0 && (friction_gap < 0.0 ? a * h < DEFAULT_AHF : h < friction_gap);
      if (recording && (friction_row || implicit_row))
        record_contact(i, j, c, fn, a, friction_row, implicit_row ? 1.0 / (a * dt * fn) : 0.0);
      else
        explicit_rate_max = std::max(explicit_rate_max, rate);
      // virial (x_i - x_j) F_i with the segment centres, as for rigid bodies
      if (evflag) ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, Fi[0], Fi[1], Fi[2], rij[0], rij[1], rij[2]);
    }
  }
  pvector[0] = ncontact;
  pvector[1] = fsum;

  for (int k = 0; k < 6; k++) normal_virial[k] = W[k];
  fcontact_summed = !newton_pair;    // else when extract reads it
}

/* per local and ghost atom: contact force and counts zeroed, the axis p of
   this force evaluation */

void PairFiberFriction::prepare_atoms()
{
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const int nall = atom->nlocal + atom->nghost;
  if (atom->nmax > nmax_contact) {
    nmax_contact = atom->nmax;
    memory->grow(fcontact, nmax_contact, 5, "pair:fcontact");
    memory->grow(axis, nmax_contact, 3, "pair:axis");
  }
  for (int i = 0; i < nall; i++) {
    for (int k = 0; k < 5; k++) fcontact[i][k] = 0.0;
    const Eigen::Vector3d p = FiberNumerics::quat_axis(quat[i]);
    axis[i][0] = p[0], axis[i][1] = p[1], axis[i][2] = p[2];
  }
}

/* F exp(-a h) of a type pair at gap h (MODEL.md 2.6); the scaled law takes
   the mean half-length l and radius b of the two segments. a: the decay
   rate used */

double PairFiberFriction::normal_force(int itype, int jtype, double l, double b, double h, double &a) const
{
  double F = Fcoef[itype][jtype];
  a = acoef[itype][jtype];
  if (law[itype][jtype] == SCALED) {
    F *= MY_PI * mobility.eta0 * l * b * gdot;
    a /= b;
  }
  return F * std::exp(-a * h);
}

/* the contact of i and the image j of the neighbor list as rows of the
   velocity solve: friction acts at the gap midpoint (MODEL.md 2.6), levers
   from the centres of i and of j; compliance > 0: implicit normal row */

void PairFiberFriction::record_contact(int i, int j, const FiberNumerics::SegmentContact &c, double fn, double a,
                                       bool friction_row, double compliance)
{
  const Eigen::Map<const Eigen::Vector3d> ri(atom->x[i]), rj(atom->x[j]);
  const Eigen::Vector3d mid = 0.5 * (c.ci + c.cj), ra = mid - ri, rb = mid - rj, dx = rj - ri;
  const int itype = atom->type[i], jtype = atom->type[j];
  FiberNumerics::ContactRecord R;
  R.tag_a = atom->tag[i];
  R.tag_b = atom->tag[j];
  R.fiber_a = atom->molecule[i];
  R.fiber_b = atom->molecule[j];
  for (int k = 0; k < 3; k++) {
    R.ra[k] = ra[k];
    R.rb[k] = rb[k];
    R.n[k] = c.n[k];
    R.dx[k] = dx[k];
  }
  R.fn = fn;
  R.mu_s = friction_row ? mu_s[itype][jtype] : 0.0;
  R.mu_k = friction_row ? mu_k[itype][jtype] : 0.0;
  R.compliance = compliance;
  R.decay = a;
  records.push_back(R);
}

/* the contact force of ghosts goes to their owners */

int PairFiberFriction::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < 5; k++) buf[m++] = fcontact[i][k];
  return m;
}

void PairFiberFriction::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    double *fc = fcontact[list[i]];
    for (int k = 0; k < 4; k++) fc[k] += buf[m++];
    fc[4] = std::max(fc[4], buf[m++]);    // a maximum, not a sum
  }
}

/* for compute stress/slenderbody and compute fiber/contact/atom:
   "contact_virial" (6, this rank's share of the normal forces; the friction
   part is the velocity solve's, fix fiber/inertialess), "fcontact" (per
   atom: normal contact force 0-2, number of contacts 3, largest gap
   relaxation rate times dt 4, of the last force evaluation; with newton
   on, the first read after a force evaluation adds the ghosts' share into
   their owners, a reverse communication: every rank must read it, as the
   computes do) */

void *PairFiberFriction::extract(const char *name, int &dim)
{
  if (strcmp(name, "contact_virial") == 0) {
    for (int k = 0; k < 6; k++) contact_virial[k] = normal_virial[k];
    dim = 1;
    return contact_virial;
  }
  if (strcmp(name, "fcontact") == 0) {
    if (!fcontact_summed) {
      comm->reverse_comm_pair(this);
      fcontact_summed = true;
    }
    dim = 2;
    return fcontact;
  }
  return nullptr;
}

/* ---------------------------------------------------------------------- */

void PairFiberFriction::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&law[i][j], sizeof(int), 1, fp);
        const double v[4] = {Fcoef[i][j], acoef[i][j], mu_s[i][j], mu_k[i][j]};
        fwrite(v, sizeof(double), 4, fp);
      }
    }
}

void PairFiberFriction::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        double v[4];
        if (me == 0) {
          utils::sfread(FLERR, &law[i][j], sizeof(int), 1, fp, nullptr, error);
          utils::sfread(FLERR, v, sizeof(double), 4, fp, nullptr, error);
        }
        MPI_Bcast(&law[i][j], 1, MPI_INT, 0, world);
        MPI_Bcast(v, 4, MPI_DOUBLE, 0, world);
        Fcoef[i][j] = v[0];
        acoef[i][j] = v[1];
        mu_s[i][j] = v[2];
        mu_k[i][j] = v[3];
      }
    }
}

/* settings: h_c and exclude, then (files since the friction solve) a tag
   and normal, implicit_rate, friction_cutoff. An older file has the first
   coefficient flag (0 or 1) where the tag is: it is read again as such, and
   the newer settings take their defaults. */

namespace {
constexpr int SETTINGS_TAG = 0x46494232;    // "FIB2"
}

void PairFiberFriction::write_restart_settings(FILE *fp)
{
  fwrite(&hcut_global, sizeof(double), 1, fp);
  fwrite(&exclude_fiber, sizeof(int), 1, fp);
  fwrite(&SETTINGS_TAG, sizeof(int), 1, fp);
  fwrite(&normal_implicit, sizeof(int), 1, fp);
  fwrite(&implicit_rate_dt, sizeof(double), 1, fp);
  fwrite(&friction_gap, sizeof(double), 1, fp);
}

void PairFiberFriction::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &hcut_global, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &exclude_fiber, sizeof(int), 1, fp, nullptr, error);
    int tag = 0;
    utils::sfread(FLERR, &tag, sizeof(int), 1, fp, nullptr, error);
    if (tag == SETTINGS_TAG) {
      utils::sfread(FLERR, &normal_implicit, sizeof(int), 1, fp, nullptr, error);
      utils::sfread(FLERR, &implicit_rate_dt, sizeof(double), 1, fp, nullptr, error);
      utils::sfread(FLERR, &friction_gap, sizeof(double), 1, fp, nullptr, error);
    } else {
      if (fseek(fp, -static_cast<long>(sizeof(int)), SEEK_CUR) != 0)
        error->one(FLERR, "Pair fiber/friction: cannot read the settings of this restart file");
      normal_implicit = 0;
      implicit_rate_dt = DEFAULT_IMPLICIT_RATE_DT;
      friction_gap = -1.0;
    }
  }
  MPI_Bcast(&hcut_global, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&exclude_fiber, 1, MPI_INT, 0, world);
  MPI_Bcast(&normal_implicit, 1, MPI_INT, 0, world);
  MPI_Bcast(&implicit_rate_dt, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&friction_gap, 1, MPI_DOUBLE, 0, world);
}
