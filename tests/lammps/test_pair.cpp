// SPDX-License-Identifier: GPL-2.0-only
// pair_style fiber/friction (normal repulsion): force law, force and torque
// balance, newton on/off, the scaled law of the paper, and the equilibrium
// gap of two segments pressed together.
#include "fiber_data.h"
#include "lammps_fixture.h"

#include "atom_vec_fiberseg.h"
#include "fiber_quaternion.h"
#include "fiber_resistance.h"
#include "fiber_segment_contact.h"

#include <cstdlib>
#include <gtest/gtest.h>

using namespace FiberTest;

namespace {
// two crossed segments: i along x at the origin region, j along dir, offset
void two_segments(Lammps &L, const std::string &name, const Eigen::Vector3d &xj, const Eigen::Vector3d &pj,
                  const std::string &newton, const std::string &coeff)
{
  const auto qi = quat_from_axis(1, 0, 0), qj = quat_from_axis(pj[0], pj[1], pj[2]);
  write_data(tmp(name), 20.0,
             {{1, 1, 0.1, 1.0, qi[0], qi[1], qi[2], qi[3], 10, 10, 10},
              {2, 1, 0.1, 1.0, qj[0], qj[1], qj[2], qj[3], 10 + xj[0], 10 + xj[1], 10 + xj[2]}});
  L.cmds("units lj\nnewton " + newton + "\natom_style fiberseg\nread_data " + tmp(name) +
         "\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\npair_coeff * * " + coeff +
         "\nfix move all fiber/inertialess eta0 1.0\nrun 0");
}

// two crossed one-segment fibers (along x and y, radius 0.1) with centres
// dz apart along z, pushed together with +-0.5 along z by fix addforce, F = 50,
// a = 200, scheme euler; 'extra' goes before the run, 'run' is the run command
void pressed_pair(Lammps &L, const std::string &name, double dz, const std::string &extra, const std::string &run)
{
  const auto qi = quat_from_axis(1, 0, 0), qj = quat_from_axis(0, 1, 0);
  write_data(tmp(name), 20.0, {{1, 1, 0.1, 1.0, qi[0], qi[1], qi[2], qi[3], 10, 10, 10},
                               {2, 1, 0.1, 1.0, qj[0], qj[1], qj[2], qj[3], 10, 10, 10 + dz}});
  L.cmds("units lj\natom_style fiberseg\nread_data " + tmp(name) +
         "\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\npair_coeff * * 50.0 200.0"
         "\ngroup one id 1\ngroup two id 2\nfix p1 one addforce 0 0 0.5\nfix p2 two addforce 0 0 -0.5"
         "\nfix move all fiber/inertialess eta0 1.0 scheme euler\n" + extra + "\n" + run);
}
}    // namespace

TEST(Pair, ForceLawAndBalance)
{
  const double F = 50.0, a = 200.0, b = 0.1;
  for (const char *newton : {"on", "off"}) {
    // j along y, centre shifted along i by 0.3 and along j by -0.2, gap 0.02 in z
    const double d = 2 * b + 0.02;
    Lammps L;
    two_segments(L, "pair.data", {0.3, 0.2, d}, {0, 1, 0}, newton, "50.0 200.0");
    auto *atom = L.lmp->atom;
    const int i = L.local(1), j = L.local(2);
    const double fn = F * std::exp(-a * 0.02);
    EXPECT_NEAR(atom->f[i][2], -fn, 1e-12 * fn) << newton;
    EXPECT_NEAR(atom->f[j][2], fn, 1e-12 * fn) << newton;
    EXPECT_NEAR(atom->f[i][0], 0.0, 1e-12);
    // contact at s = 0.3 on i, t = -0.2 on j: torques s p_i x F_i, t p_j x F_j
    const Eigen::Vector3d Ti = Eigen::Vector3d(0.3, 0, 0).cross(Eigen::Vector3d(0, 0, -fn));
    const Eigen::Vector3d Tj = Eigen::Vector3d(0, -0.2, 0).cross(Eigen::Vector3d(0, 0, fn));
    for (int k = 0; k < 3; k++) {
      EXPECT_NEAR(atom->torque[i][k], Ti[k], 1e-12 * fn) << newton;
      EXPECT_NEAR(atom->torque[j][k], Tj[k], 1e-12 * fn) << newton;
    }
    // total torque about the origin vanishes: forces act along the contact line
    const Eigen::Vector3d xi(atom->x[i]), xj(atom->x[j]);
    const Eigen::Vector3d tot = Eigen::Vector3d(atom->torque[i]) + Eigen::Vector3d(atom->torque[j]) +
        xi.cross(Eigen::Vector3d(atom->f[i])) + xj.cross(Eigen::Vector3d(atom->f[j]));
    EXPECT_LT(tot.norm(), 1e-11 * fn);
    EXPECT_NEAR(L.lmp->force->pair->pvector[0], 1.0, 1e-15);
  }
}

