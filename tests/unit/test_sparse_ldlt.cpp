// SPDX-License-Identifier: GPL-2.0-only
// SparseLDLT (fiber_sparse_ldlt.h) against Eigen's dense Cholesky, with and
// without its dense tail, and its refusal of matrices that are not positive
// definite.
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

// the dense tail: all sparse (dense_speed 0), all dense (a huge speed), and
// the tail the cost model picks for a matrix that fills in; the same
// solution to round-off each time, also when the same pattern comes again
TEST(SparseLDLT, DenseTailSolvesLikeTheSparseRows)
{
  const int n = 160;
  const Eigen::MatrixXd A = random_spd(n, 4, 29u);    // fills in: a dense tail pays
  std::vector<int> Ap, Ai;
  std::vector<double> Ax;
  upper_columns(A, Ap, Ai, Ax);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  const Eigen::VectorXd ref = A.llt().solve(b);
  const double cond = 1.0 / A.llt().rcond();
  int tails[3];
  const double speeds[3] = {0.0, SparseLDLT::DENSE_SPEED, 1e30};
  for (int c = 0; c < 3; c++) {
    SparseLDLT ldl;
    ldl.dense_speed = speeds[c];
    for (int again = 0; again < 2; again++) {
      ASSERT_TRUE(ldl.factor(n, Ap.data(), Ai.data(), Ax.data())) << c;
      Eigen::VectorXd x = b;
      ldl.solve(x.data());
      EXPECT_LE((x - ref).norm(), 100.0 * cond * 1e-16 * ref.norm()) << c;
      EXPECT_LE((A * x - b).norm(), 1e-10 * b.norm() * A.norm()) << c;
    }
    tails[c] = ldl.tail();
  }
  EXPECT_EQ(tails[0], n);                  // never dense
  EXPECT_EQ(tails[2], 0);                  // all dense
  EXPECT_GT(tails[1], 0);                  // this one: sparse rows, then a dense block
  EXPECT_LT(tails[1], n - SparseLDLT::DENSE_MIN + 1);
}

TEST(SparseLDLT, DenseTailRefusesIndefinite)
{
  const int n = 120;
  Eigen::MatrixXd A = random_spd(n, 4, 31u);
  A(n - 3, n - 3) = -A(n - 3, n - 3) - 10.0;    // a negative pivot in the tail
  std::vector<int> Ap, Ai;
  std::vector<double> Ax;
  upper_columns(A, Ap, Ai, Ax);
  SparseLDLT ldl;
  ldl.dense_speed = 1e30;
  EXPECT_FALSE(ldl.factor(n, Ap.data(), Ai.data(), Ax.data()));
  ldl.dense_speed = 0.0;
  EXPECT_FALSE(ldl.factor(n, Ap.data(), Ai.data(), Ax.data()));
}

// a block arrow: 20 dense 6 x 6 blocks, each coupled to all of a dense
// border of 60 rows at the end; the dense tail takes the border and some
// blocks, and each block before it (six columns, one supernode of L with the
// same rows in the tail) updates the tail as one blocked product
TEST(SparseLDLT, BlockedTailUpdateSolvesLikeDenseCholesky)
{
  const int nb = 20, w = 6, m = 60, n = nb * w + m;
  std::mt19937 rng(37u);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < nb; k++)
    for (int j = k * w; j < (k + 1) * w; j++) {
      for (int i = k * w; i < (k + 1) * w; i++) B(i, j) = val(rng);
      for (int i = nb * w; i < n; i++) B(i, j) = val(rng);
    }
  for (int j = nb * w; j < n; j++)
    for (int i = nb * w; i < n; i++) B(i, j) = val(rng);
  const Eigen::MatrixXd A = B * B.transpose() + 1e-2 * Eigen::MatrixXd::Identity(n, n);
  std::vector<int> Ap, Ai;
  std::vector<double> Ax;
  upper_columns(A, Ap, Ai, Ax);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  const Eigen::VectorXd ref = A.llt().solve(b);
  const double cond = 1.0 / A.llt().rcond();
  SparseLDLT ldl;
  ASSERT_TRUE(ldl.factor(n, Ap.data(), Ai.data(), Ax.data()));
  EXPECT_GT(ldl.tail(), 2 * w);    // blocks before the tail ...
  EXPECT_LE(ldl.tail(), nb * w);   // ... and the whole border in it
  Eigen::VectorXd x = b;
  ldl.solve(x.data());
  EXPECT_LE((x - ref).norm(), 100.0 * cond * 1e-16 * ref.norm());
  EXPECT_LE((A * x - b).norm(), 1e-10 * b.norm() * A.norm());
}
