// SPDX-License-Identifier: GPL-2.0-only
// The four-lane chain solver gives the forces of the scalar ChainSolver, for
// four different bent, twisted chains with forces on them, in the full solve
// and in heun's refinement from a kept batch; a lane that is not positive
// definite makes the batch fail without writing.
#include "fiber_chain_batch.h"
#include "fiber_hinge.h"
#include "fiber_resistance.h"

#include <gtest/gtest.h>
#include <limits>
#include <random>

using namespace FiberNumerics;

namespace {
AmbientFlow shear()
{
  const double h[6] = {100, 100, 100, 0, 0, 0}, hr[6] = {0, 0, 0, 0, 100, 0}, z[3] = {0, 0, 0};
  return ambient_flow(h, hr, z, z);
}

Eigen::Quaterniond random_rotation(std::mt19937 &rng, double angle)
{
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d a = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, a));
}

// a chain of n links with joints closed, each link turned from the previous
// by a random rotation of up to `bend` rad, random forces and torques on it,
// rest shapes of random bend; half-length 1, aspect ratio re
void random_chain(std::mt19937 &rng, int n, double bend, double re, std::vector<ChainLink> &links,
                  std::vector<ChainJoint> &joints)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  links.clear();
  joints.clear();
  Eigen::Quaterniond q = random_rotation(rng, 3.0);
  Eigen::Vector3d end(u(rng) * 10, u(rng) * 10, u(rng) * 10);
  for (int s = 0; s < n; s++) {
    if (s > 0) q = q * random_rotation(rng, bend * (0.5 + 0.5 * std::fabs(u(rng))));
    q.normalize();
    const Eigen::Vector3d p = q * Eigen::Vector3d::UnitZ();
    links.push_back({end + p, p, q, 1.0, segment_mobility(1.0, re, 1.0), Eigen::Vector3d(u(rng), u(rng), u(rng)),
                     Eigen::Vector3d(u(rng), u(rng), u(rng))});
    end += 2.0 * p;
  }
  for (int k = 0; k + 1 < n; k++)
    joints.push_back({random_rotation(rng, bend), 3.0 + u(rng), 2.0 + u(rng)});
}

double max_difference(const std::vector<Eigen::Vector3d> &a, const Eigen::Vector3d *b)
{
  double d = 0.0;
  for (size_t s = 0; s < a.size(); s++) d = std::max(d, (a[s] - b[s]).cwiseAbs().maxCoeff());
  return d;
}

struct Batch {
  std::vector<ChainLink> links[LANES];
  std::vector<ChainJoint> joints[LANES];
  std::vector<Eigen::Vector3d> F[LANES], T[LANES];
  const ChainLink *lp[LANES];
  const ChainJoint *jp[LANES];
  Eigen::Vector3d *Fp[LANES], *Tp[LANES];
  void point(int n)
  {
    for (int c = 0; c < LANES; c++) {
      F[c].assign(n, Eigen::Vector3d::Zero());
      T[c].assign(n, Eigen::Vector3d::Zero());
      lp[c] = links[c].data(), jp[c] = joints[c].data(), Fp[c] = F[c].data(), Tp[c] = T[c].data();
    }
  }
};
}    // namespace

TEST(ChainBatch, SolveMatchesScalarChainSolver)
{
  std::mt19937 rng(7);
  const AmbientFlow flow = shear();
  for (int n : {2, 3, 5, 10}) {
    Batch B;
    for (int c = 0; c < LANES; c++) random_chain(rng, n, 0.3 + 0.2 * c, 10.0 + 5 * c, B.links[c], B.joints[c]);
    B.joints[1][0].kb = B.joints[1][0].kt = std::numeric_limits<double>::infinity();    // a rigid joint
    B.point(n);
    ChainBatchSolver batch;
    ChainDiagnostics d[LANES];
    ASSERT_TRUE(batch.solve(flow, B.lp, B.jp, n, 0.004, B.Fp, B.Tp, d, nullptr));
    for (int c = 0; c < LANES; c++) {
      ChainSolver scalar;
      ChainDiagnostics ds;
      std::vector<Eigen::Vector3d> F, T;
      scalar.solve(flow, B.links[c], B.joints[c], HingeMode::Implicit, 0.004, F, T, ds);
      const double scale = std::max(F[0].norm(), T[0].norm()) + 1.0;
      // the same arithmetic in a different order: round-off of the condition
      // of W (compliances 1/(k dt) ~ 100 against mobilities ~ 0.01)
      EXPECT_LT(max_difference(F, B.F[c].data()), 1e-10 * scale) << "n " << n << " lane " << c;
      EXPECT_LT(max_difference(T, B.T[c].data()), 1e-10 * scale) << "n " << n << " lane " << c;
      EXPECT_NEAR(d[c].max_gap, ds.max_gap, 1e-14);
      EXPECT_NEAR(d[c].max_psi, ds.max_psi, 1e-12);
      EXPECT_NEAR(d[c].max_residual, ds.max_residual, 1e-9);
      EXPECT_EQ(d[c].njoints, n - 1);
    }
  }
}

