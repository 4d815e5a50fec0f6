// SPDX-License-Identifier: GPL-2.0-only
// fix fiber/inertialess against exact results: rest in zero flow, the
// mobility A^-1 F, Jeffery's period and orbit constant (MODEL.md 3.3),
// convergence order of the schemes, restart continuation.
#include "lammps_fixture.h"

#include "atom_vec_fiberseg.h"
#include "domain.h"
#include "fiber_quaternion.h"
#include "fiber_resistance.h"

#include <Eigen/Core>
#include <cstdlib>
#include <gtest/gtest.h>

using namespace FiberTest;

namespace {
Eigen::Vector3d axis_of(Lammps &L, int tag)
{
  const int i = L.local(tag);
  return FiberNumerics::quat_axis(LAMMPS_NS::AtomVecFiberSeg::quat_of(L.lmp->atom)[i]);
}

// a box with isolated segments of the given r_e (halflen 1, re_factor 0.7)
void isolated_segments(Lammps &L, const std::string &data, const std::vector<double> &re,
                       const std::vector<Eigen::Vector3d> &p, const std::string &scheme, double dt,
                       bool shear = true)
{
  std::vector<std::vector<double>> atoms;
  for (size_t k = 0; k < re.size(); k++) {
    const auto q = quat_from_axis(p[k][0], p[k][1], p[k][2]);
    atoms.push_back({double(k + 1), 1, 0.7 / re[k], 1.0, q[0], q[1], q[2], q[3], 5.0 + 10.0 * k, 5, 5});
  }
  write_data(data, 10.0 * re.size(), atoms);
  L.cmds("units lj\natom_style fiberseg\nread_data " + data + "\ntimestep " + std::to_string(dt));
  if (shear) L.cmd("fix flow all deform 1 xz erate 1.0 remap v");
  L.cmd("fix move all fiber/inertialess eta0 1.0 scheme " + scheme);
}

// times at which p_x of atom 'tag' changes sign, linearly interpolated,
// sampled every step of 'steps'; also the extreme relative change of C
struct Orbit {
  std::vector<double> crossings;
  double c_drift = 0.0;
};

Orbit follow_orbit(Lammps &L, int tag, double re, int steps, int chunk, double dt)
{
  Orbit o;
  auto C = [re](const Eigen::Vector3d &p) { return std::sqrt(p[0] * p[0] + re * re * p[2] * p[2]) / std::fabs(p[1]); };
  Eigen::Vector3d prev = axis_of(L, tag);
  const double c0 = C(prev);
  double t = 0.0;
  for (int s = 0; s < steps; s += chunk) {
    L.cmd("run " + std::to_string(chunk) + " pre no post no");
    t += chunk * dt;
    const Eigen::Vector3d p = axis_of(L, tag);
    if ((prev[0] < 0) != (p[0] < 0)) o.crossings.push_back(t - chunk * dt * p[0] / (p[0] - prev[0]));
    o.c_drift = std::max(o.c_drift, std::fabs(C(p) / c0 - 1.0));
    prev = p;
  }
  return o;
}

double period_from(const Orbit &o)
{
  // crossings are half a period apart; use first and last
  const size_t n = o.crossings.size();
  if (n < 3) return -1.0;
  return 2.0 * (o.crossings[n - 1] - o.crossings[0]) / double(n - 1);
}
}    // namespace

TEST(Inertialess, SegmentInZeroFlowStaysPut)
{
  Lammps L;
  isolated_segments(L, tmp("rest.data"), {10.5}, {Eigen::Vector3d(0.3, -0.4, 0.5)}, "ab2", 0.01, false);
  const int i = L.local(1);
  double **quat = LAMMPS_NS::AtomVecFiberSeg::quat_of(L.lmp->atom);
  const Eigen::Vector3d x0(L.lmp->atom->x[i]);
  const Eigen::Vector4d q0(quat[i][0], quat[i][1], quat[i][2], quat[i][3]);
  L.cmd("run 500");
  EXPECT_EQ(Eigen::Vector3d(L.lmp->atom->x[i]), x0);
  EXPECT_EQ(Eigen::Vector4d(quat[i][0], quat[i][1], quat[i][2], quat[i][3]), q0);
  EXPECT_EQ(output(L.fix("move"), FixFiberInertialess::REL_SPEED), 0.0);
  EXPECT_EQ(output(L.fix("move"), FixFiberInertialess::SPIN), 0.0);
}

