// SPDX-License-Identifier: GPL-2.0-only
// Joint system of a chain: the block-tridiagonal W of MODEL.md 2.5 and 7.2
// equals J M J^T (+ the hinge compliance) built from the joint Jacobian, its
// block Cholesky factor solves it, and the chain solver's refinement from a
// kept factor recovers the solve at a nearby configuration to second order.
#include "fiber_block_tridiagonal.h"
#include "fiber_chain.h"
#include "fiber_resistance.h"
#include "fiber_small_matrix.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <random>

using namespace FiberNumerics;

namespace {
struct RandomChain {
  std::vector<LinkPieces> pieces;
  std::vector<Eigen::Vector3d> p;
  std::vector<double> l;
  std::vector<SegmentMobility> m;
  std::vector<Eigen::Matrix3d> C;
  RandomChain(int n, std::mt19937 &rng)
  {
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 0; i < n; i++) {
      l.push_back(1.0 + 0.1 * i);
      m.push_back(segment_mobility(l.back(), 5.0 + i, 1.0));
      p.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
      pieces.emplace_back();
      pieces.back().set(p.back(), l.back(), m.back());
      const Eigen::Matrix3d R = Eigen::Matrix3d::Random();
      C.push_back(R * R.transpose() + 0.1 * Eigen::Matrix3d::Identity());
    }
  }
  // dense J M J^T (+ blockdiag(0, C_k) with hinge rows)
  Eigen::MatrixXd dense(int B) const
  {
    const int n = static_cast<int>(p.size()), nj = n - 1;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(B * nj, 6 * n), M = Eigen::MatrixXd::Zero(6 * n, 6 * n);
    for (int i = 0; i < n; i++) {
      M.block<3, 3>(6 * i, 6 * i) = axial(p[i], m[i].mu_t_par, m[i].mu_t_perp);
      M.block<3, 3>(6 * i + 3, 6 * i + 3) = axial(p[i], m[i].mu_r_par, m[i].mu_r_perp);
    }
    for (int k = 0; k < nj; k++) {
      J.block<3, 3>(B * k, 6 * k) = Eigen::Matrix3d::Identity();
      J.block<3, 3>(B * k, 6 * k + 3) = -l[k] * cross_matrix(p[k]);    // w x l p = -l [p]x w
      J.block<3, 3>(B * k, 6 * (k + 1)) = -Eigen::Matrix3d::Identity();
      J.block<3, 3>(B * k, 6 * (k + 1) + 3) = -l[k + 1] * cross_matrix(p[k + 1]);
      if (B == 6) {
        J.block<3, 3>(B * k + 3, 6 * k + 3) = Eigen::Matrix3d::Identity();
        J.block<3, 3>(B * k + 3, 6 * (k + 1) + 3) = -Eigen::Matrix3d::Identity();
      }
    }
    Eigen::MatrixXd W = J * M * J.transpose();
    if (B == 6)
      for (int k = 0; k < nj; k++) W.block<3, 3>(6 * k + 3, 6 * k + 3) += C[k];
    return W;
  }
  // the joint system by blocks, assembled from the axis products
  template <int B> BlockTridiagonal<B> joint_system() const
  {
    const int n = static_cast<int>(p.size());
    BlockTridiagonal<B> W;
    W.resize(n - 1);
    assemble_chain_matrix<B>(n, pieces.data(), C.data(), W.diag.data(), W.lower.data());
    return W;
  }
  // its block LDL^T factor; false if not positive definite
  template <int B> bool factor(std::vector<TridiagonalFactor<B>> &f) const
  {
    const BlockTridiagonal<B> W = joint_system<B>();
    f.resize(W.size());
    return factor_block_tridiagonal<B>(W.size(), W.diag.data(), W.lower.data(), f.data());
  }
};

