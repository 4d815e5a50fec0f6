// SPDX-License-Identifier: GPL-2.0-only
// Static friction of pair fiber/friction in the velocity solve (MODEL.md 2.7,
// 7.5, 7.8 step 7): a contact sticks (zero tangential relative velocity at the
// contact point) inside the Coulomb disc and slides at its bound otherwise;
// mu_k = 0 sliding and mu_s = 0 are frictionless exactly; a contact through a
// sheared periodic boundary behaves as the same contact inside the box; the
// result does not depend on the numbering of the segments.
#include "fiber_data.h"
#include "lammps_fixture.h"

#include "atom_vec_fiberseg.h"
#include "domain.h"
#include "neighbor.h"
#include "update.h"
#include "fiber_quaternion.h"
#include "fiber_segment_contact.h"
#include "pair_fiber_friction.h"

#include <algorithm>
#include <array>
#include <gtest/gtest.h>
#include <random>

using namespace FiberTest;

namespace {
// pressing force, and its contact law F e^(-a h): equilibrium gap ln(F/push)/a,
// a h = ln 4 < 2: within the default friction range
const double PUSH = 0.5, FN = 2.0, AN = 200.0;
const double GAP = 0.2 + std::log(FN / PUSH) / AN;

struct Crossed {
  double z1 = 10.0, x2 = 10.0, z2 = 10.0 + GAP, xz = 0.0, tangential = 0.1;
  std::string coeff = "", extra = "", run = "run 0";
};

// rod 1 along x, rod 2 along y above it, pressed together along z, rod 2
// pushed along x by 'tangential' (the force friction must transmit)
void crossed_rods(Lammps &L, const std::string &name, const Crossed &c)
{
  const auto qi = quat_from_axis(1, 0, 0), qj = quat_from_axis(0, 1, 0);
  write_data(tmp(name), 20.0, {{1, 1, 0.1, 1.0, qi[0], qi[1], qi[2], qi[3], 10, 10, c.z1},
                               {2, 1, 0.1, 1.0, qj[0], qj[1], qj[2], qj[3], c.x2, 10.3, c.z2}}, 1, c.xz);
  L.cmds("units lj\natom_style fiberseg\nread_data " + tmp(name) +
         "\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\npair_coeff * * 2.0 200.0 " + c.coeff +
         "\ngroup one id 1\ngroup two id 2\nfix p1 one addforce 0 0 " + std::to_string(PUSH) +
         "\nfix p2 two addforce " + std::to_string(c.tangential) + " 0 " + std::to_string(-PUSH) + "\n" + c.extra +
         "\nfix move all fiber/inertialess eta0 1.0 scheme euler\n" + c.run);
}

// tangential velocity of rod 2 against rod 1 at the gap midpoint; 'shift' is
// the lattice vector from rod 2's stored position to its touching image
Eigen::Vector3d slip(Lammps &L, const Eigen::Vector3d &shift = Eigen::Vector3d::Zero(),
                     const Eigen::Vector3d &image_velocity = Eigen::Vector3d::Zero())
{
  auto *atom = L.lmp->atom;
  double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(atom);
  const int i = L.local(1), j = L.local(2);
  const Eigen::Vector3d xi(atom->x[i]), xj = Eigen::Vector3d(atom->x[j]) + shift;
  const auto c = FiberNumerics::segment_contact(xi, FiberNumerics::quat_axis(q[i]), 1.0, xj,
                                                FiberNumerics::quat_axis(q[j]), 1.0);
  const Eigen::Vector3d mid = 0.5 * (c.ci + c.cj);
  const Eigen::Vector3d u = (Eigen::Vector3d(atom->v[j]) + image_velocity + Eigen::Vector3d(atom->omega[j]).cross(mid - xj)) -
      (Eigen::Vector3d(atom->v[i]) + Eigen::Vector3d(atom->omega[i]).cross(mid - xi));
  return u - c.n.dot(u) * c.n;
}

// the rate of the gap, n.(u_2 - u_1) at the contact point
double gap_rate(Lammps &L)
{
  auto *atom = L.lmp->atom;
  double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(atom);
  const int i = L.local(1), j = L.local(2);
  const Eigen::Vector3d xi(atom->x[i]), xj(atom->x[j]);
  const auto c = FiberNumerics::segment_contact(xi, FiberNumerics::quat_axis(q[i]), 1.0, xj,
                                                FiberNumerics::quat_axis(q[j]), 1.0);
  const Eigen::Vector3d mid = 0.5 * (c.ci + c.cj);
  const Eigen::Vector3d u = (Eigen::Vector3d(atom->v[j]) + Eigen::Vector3d(atom->omega[j]).cross(mid - xj)) -
      (Eigen::Vector3d(atom->v[i]) + Eigen::Vector3d(atom->omega[i]).cross(mid - xi));
  return c.n.dot(u);
}

Eigen::Vector3d friction_on(Lammps &L, int tag)
{
  int dim;
  double **ff = static_cast<double **>(L.fix("move")->extract("friction_force", dim));
  const int i = L.local(tag);
  return ff ? Eigen::Vector3d(ff[i][0], ff[i][1], ff[i][2]) : Eigen::Vector3d::Zero();
}
}    // namespace

TEST(Friction, StickHoldsTheContactPoint)
{
  // without friction the push makes rod 2 slide over rod 1
  Lammps L0;
  crossed_rods(L0, "stick0.data", Crossed());
  const double free_slip = slip(L0).norm();
  EXPECT_GT(free_slip, 1e-3);
  // mu_s = 5: the contact sticks; the relative tangential velocity at the
  // contact point is zero to round-off of the direct solve
  Crossed c;
  c.coeff = "5.0";
  Lammps L;
  crossed_rods(L, "stick.data", c);
  auto *move = L.fix("move");
  EXPECT_EQ(output(move, FixFiberInertialess::STICKING), 1.0);    // sticking
  EXPECT_EQ(output(move, FixFiberInertialess::SLIDING), 0.0);    // sliding
  EXPECT_EQ(output(move, FixFiberInertialess::PASSES), 1.0);    // one active-set pass
  EXPECT_LT(output(move, FixFiberInertialess::CLUSTER_RESIDUAL), 1e-13);
  EXPECT_EQ(output(move, FixFiberInertialess::CLUSTERS), 1.0);    // one cluster
  EXPECT_EQ(output(move, FixFiberInertialess::LARGEST_CLUSTER), 2.0);    // of two segments
  // its contact problem: two friction rows, factorised dense (3 entries,
  // (2^2 + 1^2) / 2 multiply-adds); none without friction
  EXPECT_EQ(output(move, FixFiberInertialess::CONTACT_ROWS), 2.0);
  EXPECT_EQ(output(move, FixFiberInertialess::FACTOR_ENTRIES), 3.0);
  EXPECT_EQ(output(move, FixFiberInertialess::FACTOR_WORK), 2.5);
  EXPECT_EQ(output(L0.fix("move"), FixFiberInertialess::CONTACT_ROWS), 0.0);
  EXPECT_EQ(output(L0.fix("move"), FixFiberInertialess::FACTOR_ENTRIES), 0.0);
  EXPECT_LT(slip(L).norm(), 1e-13 * free_slip);
  // output 12: the change of the gap in one step, |hdot| dt
  const double hdt = std::fabs(gap_rate(L)) * L.lmp->update->dt;
  EXPECT_GT(hdt, 0.0);
  EXPECT_NEAR(output(move, FixFiberInertialess::GAP_CHANGE), hdt, 1e-12 * hdt + 1e-300);
  // the friction pair is equal and opposite, tangential, inside the disc
  const Eigen::Vector3d f1 = friction_on(L, 1), f2 = friction_on(L, 2);
  EXPECT_LT((f1 + f2).norm(), 1e-15);
  EXPECT_GT(f2.norm(), 1e-3);
  EXPECT_LT(std::fabs(f2.z()), 1e-14);
  EXPECT_LE(f2.norm(), 5.0 * PUSH * (1 + 1e-6));
  EXPECT_LT(f2.x(), 0.0);    // it holds rod 2 back against its push
}

