// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_sparse_cholesky.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace FiberNumerics {

namespace {
constexpr long DENSE_PRODUCT_MIN = 2048;    // multiply-adds from which an update is Eigen's blocked product
constexpr int DENSE_PANEL_MIN = 16;         // columns from which a panel is factorised by Eigen's blocked kernels
constexpr long ALIGN = 8;                   // panels start at multiples of this many entries (64 bytes)
using Strided = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstStrided = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
}    // namespace

/* set_relpos: the position of each row of supernode s in its panel;
   link: d joins the list of s (the children of s, or the descendants that
   update s next); gather_below: x at the rows below s's panel, into xb */

void SparseCholesky::set_relpos(int s)
{
  for (int a = 0; a < Rp[s + 1] - Rp[s]; a++) relpos[Ri[Rp[s] + a]] = a;
}

void SparseCholesky::link(int d, int s)
{
  link_next[d] = link_head[s];
  link_head[s] = d;
}

const int *SparseCholesky::gather_below(int s, const double *x) const
{
  const int w = super[s + 1] - super[s], nb = Rp[s + 1] - Rp[s] - w;
  const int *R = &Ri[Rp[s]] + w;
  xb.resize(nb);
  for (int a = 0; a < nb; a++) xb[a] = x[R[a]];
  return R;
}

/* elimination tree and the number of entries below the diagonal of each
   column of L: row k of L has an entry in column i when i is reached from
   an entry of column k of A (the upper triangle) by climbing the tree */

void SparseCholesky::tree(const int *Ap, const int *Ai)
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
}

/* fundamental supernodes: column j joins the supernode of j - 1 when it is
   j - 1's parent, its only child, and column j - 1's pattern is column j's
   plus j itself (the patterns nest, so the columns are one dense panel) */

void SparseCholesky::find_supernodes()
{
  child_count.assign(n, 0);
  for (int j = 0; j < n; j++)
    if (parent[j] >= 0) child_count[parent[j]]++;
  super.clear();
  col_super.resize(n);
  for (int j = 0; j < n; j++) {
    const bool joins = j > 0 && parent[j - 1] == j && count[j - 1] == count[j] + 1 && child_count[j] == 1;
    if (!joins) super.push_back(j);
    col_super[j] = static_cast<int>(super.size()) - 1;
  }
  super.push_back(n);
  ns = static_cast<int>(super.size()) - 1;
}

/* the rows of each supernode: its columns, then the rows below them of the
   entries of A in its columns and of the rows of its child supernodes
   (the structure of L, column by column, is that of A and the children's) */

void SparseCholesky::supernode_rows()
{
  link_head.assign(ns, -1);    // the child supernodes of each, as lists
  link_next.assign(ns, -1);
  for (int s = 0; s < ns; s++) {
    const int up = parent[super[s + 1] - 1];
    if (up >= 0) link(s, col_super[up]);
  }
  Rp.assign(ns + 1, 0);
  Ri.clear();
  flag.assign(n, -1);
  for (int s = 0; s < ns; s++) {
    const int f = super[s], l = super[s + 1];
    for (int j = f; j < l; j++) {
      Ri.push_back(j);
      flag[j] = s;
    }
    const size_t below = Ri.size();
    for (int j = f; j < l; j++)
      for (int q = lower_p[j]; q < lower_p[j + 1]; q++)
        if (flag[lower_i[q]] != s) {
          flag[lower_i[q]] = s;
          Ri.push_back(lower_i[q]);
        }
    for (int c = link_head[s]; c >= 0; c = link_next[c])
      for (int a = Rp[c] + (super[c + 1] - super[c]); a < Rp[c + 1]; a++)
        if (flag[Ri[a]] != s) {
          flag[Ri[a]] = s;
          Ri.push_back(Ri[a]);
        }
    std::sort(Ri.begin() + static_cast<long>(below), Ri.end());
    Rp[s + 1] = static_cast<int>(Ri.size());
  }
  Lp.resize(ns + 1);
  Lp[0] = 0;
  for (int s = 0; s < ns; s++) {
    const long size = static_cast<long>(Rp[s + 1] - Rp[s]) * (super[s + 1] - super[s]);
    Lp[s + 1] = Lp[s] + (size + ALIGN - 1) / ALIGN * ALIGN;
  }
}

/* A by lower columns (column j: rows k >= j, ascending, with the index of
   the entry in A), and the place of every entry of A in the panels */

