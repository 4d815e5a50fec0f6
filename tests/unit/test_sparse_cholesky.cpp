// SPDX-License-Identifier: GPL-2.0-only
// SparseCholesky (fiber_sparse_cholesky.h) against Eigen's dense Cholesky:
// sparse and filling matrices, its supernodes, a pattern kept and one
// changed, and its refusal of matrices that are not positive definite.
#include "fiber_sparse_cholesky.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using FiberNumerics::SparseCholesky;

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

// sparse SPD: B B^T + 1e-3 I with B sparse (about 'per' entries per column)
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

// a block arrow: nb dense w x w blocks, each coupled to all of a dense
// border of m rows at the end
Eigen::MatrixXd block_arrow(int nb, int w, int m, unsigned seed)
{
  const int n = nb * w + m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < nb; k++)
    for (int j = k * w; j < (k + 1) * w; j++) {
      for (int i = k * w; i < (k + 1) * w; i++) B(i, j) = val(rng);
      for (int i = nb * w; i < n; i++) B(i, j) = val(rng);
    }
  for (int j = nb * w; j < n; j++)
    for (int i = nb * w; i < n; i++) B(i, j) = val(rng);
  return B * B.transpose() + 1e-2 * Eigen::MatrixXd::Identity(n, n);
}

// the solution of A x = b by the factor against the dense Cholesky's: to
// the round-off of a Cholesky solve, ~ cond(A) eps |x|
void expect_solves(SparseCholesky &chol, const Eigen::MatrixXd &A, const char *what)
{
  const int n = static_cast<int>(A.rows());
  std::vector<int> Ap, Ai;
  std::vector<double> Ax;
  upper_columns(A, Ap, Ai, Ax);
  ASSERT_TRUE(chol.factor(n, Ap.data(), Ai.data(), Ax.data())) << what;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  Eigen::VectorXd x = b;
  chol.solve(x.data());
  const Eigen::VectorXd ref = A.llt().solve(b);
  const double cond = 1.0 / A.llt().rcond();
  EXPECT_LE((x - ref).norm(), 100.0 * cond * 1e-16 * ref.norm()) << what;
  EXPECT_LE((A * x - b).norm(), 1e-10 * b.norm() * A.norm()) << what;
}
}    // namespace

TEST(SparseCholesky, SolvesLikeDenseCholesky)
{
  for (const int n : {1, 7, 60, 200}) {
    SparseCholesky chol;
    expect_solves(chol, random_spd(n, 2, 11u + n), "sparse");
    EXPECT_GE(chol.supernodes(), 1);
    EXPECT_LE(chol.supernodes(), n);
  }
}

// fills in: large panels at the end, updated by Eigen's blocked products and
// factorised by its blocked LL^T; the same again (the kept pattern) with
// other values
TEST(SparseCholesky, FillingMatrixSolvesLikeDenseCholesky)
{
  SparseCholesky chol;
  expect_solves(chol, random_spd(160, 4, 29u), "filling");
  const int ns = chol.supernodes();
  EXPECT_LT(ns, 160);
  Eigen::MatrixXd A = random_spd(160, 4, 29u);
  A.diagonal() *= 1.5;    // same pattern, other values
  expect_solves(chol, A, "filling, kept pattern");
  EXPECT_EQ(chol.supernodes(), ns);
}

// each block's columns are one supernode (nested patterns: the rest of the
// block and the whole border), the border another: 21 panels holding the
// lower triangle of L exactly, and the border updated by each block
TEST(SparseCholesky, BlockArrowHasOnePanelPerBlock)
{
  const int nb = 20, w = 6, m = 60;
  SparseCholesky chol;
  expect_solves(chol, block_arrow(nb, w, m, 37u), "block arrow");
  EXPECT_EQ(chol.supernodes(), nb + 1);
  EXPECT_EQ(chol.factor_nonzeros(), nb * (w * (w + 1) / 2 + w * m) + m * (m + 1) / 2);
}

TEST(SparseCholesky, RefactorsWithAnotherPattern)
{
  SparseCholesky chol;
  for (int round = 0; round < 3; round++) {
    const int n = 40 + 30 * round;
    expect_solves(chol, random_spd(n, 1 + round, 5u + round), "another pattern");
  }
  expect_solves(chol, block_arrow(4, 20, 30, 3u), "block arrow after");
}