TEST(Friction, ActiveSetChangesCountWhatMovedSinceTheSolveBefore)
{
  // the crossed pair sticks at mu_s 5 (the push needs 0.1, the disc holds
  // ~2.5); at mu_s 0.01 it slides (bound ~0.005). The fix's benchmark sums
  // (extract "active_set_changes", which starts them: slid in the solve
  // before, restuck, released, solves) compare each solve with the one
  // before (each run 0 solves once)
  Crossed c;
  c.coeff = "5.0";
  c.run = "";
  Lammps L;
  crossed_rods(L, "churn.data", c);
  auto *move = L.fix("move");
  int dim = -1;
  const double *sums = static_cast<const double *>(move->extract("active_set_changes", dim));    // counts from now on
  ASSERT_NE(sums, nullptr);
  EXPECT_EQ(dim, 1);
  L.cmds("run 0");
  const auto counts = [&](double sticking, double slid_before, double restuck, double released, double solves) {
    EXPECT_EQ(output(move, FixFiberInertialess::STICKING), sticking);
    EXPECT_EQ(output(move, FixFiberInertialess::SLIDING), 1.0 - sticking);
    EXPECT_EQ(sums[0], slid_before);
    EXPECT_EQ(sums[1], restuck);
    EXPECT_EQ(sums[2], released);
    EXPECT_EQ(sums[3], solves);
  };
  counts(1.0, 0, 0, 0, 1);    // the first solve: nothing before it
  L.cmds("pair_coeff * * 2.0 200.0 0.01\nrun 0");
  counts(0.0, 0, 0, 1, 2);    // released: it stuck in the solve before
  L.cmds("run 0");
  counts(0.0, 1, 0, 1, 3);    // sliding in both
  L.cmds("pair_coeff * * 2.0 200.0 5.0\nrun 0");
  counts(1.0, 2, 1, 1, 4);    // restuck: it slid in the solve before
  L.cmds("run 0");
  counts(1.0, 2, 1, 1, 5);
}

TEST(Friction, FrictionCutoffLimitsTheFrictionRange)
{
  // F = 50: the pressed pair settles at the gap ln(100)/a = 0.023, a h = 4.6,
  // inside the default friction range a h < 5: it sticks; with
  // friction_cutoff 0.02 (below that gap) it has no friction row and moves
  // exactly as without friction
  auto pressed = [](Lammps &L, const std::string &name, const std::string &pair, const std::string &mu) {
    const auto qi = quat_from_axis(1, 0, 0), qj = quat_from_axis(0, 1, 0);
    const double gap = 0.2 + std::log(50.0 / PUSH) / AN;
    write_data(tmp(name), 20.0, {{1, 1, 0.1, 1.0, qi[0], qi[1], qi[2], qi[3], 10, 10, 10},
                                 {2, 1, 0.1, 1.0, qj[0], qj[1], qj[2], qj[3], 10, 10.3, 10 + gap}});
    L.cmds("units lj\natom_style fiberseg\nread_data " + tmp(name) + "\nspecial_bonds lj 0.0 1.0 1.0\n" + pair +
           "\npair_coeff * * 50.0 200.0 " + mu + "\ngroup one id 1\ngroup two id 2\nfix p1 one addforce 0 0 0.5\n"
           "fix p2 two addforce 0.1 0 -0.5\nfix move all fiber/inertialess eta0 1.0 scheme euler\nrun 0");
  };
  Lammps L0, Ld, Ln;
  pressed(L0, "range0.data", "pair_style fiber/friction", "");
  pressed(Ld, "ranged.data", "pair_style fiber/friction", "5.0");
  pressed(Ln, "rangen.data", "pair_style fiber/friction friction_cutoff 0.02", "5.0");
  EXPECT_EQ(output(Ld.fix("move"), FixFiberInertialess::STICKING), 1.0);
  EXPECT_LT(slip(Ld).norm(), 1e-13 * slip(L0).norm());
  EXPECT_EQ(output(Ln.fix("move"), FixFiberInertialess::STICKING) + output(Ln.fix("move"), FixFiberInertialess::SLIDING), 0.0);
  for (int tag : {1, 2})
    for (int k = 0; k < 3; k++) EXPECT_EQ(Ln.lmp->atom->v[Ln.local(tag)][k], L0.lmp->atom->v[L0.local(tag)][k]);
}

TEST(Friction, ContactStressIncludesFriction)
{
  // MODEL.md 5.4 term (c) for one contact of two one-segment fibers:
  // sigma^c = -1/V sym((x_1 - x_2) F_1), F_1 = normal + friction force on 1
  Crossed c;
  c.coeff = "5.0";
  c.extra = "compute sig all stress/slenderbody";
  Lammps L;
  crossed_rods(L, "cstress_f.data", c);
  auto *atom = L.lmp->atom;
  int dim;
  double **fcon = static_cast<double **>(L.lmp->force->pair->extract("fcontact", dim));
  const int i = L.local(1), j = L.local(2);
  const Eigen::Vector3d F1 = Eigen::Vector3d(fcon[i][0], fcon[i][1], fcon[i][2]) + friction_on(L, 1);
  const Eigen::Vector3d r12 = Eigen::Vector3d(atom->x[i]) - Eigen::Vector3d(atom->x[j]);
  const Eigen::Matrix3d S = -(r12 * F1.transpose() + F1 * r12.transpose()) / (2.0 * 8000.0);
  auto *sig = L.compute("sig");
  sig->compute_vector();
  const double expect[6] = {S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2)};
  ASSERT_GT(std::fabs(S(0, 2)), 1e-7);    // the friction (along x) gives an xz part
  for (int k = 0; k < 6; k++) EXPECT_NEAR(sig->vector[8 + k], expect[k], 1e-12 * std::fabs(S(2, 2))) << k;
}

