// SPDX-License-Identifier: GPL-2.0-only
// SparseLDLT (fiber_sparse_ldlt.h) against Eigen's dense Cholesky, and its
// refusal of matrices that are not positive definite.
#include "fiber_sparse_ldlt.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <gtest/gtest.h>
#include <random>
#include <vector>

using FiberNumerics::SparseLDLT;

namespace {
// upper triangle of A by columns
void upper_columns(const Eigen::MatrixXd &A, std::vector<int> &Ap, std::vector<int> &Ai, std::vector<double> &Ax)
{
  const int n = static_cast<int>(A.rows());
  Ap.assign(1, 0);
  Ai.clear();
  Ax.clear();
  for (int k = 0; k < n; k++) {
    for (int i = 0; i <= k; i++)
      if (A(i, k) != 0.0) {
        Ai.push_back(i);
        Ax.push_back(A(i, k));
      }
    Ap.push_back(static_cast<int>(Ai.size()));
  }
}

// sparse SPD: B B^T + n I with B sparse (about 'per' entries per column)
Eigen::MatrixXd random_spd(int n, int per, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> row(0, n - 1);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; j++)
    for (int k = 0; k < per; k++) B(row(rng), j) = val(rng);
  return B * B.transpose() + 1e-3 * Eigen::MatrixXd::Identity(n, n);
}
}    // namespace

TEST(SparseLDLT, SolvesLikeDenseCholesky)
{
  for (const int n : {1, 7, 60, 200}) {
    const Eigen::MatrixXd A = random_spd(n, 2, 11u + n);
    std::vector<int> Ap, Ai;
    std::vector<double> Ax;
    upper_columns(A, Ap, Ai, Ax);
    SparseLDLT ldl;
    ASSERT_TRUE(ldl.factor(n, Ap.data(), Ai.data(), Ax.data())) << n;
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), x = b;
    ldl.solve(x.data());
    const Eigen::VectorXd ref = A.llt().solve(b);
    // round-off of a Cholesky solve: ~ cond(A) eps |x|
    const double cond = 1.0 / A.llt().rcond();
    EXPECT_LE((x - ref).norm(), 100.0 * cond * 1e-16 * ref.norm()) << n;
    EXPECT_LE((A * x - b).norm(), 1e-10 * b.norm() * A.norm()) << n;
    EXPECT_GE(ldl.factor_nonzeros(), 0);
  }
}

TEST(SparseLDLT, RefactorsWithAnotherPattern)
{
  SparseLDLT ldl;
  for (int round = 0; round < 3; round++) {
    const int n = 40 + 30 * round;
    const Eigen::MatrixXd A = random_spd(n, 1 + round, 5u + round);
    std::vector<int> Ap, Ai;
    std::vector<double> Ax;
    upper_columns(A, Ap, Ai, Ax);
    ASSERT_TRUE(ldl.factor(n, Ap.data(), Ai.data(), Ax.data()));
    Eigen::VectorXd b = Eigen::VectorXd::Ones(n), x = b;
    ldl.solve(x.data());
    EXPECT_LE((A * x - b).norm(), 1e-10 * A.norm() * b.norm());
  }
}

TEST(SparseLDLT, RefusesIndefiniteAndSingular)
{
  Eigen::MatrixXd A = random_spd(30, 2, 3u);
  A(17, 17) = -A(17, 17) - 10.0;    // a negative pivot
  std::vector<int> Ap, Ai;
  std::vector<double> Ax;
  upper_columns(A, Ap, Ai, Ax);
  SparseLDLT ldl;
  EXPECT_FALSE(ldl.factor(30, Ap.data(), Ai.data(), Ax.data()));
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(3, 3);
  Z(0, 0) = 1.0;    // rows 1, 2 empty: zero pivots
  upper_columns(Z, Ap, Ai, Ax);
  EXPECT_FALSE(ldl.factor(3, Ap.data(), Ai.data(), Ax.data()));
}
