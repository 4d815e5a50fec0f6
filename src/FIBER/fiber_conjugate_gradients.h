// SPDX-License-Identifier: GPL-2.0-only
// Preconditioned conjugate gradients (Hestenes & Stiefel 1952; the form of
// Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., alg. 9.1) for
// A x = b with A symmetric positive definite and a symmetric positive
// definite preconditioner M^-1, both given as functions. For the friction
// clusters (fiber_cluster.h): A is the Schur complement of this solve and
// M the sparse factor of a nearby one (the same contacts a few steps
// before), so that a few iterations replace a factorisation.
#ifndef FIBER_CONJUGATE_GRADIENTS_H
#define FIBER_CONJUGATE_GRADIENTS_H

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace FiberNumerics {

struct ConjugateGradientWork {
  std::vector<double, Eigen::aligned_allocator<double>> r, z, p, q;
};

// x <- the solution, from x = 0 or (start) from the x given, when the true
// residual |b - A x| reaches tol |b| within max_iterations; returns the
// iterations taken, or -1 (x is then unspecified). times(u, out): out = A u;
// precondition(u): u <- M^-1 u.
template <class Times, class Precondition>
int conjugate_gradients(int n, const Times &times, const Precondition &precondition, const double *b, double *x,
                        double tol, int max_iterations, ConjugateGradientWork &w, bool start = false)
{
  using Vec = Eigen::Map<Eigen::VectorXd>;
  using ConstVec = Eigen::Map<const Eigen::VectorXd>;
  w.r.resize(n);
  w.z.resize(n);
  w.p.resize(n);
  w.q.resize(n);
  const ConstVec B(b, n);
  Vec X(x, n), R(w.r.data(), n), Z(w.z.data(), n), P(w.p.data(), n), Q(w.q.data(), n);
  const double limit = tol * B.norm();
  if (limit == 0.0 || !start) X.setZero();
  if (limit == 0.0) return 0;    // b = 0: x = 0
  if (start) {
    times(x, w.q.data());
    R = B - Q;
    if (R.norm() <= limit) return 0;
  } else {
    R = B;
  }
  Z = R;
  precondition(w.z.data());
  P = Z;
  double rz = R.dot(Z);
  for (int it = 1; it <= max_iterations; it++) {
    times(w.p.data(), w.q.data());
    const double pq = P.dot(Q);
    if (!(pq > 0.0) || !std::isfinite(rz)) return -1;    // not positive definite along p
    const double alpha = rz / pq;
    X += alpha * P;
    R -= alpha * Q;
    if (R.norm() <= limit) {
      // the recurred residual drifts from the true one: accept on the latter
      times(x, w.q.data());
      if ((B - Q).norm() <= limit) return it;
    }
    Z = R;
    precondition(w.z.data());
    const double rz_next = R.dot(Z);
    P = Z + (rz_next / rz) * P;
    rz = rz_next;
  }
  return -1;
}

}    // namespace FiberNumerics

#endif
