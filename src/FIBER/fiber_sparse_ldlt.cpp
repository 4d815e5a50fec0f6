// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_sparse_ldlt.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace FiberNumerics {


/* elimination tree and the number of entries of each column of L: row k of
   L has an entry in column i when i is reached from an entry of column k of
   A by climbing the tree (each node once per row: flag) */

void SparseLDLT::tree(const int *Ap, const int *Ai)
{
  parent.assign(n, -1);
  count.assign(n, 0);
  flag.resize(n);
  for (int k = 0; k < n; k++) {
    flag[k] = k;
    for (int p = Ap[k]; p < Ap[k + 1]; p++)
      for (int i = Ai[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] < 0) parent[i] = k;
        count[i]++;
        flag[i] = k;
      }
  }
  Lp.resize(n + 1);
  Lp[0] = 0;
  for (int k = 0; k < n; k++) Lp[k + 1] = Lp[k] + count[k];
  Li.resize(Lp[n]);
  Lx.resize(Lp[n]);
}

/* the tail that minimises sum_{j < t} c_j (c_j + 1) / 2 (the sparse rows'
   multiply-adds) + (n - t)^3 / (6 dense_speed) (the dense block's) */

void SparseLDLT::choose_tail()
{
  t = n;
  if (dense_speed <= 0.0 || n < DENSE_MIN) return;
  double sparse = 0.0;
  for (int j = 0; j < n; j++) sparse += 0.5 * count[j] * (count[j] + 1.0);
  double best = sparse;
  for (int j = n - 1; j >= 0; j--) {
    sparse -= 0.5 * count[j] * (count[j] + 1.0);    // the rows before j sparse, from j on dense
    const double m = n - j;
    const double cost = sparse + m * m * m / (6.0 * dense_speed);
    if (cost < best && n - j >= DENSE_MIN) {
      best = cost;
      t = j;
    }
  }
}

void SparseLDLT::analyze(int size, const int *Ap, const int *Ai)
{
  // the pattern of the last call again (the heun predictor's first pass
  // often repeats the first solve's last): its tree, counts and tail stand
  const bool same = size == n && !Lp.empty() && kept_speed == dense_speed &&
      kept_p.size() == static_cast<size_t>(size) + 1 && std::equal(Ap, Ap + size + 1, kept_p.begin()) &&
      std::equal(Ai, Ai + Ap[size], kept_i.begin(), kept_i.end());
  n = size;
  if (same) return;
  tree(Ap, Ai);
  choose_tail();
  kept_p.assign(Ap, Ap + n + 1);
  kept_i.assign(Ai, Ai + Ap[n]);
  kept_speed = dense_speed;
}