TEST(SparseCholesky, RefusesIndefiniteAndSingular)
{
  std::vector<int> Ap, Ai;
  std::vector<double> Ax;
  SparseCholesky chol;
  Eigen::MatrixXd A = random_spd(30, 2, 3u);
  A(17, 17) = -A(17, 17) - 10.0;    // a negative pivot in a narrow panel
  upper_columns(A, Ap, Ai, Ax);
  EXPECT_FALSE(chol.factor(30, Ap.data(), Ai.data(), Ax.data()));
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(3, 3);
  Z(0, 0) = 1.0;    // rows 1, 2 empty: zero pivots
  upper_columns(Z, Ap, Ai, Ax);
  EXPECT_FALSE(chol.factor(3, Ap.data(), Ai.data(), Ax.data()));
  Eigen::MatrixXd E = block_arrow(3, 4, 40, 7u);
  E(50, 50) = -E(50, 50) - 10.0;    // in the border: a panel of 40 columns
  upper_columns(E, Ap, Ai, Ax);
  EXPECT_FALSE(chol.factor(52, Ap.data(), Ai.data(), Ax.data()));
  E(50, 50) = std::nan("");
  upper_columns(E, Ap, Ai, Ax);
  EXPECT_FALSE(chol.factor(52, Ap.data(), Ai.data(), Ax.data()));
}

// rows made identity rows one after another on the factor (the active-set
// passes of a friction cluster release contacts): each time the factor is
// that of A with those rows and columns replaced by the identity's, as a
// new factorisation of that matrix gives it, in sparse and filling
// matrices and in the narrow and the wide (blocked) panels; the rows are
// picked spread over the order, the last included
TEST(SparseCholesky, IdentityRowsOnTheFactorSolveLikeAFactorOfTheNewMatrix)
{
  struct Case {
    Eigen::MatrixXd A;
    const char *what;
  };
  for (const Case &C : {Case{random_spd(200, 2, 41u), "sparse"}, Case{random_spd(160, 4, 29u), "filling"},
                        Case{block_arrow(6, 8, 40, 5u), "block arrow"}}) {
    const int n = static_cast<int>(C.A.rows());
    std::vector<int> Ap, Ai;
    std::vector<double> Ax;
    upper_columns(C.A, Ap, Ai, Ax);
    SparseCholesky chol;
    ASSERT_TRUE(chol.factor(n, Ap.data(), Ai.data(), Ax.data())) << C.what;
    Eigen::MatrixXd A = C.A;
    for (const int k : {n / 3, 0, n - 1, n / 2, n / 2 + 1, 2 * n / 3}) {
      chol.make_identity_row(k);
      A.row(k).setZero();
      A.col(k).setZero();
      A(k, k) = 1.0;
      const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
      Eigen::VectorXd x = b;
      chol.solve(x.data());
      const Eigen::VectorXd ref = A.llt().solve(b);
      const double cond = 1.0 / A.llt().rcond();
      EXPECT_LE((x - ref).norm(), 100.0 * cond * 1e-16 * ref.norm()) << C.what << ", row " << k;
      EXPECT_EQ(x(k), b(k)) << C.what << ", row " << k;
      // the pivots are those of a new factorisation
      SparseCholesky fresh;
      upper_columns(A, Ap, Ai, Ax);
      ASSERT_TRUE(fresh.factor(n, Ap.data(), Ai.data(), Ax.data()));
      double worst = 0.0;
      for (int i = 0; i < n; i++) worst = std::max(worst, std::fabs(chol.diagonal(i) / fresh.diagonal(i) - 1.0));
      EXPECT_LE(worst, 1e-10) << C.what << ", row " << k;
    }
  }
}

// what an identity row costs: the entries of L on its path. In the block
// arrow, from the first column of a block: the rest of its panel (the
// block's columns after it, each with the border below), then all of the
// border's triangle; from the border's first column the rest of the
// border; the last row has no path
TEST(SparseCholesky, IdentityRowCostIsItsPathsEntries)
{
  const int nb = 6, w = 8, m = 40, n = nb * w + m;
  std::vector<int> Ap, Ai;
  std::vector<double> Ax;
  upper_columns(block_arrow(nb, w, m, 5u), Ap, Ai, Ax);
  SparseCholesky chol;
  ASSERT_TRUE(chol.factor(n, Ap.data(), Ai.data(), Ax.data()));
  ASSERT_EQ(chol.supernodes(), nb + 1);
  double block_rest = 0.0;
  for (int j = 1; j < w; j++) block_rest += w + m - j;
  EXPECT_EQ(chol.identity_row_cost(2 * w), block_rest + m * (m + 1) / 2.0);
  EXPECT_EQ(chol.identity_row_cost(n - m), m * (m - 1) / 2.0);    // the border's first column: the rest of it
  EXPECT_EQ(chol.identity_row_cost(n - 1), 0.0);
}