template <int B> void check_assembly_and_solve(int n, std::mt19937 &rng)
{
  const RandomChain c(n, rng);
  const int nj = n - 1;
  const BlockTridiagonal<B> W = c.joint_system<B>();
  const Eigen::MatrixXd D = c.dense(B);
  for (int j = 0; j < nj; j++)
    for (int k = 0; k < nj; k++) {
      Block<B> expect = Block<B>::Zero();
      if (j == k) expect = W.diag[j];
      else if (j == k + 1) expect = W.lower[j];
      else if (k == j + 1) expect = W.lower[k].transpose();
      EXPECT_LT((D.block<B, B>(B * j, B * k) - expect).norm(), 1e-12 * D.norm()) << n << " " << j << " " << k;
    }
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<BlockVec<B>> b(nj), y(nj);
  Eigen::VectorXd rhs(B * nj);
  for (int j = 0; j < nj; j++) {
    for (int i = 0; i < B; i++) b[j][i] = g(rng);
    rhs.segment<B>(B * j) = b[j];
  }
  const std::vector<BlockVec<B>> b0 = b;
  std::vector<TridiagonalFactor<B>> f;
  ASSERT_TRUE(solve_block_tridiagonal<B>(W, b, f));
  const Eigen::VectorXd x = D.ldlt().solve(rhs);
  for (int j = 0; j < nj; j++) EXPECT_LT((b[j] - x.segment<B>(B * j)).norm(), 1e-9 * x.norm()) << n;
  // W x from the blocks reproduces the right-hand side
  multiply_block_tridiagonal<B>(nj, W.diag.data(), W.lower.data(), b.data(), y.data());
  for (int j = 0; j < nj; j++) EXPECT_LT((y[j] - b0[j]).norm(), 1e-9 * rhs.norm()) << n;
}
}    // namespace

TEST(BlockTridiagonal, BallJointMatrixIsJMJtAndSolves)
{
  std::mt19937 rng(3);
  for (int n : {2, 3, 5, 20, 50}) check_assembly_and_solve<3>(n, rng);
}

TEST(BlockTridiagonal, HingeMatrixIsJMJtPlusComplianceAndSolves)
{
  std::mt19937 rng(4);
  for (int n : {2, 3, 5, 20, 50}) check_assembly_and_solve<6>(n, rng);
}

template <int B> void check_weighted_dots(int n, int j0, std::mt19937 &rng)
{
  // u^T W^-1 v_k from the forward sweeps of u (zero before block j0) and v_k
  const RandomChain c(n, rng);
  const int nj = n - 1;
  std::vector<TridiagonalFactor<B>> f;
  ASSERT_TRUE(c.factor<B>(f));
  const Eigen::MatrixXd D = c.dense(B);
  std::normal_distribution<double> g(0.0, 1.0);
  const int m = 7;    // one group of four and a remainder of three
  Eigen::MatrixXd V(B * nj, m);
  for (int i = 0; i < V.size(); i++) V.data()[i] = g(rng);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(B * nj);
  for (int i = B * j0; i < B * nj; i++) u[i] = g(rng);
  const Eigen::VectorXd expect = V.transpose() * D.ldlt().solve(u);
  Eigen::VectorXd wu = u;
  forward_block_tridiagonal<B>(nj, f.data(), wu.data(), j0);
  Eigen::MatrixXd WV = V;
  std::vector<const double *> v(m);
  for (int k = 0; k < m; k++) {
    forward_block_tridiagonal<B>(nj, f.data(), WV.col(k).data(), 0);
    v[k] = WV.col(k).data();
  }
  std::vector<double> out(m), w(B * nj);
  weighted_dots<B>(nj, f.data(), wu.data(), j0, v.data(), m, out.data(), w.data());
  for (int k = 0; k < m; k++) EXPECT_LT(std::fabs(out[k] - expect[k]), 1e-9 * expect.norm()) << n << " " << j0 << " " << k;
}

TEST(BlockTridiagonal, WeightedDotsOfForwardSweepsAreTheInverseForm)
{
  std::mt19937 rng(5);
  for (int n : {2, 5, 20})
    for (int j0 : {0, (n - 1) / 2 + (n > 2)}) {    // from the first joint, or from one past the middle
      check_weighted_dots<3>(n, j0, rng);
      check_weighted_dots<6>(n, j0, rng);
    }
}

