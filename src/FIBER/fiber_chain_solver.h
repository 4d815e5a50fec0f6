// SPDX-License-Identifier: GPL-2.0-only
// Joint system of one fiber (MODEL.md 2.5): W X = b with W = J M J^T
// symmetric positive definite and block tridiagonal, solved by block Thomas
// (block Cholesky) in O(N) without pivoting. LAMMPS-free; groundwork for
// fix fiber/joint. Block size B = 3 (ball joints) or 6 (with the compliant
// hinge rows of MODEL.md 7.2).
#ifndef FIBER_CHAIN_SOLVER_H
#define FIBER_CHAIN_SOLVER_H

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace FiberNumerics {

template <int B> struct BlockTridiagonal {
  using Block = Eigen::Matrix<double, B, B>;
  using Vec = Eigen::Matrix<double, B, 1>;
  std::vector<Block> diag;     // W_jj, j = 0..n-1
  std::vector<Block> lower;    // W_(j,j-1), j = 1..n-1 (lower[0] unused); W_(j-1,j) = lower[j]^T

  void resize(int n)
  {
    diag.assign(n, Block::Zero());
    lower.assign(n, Block::Zero());
  }
  int size() const { return static_cast<int>(diag.size()); }
};

// Cholesky factor of a small SPD block with compile-time size: unrolled
// loops on fixed arrays (Eigen's LLT dispatches 6x6 solves to its general
// triangular kernels, several times slower at this size).
template <int B> class SmallCholesky {
 public:
  using Block = Eigen::Matrix<double, B, B>;
  using Vec = Eigen::Matrix<double, B, 1>;
  bool compute(const Block &A)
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
  // x = A^-1 b, in place
  template <class V> void solve_in_place(V &&b) const
  {
    for (int i = 0; i < B; i++) {
      double v = b[i];
      for (int k = 0; k < i; k++) v -= L[i][k] * b[k];
      b[i] = v * inv[i];
    }
    for (int i = B - 1; i >= 0; i--) {
      double v = b[i];
      for (int k = i + 1; k < B; k++) v -= L[k][i] * b[k];
      b[i] = v * inv[i];
    }
  }
  Block solve(const Block &R) const
  {
    Block X = R;
    for (int c = 0; c < B; c++) solve_in_place(X.col(c));
    return X;
  }
  Vec solve(const Vec &r) const
  {
    Vec x = r;
    solve_in_place(x);
    return x;
  }

 private:
  double L[B][B] = {}, inv[B] = {};
};

// Solves W x = b in place of b by block Thomas (block Cholesky), MODEL.md 2.5.
// Workspace d (factored pivots) is resized once and reused, so repeated
// solves of chains of one length allocate nothing. Returns false if a pivot
// block is not positive definite.
template <int B>
bool solve_block_tridiagonal(const BlockTridiagonal<B> &W, std::vector<typename BlockTridiagonal<B>::Vec> &b,
                             std::vector<SmallCholesky<B>> &d)
{
  using Block = typename BlockTridiagonal<B>::Block;
  const int n = W.size();
  d.resize(n);
  // forward sweep: D_j = W_jj - L_j D_(j-1)^-1 L_j^T, b_j -= L_j D_(j-1)^-1 b_(j-1)
  if (!d[0].compute(W.diag[0])) return false;
  for (int j = 1; j < n; j++) {
    const Block S = d[j - 1].solve(Block(W.lower[j].transpose()));    // D_(j-1)^-1 L_j^T
    if (!d[j].compute(W.diag[j] - W.lower[j].lazyProduct(S))) return false;
    b[j] -= W.lower[j] * d[j - 1].solve(b[j - 1]);
  }
  // back substitution: x_j = D_j^-1 (b_j - L_(j+1)^T x_(j+1))
  d[n - 1].solve_in_place(b[n - 1]);
  for (int j = n - 2; j >= 0; j--) {
    b[j] -= W.lower[j + 1].transpose() * b[j + 1];
    d[j].solve_in_place(b[j]);
  }
  return true;
}

// One segment of a chain, for assembling W: axis p, half-length l and the
// translational / perpendicular rotational mobility coefficients.
struct ChainSegment {
  Eigen::Vector3d p;
  double l, mu_t_par, mu_t_perp, mu_r_perp;
};

// W of the ball joints joining segments 0..N-1 (joint k between segments k
// and k+1, k = 0..N-2), MODEL.md 2.5:
//   W_kk     = Mt_k + Mt_(k+1) + l_k^2 mu_r_k P_k + l_(k+1)^2 mu_r_(k+1) P_(k+1)
//   W_(k,k-1) = -Mt_k + l_k^2 mu_r_k P_k, P = 1 - pp
// (uses (M^r (l p x X)) x l p = l^2 mu_r_perp P X, exact for the spheroid
// mobility since the axial part drops out of the cross products)
inline void assemble_joint_matrix(const std::vector<ChainSegment> &seg, BlockTridiagonal<3> &W)
{
  const int nj = static_cast<int>(seg.size()) - 1;
  W.resize(nj);
  auto Mt = [](const ChainSegment &s) {
    return Eigen::Matrix3d(s.mu_t_perp * Eigen::Matrix3d::Identity() + (s.mu_t_par - s.mu_t_perp) * s.p * s.p.transpose());
  };
  auto R = [](const ChainSegment &s) {
    return Eigen::Matrix3d(s.l * s.l * s.mu_r_perp * (Eigen::Matrix3d::Identity() - s.p * s.p.transpose()));
  };
  for (int k = 0; k < nj; k++) {
    W.diag[k] = Mt(seg[k]) + Mt(seg[k + 1]) + R(seg[k]) + R(seg[k + 1]);
    if (k > 0) W.lower[k] = -Mt(seg[k]) + R(seg[k]);
  }
}

}    // namespace FiberNumerics

#endif
