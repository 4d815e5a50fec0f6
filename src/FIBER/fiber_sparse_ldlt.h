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
//
// Dense flocs fill the last rows of the factor (the last separator of the
// fill-reducing order): there the rows from tail() on are factorised as one
// dense block, A = [L11 0; L21 I] diag(D1, S22) [L11 0; L21 I]^T with the
// dense Schur complement S22 = A22 - L21 D1 L21^T and its blocked LL^T. The
// tail starts where the multiply-adds of the sparse rows, from the column
// counts, exceed those of the dense block divided by dense_speed.
#ifndef FIBER_SPARSE_LDLT_H
#define FIBER_SPARSE_LDLT_H

#include <Eigen/Core>
#include <vector>

namespace FiberNumerics {

class SparseLDLT {
 public:
  // the pattern (elimination tree, column counts of L, the start of the
  // dense tail; kept while the same pattern is given again) and the values;
  // false if the matrix is not positive definite
  bool factor(int n, const int *Ap, const int *Ai, const double *Ax);
  // x <- A^-1 x
  void solve(double *x) const;
  int size() const { return n; }
  int tail() const { return t; }     // first row of the dense block (n: none)
  int factor_nonzeros() const { return n > 0 ? Lp[t] + (n - t) * (n - t + 1) / 2 : 0; }
  // multiply-adds of the dense kernel per one of the sparse rows: the
  // exchange rate of the tail's choice (0: never dense; very large: all dense)
  static constexpr double DENSE_SPEED = 4.0;
  static constexpr int DENSE_MIN = 48;    // smallest dense block worth its set-up
  static constexpr int GROUP_MIN = 4;     // columns and tail rows of a blocked update of S22
  double dense_speed = DENSE_SPEED;

 private:
  int n = 0, t = 0;
  std::vector<int> parent, count, count_t, flag, pattern, Lp, Li;
  std::vector<int> kept_p, kept_i;    // the pattern analyze() last saw
  double kept_speed = -1.0;
  std::vector<double> Lx, D, y;
  // the dense block S22 and, after factor, its L22 (lower, by columns); an
  // aligned buffer, so that Eigen's vectorised sums do not depend on where
  // the heap put it (results the same on any number of ranks)
  using AlignedVector = std::vector<double, Eigen::aligned_allocator<double>>;
  using DenseMap = Eigen::Map<Eigen::MatrixXd, Eigen::Aligned16>;
  AlignedVector S22, G, GD, U;    // G, GD, U: a group of columns in the tail update
  void tail_update(int j0, int j1, int p0, int r, DenseMap &S);
  void analyze(int n, const int *Ap, const int *Ai);
  void tree(const int *Ap, const int *Ai);
  void choose_tail();
};

}    // namespace FiberNumerics

#endif
