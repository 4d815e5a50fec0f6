// SPDX-License-Identifier: GPL-2.0-only
// fix fiber/joint against exact results: periods of straight chains (MODEL.md
// 3.4, paper Appendix / Fig. 12), shapes at rest, hinge relaxation rates,
// joint drift, restart, stability over the stiffness range.
#include "fiber_data.h"
#include "lammps_fixture.h"

#include "atom_vec_fiberseg.h"
#include "domain.h"
#include "fiber_quaternion.h"
#include "fiber_resistance.h"

#include <cstdlib>
#include <gtest/gtest.h>

using namespace FiberTest;

namespace {
Eigen::Quaterniond tilted(const Eigen::Vector3d &p)
{
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p.normalized());
}

// r_p, N_seg -> closed-form period of a rigid straight chain, and Cox's
double chain_period(double rp, int n)
{
  const double re = 0.7 * rp / n;
  const auto s = FiberNumerics::spheroid_resistance(re);
  const double reff = std::sqrt(re * re + 0.25 * (n * n - 1) * (re * re + 1) * s.YA / s.YC);
  return 2 * PI * (reff + 1 / reff);
}
double cox_period(double rp)
{
  const double r = 1.24 * rp / std::sqrt(std::log(rp));
  return 2 * PI * (r + 1 / r);
}

void setup_fibers(Lammps &L, const std::string &data, double box, const std::vector<FiberSpec> &f,
                  const std::string &joint, const std::string &scheme, double dt, bool shear)
{
  write_fibers(data, box, f);
  double longest = 0;
  for (const auto &s : f) longest = std::max(longest, 2.0 * s.halflen * s.nseg);
  L.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + data + "\nbond_coeff *\n"
         "comm_modify cutoff " + std::to_string(longest + 1.0) + "\ntimestep " + std::to_string(dt));
  if (shear) L.cmd("fix flow all deform 1 xz erate 1.0 remap v");
  L.cmd("fix move all fiber/inertialess eta0 1.0 scheme " + scheme);
  L.cmd("fix joint all " + joint);
}

// mean axis of the chain (end to end), for the orbit
Eigen::Vector3d fiber_axis(Lammps &L, int first, int last)
{
  if (first == last)
    return FiberNumerics::quat_axis(LAMMPS_NS::AtomVecFiberSeg::quat_of(L.lmp->atom)[L.local(first)]);
  // end to end, with the closest image of the last segment (the fiber is
  // shorter than half the box)
  double **x = L.lmp->atom->x;
  const int i = L.local(first), j = L.lmp->domain->closest_image(i, L.local(last));
  return (Eigen::Vector3d(x[j]) - Eigen::Vector3d(x[i])).normalized();
}

double measure_period(Lammps &L, int nseg, double dt, double T, int chunk)
{
  Eigen::Vector3d prev = fiber_axis(L, 1, nseg);
  std::vector<double> cross;
  double t = 0;
  const int steps = static_cast<int>(2.2 * T / dt);
  L.cmd("run " + std::to_string(chunk));
  t += chunk * dt;
  prev = fiber_axis(L, 1, nseg);
  for (int s = chunk; s < steps; s += chunk) {
    L.cmd("run " + std::to_string(chunk) + " pre no post no");
    t += chunk * dt;
    const Eigen::Vector3d p = fiber_axis(L, 1, nseg);
    if ((prev[0] < 0) != (p[0] < 0)) cross.push_back(t - chunk * dt * p[0] / (p[0] - prev[0]));
    prev = p;
  }
  if (cross.size() < 3) return -1;
  return 2 * (cross.back() - cross.front()) / (cross.size() - 1);
}
}    // namespace