TEST(Friction, SlipAtTheCoulombBound)
{
  Crossed c;
  c.coeff = "5.0";
  Lammps Ls;
  crossed_rods(Ls, "slip0.data", c);
  const double needed = friction_on(Ls, 2).norm();
  int dim;
  double **fcon = static_cast<double **>(Ls.lmp->force->pair->extract("fcontact", dim));
  const double fn = Eigen::Vector3d(fcon[Ls.local(2)]).norm();
  ASSERT_NEAR(fn, PUSH, 1e-6);

  // mu_s below needed / F_N: the contact slides; mu_k = 0: no friction
  // force, and the velocities are those of the frictionless contact exactly
  Lammps L0;
  crossed_rods(L0, "slipf.data", Crossed());
  c.coeff = std::to_string(0.5 * needed / fn);
  Lammps L;
  crossed_rods(L, "slip.data", c);
  auto *move = L.fix("move");
  EXPECT_EQ(output(move, FixFiberInertialess::STICKING), 0.0);
  EXPECT_EQ(output(move, FixFiberInertialess::SLIDING), 1.0);
  EXPECT_EQ(output(move, FixFiberInertialess::PASSES), 2.0);    // stick, then release
  EXPECT_EQ(friction_on(L, 2).norm(), 0.0);
  for (int tag : {1, 2})
    for (int k = 0; k < 3; k++) {
      EXPECT_EQ(L.lmp->atom->v[L.local(tag)][k], L0.lmp->atom->v[L0.local(tag)][k]);
      EXPECT_EQ(L.lmp->atom->omega[L.local(tag)][k], L0.lmp->atom->omega[L0.local(tag)][k]);
    }
  // mu_k > 0: the kinetic force mu_k F_N, against the sliding
  const double mus = 0.5 * needed / fn, muk = 0.25 * needed / fn;
  c.coeff = std::to_string(mus) + " " + std::to_string(muk);
  Lammps Lk;
  crossed_rods(Lk, "slipk.data", c);
  const Eigen::Vector3d fk = friction_on(Lk, 2);
  EXPECT_NEAR(fk.norm(), std::stod(std::to_string(muk)) * fn, 1e-12);
  EXPECT_LT(fk.dot(slip(Lk)), 0.0);
  EXPECT_EQ(output(Lk.fix("move"), FixFiberInertialess::SLIDING), 1.0);
}

TEST(Friction, ContactThroughAShearedBoundary)
{
  // the same sticking pair in the middle of a sheared box and split across
  // its z boundary (rod 2 stored at the bottom, its image touching rod 1 at
  // the top, one tilt xz further along x): the same motion relative to the
  // flow, which needs the image velocity gdot L_z of the contact partner
  const std::string deform = "fix flow all deform 1 xz erate 1.0 remap v";
  Crossed in;
  in.coeff = "5.0";
  in.extra = deform;
  in.run = "run 1";
  Crossed across = in;
  across.xz = 3.0;
  across.z1 = 19.95;
  across.z2 = 19.95 + GAP - 20.0;
  across.x2 = 10.0 - 3.0;
  Crossed in_tilted = in;
  in_tilted.xz = 3.0;
  Lammps A, B;
  crossed_rods(A, "le_in.data", in_tilted);
  crossed_rods(B, "le_across.data", across);
  auto *atom_a = A.lmp->atom, *atom_b = B.lmp->atom;
  const auto *dom = B.lmp->domain;
  ASSERT_NEAR(dom->h_rate[4], 20.0, 1e-12);    // gdot L_z
  for (int tag : {1, 2}) {
    const int ia = A.local(tag), ib = B.local(tag);
    // velocity relative to the flow (U = gdot (z - zlo) along x)
    const double ua = atom_a->v[ia][0] - (atom_a->x[ia][2] - A.lmp->domain->boxlo[2]);
    const double ub = atom_b->v[ib][0] - (atom_b->x[ib][2] - dom->boxlo[2]);
    EXPECT_NEAR(ua, ub, 1e-10) << tag;
    for (int k = 1; k < 3; k++) EXPECT_NEAR(atom_a->v[ia][k], atom_b->v[ib][k], 1e-10) << tag;
    for (int k = 0; k < 3; k++) EXPECT_NEAR(atom_a->omega[ia][k], atom_b->omega[ib][k], 1e-10) << tag;
  }
  EXPECT_EQ(output(B.fix("move"), FixFiberInertialess::STICKING), 1.0);
  // the sticking holds at the image: zero slip with the image's velocity
  const Eigen::Vector3d S(dom->xz, 0.0, dom->zprd);
  EXPECT_LT(slip(B, S, Eigen::Vector3d(dom->h_rate[4], 0, 0)).norm(), 1e-12);
}

namespace {
// rods in a small sheared box, dense enough for contacts; 'perm' renumbers them
void rod_suspension(Lammps &L, const std::string &name, const std::string &coeff, int steps, bool reverse = false,
                    int ntypes = 1, const std::string &pair = "pair_style fiber/friction", const std::string &move = "")
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 40;
  const double box = 4.0;
  std::vector<std::vector<double>> atoms;
  std::vector<Eigen::Vector3d> xs, ps;
  while (static_cast<int>(atoms.size()) < n) {
    // random placement without overlap (gap > b, minimum image; MODEL.md 7.7)
    const Eigen::Vector3d p = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d x(box * u(rng), box * u(rng), box * u(rng));
    bool clear = true;
    for (size_t k = 0; k < xs.size() && clear; k++) {
      Eigen::Vector3d d = x - xs[k];
      for (int c = 0; c < 3; c++) d[c] -= box * std::round(d[c] / box);
      const auto sc = FiberNumerics::segment_contact(xs[k], ps[k], 1.0, xs[k] + d, p, 1.0);
      clear = sc.d > 3 * 0.04;
    }
    if (!clear) continue;
    xs.push_back(x);
    ps.push_back(p);
    const auto q = quat_from_axis(p[0], p[1], p[2]);
    const double type = (ntypes > 1 && atoms.empty()) ? 1 : ntypes;
    atoms.push_back({static_cast<double>(atoms.size() + 1), type, 0.04, 1.0, q[0], q[1], q[2], q[3], x[0], x[1], x[2]});
  }
  if (reverse) {
    std::reverse(atoms.begin(), atoms.end());
    for (int k = 0; k < n; k++) atoms[k][0] = n - k;    // fiber IDs follow the atom IDs
  }
  write_data(tmp(name), box, atoms, ntypes);
  L.cmds("units lj\natom_style fiberseg\nread_data " + tmp(name) +
         "\ncomm_modify cutoff 2.5\nspecial_bonds lj 0.0 1.0 1.0\n" + pair + "\n" + coeff +
         "\ntimestep 0.002\nfix flow all deform 1 xz erate 1.0 remap v flip yes"
         "\nfix move all fiber/inertialess eta0 1.0 scheme ab2" + move + "\ncompute P all pair fiber/friction"
         "\nthermo_style custom step c_P[1] f_move[5] f_move[6]\nthermo 50\nrun " + std::to_string(steps));
}
}    // namespace

