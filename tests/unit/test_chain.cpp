// SPDX-License-Identifier: GPL-2.0-only
// Constraint solve of one chain: rigid straight chains rotate with Jeffery's
// law of the effective aspect ratio of MODEL.md 3.4; joints stay closed at
// velocity level; implicit hinges tend to explicit ones as dt -> 0;
// projection closes joints and keeps the centroid.
#include "fiber_chain.h"
#include "fiber_hinge.h"
#include "fiber_resistance.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <limits>
#include <random>

using namespace FiberNumerics;

namespace {
const double INF = std::numeric_limits<double>::infinity();

AmbientFlow shear()
{
  const double h[6] = {100, 100, 100, 0, 0, 0}, hr[6] = {0, 0, 0, 0, 100, 0}, z[3] = {0, 0, 0};
  return ambient_flow(h, hr, z, z);
}

// straight chain of n links along p, centred at c
std::vector<ChainLink> straight(int n, const Eigen::Vector3d &p, double re, const Eigen::Vector3d &c)
{
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p);
  std::vector<ChainLink> links;
  for (int k = 0; k < n; k++)
    links.push_back({c + (2.0 * k - n + 1) * p, p, q, 1.0, segment_mobility(1.0, re, 1.0),
                     Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  return links;
}

void velocities(const std::vector<ChainLink> &links, const AmbientFlow &flow, const std::vector<Eigen::Vector3d> &Fc,
                const std::vector<Eigen::Vector3d> &Tc, std::vector<Eigen::Vector3d> &v, std::vector<Eigen::Vector3d> &w)
{
  v.clear();
  w.clear();
  for (size_t s = 0; s < links.size(); s++) {
    const ChainLink &L = links[s];
    const Eigen::Vector3d F = L.F + Fc[s], T = L.T + Tc[s];
    v.push_back(flow.velocity(L.x) + L.m.mu_t_perp * F + (L.m.mu_t_par - L.m.mu_t_perp) * L.p.dot(F) * L.p);
    w.push_back(flow.Omega + L.m.lambda * L.p.cross(flow.E * L.p) + L.m.mu_r_perp * T +
                (L.m.mu_r_par - L.m.mu_r_perp) * L.p.dot(T) * L.p);
  }
}
}    // namespace

TEST(Chain, RigidStraightChainFollowsEffectiveJeffery)
{
  // r_eff^2 = r_e^2 + (N^2-1)/4 (r_e^2+1) Y^A/Y^C (MODEL.md 3.4): 44.99 for r_p 75, N 5
  const int n = 5;
  const double re = 10.5;
  const SpheroidResistance s = spheroid_resistance(re);
  const double reff2 = re * re + 0.25 * (n * n - 1) * (re * re + 1) * s.YA / s.YC;
  EXPECT_NEAR(std::sqrt(reff2), 44.99, 0.005);
  const double lam = (reff2 - 1) / (reff2 + 1);
  const AmbientFlow flow = shear();
  const Eigen::Vector3d p = Eigen::Vector3d(0.5, 0.4, 0.7).normalized();
  const auto links = straight(n, p, re, Eigen::Vector3d(3, -1, 2));
  std::vector<ChainJoint> joints(n - 1, {Eigen::Quaterniond::Identity(), INF, INF});
  ChainSolver solver;
  std::vector<Eigen::Vector3d> Fc, Tc, v, w;
  ChainDiagnostics d;
  solver.solve(flow, links, joints, HingeMode::Implicit, 0.01, Fc, Tc, d);
  ASSERT_TRUE(d.ok);
  velocities(links, flow, Fc, Tc, v, w);
  const Eigen::Vector3d Ep = flow.E * p;
  const Eigen::Vector3d pdot = flow.Omega.cross(p) + lam * (Ep - p.dot(Ep) * p);
  for (int k = 0; k < n; k++) {
    EXPECT_LT((w[k].cross(p) - pdot).norm(), 1e-10) << k;
    EXPECT_LT((w[k] - w[0]).norm(), 1e-10) << k;    // rigid: one angular velocity
  }
  // the centre moves with the flow and the chain stays closed
  for (int k = 0; k + 1 < n; k++)
    EXPECT_LT(((v[k] + w[k].cross(p)) - (v[k + 1] - w[k + 1].cross(p))).norm(), 1e-12);
  EXPECT_LT(d.max_residual, 1e-12);
  // no force on a torque-free rigid rod means total constraint force zero
  Eigen::Vector3d Fsum = Eigen::Vector3d::Zero();
  for (const auto &F : Fc) Fsum += F;
  EXPECT_LT(Fsum.norm(), 1e-12);
}

TEST(Chain, ExplicitHingesKeepJointsClosedAndBalanceForces)
{
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  const AmbientFlow flow = shear();
  for (int n : {2, 5, 20}) {
    auto links = straight(n, Eigen::Vector3d(0.2, 0.9, 0.3).normalized(), 10.5, Eigen::Vector3d::Zero());
    // perturb orientations, keep joints closed by rebuilding the centres
    for (auto &L : links) {
      L.q = (L.q * Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized()))).normalized();
      L.p = L.q * Eigen::Vector3d::UnitZ();
      L.F = 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      L.T = 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    }
    std::vector<Eigen::Vector3d> dx;
    project_chain(links, dx);
    for (int s = 0; s < n; s++) links[s].x += dx[s];
    std::vector<ChainJoint> joints(n - 1, {Eigen::Quaterniond::Identity(), 2.0, 1.3});
    ChainSolver solver;
    std::vector<Eigen::Vector3d> Fc, Tc, v, w;
    ChainDiagnostics d;
    solver.solve(flow, links, joints, HingeMode::Explicit, 0.01, Fc, Tc, d);
    ASSERT_TRUE(d.ok);
    EXPECT_LT(d.max_gap, 1e-12);
    velocities(links, flow, Fc, Tc, v, w);
    for (int k = 0; k + 1 < n; k++) {
      const Eigen::Vector3d wa = v[k] + w[k].cross(links[k].l * links[k].p);
      const Eigen::Vector3d wb = v[k + 1] - w[k + 1].cross(links[k + 1].l * links[k + 1].p);
      EXPECT_LT((wa - wb).norm(), 1e-12) << n << " joint " << k;
    }
    // internal forces: zero net force, and zero net torque about the origin
    Eigen::Vector3d Fsum = Eigen::Vector3d::Zero(), Tsum = Eigen::Vector3d::Zero();
    for (int s = 0; s < n; s++) {
      Fsum += Fc[s];
      Tsum += Tc[s] + links[s].x.cross(Fc[s]);
    }
    EXPECT_LT(Fsum.norm(), 1e-12) << n;
    EXPECT_LT(Tsum.norm(), 1e-11) << n;
    EXPECT_GT(d.max_psi, 0.0);
  }
}