TEST(Pair, ScaledLawOfThePaper)
{
  // F = 900 pi eta0 l b gdot, a = 20 / b (MODEL.md 1.4); gdot from fix deform
  Lammps L;
  const auto q = quat_from_axis(1, 0, 0), qj = quat_from_axis(0, 1, 0);
  write_data(tmp("scaled.data"), 20.0, {{1, 1, 0.1, 1.0, q[0], q[1], q[2], q[3], 10, 10, 10},
                                        {2, 1, 0.1, 1.0, qj[0], qj[1], qj[2], qj[3], 10, 10, 10.21}});
  L.cmds("units lj\natom_style fiberseg\nread_data " + tmp("scaled.data") +
         "\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction\npair_coeff * * scaled 900 20"
         "\nfix flow all deform 1 xz erate 0.5 remap v\nfix move all fiber/inertialess eta0 2.0\nrun 1");
  // after one step: the force on j from the exact closest points of the axes
  auto *atom = L.lmp->atom;
  const int i = L.local(1), j = L.local(2);
  double **qq = LAMMPS_NS::AtomVecFiberSeg::quat_of(atom);
  const auto c = FiberNumerics::segment_contact(Eigen::Vector3d(atom->x[i]), FiberNumerics::quat_axis(qq[i]), 1.0,
                                                Eigen::Vector3d(atom->x[j]), FiberNumerics::quat_axis(qq[j]), 1.0);
  const double Fs = 900 * PI * 2.0 * 1.0 * 0.1 * 0.5, a = 20 / 0.1;
  const double fn = Fs * std::exp(-a * (c.d - 0.2));
  EXPECT_NEAR(Eigen::Vector3d(atom->f[j]).norm(), fn, 1e-12 * fn);
  EXPECT_GT(Eigen::Vector3d(atom->f[j]).dot(c.n), 0.0);    // j is pushed away from i
}

TEST(Pair, PressedSegmentsSettleAtTheForceBalanceGap)
{
  // two crossed segments pushed together by fix addforce: the inertialess
  // steady state has F exp(-a h) = f_push, h = ln(F / f_push) / a
  const double F = 50.0, a = 200.0, push = 0.5;
  Lammps L;
  pressed_pair(L, "press.data", 0.4, "timestep 0.002", "run 20000");
  auto *atom = L.lmp->atom;
  const double gap = atom->x[L.local(2)][2] - atom->x[L.local(1)][2] - 0.2;
  const double expect = std::log(F / push) / a;
  std::printf("[ press ] gap %.10f  force balance %.10f\n", gap, expect);
  EXPECT_NEAR(gap, expect, 1e-9);
  EXPECT_LT(std::fabs(atom->f[L.local(1)][2] + atom->f[L.local(2)][2]), 1e-12);
}