TEST(Friction, ReneighborFlowKeepsTheListsExact)
{
  // the flow-frame check of fix fiber/inertialess (reneighbor flow, the
  // default) against lists rebuilt at every step: a dense sheared rod
  // suspension in contact follows the same trajectory (to the round-off of
  // the order of the pairs) with far fewer builds
  Lammps A, B;
  const std::string coeff = "pair_coeff * * scaled 900 20";
  rod_suspension(A, "rnf_a.data", coeff, 10);
  const LAMMPS_NS::bigint a0 = A.lmp->neighbor->ncalls;
  A.cmd("run 1500");
  rod_suspension(B, "rnf_b.data", coeff, 10, false, 1, "pair_style fiber/friction", " reneighbor lammps");
  B.cmd("neigh_modify every 1 delay 0 check no");
  const LAMMPS_NS::bigint b0 = B.lmp->neighbor->ncalls;
  B.cmd("run 1500");
  const LAMMPS_NS::bigint builds_a = A.lmp->neighbor->ncalls - a0, builds_b = B.lmp->neighbor->ncalls - b0;
  EXPECT_GT(A.lmp->force->pair->pvector[0], 0.0);    // rods in contact
  double worst = 0.0;
  for (int tag = 1; tag <= 40; tag++)
    for (int k = 0; k < 3; k++)
      worst = std::max(worst, std::fabs(A.lmp->atom->x[A.local(tag)][k] - B.lmp->atom->x[B.local(tag)][k]));
  std::printf("[ reneighbor ] builds %lld (flow) and %lld (every step); largest position difference %.3e\n",
              static_cast<long long>(builds_a), static_cast<long long>(builds_b), worst);
  EXPECT_LT(worst, 1e-9);
  // strain 3 in a cell of 4: the box has flipped (fix deform flips at a
  // rebuild, which the check must give it), in both runs alike
  EXPECT_LE(std::fabs(A.lmp->domain->xz), 0.5 * A.lmp->domain->xprd + 1e-12);
  EXPECT_EQ(A.lmp->domain->xz, B.lmp->domain->xz);
  EXPECT_GE(builds_b, 1499);    // every step
  EXPECT_GT(builds_a, 1);
  EXPECT_LT(builds_a, builds_b / 4);
}

TEST(Friction, ZeroStaticFrictionIsFrictionlessExactly)
{
  // mu_s = 0 builds no friction rows: with a friction solve present (mu_s > 0
  // on the 1-1 pair, which has a single rod) the trajectory is bitwise that of
  // pure repulsion
  Lammps L0, L1;
  rod_suspension(L0, "zero0.data", "pair_coeff * * scaled 900 20", 2000, false, 2);
  rod_suspension(L1, "zero1.data", "pair_coeff * * scaled 900 20 0\npair_coeff 1 1 scaled 900 20 5", 2000, false, 2);
  EXPECT_GT(L0.lmp->force->pair->pvector[0], 0.0);    // rods in contact
  int dim;
  ASSERT_TRUE(static_cast<LAMMPS_NS::PairFiberFriction *>(L1.lmp->force->pair)->records_contacts());
  EXPECT_EQ(output(L1.fix("move"), FixFiberInertialess::CLUSTERS), 0.0);    // no clusters
  auto *a0 = L0.lmp->atom, *a1 = L1.lmp->atom;
  for (int tag = 1; tag <= 40; tag++)
    for (int k = 0; k < 3; k++) EXPECT_EQ(a0->x[L0.local(tag)][k], a1->x[L1.local(tag)][k]);
}

TEST(Friction, ResultDoesNotDependOnTheNumbering)
{
  // the same frictional suspension with the segments numbered backwards:
  // contacts and bodies enter the cluster solve in another order
  const std::string coeff = "pair_coeff * * scaled 900 20 20";
  Lammps A, B;
  // friction out to the gap cutoff b = 0.04: more sticking contacts in this
  // short run than the default range a h < 5
  const std::string wide = "pair_style fiber/friction friction_cutoff 0.04";
  rod_suspension(A, "num_a.data", coeff, 2000, false, 1, wide);
  rod_suspension(B, "num_b.data", coeff, 2000, true, 1, wide);
  auto *move = A.fix("move");
  std::printf("[ numbering ] sticking %g sliding %g clusters %g\n", output(move, FixFiberInertialess::STICKING), output(move, FixFiberInertialess::SLIDING),
              output(move, FixFiberInertialess::CLUSTERS));
  EXPECT_GT(output(move, FixFiberInertialess::STICKING), 0.0);
  EXPECT_EQ(output(move, FixFiberInertialess::STICKING), output(B.fix("move"), FixFiberInertialess::STICKING));
  double worst = 0.0;
  for (int tag = 1; tag <= 40; tag++)
    for (int k = 0; k < 3; k++)
      worst = std::max(worst, std::fabs(A.lmp->atom->x[A.local(tag)][k] - B.lmp->atom->x[B.local(41 - tag)][k]));
  std::printf("[ numbering ] largest position difference %.3e\n", worst);
  EXPECT_LT(worst, 1e-10);
}

namespace {
// two straight 5-segment fibers crossing at their middle segments (atoms 3
// and 8): fiber 1 along x, fiber 2 along y above it, the middle segments
// pressed together and segment 8 pushed along x; implicit hinges
void crossed_fibers(Lammps &L, const std::string &name, const std::string &coeff)
{
  const Eigen::Quaterniond qx = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  const Eigen::Quaterniond qy = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  write_fibers(tmp(name), 30.0, {{5, 1.0, 0.1, 0.0, 0.0, qx, {15, 15, 15}}, {5, 1.0, 0.1, 0.0, 0.0, qy, {15, 15, 15 + GAP}}});
  L.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + tmp(name) +
         "\nbond_coeff *\ncomm_modify cutoff 11\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\n"
         "pair_coeff * * 2.0 200.0 " + coeff + "\ngroup a id 3\ngroup b id 8\nfix p1 a addforce 0 0 0.5\n"
         "fix p2 b addforce 0.1 0.05 -0.5\nfix move all fiber/inertialess eta0 1.0 scheme euler\n"
         "fix joint all fiber/joint kappa 20\nrun 0");
}
}    // namespace

TEST(Friction, JointedFibersInAClusterSlideAsTheChainSolveAndStick)
{
  // sliding with mu_k = 0: the cluster solve of the two fibers (joints,
  // hinges) gives the velocities of the two separate chain solves
  Lammps L0, Ls, Lk;
  crossed_fibers(L0, "xf0.data", "");
  crossed_fibers(Ls, "xfs.data", "1e-9");
  EXPECT_EQ(output(Ls.fix("move"), FixFiberInertialess::SLIDING), 1.0);    // sliding
  EXPECT_EQ(output(Ls.fix("move"), FixFiberInertialess::LARGEST_CLUSTER), 10.0);   // one cluster of both fibers
  double scale = 0.0, worst = 0.0;
  for (int tag = 1; tag <= 10; tag++)
    for (int k = 0; k < 3; k++) {
      const double v0 = L0.lmp->atom->v[L0.local(tag)][k], w0 = L0.lmp->atom->omega[L0.local(tag)][k];
      scale = std::max({scale, std::fabs(v0), std::fabs(w0)});
      worst = std::max({worst, std::fabs(v0 - Ls.lmp->atom->v[Ls.local(tag)][k]),
                        std::fabs(w0 - Ls.lmp->atom->omega[Ls.local(tag)][k])});
    }
  EXPECT_LT(worst, 1e-11 * scale);
  // sticking: zero tangential relative velocity at the contact of 3 and 8,
  // while the joints stay closed in velocity (residual) and the fibers move
  crossed_fibers(Lk, "xfk.data", "10.0");
  auto *move = Lk.fix("move");
  EXPECT_EQ(output(move, FixFiberInertialess::STICKING), 1.0);
  EXPECT_LT(output(move, FixFiberInertialess::CLUSTER_RESIDUAL), 1e-12 * scale);
  auto *atom = Lk.lmp->atom;
  double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(atom);
  const int i = Lk.local(3), j = Lk.local(8);
  const auto c = FiberNumerics::segment_contact(Eigen::Vector3d(atom->x[i]), FiberNumerics::quat_axis(q[i]), 1.0,
                                                Eigen::Vector3d(atom->x[j]), FiberNumerics::quat_axis(q[j]), 1.0);
  const Eigen::Vector3d mid = 0.5 * (c.ci + c.cj);
  const Eigen::Vector3d u = (Eigen::Vector3d(atom->v[j]) + Eigen::Vector3d(atom->omega[j]).cross(mid - Eigen::Vector3d(atom->x[j]))) -
      (Eigen::Vector3d(atom->v[i]) + Eigen::Vector3d(atom->omega[i]).cross(mid - Eigen::Vector3d(atom->x[i])));
  EXPECT_LT((u - c.n.dot(u) * c.n).norm(), 1e-12 * scale);
  EXPECT_GT(Eigen::Vector3d(atom->v[Lk.local(1)]).norm(), 1e-3 * scale);    // fiber 1 is dragged along
}