void SparseCholesky::place_entries(const int *Ap, const int *Ai)
{
  const int nnz = Ap[n];
  lower_p.assign(n + 1, 0);
  for (int p = 0; p < nnz; p++) lower_p[Ai[p] + 1]++;
  for (int j = 0; j < n; j++) lower_p[j + 1] += lower_p[j];
  lower_i.resize(nnz);
  lower_from.resize(nnz);
  relpos.assign(lower_p.begin(), lower_p.end() - 1);    // where the next entry of each column goes
  for (int k = 0; k < n; k++)
    for (int p = Ap[k]; p < Ap[k + 1]; p++) {
      const int q = relpos[Ai[p]]++;
      lower_i[q] = k;
      lower_from[q] = p;
    }
  supernode_rows();
  dest.resize(nnz);
  for (int s = 0; s < ns; s++) {
    const int f = super[s], nrow = Rp[s + 1] - Rp[s];
    set_relpos(s);
    for (int j = f; j < super[s + 1]; j++)
      for (int q = lower_p[j]; q < lower_p[j + 1]; q++)
        dest[lower_from[q]] = static_cast<int>(Lp[s] + static_cast<long>(j - f) * nrow + relpos[lower_i[q]]);
  }
}

void SparseCholesky::analyze(int size, const int *Ap, const int *Ai)
{
  // the pattern of the last call again (the heun predictor's first pass
  // often repeats the first solve's last): all of it stands
  const bool same = size == n && !Rp.empty() && kept_p.size() == static_cast<size_t>(size) + 1 &&
      std::equal(Ap, Ap + size + 1, kept_p.begin()) && std::equal(Ai, Ai + Ap[size], kept_i.begin(), kept_i.end());
  n = size;
  if (same) return;
  tree(Ap, Ai);
  find_supernodes();
  place_entries(Ap, Ai);
  // the size and cost of the factor of this pattern: a panel of w columns
  // and nrow rows holds w (w + 1) / 2 + (nrow - w) w entries, its column j
  // costs (nrow - j)^2 / 2 multiply-adds
  factor_nz = 0;
  factor_madds = 0.0;
  for (int s = 0; s < ns; s++) {
    const long w = super[s + 1] - super[s], nrow = Rp[s + 1] - Rp[s];
    factor_nz += w * (w + 1) / 2 + (nrow - w) * w;
    for (long j = 0; j < w; j++) factor_madds += 0.5 * static_cast<double>(nrow - j) * (nrow - j);
  }
  kept_p.assign(Ap, Ap + n + 1);
  kept_i.assign(Ai, Ai + Ap[n]);
}

/* the update of supernode s by a descendant d: the rows of d from
   next_row[d] on, L_d(rows) L_d(rows in s's columns)^T, subtracted from s's
   panel at the positions of those rows (relpos, set for s) */

void SparseCholesky::update(int s, int d)
{
  const int *Rd = &Ri[Rp[d]];
  const int nd = Rp[d + 1] - Rp[d], wd = super[d + 1] - super[d];
  const int p1 = next_row[d], l = super[s + 1];
  int p2 = p1;
  while (p2 < nd && Rd[p2] < l) p2++;
  const int m1 = p2 - p1, m2 = nd - p1;
  const double *Ld = &Lx[Lp[d]] + p1;
  C.resize(static_cast<size_t>(m2) * m1);
  if (static_cast<long>(m2) * m1 * wd < DENSE_PRODUCT_MIN) {
    std::fill(C.begin(), C.end(), 0.0);
    for (int k = 0; k < wd; k++) {
      const double *col = Ld + static_cast<long>(k) * nd;
      for (int b = 0; b < m1; b++) {
        const double lb = col[b];
        double *cb = &C[static_cast<size_t>(b) * m2];
        for (int a = b; a < m2; a++) cb[a] += col[a] * lb;
      }
    }
  } else {
    const ConstStrided L2(Ld, m2, wd, Eigen::OuterStride<>(nd));
    Eigen::Map<Eigen::MatrixXd, Eigen::Aligned16> c(C.data(), m2, m1);
    c.noalias() = L2 * L2.topRows(m1).transpose();
  }
  double *P = &Lx[Lp[s]];
  const int f = super[s], nrow = Rp[s + 1] - Rp[s];
  for (int b = 0; b < m1; b++) {
    double *pc = P + static_cast<long>(Rd[p1 + b] - f) * nrow;
    const double *cb = &C[static_cast<size_t>(b) * m2];
    for (int a = b; a < m2; a++) pc[relpos[Rd[p1 + a]]] -= cb[a];
  }
  next_row[d] = p2;
  if (p2 < nd) link(d, col_super[Rd[p2]]);
}

/* the panel of s, all updates applied: L of its diagonal block and, below
   it, B L^-T; false if a pivot is not positive */