TEST(Chain, ImplicitHingesTendToExplicitAsDtVanishes)
{
  auto links = straight(4, Eigen::Vector3d(0.1, 0.2, 0.97).normalized(), 5.0, Eigen::Vector3d::Zero());
  for (size_t s = 0; s < links.size(); s++) {
    links[s].q = (links[s].q * Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * s, Eigen::Vector3d::UnitX()))).normalized();
    links[s].p = links[s].q * Eigen::Vector3d::UnitZ();
  }
  std::vector<Eigen::Vector3d> dx;
  project_chain(links, dx);
  for (size_t s = 0; s < links.size(); s++) links[s].x += dx[s];
  std::vector<ChainJoint> joints(3, {Eigen::Quaterniond::Identity(), 3.0, 2.0});
  ChainSolver solver;
  std::vector<Eigen::Vector3d> Fe, Te, Fi, Ti;
  ChainDiagnostics d1, d2;
  solver.solve(shear(), links, joints, HingeMode::Explicit, 1e-9, Fe, Te, d1);
  solver.solve(shear(), links, joints, HingeMode::Implicit, 1e-9, Fi, Ti, d2);
  for (size_t s = 0; s < links.size(); s++) {
    EXPECT_LT((Fe[s] - Fi[s]).norm(), 1e-6 * (1 + Fe[s].norm())) << s;
    EXPECT_LT((Te[s] - Ti[s]).norm(), 1e-6 * (1 + Te[s].norm())) << s;
  }
  // the hinge rows carry C Y with C = 1/(k dt) ~ 3e8 here: their round-off
  // floor is ~ eps |C Y| ~ 1e-8 (rad per unit time), the joint rows ~ 1e-16
  EXPECT_LT(d2.max_residual, 1e-7);
}