TEST(Pair, ContactStressOfPressedSegments)
{
  // MODEL.md 5.4 term (c): sigma^c = -1/V sum r_ab F_ab; two one-segment
  // fibers pressed together along z with force f at centre distance d:
  // sigma_zz = -d f / V, all other components zero
  const double push = 0.5;
  Lammps L;
  pressed_pair(L, "cstress.data", 0.4, "timestep 0.002\ncompute sig all stress/slenderbody\ncompute ca all fiber/contact/atom",
               "run 20000");
  auto *atom = L.lmp->atom;
  const double d = atom->x[L.local(2)][2] - atom->x[L.local(1)][2];
  auto *c = L.compute("sig");
  c->compute_vector();
  const double expect = -d * push / 8000.0;
  EXPECT_NEAR(c->vector[8 + 2], expect, 1e-9 * std::fabs(expect));
  EXPECT_NEAR(c->vector[2], expect, 1e-9 * std::fabs(expect));    // at rest: no hydrodynamic part
  for (int k : {0, 1, 3, 4, 5}) EXPECT_NEAR(c->vector[8 + k], 0.0, 1e-12 * std::fabs(expect));
  // the pair virial (compute pressure) has the same contact sum: P = -sigma_zz/3 for z
  L.cmd("compute pv all pressure NULL pair");
  L.cmd("thermo_style custom step c_pv");
  L.cmd("run 1");
  auto *pv = L.compute("pv");
  const double p = pv->compute_scalar();
  EXPECT_NEAR(p, d * push / (3 * 8000.0), 1e-6 * d * push / 8000.0);
  // per segment: one contact each, the contact force balancing the push
  auto *ca = L.compute("ca");
  ca->compute_peratom();
  EXPECT_EQ(ca->array_atom[L.local(1)][0], 1.0);
  EXPECT_EQ(ca->array_atom[L.local(2)][0], 1.0);
  EXPECT_NEAR(ca->array_atom[L.local(1)][3], -push, 1e-9);
  EXPECT_NEAR(ca->array_atom[L.local(2)][3], push, 1e-9);
}

TEST(Pair, JoinedSegmentsNeverTouch)
{
  // a non-zero coul 1-2 factor keeps joined pairs in the neighbor list; the
  // joint still excludes them (their ends overlap by construction)
  Lammps L;
  write_fibers(tmp("joined.data"), 20.0,
               {{3, 1.0, 0.1, 0.2, 0.0, Eigen::Quaterniond::Identity(), {10, 10, 10}}});
  L.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + tmp("joined.data") +
         "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0 coul 1.0 1.0 1.0\npair_style fiber/friction\n"
         "pair_coeff * * 1.0 20.0\nfix move all fiber/inertialess eta0 1.0\nrun 0");
  EXPECT_EQ(L.lmp->force->pair->pvector[0], 0.0);
  for (int t = 1; t <= 3; t++) EXPECT_EQ(Eigen::Vector3d(L.lmp->atom->f[L.local(t)]).norm(), 0.0);
}

TEST(Pair, StiffnessDiagnosticPredictsTheStepLimit)
{
  // column 5 of compute fiber/contact/atom: a F e^(-a h) m_n dt, the gap's
  // relaxation rate times dt (MODEL.md 7.1). For two crossed segments touching
  // at their centres m_n = 2 mu_t_perp. Euler relaxes for rate dt < 2 and
  // oscillates without decay above.
  const double a = 200.0, push = 0.5;
  const auto m = FiberNumerics::segment_mobility(1.0, 0.7 * 1.0 / 0.1, 1.0);
  const double rate = a * push * 2 * m.mu_t_perp;
  for (double rdt : {1.5, 2.5}) {
    Lammps L;
    const double gap0 = std::log(50.0 / push) / a;
    char dtline[64];
    std::snprintf(dtline, sizeof(dtline), "timestep %.17g", rdt / rate);
    pressed_pair(L, "stiff.data", 0.2 + gap0 + 1e-4, std::string(dtline) + "\ncompute ca all fiber/contact/atom", "run 0");
    auto *atom = L.lmp->atom;
    auto *ca = L.compute("ca");
    ca->compute_peratom();
    const double reported = ca->array_atom[L.local(1)][4];    // at the start, gap 1e-4 above balance
    L.cmd("run 400");
    const double gap = atom->x[L.local(2)][2] - atom->x[L.local(1)][2] - 0.2;
    std::printf("[ stiffness ] rate dt set %.2f, reported %.4f, gap error after 400 steps %.2e\n", rdt, reported,
                gap - gap0);
    EXPECT_NEAR(reported, rdt * std::exp(-a * 1e-4), 1e-6 * rdt);
    if (rdt < 2) EXPECT_LT(std::fabs(gap - gap0), 1e-10);
    else EXPECT_GT(std::fabs(gap - gap0), 1e-5);
  }
}
