// SPDX-License-Identifier: GPL-2.0-only
// Block-tridiagonal SPD systems W x = b, the joint system of one fiber
// (MODEL.md 2.5, 7.2): block Cholesky W = L L^T with L block lower
// bidiagonal, kept so that more right-hand sides can be solved later
// (iterative refinement, Schur complements of contact rows). Block size B = 3
// (ball joints) or 6 (with the compliant hinge rows). LAMMPS-free.
//
// Cost per block (B = 6): factor 36 + 126 + 126 multiply-adds (pivot
// Cholesky, coupling Z, pivot update), solve 2 x 57. The loops have
// compile-time bounds and plain arrays, so they unroll completely: Eigen's
// general kernels (LLT, triangular solves of dynamic or 6x6 size) dispatch to
// blocked code that is several times slower at this size.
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

// Cholesky factor A = L L^T of one SPD pivot block (its lower triangle is
// read), with the inverse diagonal
template <int B> struct PivotFactor {
  double L[B][B];
  double inv[B];

  bool compute(const Block<B> &A)
  {
    for (int j = 0; j < B; j++) {
      double d = A(j, j);
      for (int k = 0; k < j; k++) d -= L[j][k] * L[j][k];
      if (!(d > 0.0)) return false;
      L[j][j] = std::sqrt(d);
      inv[j] = 1.0 / L[j][j];
      for (int i = j + 1; i < B; i++) {
        double v = A(i, j);
        for (int k = 0; k < j; k++) v -= L[i][k] * L[j][k];
        L[i][j] = v * inv[j];
      }
    }
    return true;
  }
  // x <- L^-1 x
  template <class V> void forward(V &&x) const
  {
    for (int i = 0; i < B; i++) {
      double v = x[i];
      for (int k = 0; k < i; k++) v -= L[i][k] * x[k];
      x[i] = v * inv[i];
    }
  }
  // x <- L^-T x
  template <class V> void backward(V &&x) const
  {
    for (int i = B - 1; i >= 0; i--) {
      double v = x[i];
      for (int k = i + 1; k < B; k++) v -= L[k][i] * x[k];
      x[i] = v * inv[i];
    }
  }
};

// The factor of a block-tridiagonal W: pivot factors L_j (L_j L_j^T =
// W_jj - Z_j^T Z_j) and couplings Z_j = L_(j-1)^-1 W_(j,j-1)^T, j >= 1 (the
// block L_(j,j-1) of the Cholesky factor is Z_j^T)
template <int B> struct TridiagonalFactor {
  PivotFactor<B> pivot;
  Block<B> Z;
};

// Factorises W (n blocks) into f[0..n-1]; false if W is not positive definite
template <int B>
bool factor_block_tridiagonal(int n, const Block<B> *diag, const Block<B> *lower, TridiagonalFactor<B> *f)
{
  if (!f[0].pivot.compute(diag[0])) return false;
  Block<B> D;
  for (int j = 1; j < n; j++) {
    Block<B> &Z = f[j].Z;
    const PivotFactor<B> &P = f[j - 1].pivot;
    for (int c = 0; c < B; c++) {    // column c of Z: L^-1 (row c of W_(j,j-1))
      for (int i = 0; i < B; i++) {
        double v = lower[j](c, i);
        for (int k = 0; k < i; k++) v -= P.L[i][k] * Z(k, c);
        Z(i, c) = v * P.inv[i];
      }
    }
    for (int c = 0; c < B; c++)
      for (int r = c; r < B; r++) {
        double v = diag[j](r, c);
        for (int k = 0; k < B; k++) v -= Z(k, r) * Z(k, c);
        D(r, c) = v;
      }
    if (!f[j].pivot.compute(D)) return false;
  }
  return true;
}

// x = W^-1 b in place of b (n B-blocks stored contiguously from x), with the
// factor of factor_block_tridiagonal
template <int B> void solve_block_tridiagonal(int n, const TridiagonalFactor<B> *f, double *x)
{
  using Map = Eigen::Map<BlockVec<B>>;
  // forward: y_j = L_j^-1 (b_j - Z_j^T y_(j-1)); backward: x_j = L_j^-T (y_j - Z_(j+1) x_(j+1))
  f[0].pivot.forward(Map(x));
  for (int j = 1; j < n; j++) {
    Map(x + B * j).noalias() -= f[j].Z.transpose() * Map(x + B * (j - 1));
    f[j].pivot.forward(Map(x + B * j));
  }
  f[n - 1].pivot.backward(Map(x + B * (n - 1)));
  for (int j = n - 2; j >= 0; j--) {
    Map(x + B * j).noalias() -= f[j + 1].Z * Map(x + B * (j + 1));
    f[j].pivot.backward(Map(x + B * j));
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