TEST(Chain, ProjectionClosesJointsAndKeepsCentroid)
{
  auto links = straight(6, Eigen::Vector3d(1, 0, 0), 5.0, Eigen::Vector3d(1, 2, 3));
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  for (size_t s = 0; s < links.size(); s++) {
    links[s].x += Eigen::Vector3d(1e-3 * s, -2e-3, 1e-3 * (s % 2));
    c0 += links[s].x;
  }
  std::vector<Eigen::Vector3d> dx;
  project_chain(links, dx);
  Eigen::Vector3d c1 = Eigen::Vector3d::Zero();
  for (size_t s = 0; s < links.size(); s++) {
    links[s].x += dx[s];
    c1 += links[s].x;
  }
  EXPECT_LT((c1 - c0).norm(), 1e-13);
  for (size_t k = 0; k + 1 < links.size(); k++)
    EXPECT_LT(((links[k].x + links[k].p) - (links[k + 1].x - links[k + 1].p)).norm(), 1e-14);
}

TEST(Hinge, RestRotationAndAngles)
{
  // Q_eq = R_e1(theta) R_e3(phi) decomposes back into (theta, phi) (MODEL.md 4.2)
  for (double th : {0.0, 0.1, 0.8, 2.0})
    for (double ph : {0.0, 0.7, -1.2}) {
      const Eigen::Quaterniond Q = rest_rotation(th, ph);
      const Eigen::Quaterniond R = Eigen::Quaterniond(Eigen::AngleAxisd(th, Eigen::Vector3d::UnitX())) *
                                   Eigen::Quaterniond(Eigen::AngleAxisd(ph, Eigen::Vector3d::UnitZ()));
      EXPECT_NEAR(std::fabs(Q.dot(R)), 1.0, 1e-15);
      double t, p;
      bend_twist(Q, t, p);
      EXPECT_NEAR(t, th, 1e-7);
      if (th < 1.0) EXPECT_NEAR(p, ph, 1e-12);    // twist read-out is exact for alpha = 0
    }
}

TEST(Hinge, TorqueOfPureBendAndTwist)
{
  // |Y| = kb |theta - theta_eq| for a pure bend, kt |phi - phi_eq| for a pure twist (Eq. 6)
  const Eigen::Quaterniond q0 = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const double kb = 2.5, kt = 1.7;
  for (double dev : {1e-6, 1e-3, 0.05}) {
    const Eigen::Quaterniond bend = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(dev, Eigen::Vector3d::UnitY()));
    const Eigen::Vector3d psi = hinge_deviation(q0.conjugate() * bend, Eigen::Quaterniond::Identity());
    EXPECT_NEAR(hinge_torque(bend, psi, kb, kt).norm(), kb * dev, 1e-12);
    const Eigen::Quaterniond twist = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(dev, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d psi2 = hinge_deviation(q0.conjugate() * twist, Eigen::Quaterniond::Identity());
    EXPECT_NEAR(hinge_torque(twist, psi2, kb, kt).norm(), kt * dev, 1e-12);
    // restoring: the torque on the second segment, -Y, turns it back
    const Eigen::Vector3d axis_lab = bend * Eigen::Vector3d::UnitY();
    EXPECT_LT((-hinge_torque(bend, psi, kb, kt)).dot(axis_lab), 0.0);
  }
}