TEST(Friction, RestartContinuesTheFrictionalRun)
{
  // the friction solve keeps no state between steps; the pair settings and
  // coefficients (mu_s, mu_k) come back from the restart file
  const std::string coeff = "pair_coeff * * scaled 900 20 20";
  Lammps A, B;
  const std::string wide = "pair_style fiber/friction friction_cutoff 0.04";    // as in the numbering test
  rod_suspension(A, "rsf_a.data", coeff, 2000, false, 1, wide);
  rod_suspension(B, "rsf_b.data", coeff, 1000, false, 1, wide);
  B.cmd("write_restart " + tmp("rsf.restart"));
  B.cmd("clear");
  B.cmd("read_restart " + tmp("rsf.restart"));
  B.cmds("comm_modify cutoff 2.5\ntimestep 0.002\nfix flow all deform 1 xz erate 1.0 remap v flip yes\n"
         "fix move all fiber/inertialess eta0 1.0 scheme ab2\nrun 1000");
  EXPECT_GT(output(A.fix("move"), FixFiberInertialess::STICKING), 0.0);    // sticking contacts at the end
  EXPECT_EQ(output(A.fix("move"), FixFiberInertialess::STICKING), output(B.fix("move"), FixFiberInertialess::STICKING));
  double worst = 0.0;
  for (int tag = 1; tag <= 40; tag++)
    for (int k = 0; k < 3; k++)
      worst = std::max(worst, std::fabs(A.lmp->atom->x[A.local(tag)][k] - B.lmp->atom->x[B.local(tag)][k]));
  std::printf("[ restart ] largest position difference %.3e\n", worst);
  EXPECT_LT(worst, 1e-10);
}

TEST(Friction, TwoFibersShearedIntoContact)
{
  // two straight 5-segment fibers along the vorticity axis y (which they keep
  // in shear), the upper one behind: the flow carries it onto the lower one.
  // The paper's law F = 900 pi eta0 l b gdot is far above the drag that
  // presses them (about 6 pi eta0 L gdot dz), so the gap stays positive at
  // its smallest, h_min = ln(F / f)/a > 0: no interpenetration. The contact
  // forces (normal and friction) balance pairwise at every step.
  for (const char *mu : {"0", "20"}) {
    const double b = 0.1, dz = 1.5 * b;
    const Eigen::Quaterniond qy = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
    Lammps L;
    const std::string name = std::string("sheared_") + mu + ".data";
    write_fibers(tmp(name), 30.0, {{5, 1.0, b, 0.0, 0.0, qy, {15.6, 15, 15 - 0.5 * dz}},
                                   {5, 1.0, b, 0.0, 0.0, qy, {15.0, 15, 15 + 0.5 * dz}}});
    L.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + tmp(name) +
           "\nbond_coeff *\ncomm_modify cutoff 11\nspecial_bonds lj 0.0 1.0 1.0\n"
           "pair_style fiber/friction normal implicit\npair_coeff * * scaled 900 20 " + mu +
           "\ntimestep 0.002\nfix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0\n"
           "fix joint all fiber/joint kappa 250\nrun 1");    // kappa_b = 8 N^4 S_eff at S_eff 0.05
    auto *atom = L.lmp->atom;
    double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(atom);
    int dim;
    double hmin = 1e9, worst_balance = 0.0, fmax = 0.0;
    for (int chunk = 0; chunk < 400; chunk++) {
      L.cmd("run 5 pre no post no");
      for (int i = 1; i <= 5; i++)
        for (int j = 6; j <= 10; j++) {
          const int a = L.local(i), c = L.local(j);
          const auto sc = FiberNumerics::segment_contact(Eigen::Vector3d(atom->x[a]), FiberNumerics::quat_axis(q[a]), 1.0,
                                                         Eigen::Vector3d(atom->x[c]), FiberNumerics::quat_axis(q[c]), 1.0);
          hmin = std::min(hmin, sc.d - 2 * b);
        }
      double **fc = static_cast<double **>(L.lmp->force->pair->extract("fcontact", dim));
      double **ff = static_cast<double **>(L.fix("move")->extract("friction_force", dim));
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int i = 0; i < atom->nlocal; i++) {
        Eigen::Vector3d f(fc[i][0], fc[i][1], fc[i][2]);
        if (ff) f += Eigen::Vector3d(ff[i][0], ff[i][1], ff[i][2]);
        sum += f;
        fmax = std::max(fmax, f.norm());
      }
      worst_balance = std::max(worst_balance, sum.norm());
    }
    const double F = 900 * PI * 1.0 * b * 1.0, a = 20 / b;
    std::printf("[ sheared mu_s %s ] smallest gap %.4f b (ln(F/f_max)/a = %.4f b), largest contact force %.3g\n", mu,
                hmin / b, std::log(F / fmax) / a / b, fmax);
    EXPECT_GT(fmax, 1e-2) << mu;                       // they did collide
    EXPECT_GT(hmin, 0.0) << mu;                        // no interpenetration
    EXPECT_LT(worst_balance, 1e-12 * fmax) << mu;      // pairwise balance
    EXPECT_GT(atom->x[L.local(8)][2] - atom->x[L.local(3)][2], dz) << mu;    // the upper fiber passed over
  }
}