TEST(Joint, StraightChainPeriodMatchesClosedForm)
{
  // flexible but stiff (S_eff = 0.2, implicit hinges) chains from a 3D start
  struct Case {
    double rp;
    int n;
  };
  const Case cases[] = {{75, 1}, {75, 3}, {75, 5}, {75, 10}, {100, 5}, {150, 3}, {150, 5}};
  double dev75 = 0, dev150 = 0;
  for (const Case &c : cases) {
    const double T = chain_period(c.rp, c.n), dt = 0.01;
    const double b = c.n / c.rp;    // l = 1, r_p = l N / b
    Lammps L;
    setup_fibers(L, tmp("chain.data"), 60.0, {{c.n, 1.0, b, 0.0, 0.0, tilted({0.6, 0.5, 0.62}), {30, 30, 30}}},
                 "fiber/joint seff 0.2", "euler", dt, true);
    const double Tm = measure_period(L, c.n, dt, T, 5);
    ASSERT_GT(Tm, 0) << c.rp << " " << c.n;
    const double err = Tm / T - 1, vs_cox = Tm / cox_period(c.rp) - 1;
    std::printf("[ chain ] r_p %5.0f N %2d  T %.4f  closed form %.4f  rel.err %+.2e  vs Cox %+.2f %%\n", c.rp, c.n, Tm, T,
                err, 100 * vs_cox);
    EXPECT_LT(std::fabs(err), 2e-3) << "r_p " << c.rp << " N " << c.n;
    if (c.rp == 75 && c.n == 5) dev75 = vs_cox;
    if (c.rp == 150 && c.n == 5) dev150 = vs_cox;
  }
  // the paper's Appendix: 0.5 % and 11 % deviation from Cox at N_seg = 5
  EXPECT_NEAR(100 * dev75, 0.5, 0.1);
  EXPECT_NEAR(100 * dev150, 11.0, 0.5);
}

TEST(Joint, ShapesStayPutInZeroFlow)
{
  for (auto shape : {std::pair<double, double>{0.3, 0.0}, {0.8, 0.7}}) {
    Lammps L;
    setup_fibers(L, tmp("shape.data"), 30.0,
                 {{5, 1.0, 1.0 / 15, shape.first, shape.second, tilted({0.3, -0.2, 0.9}), {15, 15, 15}}},
                 "fiber/joint kappa 10.0", "euler", 0.01, false);
    auto *atom = L.lmp->atom;
    std::vector<Eigen::Vector3d> x0;
    for (int t = 1; t <= 5; t++) x0.push_back(Eigen::Vector3d(atom->x[L.local(t)]));
    L.cmd("run 1000");
    for (int t = 1; t <= 5; t++) EXPECT_LT((Eigen::Vector3d(atom->x[L.local(t)]) - x0[t - 1]).norm(), 1e-12);
    EXPECT_LT(output(L.fix("joint"), FixFiberJoint::MEAN_BEND), 1e-12);    // mean |theta - theta_eq|
    EXPECT_LT(output(L.fix("joint"), FixFiberJoint::MEAN_TWIST), 1e-12);
    EXPECT_EQ(output(L.fix("joint"), FixFiberJoint::JOINTS), 4.0);
  }
}

TEST(Joint, HingesRelaxAtTheirRates)
{
  // two segments, symmetric bend or twist by 0.01 in zero flow; exact rates:
  // bend  lambda_b = 2 kb mu_r_perp: the two centres stay at rest (their
  //       drags would otherwise not balance), each segment turns about its
  //       centre and the joint slides; no joint force
  // twist lambda_t = 2 kt mu_r_par: axial spin does not move the joint
  const double re = 10.5, kb = 0.02, ratio = 0.67;
  const auto m = FiberNumerics::segment_mobility(1.0, re, 1.0);
  const double lam_b = 2 * kb * m.mu_r_perp;
  const double lam_t = 2 * ratio * kb * m.mu_r_par;
  for (const char *mode : {"explicit", "implicit"})
    for (int twist = 0; twist < 2; twist++) {
      const double lam = twist ? lam_t : lam_b, dt = 1e-3 / lam, dev = 0.01;
      const Eigen::Vector3d p(0, 0, 1);
      const Eigen::Quaterniond half = twist ? Eigen::Quaterniond(Eigen::AngleAxisd(-dev / 2, Eigen::Vector3d::UnitZ()))
                                            : Eigen::Quaterniond(Eigen::AngleAxisd(-dev / 2, Eigen::Vector3d::UnitX()));
      // straight rest shape (shape 0 0), start deformed: first segment turned by
      // -dev/2, second by +dev/2 (R_e1 bend or R_e3 twist)
      FiberSpec f{2, 1.0, 0.7 / re, twist ? 0.0 : dev, twist ? dev : 0.0, half, {10, 10, 10}};
      Lammps L;
      setup_fibers(L, tmp("relax.data"), 20.0, {f},
                   std::string("fiber/joint kappa ") + std::to_string(kb) + " shape 0 0 hinges " + mode, "euler", dt, false);
      const int steps = static_cast<int>(std::lround(1.0 / (lam * dt)));    // one relaxation time
      L.cmd("run 0");
      const double d0 = twist ? output(L.fix("joint"), FixFiberJoint::MEAN_TWIST) : output(L.fix("joint"), FixFiberJoint::MEAN_BEND);
      L.cmd("run " + std::to_string(steps));
      const double d1 = twist ? output(L.fix("joint"), FixFiberJoint::MEAN_TWIST) : output(L.fix("joint"), FixFiberJoint::MEAN_BEND);
      const double rate = std::log(d0 / d1) / (steps * dt);
      std::printf("[ relax ] %-8s %-5s  rate %.6e  exact %.6e  rel.err %+.2e\n", mode, twist ? "twist" : "bend", rate, lam,
                  rate / lam - 1);
      EXPECT_NEAR(d0, dev, 1e-9);
      // Euler at lambda dt = 1e-3: rate error ~ lambda dt / 2
      EXPECT_NEAR(rate / lam, 1.0, 2e-3) << mode << (twist ? " twist" : " bend");
    }
}