TEST(Inertialess, AddforceGivesMobilityTimesForce)
{
  Lammps L;
  const Eigen::Vector3d p = Eigen::Vector3d(0.2, 0.7, -0.4).normalized();
  isolated_segments(L, tmp("force.data"), {10.5}, {p}, "euler", 0.001, false);
  // defined after the integrator on purpose: its force must still enter from
  // the first step on (the integrator solves again before moving)
  L.cmd("fix push all addforce 0.3 -0.2 0.5");
  const int i0 = L.local(1);
  const Eigen::Vector3d x0(L.lmp->atom->x[i0]);
  L.cmd("run 1");
  const int i = L.local(1);
  const auto m = FiberNumerics::segment_mobility(1.0, 10.5, 1.0);
  const Eigen::Vector3d F(0.3, -0.2, 0.5);
  const Eigen::Vector3d expect = m.mu_t_perp * F + (m.mu_t_par - m.mu_t_perp) * p.dot(F) * p;
  const Eigen::Vector3d v(L.lmp->atom->v[i]);
  EXPECT_LT((v - expect).norm(), 1e-14 * expect.norm());
  // no torque: the segment does not rotate; it translates by dt v per step
  EXPECT_EQ(Eigen::Vector3d(L.lmp->atom->omega[i]).norm(), 0.0);
  L.cmd("run 99");
  EXPECT_LT((Eigen::Vector3d(L.lmp->atom->x[L.local(1)]) - x0 - 0.1 * expect).norm(), 1e-13);
}

TEST(Inertialess, JefferyPeriodAndOrbitConstant)
{
  // T gdot = 2 pi (r_e + 1/r_e); 3D start orientations (p_y != 0)
  const std::vector<double> re = {2.0, 10.5, 52.5};
  const double dt = 0.01;
  for (size_t k = 0; k < re.size(); k++) {
    Lammps L;
    isolated_segments(L, tmp("jeffery.data"), {re[k]}, {Eigen::Vector3d(0.6, 0.5, 0.62)}, "ab2", dt);
    const double T = 2.0 * PI * (re[k] + 1.0 / re[k]);
    const int steps = static_cast<int>(2.3 * T / dt);
    const Orbit o = follow_orbit(L, 1, re[k], steps, 1, dt);
    const double Tm = period_from(o);
    ASSERT_GT(Tm, 0.0) << "no full orbit at r_e " << re[k];
    EXPECT_LT(std::fabs(Tm / T - 1.0), 1e-3) << "r_e " << re[k] << " T " << Tm << " theory " << T;
    EXPECT_LT(o.c_drift, 1e-3) << "orbit constant drift at r_e " << re[k];
    std::printf("[ jeffery ] r_e %5.1f  T %.6f  theory %.6f  rel.err %.2e  C drift %.2e (ab2, dt %.3g)\n",
                re[k], Tm, T, Tm / T - 1.0, o.c_drift, dt);
  }
}

TEST(Inertialess, SchemesConvergeAtTheirOrder)
{
  // Over whole orbits the O(dt) error of euler shows in the orbit constant C
  // (the orbit spirals), while the period error of both schemes is O(dt^2)
  // by the time symmetry of the orbit. Halving dt must divide the C drift by
  // 2 (euler) or 4 (ab2) and the period error by 4.
  const double re = 2.0, T = 2.0 * PI * (re + 1.0 / re);
  for (const char *scheme : {"euler", "ab2"}) {
    double drift[2], err[2];
    for (int h = 0; h < 2; h++) {
      const double dt = h == 0 ? 0.04 : 0.02;
      Lammps L;
      isolated_segments(L, tmp("order.data"), {re}, {Eigen::Vector3d(0.6, 0.5, 0.62)}, scheme, dt);
      const Orbit o = follow_orbit(L, 1, re, static_cast<int>(4.2 * T / dt), 1, dt);
      err[h] = std::fabs(period_from(o) / T - 1.0);
      drift[h] = o.c_drift;
    }
    const double rc = drift[0] / drift[1], rt = err[0] / err[1];
    std::printf("[ order ] %-5s  C drift %.3e -> %.3e (ratio %.2f)  period err %.3e -> %.3e (ratio %.2f)\n",
                scheme, drift[0], drift[1], rc, err[0], err[1], rt);
    const bool first = std::string(scheme) == "euler";
    EXPECT_GT(rc, first ? 1.6 : 3.2) << scheme;
    EXPECT_LT(rc, first ? 2.5 : 5.0) << scheme;
    EXPECT_GT(rt, 3.2) << scheme;
    EXPECT_LT(rt, 5.0) << scheme;
  }
}

