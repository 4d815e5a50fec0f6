// SPDX-License-Identifier: GPL-2.0-only
// Block-tridiagonal SPD systems W x = b, the joint system of one fiber
// (MODEL.md 2.5, 7.2): block LDL^T factorisation, kept so that more
// right-hand sides can be solved later (iterative refinement, Schur
// complements of contact rows). Block size B = 3 (ball joints) or 6 (with the
// compliant hinge rows). LAMMPS-free.
//
// Cost per block (B = 6): factor 36 + 126 + 216 multiply-adds (pivot LDL^T,
// coupling Z, pivot update with vector rows), solve 2 x (57 + 6). The loops
// have compile-time bounds and plain arrays, so they unroll completely:
// Eigen's general kernels (LLT, triangular solves of dynamic or 6x6 size)
// dispatch to blocked code that is several times slower at this size, and
// LDL^T takes the square roots off the sequential chain of each pivot.
#ifndef FIBER_BLOCK_TRIDIAGONAL_H
#define FIBER_BLOCK_TRIDIAGONAL_H

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace FiberNumerics {

template <int B> using Block = Eigen::Matrix<double, B, B>;
template <int B> using BlockVec = Eigen::Matrix<double, B, 1>;

template <int B> struct BlockTridiagonal {
  std::vector<Block<B>> diag;     // W_jj, j = 0..n-1
  std::vector<Block<B>> lower;    // W_(j,j-1), j = 1..n-1 (lower[0] unused); W_(j-1,j) = lower[j]^T
  void resize(int n)
  {
    diag.assign(n, Block<B>::Zero());
    lower.assign(n, Block<B>::Zero());
  }
  int size() const { return static_cast<int>(diag.size()); }
};

// LDL^T factor A = L D L^T of one SPD pivot block (its lower triangle is
// read): L unit lower triangular, D > 0 diagonal, kept as 1/D. No square
// roots: the sequential chain of a 6x6 pivot is six divisions only.
template <int B> struct PivotFactor {
  double L[B][B];
  double inv[B];    // 1/D

  bool compute(const Block<B> &A)
  {
    double dl[B];    // D_k L_jk of the current row j
    for (int j = 0; j < B; j++) {
      double d = A(j, j);
      for (int k = 0; k < j; k++) {
        dl[k] = L[j][k] / inv[k];
        d -= L[j][k] * dl[k];
      }
      if (!(d > 0.0)) return false;
      inv[j] = 1.0 / d;
      for (int i = j + 1; i < B; i++) {
        double v = A(i, j);
        for (int k = 0; k < j; k++) v -= L[i][k] * dl[k];
        L[i][j] = v * inv[j];
      }
    }
    return true;
  }
  // x <- L^-1 x
  template <class V> void forward(V &&x) const
  {
    for (int i = 1; i < B; i++) {
      double v = x[i];
      for (int k = 0; k < i; k++) v -= L[i][k] * x[k];
      x[i] = v;
    }
  }
  // x <- L^-T x
  template <class V> void backward(V &&x) const
  {
    for (int i = B - 2; i >= 0; i--) {
      double v = x[i];
      for (int k = i + 1; k < B; k++) v -= L[k][i] * x[k];
      x[i] = v;
    }
  }
  // x <- D^-1 x
  template <class V> void scale(V &&x) const
  {
    for (int i = 0; i < B; i++) x[i] *= inv[i];
  }
};

// The factor of a block-tridiagonal W, W = L D L^T with L unit lower
// (block bidiagonal times the pivots' L_j) and D diagonal: the pivot factors
// L_j D_j L_j^T = W_jj - Z_j^T D_(j-1)^-1 Z_j and the couplings
// Z_j = L_(j-1)^-1 W_(j,j-1)^T, j >= 1. Z is stored by rows: the forward
// substitution and the update work on whole rows at once (independent
// columns: vector instructions and no dependency stalls).
template <int B> struct TridiagonalFactor {
  PivotFactor<B> pivot;
  Eigen::Matrix<double, B, B, Eigen::RowMajor> Z;
};

// block j >= 1 of the factor of W, from block j - 1: the coupling Z_j and
// the pivot's LDL^T; false if that pivot is not positive definite
template <int B>
inline bool factor_block_tridiagonal_step(int j, const Block<B> *diag, const Block<B> *lower, TridiagonalFactor<B> *f)
{
  Block<B> D;
  Eigen::Matrix<double, B, B, Eigen::RowMajor> ZD;
  auto &Z = f[j].Z;
  const PivotFactor<B> &P = f[j - 1].pivot;
  // row i of Z: (column i of W_(j,j-1))^T - sum_k<i L_ik Z_k
  for (int i = 0; i < B; i++) {
    Eigen::Matrix<double, 1, B> r = lower[j].col(i).transpose();
    for (int k = 0; k < i; k++) r -= P.L[i][k] * Z.row(k);
    Z.row(i) = r;
    ZD.row(i) = r * P.inv[i];
  }
  D = diag[j];
  D.noalias() -= Z.transpose() * ZD;
  return f[j].pivot.compute(D);
}

// Factorises W (n blocks) into f[0..n-1]; false if W is not positive definite
template <int B>
bool factor_block_tridiagonal(int n, const Block<B> *diag, const Block<B> *lower, TridiagonalFactor<B> *f)
{
  if (!f[0].pivot.compute(diag[0])) return false;
  for (int j = 1; j < n; j++)
    if (!factor_block_tridiagonal_step<B>(j, diag, lower, f)) return false;
  return true;
}

// four systems of n blocks factorised at once (four fibers of one length),
// block by block: the operations of factor_block_tridiagonal on each, so
// that one's pivot (a chain of divisions and dependent sums) overlaps with
// the next one's coupling products; false if any is not positive definite
template <int B>
bool factor_block_tridiagonal4(int n, const Block<B> *const *diag, const Block<B> *const *lower,
                               TridiagonalFactor<B> *const *f)
{
  bool ok = true;
  for (int c = 0; c < 4; c++) ok = f[c][0].pivot.compute(diag[c][0]) && ok;
  for (int j = 1; j < n && ok; j++)
    for (int c = 0; c < 4; c++) ok = factor_block_tridiagonal_step<B>(j, diag[c], lower[c], f[c]) && ok;
  return ok;
}

// x = W^-1 b in place of b (n B-blocks stored contiguously from x), with the
// factor of factor_block_tridiagonal:
//   forward  w_j = L_j^-1 (b_j - Z_j^T D_(j-1)^-1 w_(j-1))
//   backward x_j = L_j^-T (D_j^-1 w_j - Z_(j+1) x_(j+1))
template <int B> void solve_block_tridiagonal(int n, const TridiagonalFactor<B> *f, double *x)
{
  using Map = Eigen::Map<BlockVec<B>>;
  BlockVec<B> t;
  f[0].pivot.forward(Map(x));
  for (int j = 1; j < n; j++) {
    t = Map(x + B * (j - 1));
    f[j - 1].pivot.scale(t);
    Map(x + B * j).noalias() -= f[j].Z.transpose() * t;
    f[j].pivot.forward(Map(x + B * j));
  }
  f[n - 1].pivot.scale(Map(x + B * (n - 1)));
  f[n - 1].pivot.backward(Map(x + B * (n - 1)));
  for (int j = n - 2; j >= 0; j--) {
    Map xj(x + B * j);
    xj.noalias() -= f[j + 1].Z * Map(x + B * (j + 1));
    f[j].pivot.scale(xj);
    f[j].pivot.backward(xj);
  }
}

// the forward sweep alone, w = L^-1 x, for x zero before block j0 (so is w):
// B^T W^-1 B = w^T D^-1 w (weighted_dots) needs nothing more
template <int B> void forward_block_tridiagonal(int n, const TridiagonalFactor<B> *f, double *x, int j0)
{
  using Map = Eigen::Map<BlockVec<B>>;
  BlockVec<B> t;
  f[j0].pivot.forward(Map(x + B * j0));
  for (int j = j0 + 1; j < n; j++) {
    t = Map(x + B * (j - 1));
    f[j - 1].pivot.scale(t);
    Map(x + B * j).noalias() -= f[j].Z.transpose() * t;
    f[j].pivot.forward(Map(x + B * j));
  }
}

// four forward sweeps at once, x[c] <- L_c^-1 x[c] with the factor f[c],
// each x[c] zero before block j0 (so is its result): the operations of
// forward_block_tridiagonal on each, with the four interleaved, whose
// independent chains hide the latency of the pivots' substitutions (one
// sweep alone waits on each row's sum)
template <int B>
void forward_block_tridiagonal4(int n, const TridiagonalFactor<B> *const *f, double *const *x, int j0)
{
  constexpr int W = 4;
  double t[B][W];
  for (int j = j0; j < n; j++) {
    if (j > j0)    // x_j -= Z_j^T D_(j-1)^-1 x_(j-1)
      for (int i = 0; i < B; i++) {
        double s[W];
        for (int c = 0; c < W; c++) s[c] = x[c][B * j + i];
        for (int k = 0; k < B; k++)
          for (int c = 0; c < W; c++) s[c] -= f[c][j].Z(k, i) * t[k][c];
        for (int c = 0; c < W; c++) x[c][B * j + i] = s[c];
      }
    for (int i = 1; i < B; i++) {    // L_j^-1
      double s[W];
      for (int c = 0; c < W; c++) s[c] = x[c][B * j + i];
      for (int k = 0; k < i; k++)
        for (int c = 0; c < W; c++) s[c] -= f[c][j].pivot.L[i][k] * x[c][B * j + k];
      for (int c = 0; c < W; c++) x[c][B * j + i] = s[c];
    }
    for (int i = 0; i < B; i++)    // D_j^-1 x_j for the next block
      for (int c = 0; c < W; c++) t[i][c] = x[c][B * j + i] * f[c][j].pivot.inv[i];
  }
}

// the same for four vectors of one system (the couplings of one fiber)
template <int B> void forward_block_tridiagonal4(int n, const TridiagonalFactor<B> *f, double *const *x, int j0)
{
  const TridiagonalFactor<B> *const fs[4] = {f, f, f, f};
  forward_block_tridiagonal4<B>(n, fs, x, j0);
}

// four systems of n blocks solved at once, x[c] = W_c^-1 x[c] with the
// factor f[c] (four fibers of one length): the operations of
// solve_block_tridiagonal on each, interleaved as in the sweeps above
template <int B> void solve_block_tridiagonal4(int n, const TridiagonalFactor<B> *const *f, double *const *x)
{
  constexpr int W = 4;
  forward_block_tridiagonal4<B>(n, f, x, 0);    // w_j = L_j^-1 (b_j - Z_j^T D_(j-1)^-1 w_(j-1))
  for (int j = n - 1; j >= 0; j--) {    // backward: x_j = L_j^-T D_j^-1 (w_j - Z_(j+1) x_(j+1))
    if (j + 1 < n)
      for (int i = 0; i < B; i++) {
        double s[W];
        for (int c = 0; c < W; c++) s[c] = x[c][B * j + i];
        for (int k = 0; k < B; k++)
          for (int c = 0; c < W; c++) s[c] -= f[c][j + 1].Z(i, k) * x[c][B * (j + 1) + k];
        for (int c = 0; c < W; c++) x[c][B * j + i] = s[c];
      }
    for (int i = 0; i < B; i++)
      for (int c = 0; c < W; c++) x[c][B * j + i] *= f[c][j].pivot.inv[i];
    for (int i = B - 2; i >= 0; i--) {
      double s[W];
      for (int c = 0; c < W; c++) s[c] = x[c][B * j + i];
      for (int k = i + 1; k < B; k++)
        for (int c = 0; c < W; c++) s[c] -= f[c][j].pivot.L[k][i] * x[c][B * j + k];
      for (int c = 0; c < W; c++) x[c][B * j + i] = s[c];
    }
  }
}

// out[k] = u^T D^-1 v_k for m forward sweeps v_k, u zero before block j0:
// w = D^-1 u once, then four sums at a time (independent chains of
// additions: one alone is bound by the latency of the add), each in the
// order of the entries
template <int B>
void weighted_dots(int n, const TridiagonalFactor<B> *f, const double *u, int j0, const double *const *v, int m,
                   double *out, double *w)
{
  for (int j = j0; j < n; j++)
    for (int i = 0; i < B; i++) w[B * j + i] = u[B * j + i] * f[j].pivot.inv[i];
  const int lo = B * j0, hi = B * n;
  int k = 0;
  for (; k + 4 <= m; k += 4) {
    const double *v0 = v[k], *v1 = v[k + 1], *v2 = v[k + 2], *v3 = v[k + 3];
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (int i = lo; i < hi; i++) {
      s0 += w[i] * v0[i];
      s1 += w[i] * v1[i];
      s2 += w[i] * v2[i];
      s3 += w[i] * v3[i];
    }
    out[k] = s0;
    out[k + 1] = s1;
    out[k + 2] = s2;
    out[k + 3] = s3;
  }
  for (; k < m; k++) {
    double s = 0.0;
    for (int i = lo; i < hi; i++) s += w[i] * v[k][i];
    out[k] = s;
  }
}

template <int B> void solve_block_tridiagonal(int n, const TridiagonalFactor<B> *f, BlockVec<B> *b)
{
  solve_block_tridiagonal<B>(n, f, b[0].data());
}

// y = W x (the lower triangle of the diagonal blocks is read)
template <int B>
void multiply_block_tridiagonal(int n, const Block<B> *diag, const Block<B> *lower, const BlockVec<B> *x, BlockVec<B> *y)
{
  for (int j = 0; j < n; j++) {
    y[j].noalias() = diag[j].template selfadjointView<Eigen::Lower>() * x[j];
    if (j > 0) y[j].noalias() += lower[j] * x[j - 1];
    if (j + 1 < n) y[j].noalias() += lower[j + 1].transpose() * x[j + 1];
  }
}

// one-call form: factor and solve (workspace f grown as needed)
template <int B>
bool solve_block_tridiagonal(const BlockTridiagonal<B> &W, std::vector<BlockVec<B>> &b, std::vector<TridiagonalFactor<B>> &f)
{
  const int n = W.size();
  if (static_cast<int>(f.size()) < n) f.resize(n);
  if (!factor_block_tridiagonal<B>(n, W.diag.data(), W.lower.data(), f.data())) return false;
  solve_block_tridiagonal<B>(n, f.data(), b.data());
  return true;
}

}    // namespace FiberNumerics

#endif