bool SparseLDLT::factor(int size, const int *Ap, const int *Ai, const double *Ax)
{
  analyze(size, Ap, Ai);
  const int m = n - t;
  D.resize(n);
  y.assign(n, 0.0);
  pattern.resize(n);
  count_t.resize(t);
  if (m > 0) S22.assign(static_cast<size_t>(m) * m, 0.0);
  for (int k = 0; k < n; k++) {
    if (k == t)    // column j's entries in rows < t, the rest is L21
      for (int j = 0; j < t; j++) count_t[j] = count[j];
    // y = A(0:k, k) scattered (rows >= t of a tail row go to A22); the
    // pattern of row k of L in topological order, over the sparse columns
    const int reach = std::min(k, t);
    int top = n;
    flag[k] = k;
    count[k] = 0;
    for (int p = Ap[k]; p < Ap[k + 1]; p++) {
      int i = Ai[p];
      if (i >= t) {
        S22[static_cast<size_t>(i - t) * m + (k - t)] = Ax[p];    // (k, i) of the lower triangle, by columns
        continue;
      }
      y[i] += Ax[p];
      int len = 0;
      for (; i < reach && flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    // row k of L: solve with the columns above it (over L11 for a tail
    // row); D(k) what remains
    double d = k < t ? y[k] : 0.0;
    if (k < t) y[k] = 0.0;
    for (; top < n; top++) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = Lp[i] + (k < t ? count[i] : count_t[i]);
      for (int p = Lp[i]; p < end; p++) y[Li[p]] -= Lx[p] * yi;
      const double lki = yi / D[i];
      d -= lki * yi;
      const int at = Lp[i] + count[i];
      Li[at] = k;
      Lx[at] = lki;
      count[i]++;
    }
    if (k >= t) continue;
    if (!(d > 0.0)) return false;
    D[k] = d;
  }
  if (m == 0) return true;
  // S22 = A22 - L21 D1 L21^T (lower triangle), then its LL^T in place
  DenseMap S(S22.data(), m, m);
  for (int j = 0; j < t;) {
    const int p0 = Lp[j] + count_t[j], r = count[j] - count_t[j];
    // the columns after j with the same rows in the tail (a supernode of
    // L: consecutive columns whose patterns nest) update S22 together
    int e = j + 1;
    while (e < t && count[e] - count_t[e] == r && std::equal(&Li[p0], &Li[p0] + r, &Li[Lp[e] + count_t[e]])) e++;
    tail_update(j, e, p0, r, S);
    j = e;
  }
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(S);
  return llt.info() == Eigen::Success;
}

/* S22 -= L21 D1 L21^T of the columns j0..j1-1 of L, which have the same r
   rows in the tail (column j0's from position p0 of Li): one at a time by
   the scattered rows when the group is small; else gathered into a dense
   r x w block G, whose G D G^T (the lower triangle) a blocked product forms
   and r(r+1)/2 scattered subtractions apply, instead of w of them each */

void SparseLDLT::tail_update(int j0, int j1, int p0, int r, DenseMap &S)
{
  const int w = j1 - j0;
  if (r == 0) return;
  if (w < GROUP_MIN || r < GROUP_MIN) {
    for (int j = j0; j < j1; j++) {
      const int q0 = Lp[j] + count_t[j], q1 = Lp[j] + count[j];
      for (int p = q0; p < q1; p++) {
        const double lp = Lx[p] * D[j];
        for (int q = p; q < q1; q++) S(Li[q] - t, Li[p] - t) -= lp * Lx[q];
      }
    }
    return;
  }
  G.resize(static_cast<size_t>(r) * w);
  GD.resize(static_cast<size_t>(r) * w);
  U.resize(static_cast<size_t>(r) * r);
  DenseMap g(G.data(), r, w), gd(GD.data(), r, w), u(U.data(), r, r);
  for (int j = j0; j < j1; j++) {
    const double *l = &Lx[Lp[j] + count_t[j]];
    for (int a = 0; a < r; a++) {
      g(a, j - j0) = l[a];
      gd(a, j - j0) = l[a] * D[j];
    }
  }
  u.triangularView<Eigen::Lower>() = gd * g.transpose();
  const int *rows = &Li[p0];
  for (int a = 0; a < r; a++) {
    const int ca = rows[a] - t;
    for (int b = a; b < r; b++) S(rows[b] - t, ca) -= u(b, a);
  }
}

void SparseLDLT::solve(double *x) const
{
  // [L11 0; L21 I] forward (columns < t carry L21 too), D1, S22 = L22
  // L22^T, then back
  for (int j = 0; j < t; j++)
    for (int p = Lp[j]; p < Lp[j + 1]; p++) x[Li[p]] -= Lx[p] * x[j];
  for (int j = 0; j < t; j++) x[j] /= D[j];
  const int m = n - t;
  if (m > 0) {
    const Eigen::Map<const Eigen::MatrixXd, Eigen::Aligned16> L22(S22.data(), m, m);
    Eigen::Map<Eigen::VectorXd> x2(x + t, m);
    L22.triangularView<Eigen::Lower>().solveInPlace(x2);
    L22.triangularView<Eigen::Lower>().adjoint().solveInPlace(x2);
  }
  for (int j = t - 1; j >= 0; j--)
    for (int p = Lp[j]; p < Lp[j + 1]; p++) x[j] -= Lx[p] * x[Li[p]];
}

}    // namespace FiberNumerics