template <int B> void check_four_sweeps(int n, std::mt19937 &rng)
{
  // four forward sweeps at once from the first one's block: each the single
  // sweep from its own (to the round-off of another order of the sums),
  // and exactly zero where it started zero
  const RandomChain c(n, rng);
  const int nj = n - 1;
  std::vector<TridiagonalFactor<B>> f;
  ASSERT_TRUE(c.factor<B>(f));
  std::normal_distribution<double> g(0.0, 1.0);
  const int j0 = nj / 3, starts[4] = {j0, j0, std::min(j0 + 1, nj - 1), nj - 1};
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(B * nj, 4);
  for (int q = 0; q < 4; q++)
    for (int i = B * starts[q]; i < B * nj; i++) X(i, q) = g(rng);
  Eigen::MatrixXd one = X, four = X;
  double *x[4];
  for (int q = 0; q < 4; q++) {
    forward_block_tridiagonal<B>(nj, f.data(), one.col(q).data(), starts[q]);
    x[q] = four.col(q).data();
  }
  forward_block_tridiagonal4<B>(nj, f.data(), x, j0);
  for (int q = 0; q < 4; q++) {
    for (int i = 0; i < B * starts[q]; i++) EXPECT_EQ(four(i, q), 0.0) << n << " " << q << " " << i;
    EXPECT_LT((four.col(q) - one.col(q)).norm(), 1e-13 * one.col(q).norm()) << n << " " << q;
  }
}

TEST(BlockTridiagonal, FourForwardSweepsAtOnceAreFourSweeps)
{
  std::mt19937 rng(6);
  for (int n : {2, 3, 5, 20}) {
    check_four_sweeps<3>(n, rng);
    check_four_sweeps<6>(n, rng);
  }
}

template <int B> void check_four_solves(int n, std::mt19937 &rng)
{
  // four chains of one length solved at once: each system W_c x = b_c to
  // round-off, as one solve of its own gives it
  const int nj = n - 1;
  std::vector<std::vector<TridiagonalFactor<B>>> f(4);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd X(B * nj, 4), b(B * nj, 4), dense_x(B * nj, 4);
  const TridiagonalFactor<B> *fs[4];
  double *xs[4];
  for (int c = 0; c < 4; c++) {
    const RandomChain chain(n, rng);
    ASSERT_TRUE(chain.factor<B>(f[c]));
    for (int i = 0; i < B * nj; i++) b(i, c) = g(rng);
    dense_x.col(c) = chain.dense(B).ldlt().solve(b.col(c));
    fs[c] = f[c].data();
    X.col(c) = b.col(c);
    xs[c] = X.col(c).data();
  }
  solve_block_tridiagonal4<B>(nj, fs, xs);
  for (int c = 0; c < 4; c++) {
    Eigen::VectorXd one = b.col(c);
    solve_block_tridiagonal<B>(nj, f[c].data(), one.data());
    EXPECT_LT((X.col(c) - one).norm(), 1e-13 * one.norm()) << n << " " << c;
    EXPECT_LT((X.col(c) - dense_x.col(c)).norm(), 1e-9 * dense_x.col(c).norm()) << n << " " << c;
  }
}

TEST(BlockTridiagonal, FourSolvesAtOnceAreFourSolves)
{
  std::mt19937 rng(7);
  for (int n : {2, 3, 5, 20}) {
    check_four_solves<3>(n, rng);
    check_four_solves<6>(n, rng);
  }
}

template <int B> void check_four_factors(int n, std::mt19937 &rng)
{
  // four chains of one length factorised at once: each factor is the one
  // factor_block_tridiagonal gives (the same operations in the same order:
  // exactly), and solves its system as a dense solve does
  const int nj = n - 1;
  std::vector<BlockTridiagonal<B>> W(4);
  std::vector<std::vector<TridiagonalFactor<B>>> four(4), one(4);
  std::vector<Eigen::MatrixXd> dense(4);
  const Block<B> *d[4], *l[4];
  TridiagonalFactor<B> *f[4];
  for (int c = 0; c < 4; c++) {
    const RandomChain chain(n, rng);
    W[c] = chain.joint_system<B>();
    dense[c] = chain.dense(B);
    ASSERT_TRUE(chain.factor<B>(one[c]));
    four[c].resize(nj);
    d[c] = W[c].diag.data();
    l[c] = W[c].lower.data();
    f[c] = four[c].data();
  }
  ASSERT_TRUE(factor_block_tridiagonal4<B>(nj, d, l, f));
  std::normal_distribution<double> g(0.0, 1.0);
  for (int c = 0; c < 4; c++) {
    for (int j = 0; j < nj; j++) {
      for (int i = 0; i < B; i++) {
        EXPECT_EQ(four[c][j].pivot.inv[i], one[c][j].pivot.inv[i]) << n << " " << c << " " << j;
        for (int k = 0; k < i; k++) EXPECT_EQ(four[c][j].pivot.L[i][k], one[c][j].pivot.L[i][k]) << n << " " << c;
      }
      if (j > 0) EXPECT_EQ((four[c][j].Z - one[c][j].Z).cwiseAbs().maxCoeff(), 0.0) << n << " " << c << " " << j;
    }
    Eigen::VectorXd b(B * nj);
    for (int i = 0; i < b.size(); i++) b[i] = g(rng);
    Eigen::VectorXd x = b;
    solve_block_tridiagonal<B>(nj, four[c].data(), x.data());
    const Eigen::VectorXd expect = dense[c].ldlt().solve(b);
    EXPECT_LT((x - expect).norm(), 1e-9 * expect.norm()) << n << " " << c;
  }
  // one of the four not positive definite: the batch says so
  W[2].diag[nj - 1] = -W[2].diag[nj - 1];
  d[2] = W[2].diag.data();
  EXPECT_FALSE(factor_block_tridiagonal4<B>(nj, d, l, f)) << n;
}