TEST(Joint, GapStaysClosedOverThousandStrainUnits)
{
  Lammps L;
  setup_fibers(L, tmp("drift.data"), 30.0, {{5, 1.0, 1.0 / 15, 0.1, 0.0, tilted({0.3, 0.7, 0.2}), {15, 15, 15}}},
               "fiber/joint seff 0.05", "euler", 0.01, true);
  L.cmd("run 100000");
  // gap before the projection of the last step, and after it (data positions)
  EXPECT_LT(output(L.fix("joint"), FixFiberJoint::GAP), 1e-8 * 10.0);
  auto *atom = L.lmp->atom;
  double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(atom);
  double worst = 0;
  for (int t = 1; t < 5; t++) {
    const int i = L.local(t), j = L.lmp->domain->closest_image(i, L.local(t + 1));
    const Eigen::Vector3d g = Eigen::Vector3d(atom->x[i]) + FiberNumerics::quat_axis(q[i]) -
        (Eigen::Vector3d(atom->x[j]) - FiberNumerics::quat_axis(q[j]));
    worst = std::max(worst, g.norm());
  }
  std::printf("[ drift ] 1000 strain units: gap before projection %.2e, after step %.2e (L = 10)\n",
              output(L.fix("joint"), FixFiberJoint::GAP), worst);
  EXPECT_LT(worst, 1e-8 * 10.0);
}

TEST(Joint, RigidChainStressIsSlenderBodyOfTheWholeFiber)
{
  // Eq. 11 with terms (a) + (b) for a rigid straight chain equals the
  // slender-body stress of one rod of length L = 2 l N (MODEL.md 5.2): with
  // the chain's Jeffery lambda_eff, sigma_xz/(eta0 gdot) =
  // pi n L^3/(6 ln 2 r_p) [(1-lambda)(p_x^2+p_z^2)/2 + (2 lambda - 1) p_x^2 p_z^2]
  const int n = 5;
  const double rp = 75, re = 0.7 * rp / n, box = 40;
  const auto s = FiberNumerics::spheroid_resistance(re);
  const double reff2 = re * re + 0.25 * (n * n - 1) * (re * re + 1) * s.YA / s.YC;
  const double lam = (reff2 - 1) / (reff2 + 1), L = 2.0 * n;
  const double pref = PI * (1.0 / (box * box * box)) * L * L * L / (6 * std::log(2 * rp));
  for (const Eigen::Vector3d &p0 : {Eigen::Vector3d(0.6, 0.5, 0.62), Eigen::Vector3d(-0.2, 0.1, 0.97)}) {
    Lammps Lm;
    // near the z boundary and across x: the minimum-image centroid must cope
    setup_fibers(Lm, tmp("sig.data"), box, {{n, 1.0, n / rp, 0.0, 0.0, tilted(p0), {39.5, 20, 38.0}}}, "fiber/joint rigid",
                 "euler", 0.01, true);
    Lm.cmd("compute sig all stress/slenderbody");
    Lm.cmd("run 37");
    auto *c = Lm.compute("sig");
    c->compute_vector();
    const Eigen::Vector3d p = fiber_axis(Lm, 1, n);
    const double x2 = p[0] * p[0], z2 = p[2] * p[2];
    const double expect = pref * (0.5 * (1 - lam) * (x2 + z2) + (2 * lam - 1) * x2 * z2);
    std::printf("[ chain stress ] sigma_xz %.10e  slender-body of the fiber %.10e\n", c->vector[4], expect);
    EXPECT_NEAR(c->vector[4], expect, 1e-9 * std::fabs(expect));
    EXPECT_NEAR(c->vector[6], c->vector[4], 1e-15);
  }
}