TEST(Inertialess, RestartContinuesExactly)
{
  for (const char *scheme : {"euler", "ab2"}) {
    const std::vector<double> re = {3.0, 10.5};
    const std::vector<Eigen::Vector3d> p = {Eigen::Vector3d(0.6, 0.5, 0.62), Eigen::Vector3d(-0.3, 0.1, 0.9)};
    const std::string fixes = std::string("fix flow all deform 1 xz erate 1.0 remap v\n") +
        "fix move all fiber/inertialess eta0 1.0 scheme " + scheme + "\nfix push all addforce 0.01 0.0 -0.02";
    Lammps A;
    isolated_segments(A, tmp("rs.data"), re, p, scheme, 0.01);
    A.cmd("fix push all addforce 0.01 0.0 -0.02");
    A.cmd("run 400");
    A.cmd("run 400");

    Lammps B;
    isolated_segments(B, tmp("rs.data"), re, p, scheme, 0.01);
    B.cmd("fix push all addforce 0.01 0.0 -0.02");
    B.cmd("run 400");
    B.cmd("write_restart " + tmp("rs.restart"));
    B.cmd("clear");
    B.cmd("read_restart " + tmp("rs.restart"));    // re-registers the styles after clear
    B.cmds(fixes);
    B.cmd("run 400");

    double **qa = LAMMPS_NS::AtomVecFiberSeg::quat_of(A.lmp->atom);
    double **qb = LAMMPS_NS::AtomVecFiberSeg::quat_of(B.lmp->atom);
    for (int tag = 1; tag <= 2; tag++) {
      const int ia = A.local(tag), ib = B.local(tag);
      for (int k = 0; k < 3; k++) {
        EXPECT_NEAR(A.lmp->atom->x[ia][k], B.lmp->atom->x[ib][k], 1e-12) << scheme;
        EXPECT_NEAR(A.lmp->atom->v[ia][k], B.lmp->atom->v[ib][k], 1e-12) << scheme;
      }
      for (int k = 0; k < 4; k++) EXPECT_NEAR(qa[ia][k], qb[ib][k], 1e-13) << scheme;
    }
  }
}

// 'run N pre no' skips fix deform's set-up, which would restart the box
// from the start of the run it was last set up for (a tilt jump back by that
// run's strain); this fix sets it up for the run, so the shear goes on as in
// one run, with or without run's start/stop
TEST(Inertialess, RunsWithoutSetUpContinueTheShear)
{
  const std::vector<double> re = {3.0, 10.5};
  const std::vector<Eigen::Vector3d> p = {Eigen::Vector3d(0.6, 0.5, 0.62), Eigen::Vector3d(-0.3, 0.1, 0.9)};
  Lammps A;
  isolated_segments(A, tmp("pre.data"), re, p, "ab2", 0.01);
  A.cmd("run 30");
  const double xz = A.lmp->domain->xz;
  ASSERT_NEAR(xz, 0.3 * A.lmp->domain->zprd, 1e-12);    // erate 1, strain 0.3
  for (const char *run : {"run 10", "run 10 start 0 stop 30"}) {
    for (const bool zero_first : {false, true}) {
      Lammps B;
      isolated_segments(B, tmp("pre.data"), re, p, "ab2", 0.01);
      // 'run 0' sets fix deform up for no flow, which a later run without
      // set-up kept before
      if (zero_first) B.cmd("run 0");
      else B.cmd(std::string(run) + " post no");
      for (int k = zero_first ? 0 : 1; k < 3; k++) B.cmd(std::string(run) + " pre no post no");
      EXPECT_NEAR(B.lmp->domain->xz, xz, 1e-12) << run << (zero_first ? " after run 0" : "");
      EXPECT_NEAR(B.lmp->domain->h_rate[4], A.lmp->domain->h_rate[4], 1e-12) << run;
      for (int tag = 1; tag <= 2; tag++)
        for (int k = 0; k < 3; k++)
          EXPECT_NEAR(A.lmp->atom->x[A.local(tag)][k], B.lmp->atom->x[B.local(tag)][k], 1e-12) << run;
    }
  }
}