TEST(BlockTridiagonal, FourFactorsAtOnceAreFourFactors)
{
  std::mt19937 rng(8);
  for (int n : {2, 3, 5, 20}) {
    check_four_factors<3>(n, rng);
    check_four_factors<6>(n, rng);
  }
}

TEST(BlockTridiagonal, ReportsIndefinitePivot)
{
  BlockTridiagonal<3> W;
  W.resize(2);
  W.diag[0] = Eigen::Matrix3d::Identity();
  W.diag[1] = -Eigen::Matrix3d::Identity();
  std::vector<BlockVec<3>> b(2, Eigen::Vector3d::Ones());
  std::vector<TridiagonalFactor<3>> f;
  EXPECT_FALSE(solve_block_tridiagonal<3>(W, b, f));
}

namespace {
// a bent 5-link chain with hinges in shear, rotated by angle e about a
// fixed axis per link (a configuration e away from the reference)
std::vector<ChainLink> bent_chain(double e)
{
  std::vector<ChainLink> links;
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 0.3, 0.2).normalized()));
  Eigen::Vector3d x(0.3, -0.2, 0.1);
  for (int s = 0; s < 5; s++) {
    const Eigen::Quaterniond qs =
        (Eigen::Quaterniond(Eigen::AngleAxisd(e * (1 + s), Eigen::Vector3d(0.2, 1, 0.4 * s).normalized())) * q).normalized();
    const Eigen::Vector3d p = qs * Eigen::Vector3d::UnitZ();
    if (s > 0) x += links.back().p + p;
    links.push_back({x, p, qs, 1.0, segment_mobility(1.0, 10.5, 1.0), Eigen::Vector3d(0.1 * s, -0.05, 0.02),
                     Eigen::Vector3d(0.0, 0.01 * s, 0.0)});
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))).normalized();
  }
  return links;
}
}    // namespace

namespace {
// what ChainSolver keeps of a 5-segment chain between solve and refine
struct KeptChain {
  std::vector<TridiagonalFactor<6>> f6 = std::vector<TridiagonalFactor<6>>(4);
  std::vector<BlockVec<6>> l6 = std::vector<BlockVec<6>>(4);
  std::vector<TridiagonalFactor<3>> f3 = std::vector<TridiagonalFactor<3>>(4);
  std::vector<BlockVec<3>> l3 = std::vector<BlockVec<3>>(4);
  Eigen::Quaterniond q_mid;
  ChainKeep keep{f3.data(), l3.data(), f6.data(), l6.data(), &q_mid};
  KeptChain() = default;
  KeptChain(const KeptChain &) = delete;    // keep points into this object
  KeptChain &operator=(const KeptChain &) = delete;
};
}    // namespace