TEST(Joint, RestartWithJointsAndShapesContinues)
{
  const std::vector<FiberSpec> fibers = {{5, 1.0, 1.0 / 15, 0.3, 0.0, tilted({0.3, 0.7, 0.2}), {10, 10, 10}},
                                         {4, 1.0, 1.0 / 15, 0.8, 0.7, tilted({-0.5, 0.1, 0.8}), {25, 20, 12}}};
  const std::string joint = "fiber/joint seff 0.05";
  Lammps A;
  setup_fibers(A, tmp("jr.data"), 30.0, fibers, joint, "euler", 0.005, true);
  A.cmd("run 300");
  A.cmd("run 300");
  Lammps B;
  setup_fibers(B, tmp("jr.data"), 30.0, fibers, joint, "euler", 0.005, true);
  B.cmd("run 300");
  B.cmd("write_restart " + tmp("jr.restart"));
  B.cmd("clear");
  B.cmd("read_restart " + tmp("jr.restart"));
  B.cmds("comm_modify cutoff 11\nfix flow all deform 1 xz erate 1.0 remap v\n"
         "fix move all fiber/inertialess eta0 1.0 scheme euler\nfix joint all " + joint);
  B.cmd("run 300");
  double **qa = LAMMPS_NS::AtomVecFiberSeg::quat_of(A.lmp->atom), **qb = LAMMPS_NS::AtomVecFiberSeg::quat_of(B.lmp->atom);
  for (int t = 1; t <= 9; t++) {
    const int i = A.local(t), j = B.local(t);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(A.lmp->atom->x[i][k], B.lmp->atom->x[j][k], 1e-11) << t;
    for (int k = 0; k < 4; k++) EXPECT_NEAR(qa[i][k], qb[j][k], 1e-12) << t;
  }
  // the rest shape came through the restart, so the fibers did not relax
  // toward their deformed state: same hinge deviations
  EXPECT_NEAR(output(A.fix("joint"), FixFiberJoint::MEAN_BEND), output(B.fix("joint"), FixFiberJoint::MEAN_BEND), 1e-12);
  EXPECT_GT(output(A.fix("joint"), FixFiberJoint::MEAN_BEND), 0.0);
}

TEST(Joint, RestShapeSurvivesWriteData)
{
  const std::vector<FiberSpec> fibers = {{5, 1.0, 1.0 / 15, 0.5, 0.3, tilted({0.3, 0.7, 0.2}), {10, 10, 10}}};
  Lammps A;
  setup_fibers(A, tmp("wd.data"), 30.0, fibers, "fiber/joint seff 0.05", "euler", 0.005, true);
  A.cmd("run 400");    // deformed by the flow now
  const double dev = output(A.fix("joint"), FixFiberJoint::MEAN_BEND);
  A.cmd("write_data " + tmp("wd_out.data"));
  Lammps B;
  B.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + tmp("wd_out.data") +
         "\nbond_coeff *\ncomm_modify cutoff 11\nfix move all fiber/inertialess eta0 1.0 scheme euler\n"
         "fix joint all fiber/joint kappa 1.0\nrun 0");
  // the deviation from the rest shape is that of the run, not zero
  EXPECT_GT(dev, 1e-6);
  EXPECT_NEAR(output(B.fix("joint"), FixFiberJoint::MEAN_BEND), dev, 1e-9 * dev + 1e-14);
}

TEST(Joint, StableOverTheStiffnessRange)
{
  // implicit hinges at dt gdot = 0.01: S_eff 1e-3 .. 1e3, N_seg 2, 5, 20,
  // straight / U / helix, 20 strain units: finite, closed, bounded
  for (double S : {1e-3, 1e-1, 10.0, 1e3})
    for (int n : {2, 5, 20})
      for (auto shape : {std::pair<double, double>{0, 0}, {0.3, 0}, {0.8, 0.7}}) {
        Lammps L;
        const double box = 2.0 * n * 2.5;
        setup_fibers(L, tmp("stab.data"), box,
                     {{n, 1.0, n / 75.0, shape.first, shape.second, tilted({0.3, 0.7, 0.2}), {box / 2, box / 2, box / 2}}},
                     "fiber/joint seff " + std::to_string(S), "euler", 0.01, true);
        L.cmd("compute sig all stress/slenderbody");
        L.cmd("thermo_style custom step c_sig[7]");
        L.cmd("run 2000");
        auto *c = L.compute("sig");
        c->compute_vector();
        const double gap = output(L.fix("joint"), FixFiberJoint::GAP), psi = output(L.fix("joint"), FixFiberJoint::HINGE_PSI);
        EXPECT_TRUE(std::isfinite(c->vector[6]) && std::isfinite(psi)) << S << " " << n;
        // the velocity-level joints drift by O(dt^2 |omega|^2 l) per step before
        // the projection closes them (|omega| ~ gdot here): bounded, no growth
        EXPECT_LT(gap, 1e-4) << "S_eff " << S << " N " << n << " shape " << shape.first;
        for (int t = 1; t <= n; t++)
          for (int k = 0; k < 3; k++) ASSERT_TRUE(std::isfinite(L.lmp->atom->x[L.local(t)][k]));
      }
}

