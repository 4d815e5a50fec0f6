// SPDX-License-Identifier: GPL-2.0-only
// Joint system of a chain: the block-tridiagonal W of MODEL.md 2.5 equals
// J M J^T built from the joint Jacobian, and block Thomas solves it.
#include "fiber_chain_solver.h"
#include "fiber_resistance.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <random>

using namespace FiberNumerics;

namespace {
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d &a)
{
  Eigen::Matrix3d m;
  m << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  return m;
}

std::vector<ChainSegment> random_chain(int n, std::mt19937 &rng)
{
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<ChainSegment> seg;
  for (int i = 0; i < n; i++) {
    const double l = 1.0 + 0.1 * i;
    const SegmentMobility m = segment_mobility(l, 5.0 + i, 1.0);
    seg.push_back({Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized(), l, m.mu_t_par, m.mu_t_perp, m.mu_r_perp});
  }
  return seg;
}

// dense J M J^T: joint k velocity w_k = (v_k + w_k x l_k p_k) - (v_(k+1) - w_(k+1) x l p_(k+1)),
// with the full rotational mobility (axial part included: it must drop out)
Eigen::MatrixXd dense_W(const std::vector<ChainSegment> &seg, double mu_r_par)
{
  const int n = static_cast<int>(seg.size()), nj = n - 1;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * nj, 6 * n), M = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int i = 0; i < n; i++) {
    const Eigen::Matrix3d pp = seg[i].p * seg[i].p.transpose(), I = Eigen::Matrix3d::Identity();
    M.block<3, 3>(6 * i, 6 * i) = seg[i].mu_t_perp * I + (seg[i].mu_t_par - seg[i].mu_t_perp) * pp;
    M.block<3, 3>(6 * i + 3, 6 * i + 3) = seg[i].mu_r_perp * I + (mu_r_par - seg[i].mu_r_perp) * pp;
  }
  for (int k = 0; k < nj; k++) {
    const ChainSegment &a = seg[k], &b = seg[k + 1];
    J.block<3, 3>(3 * k, 6 * k) = Eigen::Matrix3d::Identity();
    J.block<3, 3>(3 * k, 6 * k + 3) = -a.l * cross_matrix(a.p);    // w x l p = -l [p]x w
    J.block<3, 3>(3 * k, 6 * (k + 1)) = -Eigen::Matrix3d::Identity();
    J.block<3, 3>(3 * k, 6 * (k + 1) + 3) = -b.l * cross_matrix(b.p);
  }
  return J * M * J.transpose();
}
}    // namespace

TEST(ChainSolver, AssembledMatrixIsJMJt)
{
  std::mt19937 rng(3);
  for (int n : {2, 3, 5, 20}) {
    const auto seg = random_chain(n, rng);
    BlockTridiagonal<3> W;
    assemble_joint_matrix(seg, W);
    const Eigen::MatrixXd D = dense_W(seg, 7.0);    // arbitrary axial rotational mobility
    const int nj = n - 1;
    for (int j = 0; j < nj; j++)
      for (int k = 0; k < nj; k++) {
        Eigen::Matrix3d expect = Eigen::Matrix3d::Zero();
        if (j == k) expect = W.diag[j];
        else if (j == k + 1) expect = W.lower[j];
        else if (k == j + 1) expect = W.lower[k].transpose();
        EXPECT_LT((D.block<3, 3>(3 * j, 3 * k) - expect).norm(), 1e-12 * D.norm()) << n << " " << j << " " << k;
      }
  }
}

TEST(ChainSolver, BlockThomasSolvesTheSystem)
{
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<SmallCholesky<3>> work;
  for (int n : {2, 5, 50}) {
    const auto seg = random_chain(n, rng);
    BlockTridiagonal<3> W;
    assemble_joint_matrix(seg, W);
    const Eigen::MatrixXd D = dense_W(seg, 1.0);
    std::vector<Eigen::Vector3d> b(n - 1);
    Eigen::VectorXd rhs(3 * (n - 1));
    for (int j = 0; j < n - 1; j++) {
      b[j] = Eigen::Vector3d(g(rng), g(rng), g(rng));
      rhs.segment<3>(3 * j) = b[j];
    }
    ASSERT_TRUE(solve_block_tridiagonal<3>(W, b, work));
    const Eigen::VectorXd x = D.ldlt().solve(rhs);
    for (int j = 0; j < n - 1; j++) EXPECT_LT((b[j] - x.segment<3>(3 * j)).norm(), 1e-9 * x.norm()) << n;
  }
}

TEST(ChainSolver, ReportsIndefinitePivot)
{
  BlockTridiagonal<3> W;
  W.resize(2);
  W.diag[0] = Eigen::Matrix3d::Identity();
  W.diag[1] = -Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> b(2, Eigen::Vector3d::Ones());
  std::vector<SmallCholesky<3>> work;
  EXPECT_FALSE(solve_block_tridiagonal<3>(W, b, work));
}
