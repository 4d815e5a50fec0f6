// SPDX-License-Identifier: GPL-2.0-only
// Sparse LDL^T of a symmetric positive definite matrix given by its upper
// triangle in compressed columns (column k: rows i <= k, sorted), already in
// a fill-reducing order: the up-looking factorisation over the elimination
// tree (row k of L from a sparse triangular solve along the tree; Davis,
// "Algorithm 849: a concise sparse Cholesky factorization package", ACM TOMS
// 31, 587 (2005)). For the Schur complement of the friction clusters
// (fiber_cluster.h): a few hundred rows with ~12 entries each, refactorised
// every active-set pass, where the general sparse packages spend most of the
// time copying and permuting. Workspace is kept between calls.
#ifndef FIBER_SPARSE_LDLT_H
#define FIBER_SPARSE_LDLT_H

#include <vector>

namespace FiberNumerics {

class SparseLDLT {
 public:
  // the pattern (elimination tree, column counts of L) and the values; false
  // if a pivot is not positive (the matrix is not positive definite)
  bool factor(int n, const int *Ap, const int *Ai, const double *Ax);
  // x <- A^-1 x
  void solve(double *x) const;
  int size() const { return n; }
  int factor_nonzeros() const { return n > 0 ? Lp[n] : 0; }

 private:
  int n = 0;
  std::vector<int> parent, count, flag, pattern, Lp, Li;
  std::vector<int> kept_p, kept_i;    // the pattern analyze() last saw
  std::vector<double> Lx, D, y;
  void analyze(const int *Ap, const int *Ai);
};

}    // namespace FiberNumerics

#endif
