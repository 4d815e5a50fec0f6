// SPDX-License-Identifier: GPL-2.0-only
// Sparse Cholesky LL^T of a symmetric positive definite matrix given by its
// upper triangle in compressed columns (column k: rows i <= k, sorted),
// already in a fill-reducing order: left-looking and supernodal (Ng & Peyton,
// SIAM J. Sci. Comput. 14, 1034 (1993); the scheme of CHOLMOD's supernodal
// factor, Chen, Davis, Hager & Rajamanickam, ACM TOMS 35, 22 (2008)). For the
// Schur complement of the friction clusters (fiber_cluster.h): a few hundred
// to a few thousand rows, refactorised every active-set pass. Dense flocs
// fill their factor (~100 entries per row, most in the last separators of
// the order), where a row-by-row factor streams all of L through the cache
// for every row; here the columns of L whose patterns nest (a supernode)
// are one dense panel, and each update between panels is a dense product.
// The pattern (elimination tree, supernodes, their rows, where each entry of
// A goes) is kept while the same pattern is given again; workspace is kept
// between calls.
#ifndef FIBER_SPARSE_CHOLESKY_H
#define FIBER_SPARSE_CHOLESKY_H

#include <Eigen/Core>
#include <vector>

namespace FiberNumerics {

class SparseCholesky {
 public:
  // false if the matrix is not positive definite
  bool factor(int n, const int *Ap, const int *Ai, const double *Ax);
  // x <- A^-1 x
  void solve(double *x) const;
  // the factor of A with row and column k replaced by those of the identity
  // (a row that leaves the active set), from the last factor(): a rank-one
  // update of the rows after k by L's column k, along k's path in the
  // elimination tree (Davis & Hager, SIAM J. Matrix Anal. Appl. 26, 621
  // (2005), row deletion). Always stable (an update, no downdate), and it
  // costs about the entries of L on that path instead of a factorisation
  void make_identity_row(int k);
  // the entries of L that make_identity_row(k) updates (its path's columns)
  double identity_row_cost(int k) const;
  int size() const { return n; }
  // the last factor() succeeded, for this pattern: its factor stands
  bool factor_of(int n, const int *Ap, const int *Ai) const;
  void forget() { factored = false; }
  double factor_multiply_adds() const { return factor_madds; }    // of one factor() of this pattern
  int supernodes() const { return ns; }
  long factor_nonzeros() const { return factor_nz; }    // entries of L in the panels (lower triangles of the diagonal blocks)
  // L_kk of the last factor(): L_kk^2 is the pivot of row k, A_kk less what
  // the earlier rows explain of it
  double diagonal(int k) const
  {
    const int s = col_super[k], j = k - super[s];
    return Lx[Lp[s] + static_cast<long>(j) * (Rp[s + 1] - Rp[s]) + j];
  }

 private:
  using AlignedVector = std::vector<double, Eigen::aligned_allocator<double>>;
  int n = 0, ns = 0;
  bool factored = false;
  long factor_nz = 0;
  double factor_madds = 0.0;
  // pattern
  std::vector<int> parent, count, flag, child_count;
  std::vector<int> super, col_super;    // first column of each supernode (ns + 1); supernode of a column
  std::vector<int> Rp, Ri;              // rows of each supernode: its own columns, then those below, ascending
  std::vector<long> Lp;                 // start of each panel in Lx (column-major, Rp[s+1]-Rp[s] rows)
  std::vector<int> lower_p, lower_i, lower_from, dest;    // A by lower columns; Lx position of each entry of A
  std::vector<int> kept_p, kept_i;      // the pattern analyze() last saw
  // values and workspace; aligned, and every panel starts at a multiple of
  // eight entries, so that Eigen's kernels see the same alignment (and sum
  // in the same order) wherever the heap put the buffers
  AlignedVector Lx, C, Dg;
  mutable AlignedVector xb;             // solve(): the rows below a panel; make_identity_row(): its rows
  std::vector<double> wk;               // make_identity_row(): the update vector, by row (zero between calls)
  static constexpr int WIDE_PANEL = 16;   // solve(): panels this wide by Eigen's kernels
  std::vector<int> relpos, next_row, link_head, link_next;
  void analyze(int n, const int *Ap, const int *Ai);
  void tree(const int *Ap, const int *Ai);
  void find_supernodes();
  void supernode_rows();
  void place_entries(const int *Ap, const int *Ai);
  void set_relpos(int s);
  void link(int d, int s);
  const int *gather_below(int s, const double *x) const;    // fills xb, returns the rows
  void update(int s, int d);
  bool factor_panel(int s);
};

}    // namespace FiberNumerics

#endif