TEST(Joint, HeunIsSecondOrderWithImplicitHinges)
{
  // orbit constant C = sqrt(p_x^2 + r_eff^2 p_z^2)/|p_y| of a rigid 5-segment
  // chain (r_p 75; implicit hinges of zero compliance) over one period: euler
  // drifts O(dt), heun O(dt^2). (A flexible chain, e.g. S_eff 0.2, bends a
  // little along the orbit and its C varies by ~4e-4 physically.)
  const int n = 5;
  const double rp = 75, re = 0.7 * rp / n;
  const auto sr = FiberNumerics::spheroid_resistance(re);
  const double reff = std::sqrt(re * re + 0.25 * (n * n - 1) * (re * re + 1) * sr.YA / sr.YC);
  const double T = 2 * PI * (reff + 1 / reff);
  auto C = [reff](const Eigen::Vector3d &p) { return std::sqrt(p[0] * p[0] + reff * reff * p[2] * p[2]) / std::fabs(p[1]); };
  double drift[2][2];
  const char *schemes[2] = {"euler", "heun"};
  for (int sc = 0; sc < 2; sc++)
    for (int h = 0; h < 2; h++) {
      const double dt = h == 0 ? 0.04 : 0.02;
      Lammps L;
      setup_fibers(L, tmp("heun.data"), 60.0, {{n, 1.0, n / rp, 0.0, 0.0, tilted({0.6, 0.5, 0.62}), {30, 30, 30}}},
                   "fiber/joint rigid", schemes[sc], dt, true);
      const double c0 = C(fiber_axis(L, 1, n));
      const int chunk = static_cast<int>(std::lround(0.2 / dt));
      double worst = 0;
      L.cmd("run " + std::to_string(chunk));
      for (double t = chunk * dt; t < T; t += chunk * dt) {
        L.cmd("run " + std::to_string(chunk) + " pre no post no");
        worst = std::max(worst, std::fabs(C(fiber_axis(L, 1, n)) / c0 - 1));
      }
      drift[sc][h] = worst;
    }
  for (int sc = 0; sc < 2; sc++)
    std::printf("[ order ] %-5s implicit hinges: C drift over one period %.3e (dt 0.04) %.3e (dt 0.02) ratio %.2f\n",
                schemes[sc], drift[sc][0], drift[sc][1], drift[sc][0] / drift[sc][1]);
  EXPECT_GT(drift[0][0] / drift[0][1], 1.6);
  EXPECT_LT(drift[0][0] / drift[0][1], 2.5);
  EXPECT_GT(drift[1][0] / drift[1][1], 3.2);
  EXPECT_LT(drift[1][0] / drift[1][1], 5.0);
  EXPECT_LT(drift[1][1], 0.05 * drift[0][1]);
}

TEST(Joint, StressOfAFiberLongerThanHalfTheBox)
{
  // the chain-walk centroid of term (b) is exact in any box: sigma V of one
  // rigid fiber (L = 10) is the same in a box of 12 and of 40
  const int n = 5;
  double sV[2];
  const double boxes[2] = {12.0, 40.0};
  for (int k = 0; k < 2; k++) {
    Lammps L;
    setup_fibers(L, tmp("small.data"), boxes[k],
                 {{n, 1.0, n / 75.0, 0.0, 0.0, tilted({1.0, 0.0, 0.3}), {boxes[k] / 2, boxes[k] / 2, boxes[k] / 2}}},
                 "fiber/joint rigid", "euler", 0.01, true);
    L.cmd("compute sig all stress/slenderbody");
    L.cmd("run 1");
    auto *c = L.compute("sig");
    c->compute_vector();
    sV[k] = c->vector[4] * boxes[k] * boxes[k] * boxes[k];
  }
  std::printf("[ small box ] sigma_xz V: box 12 %.12e, box 40 %.12e\n", sV[0], sV[1]);
  EXPECT_NEAR(sV[0], sV[1], 1e-9 * std::fabs(sV[1]));
}