TEST(ChainBatch, RefineMatchesScalarRefine)
{
  std::mt19937 rng(11);
  const AmbientFlow flow = shear();
  const int n = 5, nj = n - 1;
  Batch B, moved;
  for (int c = 0; c < LANES; c++) random_chain(rng, n, 0.4, 20.0, B.links[c], B.joints[c]);
  B.point(n);
  ChainBatchSolver batch;
  ChainBatchSolver::Keep keep;
  ChainDiagnostics d[LANES];
  ASSERT_TRUE(batch.solve(flow, B.lp, B.jp, n, 0.004, B.Fp, B.Tp, d, &keep));
  // the configuration a predictor step later: every link turned a little,
  // differently, and the whole fiber by a larger rotation
  for (int c = 0; c < LANES; c++) {
    moved.links[c] = B.links[c];
    moved.joints[c] = B.joints[c];
    const Eigen::Quaterniond whole = random_rotation(rng, 0.2);
    for (ChainLink &L : moved.links[c]) {
      L.q = (whole * L.q * random_rotation(rng, 0.01)).normalized();
      L.p = L.q * Eigen::Vector3d::UnitZ();
      L.x = whole * L.x;
    }
  }
  moved.point(n);
  ChainDiagnostics dr[LANES];
  batch.refine(flow, moved.lp, moved.jp, n, 0.004, moved.Fp, moved.Tp, dr, keep);
  for (int c = 0; c < LANES; c++) {
    ChainSolver scalar;
    std::vector<TridiagonalFactor<6>> f(nj);
    std::vector<BlockVec<6>> lambda(nj);
    Eigen::Quaterniond middle;
    ChainKeep k;
    k.f6 = f.data(), k.lambda6 = lambda.data(), k.orientation = &middle;
    std::vector<Eigen::Vector3d> F(n), T(n);
    ChainDiagnostics ds, dsr;
    scalar.solve(flow, B.links[c].data(), n, B.joints[c].data(), HingeMode::Implicit, 0.004, F.data(), T.data(), ds, &k);
    scalar.refine(flow, moved.links[c].data(), n, moved.joints[c].data(), HingeMode::Implicit, 0.004, F.data(), T.data(),
                  dsr, k);
    const double scale = std::max(F[0].norm(), T[0].norm()) + 1.0;
    EXPECT_LT(max_difference(F, moved.F[c].data()), 1e-10 * scale) << "lane " << c;
    EXPECT_LT(max_difference(T, moved.T[c].data()), 1e-10 * scale) << "lane " << c;
    EXPECT_NEAR(dr[c].max_psi, dsr.max_psi, 1e-12);
  }
}

TEST(ChainBatch, NotPositiveDefiniteLaneFailsTheBatch)
{
  std::mt19937 rng(3);
  const AmbientFlow flow = shear();
  const int n = 4;
  Batch B;
  for (int c = 0; c < LANES; c++) random_chain(rng, n, 0.3, 10.0, B.links[c], B.joints[c]);
  B.links[2][1].m.mu_t_par = std::numeric_limits<double>::quiet_NaN();    // garbage mobility in one lane
  B.point(n);
  for (int c = 0; c < LANES; c++)
    for (auto &F : B.F[c]) F.setConstant(7.0);
  ChainBatchSolver batch;
  ChainDiagnostics d[LANES];
  EXPECT_FALSE(batch.solve(flow, B.lp, B.jp, n, 0.004, B.Fp, B.Tp, d, nullptr));
  for (int c = 0; c < LANES; c++)
    for (auto &F : B.F[c]) EXPECT_EQ(F[0], 7.0);    // nothing written
}
