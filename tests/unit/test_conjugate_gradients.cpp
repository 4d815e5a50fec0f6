// SPDX-License-Identifier: GPL-2.0-only
// Preconditioned conjugate gradients (fiber_conjugate_gradients.h): exact in
// n steps without a preconditioner, in one with the exact inverse, a few
// with the factor of a nearby matrix, fewer still from the solution of a
// nearby system; -1 when A is not positive definite or the iterations run
// out.
#include "fiber_conjugate_gradients.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <gtest/gtest.h>

using namespace FiberNumerics;

namespace {
// a well-conditioned SPD matrix of size n
Eigen::MatrixXd spd(int n, double shift)
{
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; i++) {
    A(i, i) = 4.0 + 0.1 * i + shift * std::sin(i);
    if (i + 1 < n) A(i, i + 1) = A(i + 1, i) = -1.0 + 0.05 * i;
    if (i + 5 < n) A(i, i + 5) = A(i + 5, i) = 0.3;
  }
  return A;
}

// start: from the x given, else from 0
int solve(const Eigen::MatrixXd &A, const Eigen::LLT<Eigen::MatrixXd> *M, const Eigen::VectorXd &b, Eigen::VectorXd &x,
          double tol, int max_iterations, bool start = false)
{
  ConjugateGradientWork w;
  const int n = static_cast<int>(b.size());
  if (!start) x.resize(n);
  const auto times = [&](const double *u, double *out) {
    Eigen::Map<Eigen::VectorXd>(out, n) = A * Eigen::Map<const Eigen::VectorXd>(u, n);
  };
  const auto precondition = [&](double *u) {
    if (M) {
      Eigen::Map<Eigen::VectorXd> v(u, n);
      v = M->solve(Eigen::VectorXd(v));
    }
  };
  return conjugate_gradients(n, times, precondition, b.data(), x.data(), tol, max_iterations, w, start);
}
}    // namespace

TEST(ConjugateGradients, ConvergesToTheTolerance)
{
  const int n = 40;
  const Eigen::MatrixXd A = spd(n, 0.0);
  Eigen::VectorXd b(n), x;
  for (int i = 0; i < n; i++) b[i] = std::cos(0.3 * i);
  const int it = solve(A, nullptr, b, x, 1e-12, 200);
  ASSERT_GT(it, 0);
  EXPECT_LE(it, n);    // exact arithmetic: at most n steps
  EXPECT_LE((b - A * x).norm(), 1e-12 * b.norm());    // the true residual, as promised
  // the exact inverse as preconditioner: one step
  const Eigen::LLT<Eigen::MatrixXd> exact(A);
  EXPECT_EQ(solve(A, &exact, b, x, 1e-12, 10), 1);
  EXPECT_LE((b - A * x).norm(), 1e-12 * b.norm());
}

TEST(ConjugateGradients, TheFactorOfANearbyMatrixTakesFewSteps)
{
  // the case of the friction clusters: A changed a little since M was factorised
  const int n = 40;
  const Eigen::MatrixXd A = spd(n, 0.05), A0 = spd(n, 0.0);
  const Eigen::LLT<Eigen::MatrixXd> near(A0);
  Eigen::VectorXd b(n), x, plain;
  for (int i = 0; i < n; i++) b[i] = std::cos(0.3 * i);
  const int it = solve(A, &near, b, x, 1e-12, 100), it_plain = solve(A, nullptr, b, plain, 1e-12, 200);
  ASSERT_GT(it, 0);
  EXPECT_LT(it, it_plain / 2);
  EXPECT_LE((b - A * x).norm(), 1e-12 * b.norm());
  EXPECT_LT((x - A.llt().solve(b)).norm(), 1e-10 * x.norm());
}

TEST(ConjugateGradients, StartsFromTheSolutionOfANearbySystem)
{
  // the friction clusters' next solve: A and b moved a little since the
  // last one, whose solution x0 is where the iterations start
  const int n = 40;
  const Eigen::MatrixXd A0 = spd(n, 0.0), A = spd(n, 0.05);
  const Eigen::LLT<Eigen::MatrixXd> near(A0);
  Eigen::VectorXd b0(n), b(n);
  for (int i = 0; i < n; i++) {
    b0[i] = std::cos(0.3 * i);
    b[i] = b0[i] + 1e-3 * std::sin(0.7 * i);
  }
  const Eigen::VectorXd x0 = A0.llt().solve(b0);
  Eigen::VectorXd cold, warm = x0;
  const int it_cold = solve(A, &near, b, cold, 1e-12, 100), it_warm = solve(A, &near, b, warm, 1e-12, 100, true);
  ASSERT_GT(it_cold, 0);
  ASSERT_GE(it_warm, 0);
  EXPECT_LT(it_warm, it_cold);
  EXPECT_LE((b - A * warm).norm(), 1e-12 * b.norm());    // the same promise as from 0
  EXPECT_LT((warm - A.llt().solve(b)).norm(), 1e-10 * warm.norm());
  // started at the solution itself: no iteration, x kept
  Eigen::VectorXd exact = A.llt().solve(b);
  const Eigen::VectorXd kept = exact;
  EXPECT_EQ(solve(A, &near, b, exact, 1e-12, 100, true), 0);
  EXPECT_EQ(exact, kept);
}

TEST(ConjugateGradients, RefusesWhatItCannotSolve)
{
  const int n = 10;
  Eigen::MatrixXd A = spd(n, 0.0);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n), x;
  EXPECT_EQ(solve(A, nullptr, b, x, 1e-14, 2), -1);    // too few iterations
  A(3, 3) = -50.0;                                       // indefinite
  EXPECT_EQ(solve(A, nullptr, b, x, 1e-12, 100), -1);
  EXPECT_EQ(solve(spd(n, 0.0), nullptr, Eigen::VectorXd::Zero(n), x, 1e-12, 10), 0);    // b = 0: x = 0
  EXPECT_EQ(x.norm(), 0.0);
}