TEST(Friction, RestartKeepsThePairSettings)
{
  // normal implicit, implicit_rate and friction_cutoff come back from the
  // restart file: implicit normal rows exist after read_restart
  Lammps A;
  Crossed c;
  c.coeff = "5.0";
  c.run = "run 0";
  crossed_rods(A, "rskeep.data", c);
  A.cmds("pair_style fiber/friction normal implicit implicit_rate 0.0 friction_cutoff 0.03\n"
         "pair_coeff * * 2.0 200.0 5.0\nrun 0\nwrite_restart " + tmp("rskeep.restart"));
  EXPECT_EQ(output(A.fix("move"), FixFiberInertialess::IMPLICIT_NORMALS), 1.0);    // one implicit normal row
  Lammps B;
  B.cmds("read_restart " + tmp("rskeep.restart") + "\ngroup one id 1\ngroup two id 2\nfix p1 one addforce 0 0 0.5\n"
         "fix p2 two addforce 0.1 0 -0.5\nfix move all fiber/inertialess eta0 1.0 scheme euler\nrun 0");
  EXPECT_EQ(output(B.fix("move"), FixFiberInertialess::IMPLICIT_NORMALS), 1.0);
  EXPECT_EQ(output(B.fix("move"), FixFiberInertialess::STICKING), 1.0);    // and the contact sticks (inside friction_cutoff)
  for (int tag : {1, 2})
    for (int k = 0; k < 3; k++) EXPECT_NEAR(A.lmp->atom->v[A.local(tag)][k], B.lmp->atom->v[B.local(tag)][k], 1e-14);
}

TEST(Friction, SubstepsResolveACollisionAsSmallStepsDo)
{
  // the two fibers of TwoFibersShearedIntoContact (a = 200/b: a stiff
  // contact law), sheared over strain 8. Apart, they move with the flow and
  // keep their orientation along the vorticity axis, which every dt gets
  // exactly: the whole error against a small-step reference (dt 0.0005) is
  // that of the contact. With 'substep 0.2' the steps of dt 0.016 whose
  // contact forces would change by more than 0.2 e-folds are taken in
  // sub-steps. Measured (largest position error): whole steps dt 0.016
  // 1.1e-4, dt 0.004 2.5e-5; substep 1 (and 2): no step sub-stepped;
  // 0.4 / 0.2 / 0.1 / 0.05 / 0.025 / 0.0125 / 0.005: 3.9 / 3.0 / 4.0 / 1.0 /
  // 0.9 / 3.7 / 6.5e-5. Sub-steps bound the change of the contact force
  // per step; the rest of the error (the fiber riding over the other, a
  // geometric error of the steps whose forces change little) is the time
  // step's, so the error does not fall further with e. The test asks for
  // half the whole-step error at e = 0.2, with sub-steps only in the steps
  // of the contact (about 50 of 500).
  const double b = 0.1, dz = 1.5 * b;
  const Eigen::Quaterniond qy = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  write_fibers(tmp("substep.data"), 30.0, {{5, 1.0, b, 0.0, 0.0, qy, {15.6, 15, 15 - 0.5 * dz}},
                                           {5, 1.0, b, 0.0, 0.0, qy, {15.0, 15, 15 + 0.5 * dz}}});
  struct Run {
    std::vector<double> x;
    double substepped = 0, late = 0, steps = 0;
  };
  const auto run = [&](double dt, const std::string &substep) {
    Lammps L;
    L.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + tmp("substep.data") +
           "\nbond_coeff *\ncomm_modify cutoff 11\nspecial_bonds lj 0.0 1.0 1.0\n"
           "pair_style fiber/friction normal implicit\npair_coeff * * scaled 900 200 20\ntimestep " +
           std::to_string(dt) + "\nfix flow all deform 1 xz erate 1.0 remap v\n"
           "fix move all fiber/inertialess eta0 1.0 substep " + substep + "\nfix joint all fiber/joint kappa 250\n"
           "run " + std::to_string(static_cast<int>(std::lround(8.0 / dt))));
    Run r;
    for (int tag = 1; tag <= 10; tag++)
      for (int k = 0; k < 3; k++) r.x.push_back(L.lmp->atom->x[L.local(tag)][k]);
    r.substepped = L.fix("move")->compute_vector(14);
    r.late = L.fix("move")->compute_vector(16);
    r.steps = static_cast<double>(L.lmp->update->ntimestep);
    return r;
  };
  const auto error = [](const Run &a, const Run &ref) {
    double e = 0.0;
    for (size_t k = 0; k < a.x.size(); k++) e = std::max(e, std::fabs(a.x[k] - ref.x[k]));
    return e;
  };
  const Run ref = run(0.0005, "no"), coarse = run(0.016, "no"), sub = run(0.016, "0.2");
  const double e_coarse = error(coarse, ref), e_sub = error(sub, ref);
  std::printf("[ substep ] largest position error: dt 0.016 %.3e, dt 0.016 substep 0.2 %.3e (%g of %g steps "
              "sub-stepped, %g of them after the predictor)\n", e_coarse, e_sub, sub.substepped, sub.steps, sub.late);
  EXPECT_EQ(coarse.substepped, 0.0);
  EXPECT_GT(sub.substepped, 0.0);
  EXPECT_LT(sub.substepped, 0.25 * sub.steps);    // the contact only
  EXPECT_LT(e_sub, 0.5 * e_coarse);
}

/* the two rods of SubstepsRecoverFromStepsThatOvershootIntoOverlap, offset
   dx in x, into L: sheared at whole steps of dt with the fix's options
   substep (their state as its shortest decimals if shortest, in a box ten
   times as long in x if long_x) */

namespace {
void overshooting_rods(Lammps &L, double dx, double dt, const std::string &substep, bool shortest, bool long_x)
{
  const double b = 0.1, dz = 1.5 * b;
  const std::vector<double> qy = quat_from_axis(0.0, 1.0, 0.0);
  if (shortest)    // the same state, its numbers as their shortest decimals
    write_data(tmp("overshoot.data"), 30.0,
               {{1, 1, b, 1.0, 0.7071067811865475, -0.7071067811865475, 0, 0, 15.0 + dx, 15, 14.925},
                {2, 1, b, 1.0, 0.7071067811865475, -0.7071067811865475, 0, 0, 15.0, 15, 15.075}});
  else
    write_data(tmp("overshoot.data"), 30.0,
               {{1, 1, b, 1.0, qy[0], qy[1], qy[2], qy[3], 15.0 + dx, 15, 15 - 0.5 * dz},
                {2, 1, b, 1.0, qy[0], qy[1], qy[2], qy[3], 15.0, 15, 15 + 0.5 * dz}});
  L.cmds("units lj\natom_style fiberseg\nread_data " + tmp("overshoot.data") +
         (long_x ? "\nchange_box all x final 0 300" : "") +
         "\ncomm_modify cutoff 11\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction normal implicit\n"
         "pair_coeff * * scaled 900 200 20\ntimestep " + std::to_string(dt) +
         "\nfix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0" + substep);
}
}    // namespace