bool SparseCholesky::factor_panel(int s)
{
  const int w = super[s + 1] - super[s], nrow = Rp[s + 1] - Rp[s];
  double *P = &Lx[Lp[s]];
  if (w < DENSE_PANEL_MIN) {    // column by column, the rows below with it
    for (int j = 0; j < w; j++) {
      double *cj = P + static_cast<long>(j) * nrow;
      if (!(cj[j] > 0.0) || !std::isfinite(cj[j])) return false;
      const double r = 1.0 / std::sqrt(cj[j]);
      for (int a = j; a < nrow; a++) cj[a] *= r;
      for (int k = j + 1; k < w; k++) {
        const double lkj = cj[k];
        double *ck = P + static_cast<long>(k) * nrow;
        for (int a = k; a < nrow; a++) ck[a] -= cj[a] * lkj;
      }
    }
    return true;
  }
  Dg.resize(static_cast<size_t>(w) * w);
  Eigen::Map<Eigen::MatrixXd, Eigen::Aligned16> D(Dg.data(), w, w);
  Strided panel(P, nrow, w, Eigen::OuterStride<>(nrow));
  D = panel.topRows(w);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(D);
  if (llt.info() != Eigen::Success || !D.diagonal().allFinite()) return false;
  panel.topRows(w).triangularView<Eigen::Lower>() = D;
  if (nrow > w) {
    auto below = panel.bottomRows(nrow - w);
    D.triangularView<Eigen::Lower>().adjoint().solveInPlace<Eigen::OnTheRight>(below);
  }
  return true;
}

bool SparseCholesky::factor_of(int size, const int *Ap, const int *Ai) const
{
  return factored && size == n && kept_p.size() == static_cast<size_t>(size) + 1 &&
      std::equal(Ap, Ap + size + 1, kept_p.begin()) && std::equal(Ai, Ai + Ap[size], kept_i.begin(), kept_i.end());
}

bool SparseCholesky::factor(int size, const int *Ap, const int *Ai, const double *Ax)
{
  factored = false;
  analyze(size, Ap, Ai);
  Lx.assign(static_cast<size_t>(Lp[ns]), 0.0);
  for (int p = 0; p < Ap[n]; p++) Lx[dest[p]] = Ax[p];
  next_row.resize(ns);
  link_head.assign(ns, -1);    // the descendants that update each supernode next
  link_next.resize(ns);
  for (int s = 0; s < ns; s++) {
    const int nrow = Rp[s + 1] - Rp[s], w = super[s + 1] - super[s];
    set_relpos(s);
    for (int d = link_head[s]; d >= 0;) {
      const int after = link_next[d];    // update() links d to the next supernode it updates
      update(s, d);
      d = after;
    }
    if (!factor_panel(s)) return false;
    if (nrow > w) {
      next_row[s] = w;
      link(s, col_super[Ri[Rp[s] + w]]);
    }
  }
  factored = true;
  return true;
}

void SparseCholesky::solve(double *x) const
{
  // the rows below each panel gathered into xb first: the same operations
  // in the same order as on x itself, on contiguous entries. Panels of
  // WIDE_PANEL columns or more (the last separators of a dense floc, which
  // hold most of L) by Eigen's triangular solve and matrix-vector products,
  // the narrow ones by the loops
  using Panel = Eigen::Map<const Eigen::MatrixXd, Eigen::Aligned16, Eigen::OuterStride<>>;
  using Vec = Eigen::Map<Eigen::VectorXd>;
  for (int s = 0; s < ns; s++) {    // L y = x
    const int f = super[s], w = super[s + 1] - f, nrow = Rp[s + 1] - Rp[s], nb = nrow - w;
    const double *P = &Lx[Lp[s]];
    const int *R = gather_below(s, x);
    double *xs = x + f;
    if (w >= WIDE_PANEL) {
      const Panel L(P, nrow, w, Eigen::OuterStride<>(nrow));
      Vec v(xs, w), b(xb.data(), nb);
      L.topRows(w).triangularView<Eigen::Lower>().solveInPlace(v);
      b.noalias() -= L.bottomRows(nb) * v;
    } else {
      for (int j = 0; j < w; j++) {
        const double *cj = P + static_cast<long>(j) * nrow;
        const double xj = xs[j] /= cj[j];
        for (int a = j + 1; a < w; a++) xs[a] -= cj[a] * xj;
        const double *bj = cj + w;
        for (int a = 0; a < nb; a++) xb[a] -= bj[a] * xj;
      }
    }
    for (int a = 0; a < nb; a++) x[R[a]] = xb[a];
  }
  for (int s = ns - 1; s >= 0; s--) {    // L^T x = y
    const int f = super[s], w = super[s + 1] - f, nrow = Rp[s + 1] - Rp[s], nb = nrow - w;
    const double *P = &Lx[Lp[s]];
    const int *R = gather_below(s, x);
    double *xs = x + f;
    if (w >= WIDE_PANEL) {
      const Panel L(P, nrow, w, Eigen::OuterStride<>(nrow));
      Vec v(xs, w), b(xb.data(), nb);
      v.noalias() -= L.bottomRows(nb).transpose() * b;
      L.topRows(w).triangularView<Eigen::Lower>().transpose().solveInPlace(v);
    } else {
      for (int j = w - 1; j >= 0; j--) {
        const double *cj = P + static_cast<long>(j) * nrow;
        double v = xs[j];
        for (int a = j + 1; a < w; a++) v -= cj[a] * xs[a];
        const double *bj = cj + w;
        for (int a = 0; a < nb; a++) v -= bj[a] * xb[a];
        xs[j] = v / cj[j];
      }
    }
  }
}

