// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_sparse_ldlt.h"

#include <algorithm>

namespace FiberNumerics {

/* elimination tree and the number of entries of each column of L: row k of
   L has an entry in column i when i is reached from an entry of column k of
   A by climbing the tree (each node once per row: flag) */

void SparseLDLT::analyze(const int *Ap, const int *Ai)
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

bool SparseLDLT::factor(int size, const int *Ap, const int *Ai, const double *Ax)
{
  // the pattern of the last call again (the heun predictor's first pass
  // often repeats the first solve's last): its tree and counts stand
  const bool same = size == n && !Lp.empty() && kept_p.size() == static_cast<size_t>(size) + 1 &&
      std::equal(Ap, Ap + size + 1, kept_p.begin()) && std::equal(Ai, Ai + Ap[size], kept_i.begin(), kept_i.end());
  n = size;
  if (!same) {
    analyze(Ap, Ai);
    kept_p.assign(Ap, Ap + n + 1);
    kept_i.assign(Ai, Ai + Ap[n]);
  }

  D.resize(n);
  y.assign(n, 0.0);
  pattern.resize(n);
  for (int k = 0; k < n; k++) {
    // y = A(0:k, k) scattered; the pattern of row k of L in topological order
    int top = n;
    flag[k] = k;
    count[k] = 0;
    for (int p = Ap[k]; p < Ap[k + 1]; p++) {
      int i = Ai[p];
      y[i] += Ax[p];
      int len = 0;
      for (; i < k && flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    // row k of L: solve with the columns above it; D(k) what remains
    double d = y[k];
    y[k] = 0.0;
    for (; top < n; top++) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = Lp[i] + count[i];
      for (int p = Lp[i]; p < end; p++) y[Li[p]] -= Lx[p] * yi;
      const double lki = yi / D[i];
      d -= lki * yi;
      Li[end] = k;
      Lx[end] = lki;
      count[i]++;
    }
    if (!(d > 0.0)) return false;
    D[k] = d;
  }
  return true;
}

void SparseLDLT::solve(double *x) const
{
  for (int j = 0; j < n; j++)
    for (int p = Lp[j]; p < Lp[j + 1]; p++) x[Li[p]] -= Lx[p] * x[j];
  for (int j = 0; j < n; j++) x[j] /= D[j];
  for (int j = n - 1; j >= 0; j--)
    for (int p = Lp[j]; p < Lp[j + 1]; p++) x[j] -= Lx[p] * x[Li[p]];
}

}    // namespace FiberNumerics