TEST(Friction, SubstepsRecoverFromStepsThatOvershootIntoOverlap)
{
  // Two parallel rods (one segment each, b = 0.1, along the vorticity axis)
  // sheared into each other with a stiff law (a = 200/b) at whole steps of
  // dt 0.2-0.3: the gap closes by up to 0.3 b per step, so a step can carry
  // the pair from beyond the rows' range (a h >= 5) into overlap. What the
  // sub-steps do with it, in turn: a plan relaxes (a sub-step up to twice the
  // last, judged by its solves and the next one's; before, offset 0.63 ended
  // with "more than 1000 sub-steps"); the end of a step is judged by the
  // solve at its end (before, 0.55 at dt 0.25 and 0.65 at dt 0.2 ended with
  // that ERROR), also after a list rebuild within the step, the step's start
  // moving with its atoms (before, 0.60 at dt 0.3 and 0.25, 0.64 at 0.3 and
  // 0.595 at 0.3, where the rebuild also flips the box, ended so); and a
  // (sub-)step that ends in an overlap more than e e-folds deeper than the
  // deepest contact at its start is taken again (an overshoot, which the
  // e-folds of its start do not see: before, such runs went through with z
  // up to 0.37 off, the rods pushed apart by the overlap, 10 of the 66 runs
  // of offsets 0.55-0.65 by 0.01 at dt 0.2, 0.25, 0.3 in a cube and in a box
  // ten times as long in x more than 1e-2 off; now all 66 are within 3.5e-3
  // of a dt 0.0005 reference, bench/README.md). So every case here must end
  // within b/10 of the reference (the collision moves each rod by ~0.027:
  // rods that passed through each other would be off by more). The hard
  // cases are one run of the whole 8 strain units, from the data below
  // written with the shortest decimals or with 17 digits: the events that
  // made them hard depend on the last digits of the state.
  const double b = 0.1, dz = 1.5 * b;
  struct Run {
    double z1 = 0, z2 = 0, substepped = 0, most_substeps = 0;
  };
  const auto run = [&](double dx, double dt, const std::string &substep, bool shortest = false,
                       bool long_x = false, bool one_run = false) {
    Lammps L;
    overshooting_rods(L, dx, dt, substep, shortest, long_x);
    Run r;
    const int n = static_cast<int>(std::lround(8.0 / dt));
    one_run = one_run || shortest || substep.empty();
    if (one_run) L.cmd("run " + std::to_string(n));
    if (one_run && !substep.empty()) r.substepped = output(L.fix("move"), FixFiberInertialess::SUBSTEPPED);
    for (int k = 0; !one_run && k < n; k++) {    // per step: the sub-steps of each
      L.cmd(k == 0 ? "run 1" : "run 1 pre no post no");
      const double m = output(L.fix("move"), FixFiberInertialess::SUBSTEPS);
      r.most_substeps = std::max(r.most_substeps, m);
      if (m > 1.0) r.substepped++;
    }
    r.z1 = L.lmp->atom->x[L.local(1)][2];
    r.z2 = L.lmp->atom->x[L.local(2)][2];
    return r;
  };
  struct Case {
    double dx, dt;
    bool hard, long_x, digits17 = false;    // hard: one run (from the shortest decimals unless digits17)
  };
  for (const Case &c : {Case{0.57, 0.25, false, false}, Case{0.59, 0.25, false, false},
                        Case{0.61, 0.25, false, false}, Case{0.63, 0.25, false, false},
                        Case{0.65, 0.25, false, false}, Case{0.55, 0.25, true, false}, Case{0.65, 0.2, true, false},
                        Case{0.65, 0.2, true, true}, Case{0.60, 0.3, true, false, true},
                        Case{0.60, 0.25, true, true, true}, Case{0.64, 0.3, true, true, true},
                        Case{0.595, 0.3, true, false, true}, Case{0.62, 0.2, true, true, true}}) {
    const Run ref = run(c.dx, 0.0005, "", false, c.long_x),
              sub = run(c.dx, c.dt, " substep 2", c.hard && !c.digits17, c.long_x, c.hard);
    const double e = std::max(std::fabs(sub.z1 - ref.z1), std::fabs(sub.z2 - ref.z2));
    const double pushed = 15.0 - 0.5 * dz - ref.z1;    // the collision's displacement of each rod
    std::printf("[ overshoot ] offset %g%s: z of the rods %.5f %.5f (reference), substep 2 at dt %g off by %.3e "
                "(%g steps sub-stepped, %s %g sub-steps)\n", c.dx, c.long_x ? ", box 300 in x" : "", ref.z1, ref.z2,
                c.dt, e, sub.substepped, c.hard ? "one run: not counted," : "at most", sub.most_substeps);
    EXPECT_GT(pushed, 0.015);    // the collision pushes the rods apart
    EXPECT_LT(e, 0.1 * b);
  }
}

TEST(Friction, AStepTakenAgainAtItsEndTalliesTheVirialOfItsEnd)
{
  // The two hard runs of SubstepsRecoverFromStepsThatOvershootIntoOverlap
  // whose whole steps end in an overlap and are taken again after
  // final_integrate's solve judged their end: LAMMPS tallied the pair
  // virial (thermo's press) at the first end, the overlap (press 4e8
  // against 4e-4 at offset 0.65). After each step (thermo tallies at a
  // run's last step) the pair virial must be the one of the configuration
  // the step ended at, evaluated again (bitwise: the same forces of the
  // same state; before, the steps taken again were off by the overlap's
  // forces). The evaluation again is the pair's own compute at the same
  // state (the ghosts as the step's last force evaluation left them):
  // 'run 0' is refused with 'scaled' coefficients.
  struct Case {
    double dx, dt;
  };
  for (const Case &c : {Case{0.55, 0.25}, Case{0.65, 0.2}}) {
    Lammps L;
    overshooting_rods(L, c.dx, c.dt, " substep 2", true, false);
    const double *virial = L.lmp->force->pair->virial;
    double late = 0.0, worst = 0.0, scale = 0.0;
    const int n = static_cast<int>(std::lround(8.0 / c.dt));
    for (int k = 0; k < n; k++) {
      L.cmd(k == 0 ? "run 1" : "run 1 pre no post no");
      if (output(L.fix("move"), FixFiberInertialess::SUBSTEP_LATE) > 0.0) late++;
      const std::array<double, 6> tallied{virial[0], virial[1], virial[2], virial[3], virial[4], virial[5]};
      L.lmp->force->pair->compute(0, LAMMPS_NS::VIRIAL_PAIR);
      for (int j = 0; j < 6; j++) {
        worst = std::max(worst, std::fabs(tallied[j] - virial[j]));
        scale = std::max(scale, std::fabs(virial[j]));
      }
    }
    std::printf("[ virial ] offset %g at dt %g: %g steps taken again after their predictor or end, largest "
                "difference of the tallied pair virial from its evaluation at the step's end %.3e (largest "
                "component %.3e)\n", c.dx, c.dt, late, worst, scale);
    EXPECT_GT(late, 0.0);
    EXPECT_GT(scale, 0.0);
    EXPECT_EQ(worst, 0.0);
  }
}