TEST(ChainSolver, RefinementFromAKeptFactorIsSecondOrder)
{
  // heun's predictor solves at y* = y_n + O(dt) with the factor of y_n and one
  // refinement step from Lambda_n: the error against the exact solve at y*
  // falls with the square of the distance (ratio 4 when it halves)
  const double h[6] = {100, 100, 100, 0, 0, 0}, hr[6] = {0, 0, 0, 0, 100, 0}, z[3] = {0, 0, 0};
  const AmbientFlow flow = ambient_flow(h, hr, z, z);
  const std::vector<ChainJoint> joints(4, {Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())), 250.0, 167.0});
  for (const HingeMode mode : {HingeMode::Implicit, HingeMode::Explicit}) {
    double err[3], lag[3];
    int i = 0;
    for (const double e : {4e-3, 2e-3, 1e-3}) {
      KeptChain kept;
      const ChainKeep &keep = kept.keep;
      ChainSolver solver;
      ChainDiagnostics d;
      std::vector<Eigen::Vector3d> Fc(5), Tc(5), Fr(5), Tr(5), Fe(5), Te(5);
      const auto y0 = bent_chain(0.0), y1 = bent_chain(e);
      solver.solve(flow, y0.data(), 5, joints.data(), mode, 0.004, Fc.data(), Tc.data(), d, &keep);
      solver.refine(flow, y1.data(), 5, joints.data(), mode, 0.004, Fr.data(), Tr.data(), d, keep);
      solver.solve(flow, y1.data(), 5, joints.data(), mode, 0.004, Fe.data(), Te.data(), d);
      ASSERT_TRUE(d.ok);
      double e2 = 0, l2 = 0, n2 = 0;
      for (int s = 0; s < 5; s++) {
        e2 += (Fr[s] - Fe[s]).squaredNorm() + (Tr[s] - Te[s]).squaredNorm();
        l2 += (Fc[s] - Fe[s]).squaredNorm() + (Tc[s] - Te[s]).squaredNorm();
        n2 += Fe[s].squaredNorm() + Te[s].squaredNorm();
      }
      err[i] = std::sqrt(e2 / n2);
      lag[i++] = std::sqrt(l2 / n2);    // the forces of y_n, unrefined: first order
    }
    const bool imp = mode == HingeMode::Implicit;
    EXPECT_NEAR(err[0] / err[1], 4.0, 0.4) << imp;
    EXPECT_NEAR(err[1] / err[2], 4.0, 0.4) << imp;
    EXPECT_NEAR(lag[1] / lag[2], 2.0, 0.2) << imp;
    EXPECT_LT(err[2], 0.1 * lag[2]) << imp;
    std::printf("[ refine ] %s hinges: relative error %.2e %.2e %.2e (unrefined %.2e %.2e %.2e)\n",
                imp ? "implicit" : "explicit", err[0], err[1], err[2], lag[0], lag[1], lag[2]);
  }
}

TEST(ChainSolver, RefinementIsExactForARigidRotationOfTheChain)
{
  // W is covariant: after a rigid rotation R of the whole chain (in zero
  // flow, with the forces turned too) the kept factor turned by R solves the
  // new system exactly, however large the rotation
  const AmbientFlow still;
  const std::vector<ChainJoint> joints(4, {Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())), 250.0, 167.0});
  const Eigen::Quaterniond R(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  auto y0 = bent_chain(0.0), y1 = y0;
  for (auto &L : y1) {
    L.x = R * L.x;
    L.q = R * L.q;
    L.p = R * L.p;
    L.F = R * L.F;
    L.T = R * L.T;
  }
  for (const HingeMode mode : {HingeMode::Implicit, HingeMode::Explicit}) {
    KeptChain kept;
    const ChainKeep &keep = kept.keep;
    ChainSolver solver;
    ChainDiagnostics d;
    std::vector<Eigen::Vector3d> Fc(5), Tc(5), Fr(5), Tr(5), Fe(5), Te(5);
    solver.solve(still, y0.data(), 5, joints.data(), mode, 0.004, Fc.data(), Tc.data(), d, &keep);
    solver.refine(still, y1.data(), 5, joints.data(), mode, 0.004, Fr.data(), Tr.data(), d, keep);
    solver.solve(still, y1.data(), 5, joints.data(), mode, 0.004, Fe.data(), Te.data(), d);
    for (int s = 0; s < 5; s++) {
      EXPECT_LT((Fr[s] - Fe[s]).norm(), 1e-11 * (1 + Fe[s].norm())) << s;
      EXPECT_LT((Tr[s] - Te[s]).norm(), 1e-11 * (1 + Te[s].norm())) << s;
    }
  }
}