TEST(Chain, RelaxationRatesOfMODEL71)
{
  // Linearised rotation response of a straight 5-segment fiber (r_p 75,
  // S_eff 0.05: kappa_b = 8 N^4 S_eff = 250, kappa_t = 0.67 kappa_b, units
  // eta0 = gdot = l = 1) in zero flow, by central differences of the chain
  // solve. MODEL.md 7.1 measured 3913 (twist) and 254 (bend) with the bounds
  // 4 kappa mu_r: 4326 and 304. Twist is exact: mu_r_par kappa_t times the
  // largest eigenvalue 2 + 2 cos(pi/5) of the path Laplacian.
  const int n = 5;
  const double re = 10.5, kb = 250.0, kt = 0.67 * kb, eps = 1e-7;
  const AmbientFlow still;
  const auto base = straight(n, Eigen::Vector3d::UnitZ(), re, Eigen::Vector3d::Zero());
  const std::vector<ChainJoint> joints(n - 1, {Eigen::Quaterniond::Identity(), kb, kt});
  ChainSolver solver;
  auto omega_after = [&](int seg, int axis, double e) {
    auto links = base;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    a[axis] = 1.0;
    links[seg].q = (Eigen::Quaterniond(Eigen::AngleAxisd(e, a)) * links[seg].q).normalized();
    links[seg].p = links[seg].q * Eigen::Vector3d::UnitZ();
    std::vector<Eigen::Vector3d> dx, Fc, Tc, v, w;
    project_chain(links, dx);
    for (int s = 0; s < n; s++) links[s].x += dx[s];
    ChainDiagnostics d;
    solver.solve(still, links, joints, HingeMode::Explicit, 1.0, Fc, Tc, d);
    velocities(links, still, Fc, Tc, v, w);
    return w;
  };
  // twist block (z rotations) and bend block (x rotations), N x N each
  Eigen::MatrixXd At(n, n), Ab(n, n);
  for (int j = 0; j < n; j++) {
    const auto tp = omega_after(j, 2, eps), tm = omega_after(j, 2, -eps);
    const auto bp = omega_after(j, 0, eps), bm = omega_after(j, 0, -eps);
    for (int i = 0; i < n; i++) {
      At(i, j) = (tp[i][2] - tm[i][2]) / (2 * eps);
      Ab(i, j) = (bp[i][0] - bm[i][0]) / (2 * eps);
    }
  }
  const Eigen::MatrixXd Mt = -At, Mb = -Ab;
  const Eigen::VectorXd twist = Mt.eigenvalues().real(), bend = Mb.eigenvalues().real();
  const double lt = twist.maxCoeff(), lb = bend.maxCoeff();
  const auto m = segment_mobility(1.0, re, 1.0);
  std::printf("[ rates ] twist %.1f (MODEL 3913, bound %.1f)  bend %.1f (MODEL 254, bound %.1f)\n", lt,
              4 * kt * m.mu_r_par, lb, 4 * kb * m.mu_r_perp);
  EXPECT_NEAR(lt, (2 + 2 * std::cos(M_PI / 5)) * kt * m.mu_r_par, 1e-4 * lt);
  EXPECT_NEAR(lt, 3913, 0.5 * 1.0 + 3913 * 5e-4);    // MODEL's four printed digits
  EXPECT_NEAR(lb, 254, 254 * 5e-3);
  EXPECT_LT(lb, 4 * kb * m.mu_r_perp);
  EXPECT_GT(twist.minCoeff(), -1e-6 * lt);    // no growing mode; one zero (rigid) mode
  EXPECT_GT(bend.minCoeff(), -1e-6 * lt);
}