TEST(Friction, DriftBoundTakesHeunAndEulerStepsAgainInSubsteps)
{
  // A straight 5-segment fiber released towards a bent rest shape (theta_eq
  // 0.6, kappa 50) at dt 0.01: its hinges relax within a few steps, so the
  // rotation rates change within a step and heun leaves the joints open by
  // ~ l dt^2 |w| |dw| (2.9e-4 l after the first step, measured) for the
  // next projection to close. With 'drift 1e-4' a whole step that leaves
  // more is taken again in ceil(sqrt(gap / 1e-4)) sub-steps, the gap falling
  // as h^2: every step must then end below the bound. Euler (first order)
  // leaves ~ l (|w| dt)^2 / 2, more; the same bound must hold for it.
  // pair fiber/friction is there because substep needs it; the fiber has no
  // contacts.
  const Eigen::Quaterniond qx = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  write_fibers(tmp("drift.data"), 20.0, {{5, 1.0, 0.05, 0.0, 0.0, qx, {10, 10, 10}}});
  struct Run {
    double gap = 0.0, redone = 0.0;
  };
  const auto run = [&](const std::string &drift, const std::string &scheme) {
    Lammps L;
    L.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + tmp("drift.data") +
           "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction normal implicit\n"
           "pair_coeff * * 1 20\ntimestep 0.01\nfix move all fiber/inertialess eta0 1.0 scheme " + scheme + " substep 2 " +
           drift +
           "\nfix joint all fiber/joint kappa 50 shape 0.6 0\nrun 0");
    Run r;
    for (int step = 0; step < 30; step++) {
      L.cmds("run 1 pre no post no");
      r.gap = std::max(r.gap, output(L.fix("joint"), 3));    // the step's gap before its projection
    }
    r.redone = output(L.fix("move"), FixFiberInertialess::SUBSTEP_DRIFT);
    return r;
  };
  for (const std::string scheme : {"heun", "euler"}) {
    const Run whole = run("", scheme), bounded = run("drift 1e-4", scheme);
    std::printf("[ drift ] %s: largest joint gap / l: whole steps %.3e, drift 1e-4 %.3e (%g steps taken again)\n",
                scheme.c_str(), whole.gap, bounded.gap, bounded.redone);
    EXPECT_GT(whole.gap, 2e-4);    // the scene needs the bound
    EXPECT_EQ(whole.redone, 0.0);
    EXPECT_GT(bounded.redone, 0.0);
    EXPECT_LE(bounded.gap, 1e-4);
  }
}

TEST(Friction, KeptFactorisationsFollowTheDirectSolve)
{
  // A dense floc of the studies (bench/data: Fig. 5 theta_eq 0.6 at strain
  // 1500, one cluster of ~780 of the 800 segments, ~500 contacts sticking)
  // for 40 steps with kept factorisations (the default) and with reuse_factor
  // no. Most solves must iterate on a kept factor, and eta_sp (the mean of
  // the 40 steps) and the sticking contacts follow the direct solve: each
  // solve to a relative residual of 1e-12, which bench_floc part 1d measured
  // as 2e-13 in eta_sp over 200 steps (round-off alone 4e-14); 1e-11 leaves
  // room for the chaos of the floc, and reuse_factor 1e-8 fails it (5e-10)
  const auto run = [](const std::string &reuse) {
    Lammps L;
    L.cmds(std::string("units lj\natom_style fiberseg\nbond_style zero\nread_data ") + FIBER_BENCH_DATA +
           "/floc_theta0.6.data\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\n"
           "pair_style fiber/friction normal implicit\npair_coeff * * scaled 900 20 20\ntimestep 0.004\n"
           "fix flow all deform 1 xz erate 1.0 remap v flip yes\n"
           "fix move all fiber/inertialess eta0 1.0 substep 2" + reuse +
           "\nfix joint all fiber/joint seff 0.05\ncompute s all stress/slenderbody\n"
           "variable eta equal c_s[7]\nfix solves all ave/time 1 40 40 f_move[19] f_move[20] v_eta\nrun 40");
    return std::array<double, 4>{output(L.fix("solves"), 1), output(L.fix("solves"), 2),
                                 output(L.fix("solves"), 3), output(L.fix("move"), FixFiberInertialess::STICKING)};
  };
  const auto kept = run(""), direct = run(" reuse_factor no");
  std::printf("[ reuse ] per solve: %.3f factorisations, %.2f iterations (direct: %.3f, %.2f); eta_sp %.12g vs "
              "%.12g; sticking %g vs %g\n", kept[0], kept[1], direct[0], direct[1], kept[2], direct[2], kept[3],
              direct[3]);
  EXPECT_EQ(direct[1], 0.0);
  EXPECT_GE(direct[0], 1.0);
  EXPECT_LT(kept[0], 0.5);
  EXPECT_GT(kept[1], 1.0);
  EXPECT_LT(std::fabs(kept[2] - direct[2]), 1e-11 * std::fabs(direct[2]));
  EXPECT_EQ(kept[3], direct[3]);
}

TEST(Friction, StepCountsSumEverySolveOfTheStep)
{
  // A Fig. 6 helix floc still growing (bench/data, strain 75 of a run at
  // mu_s 20: one cluster of ~660 segments, > 100 contact rows, so every
  // solve of it is on the sparse path): outputs 24-26 count the velocity
  // solves of the last step and their factorisations and iterations, where
  // 19-20 see only the step's last solve. Whole steps: one solve per euler
  // step, two per heun step (predictor, corrector). With sub-steps: at
  // least two per sub-step; with reuse_factor no every solve of the floc
  // factorises at least once. With kept factors (the default), in the
  // dense floc of the Fig. 5 study whose solves iterate (the growing one
  // factorises every solve), the step's iterations include those of its
  // last solve
  const auto run = [](const std::string &keywords, int steps, const std::string &data = "floc_helix_growing.data.gz") {
    Lammps L;
    L.cmds(std::string("units lj\natom_style fiberseg\nbond_style zero\nread_data ") + FIBER_BENCH_DATA + "/" +
           data + "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\n"
           "pair_style fiber/friction normal implicit\npair_coeff * * scaled 900 20 20\ntimestep 0.004\n"
           "fix flow all deform 1 xz erate 1.0 remap v flip yes\n"
           "fix move all fiber/inertialess eta0 1.0" + keywords + "\nfix joint all fiber/joint seff 0.05\nrun 1");    // not run 0: the scaled law needs the shear
    std::vector<std::array<double, 7>> out;
    for (int step = 0; step < steps; step++) {
      L.cmds("run 1 pre no post no");
      LAMMPS_NS::Fix *f = L.fix("move");
      out.push_back({output(f, FixFiberInertialess::SUBSTEPS), output(f, FixFiberInertialess::STEP_SOLVES),
                     output(f, FixFiberInertialess::STEP_FACTORISATIONS),
                     output(f, FixFiberInertialess::STEP_CG_ITERATIONS), output(f, FixFiberInertialess::FACTORISATIONS),
                     output(f, FixFiberInertialess::CG_ITERATIONS), output(f, FixFiberInertialess::CONTACT_ROWS)});
    }
    return out;
  };
  for (const auto &o : run(" scheme euler", 3)) EXPECT_EQ(o[1], 1.0);
  for (const auto &o : run(" scheme heun", 3)) EXPECT_EQ(o[1], 2.0);
  int substepped = 0;
  for (const auto &o : run(" substep 2 reuse_factor no", 8)) {
    substepped += o[0] > 1.0;
    EXPECT_GT(o[6], 100.0);    // the sparse path
    EXPECT_GE(o[1], 2.0 * o[0]);
    EXPECT_GE(o[2], o[1]);
    EXPECT_GE(o[2], o[4]);
    EXPECT_EQ(o[3], 0.0);
  }
  EXPECT_GT(substepped, 0);
  double iterations = 0.0;
  for (const auto &o : run(" substep 2", 8, "floc_theta0.6.data")) {
    EXPECT_GE(o[1], 2.0 * o[0]);
    EXPECT_GE(o[2], o[4]);
    EXPECT_GE(o[3], o[5]);
    iterations += o[3];
  }
  EXPECT_GT(iterations, 0.0);
}