double SparseCholesky::identity_row_cost(int k) const
{
  // from column j of a panel of w columns and nrow rows on, the columns
  // hold sum_{i=j}^{w-1} (nrow - i) entries; then the parent's panel
  int s = col_super[k], j = k - super[s] + 1;
  double cost = 0.0;
  while (true) {
    const int w = super[s + 1] - super[s], nrow = Rp[s + 1] - Rp[s];
    const double m = w - j;
    if (m > 0) cost += m * (nrow - j) - 0.5 * m * (m - 1);
    if (nrow == w) return cost;
    const int parent = Ri[Rp[s] + w];
    s = col_super[parent];
    j = parent - super[s];
  }
}

void SparseCholesky::make_identity_row(int k)
{
  // A = [A11 a12 A13; . a22 a23'; . . A33] with L = [L11; l12' l22; L31 l32
  // L33]: with row k the identity, L'(k, :) = e_k', the rows before keep
  // their factor (L11, L31), and L33' L33'^T = A33 - L31 L31^T = L33 L33^T +
  // l32 l32^T, a rank-one update of the columns after k by the old l32
  if (wk.size() != static_cast<size_t>(n)) wk.assign(n, 0.0);
  const int sk = col_super[k], fk = super[sk], nk = Rp[sk + 1] - Rp[sk];
  // row k of L before column k: in the supernodes whose rows hold k (and
  // k's own diagonal block), now zero
  for (int s = 0; s < sk; s++) {
    const int w = super[s + 1] - super[s], nrow = Rp[s + 1] - Rp[s];
    const int *R = &Ri[Rp[s]];
    const int *at = std::lower_bound(R + w, R + nrow, k);
    if (at == R + nrow || *at != k) continue;
    const long a = at - R;
    for (int j = 0; j < w; j++) Lx[Lp[s] + static_cast<long>(j) * nrow + a] = 0.0;
  }
  const int kk = k - fk;
  double *ck = &Lx[Lp[sk]] + static_cast<long>(kk) * nk;
  for (int j = 0; j < kk; j++) Lx[Lp[sk] + static_cast<long>(j) * nk + kk] = 0.0;
  // l32 into the update vector, column k the identity's
  const int *Rk = &Ri[Rp[sk]];
  for (int a = kk + 1; a < nk; a++) {
    wk[Rk[a]] = ck[a];
    ck[a] = 0.0;
  }
  ck[kk] = 1.0;
  if (kk + 1 >= nk) return;
  // the update along the path: the rest of k's supernode, then from each
  // supernode to the one of its first row below the diagonal block (the
  // parent column); the rotation of column j by its entry of wk (the
  // standard rank-one Cholesky update), which leaves wk(j) zero
  // Each panel works on its rows of wk gathered into xb (contiguous, as
  // its columns are), scattered back before the parent's
  int s = sk, j = kk + 1;
  while (true) {
    const int w = super[s + 1] - super[s], nrow = Rp[s + 1] - Rp[s];
    const int *R = &Ri[Rp[s]];
    double *P = &Lx[Lp[s]];
    xb.resize(nrow);
    for (int a = j; a < nrow; a++) xb[a] = wk[R[a]];
    double *x = xb.data();
    for (; j < w; j++) {
      const double xj = x[j];
      if (xj == 0.0) continue;
      double *cj = P + static_cast<long>(j) * nrow;
      const double d = cj[j], r = std::sqrt(d * d + xj * xj), c = r / d, sn = xj / d, ci = 1.0 / c;
      cj[j] = r;
      for (int a = j + 1; a < nrow; a++) {
        const double l = (cj[a] + sn * x[a]) * ci;
        x[a] = c * x[a] - sn * l;
        cj[a] = l;
      }
    }
    for (int a = w; a < nrow; a++) wk[R[a]] = x[a];
    for (int a = 0; a < w; a++) wk[super[s] + a] = 0.0;    // consumed
    if (nrow == w) break;
    const int parent = R[w];
    s = col_super[parent];
    j = parent - super[s];
  }
}

}    // namespace FiberNumerics
