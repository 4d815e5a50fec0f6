// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_cluster.h"

#include "fiber_chain.h"
#include "fiber_conjugate_gradients.h"
#include "fiber_hinge.h"
#include "fiber_segment_velocity.h"
#include "fiber_sparse_cholesky.h"

#include <Eigen/Cholesky>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

namespace FiberNumerics {

double set_hinge(ClusterJoint &J, const Eigen::Quaterniond &qa, const Eigen::Quaterniond &qb,
                 const Eigen::Quaterniond &rest, double kb, double kt, bool implicit, double dt)
{
  // MODEL.md 4.3: Y = R_b diag(kb, kb, kt) psi; rigid (infinite) constants put
  // everything in the multiplier (C = 0, Y^n = 0), as in ChainSolver
  const Eigen::Vector3d psi = hinge_deviation(qa.conjugate() * qb, rest);
  const double kbf = std::isinf(kb) ? 0.0 : kb, ktf = std::isinf(kt) ? 0.0 : kt;
  J.Y = hinge_torque(qb, psi, kbf, ktf);
  J.implicit = implicit;
  J.C.setZero();
  if (implicit) {
    // (dt K)^-1 = cb (1 - pp) + ct pp with the body axis p = R_b e3
    const Eigen::Vector3d p = qb * Eigen::Vector3d::UnitZ();
    const double cb = 1.0 / (kb * dt), ct = 1.0 / (kt * dt);
    J.C = (ct - cb) * p * p.transpose();
    J.C.diagonal().array() += cb;
  }
  return psi.norm();
}

namespace {
using Sparse = Eigen::SparseMatrix<double>;
using MatMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using VecMap = Eigen::Map<Eigen::VectorXd>;
}    // namespace

// the Schur complement of a large cluster: its rows put in a fill-reducing
// order first (AMD on the contacts, from which contacts share a fiber or an
// unjointed body: the pattern of S is known before its values; the order of
// the last solve is kept while that pattern is unchanged), then S over all
// candidate rows assembled once per solve straight into an upper triangle
// by positions; every pass factorises all of it, the inactive rows as
// identity rows, so that the factor's pattern and analysis stay from pass to
// pass and from solve to solve while the contacts do
struct ClusterSolver::SchurWork {
  struct Entry {                  // one contribution to S at positions i <= j
    int i, j;
    double v;
  };
  std::vector<Entry> t;           // in the order of assembly
  int nr = 0;
  std::vector<int> rank;          // position of each row in the fill-reducing order
  std::vector<int> Pp, Pi;        // upper triangle by position, columns sorted
  std::vector<double> Px;
  std::vector<int> start, at, by_row, by_column;    // workspace of assemble (at: of set_order too)
  std::vector<int> dest;                            // entry of Px of each contribution, in the order added
  std::vector<unsigned long long> kept_ij;          // the positions of the last assembly, in that order
  std::vector<int> signature, assembled_signature;  // of the pattern (order_schur): now, at the last assembly
  std::vector<int> ordered_signature;                // that of the last set_order (rank and friction_diag are its)
  static unsigned long long pack(const Entry &e)
  {
    return static_cast<unsigned long long>(static_cast<unsigned>(e.i)) << 32 | static_cast<unsigned>(e.j);
  }
  std::vector<char> active;           // by position: an active row
  std::vector<double> Ax;             // S over all rows, inactive ones as identity rows (pattern Pp, Pi)
  SparseCholesky chol;
  long long key = 0;                  // the cluster (0: none, the factor is not reused)
  unsigned long long used = 0;        // the call that last used it
  // iterations of the last two calls (solves) on the kept factor, 0 for a
  // direct solve, and the call of the last
  int cg_last = 0, cg_before = 0;
  unsigned long long cg_call = 0;
  std::vector<char> factor_active;    // by position: the rows active in the kept factor
  unsigned long long factor_call = 0; // the call whose S the kept factor is of (its later passes may update it)
  bool factor_regularised = false;    // its friction rows carry the regularisation
  int failures = 0, skip = 0;         // failed tries in a row; passes left before the next try
  ConjugateGradientWork cg;
  // by position: the solution of the last sparse solve, where the
  // iterations on the kept factor start (the same pattern: the same rows)
  std::vector<double> x_last;
  // the final solutions of the two calls before the last one's, and the
  // order (set_order) that each of the three is in
  std::vector<double> x_prev1, x_prev2;
  // by position: the normal force of the contact records that the
  // multiplier of each implicit normal row (the change of that force over
  // the step) is relative to, in this call and in those of the three
  // solutions (0 on friction rows)
  std::vector<double> base_now, base_last, base_prev1, base_prev2;
  unsigned long long x_last_call = 0;
  int order_stamp = 0, x_stamp[3] = {-1, -1, -1};
  template <class V> void keep_solution(const V &x, unsigned long long call)
  {
    if (call != x_last_call) {
      x_prev2.swap(x_prev1);
      x_prev1.swap(x_last);
      base_prev2.swap(base_prev1);
      base_prev1.swap(base_last);
      x_stamp[2] = x_stamp[1];
      x_stamp[1] = x_stamp[0];
      x_last_call = call;
    }
    x_last.assign(x.begin(), x.end());
    base_last = base_now;
    x_stamp[0] = order_stamp;
  }
  // the start of a call's first iterations, T_k ~ T_k-1 + (T_k-2 - T_k-3)
  // for T = lam + base (an implicit normal row's force at the end of the
  // step, which moves smoothly where the records' force it is relative to
  // jumps from one force evaluation to the next): exact where the
  // solutions move linearly from call to call, and where they alternate as
  // heun's two solves do (the second one a full step ahead of the first,
  // the next step's first O(dt^2) beside it)
  bool extrapolates(int n, unsigned long long call) const
  {
    return call != x_last_call && static_cast<int>(x_prev2.size()) == n && static_cast<int>(x_prev1.size()) == n &&
        x_stamp[0] == order_stamp && x_stamp[1] == order_stamp && x_stamp[2] == order_stamp;
  }
  void forget_factor()
  {
    chol.forget();
    cg_last = cg_before = failures = skip = 0;
    x_last.clear();
    x_prev1.clear();
    x_prev2.clear();
    base_last.clear();
    base_prev1.clear();
    base_prev2.clear();
    x_stamp[0] = x_stamp[1] = x_stamp[2] = -1;
  }
  std::vector<char> friction_row, friction_diag;    // by row, by position: a friction row (regularised)
  std::vector<int> row_start;                        // rows of each contact
  std::vector<int> group_start, group_contacts, mark;    // contacts of each fiber (or unjointed body)
  Sparse contact_pattern;                            // lower triangle of the contact graph
  std::vector<int> pattern_outer, pattern_inner;          // set_order: the contact graph of this solve
  std::vector<int> kept_outer, kept_inner, kept_order;    // the last ordering and its pattern
  void set_order(int nc, const std::vector<int> &contact_groups);
  void add(int r, int q, double v)    // field by field: an Entry built whole on the stack and copied stalls the store
  {
    Entry &e = t.emplace_back();
    e.i = std::min(rank[r], rank[q]);
    e.j = std::max(rank[r], rank[q]);
    e.v = v;
  }
  void assemble();
  void active_times(const double *x, double *out) const;    // S_AA x
};

void ClusterSolver::SchurWork::set_order(int nc, const std::vector<int> &contact_groups)
{
  // contact c touches groups contact_groups[2c], [2c + 1] (a fiber, or an
  // unjointed body; the same twice when both sides are in one): two contacts
  // couple in S when they share a group (through the body's mobility or the
  // fiber's joints). The lower triangle of that graph, columns sorted
  int ng = 0;
  for (const int g : contact_groups) ng = std::max(ng, g + 1);
  group_start.assign(ng + 1, 0);
  for (int c = 0; c < nc; c++) {
    if (contact_groups[2 * c] < 0) continue;
    group_start[contact_groups[2 * c] + 1]++;
    if (contact_groups[2 * c + 1] != contact_groups[2 * c]) group_start[contact_groups[2 * c + 1] + 1]++;
  }
  for (int g = 0; g < ng; g++) group_start[g + 1] += group_start[g];
  group_contacts.resize(group_start[ng]);
  at.assign(group_start.begin(), group_start.end() - 1);
  for (int c = 0; c < nc; c++) {    // each group's contacts ascending
    if (contact_groups[2 * c] < 0) continue;
    group_contacts[at[contact_groups[2 * c]]++] = c;
    if (contact_groups[2 * c + 1] != contact_groups[2 * c]) group_contacts[at[contact_groups[2 * c + 1]]++] = c;
  }
  std::vector<int> &outer = pattern_outer, &inner = pattern_inner;
  outer.assign(nc + 1, 0);
  inner.clear();
  mark.assign(nc, -1);
  for (int c = 0; c < nc; c++) {
    const size_t from = inner.size();
    for (int side = 0; side < 2 && contact_groups[2 * c] >= 0; side++) {
      const int g = contact_groups[2 * c + side];
      if (side == 1 && g == contact_groups[2 * c]) break;
      for (int k = group_start[g + 1] - 1; k >= group_start[g] && group_contacts[k] >= c; k--)
        if (mark[group_contacts[k]] != c) {
          mark[group_contacts[k]] = c;
          inner.push_back(group_contacts[k]);
        }
    }
    std::sort(inner.begin() + from, inner.end());
    outer[c + 1] = static_cast<int>(inner.size());
  }
  if (outer != kept_outer || inner != kept_inner) {
    kept_outer = outer;
    kept_inner = inner;
    contact_pattern.resize(nc, nc);
    contact_pattern.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), contact_pattern.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), contact_pattern.innerIndexPtr());
    std::fill(contact_pattern.valuePtr(), contact_pattern.valuePtr() + inner.size(), 1.0);
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
    Eigen::AMDOrdering<int> amd;
    amd(contact_pattern, pinv);    // on the pattern of C + C^T; contact pinv(k) is k-th
    kept_order.assign(pinv.indices().data(), pinv.indices().data() + nc);
  }
  // the rows of each contact together, in that order
  rank.resize(nr);
  for (int k = 0, pos = 0; k < nc; k++) {
    const int c = kept_order[k];
    for (int r = row_start[c]; r < row_start[c + 1]; r++) rank[r] = pos++;
  }
  friction_diag.resize(nr);
  for (int r = 0; r < nr; r++) friction_diag[rank[r]] = friction_row[r];
}

void ClusterSolver::SchurWork::assemble()
{
  // the same positions in the same order as last time (the contacts and
  // their rows unchanged, as in most solves of a settled floc): each
  // contribution straight to its entry, summed in the order added as below
  const int nt = static_cast<int>(t.size());
  bool same = nt == static_cast<int>(kept_ij.size()) && nr + 1 == static_cast<int>(Pp.size());
  for (int k = 0; same && k < nt; k++) same = kept_ij[k] == pack(t[k]);
  if (same) {
    std::fill(Px.begin(), Px.end(), 0.0);
    for (int k = 0; k < nt; k++) Px[dest[k]] += t[k].v;
    return;
  }
  // the contributions sorted by column and, within it, by row (two stable
  // counting sorts: by row, then by column), repeated entries summed in the
  // order they were added
  start.assign(nr + 1, 0);
  for (const Entry &e : t) start[e.i + 1]++;
  for (int k = 0; k < nr; k++) start[k + 1] += start[k];
  by_row.resize(nt);
  at.assign(start.begin(), start.end() - 1);
  for (int k = 0; k < nt; k++) by_row[at[t[k].i]++] = k;
  start.assign(nr + 1, 0);
  for (const Entry &e : t) start[e.j + 1]++;
  for (int k = 0; k < nr; k++) start[k + 1] += start[k];
  by_column.resize(nt);
  at.assign(start.begin(), start.end() - 1);
  for (const int k : by_row) by_column[at[t[k].j]++] = k;
  Pp.assign(nr + 1, 0);
  Pi.clear();
  Px.clear();
  dest.resize(nt);
  kept_ij.resize(nt);
  for (int j = 0; j < nr; j++) {
    for (int q = start[j]; q < start[j + 1]; q++) {
      const Entry &e = t[by_column[q]];
      if (static_cast<int>(Pi.size()) > Pp[j] && Pi.back() == e.i) {
        Px.back() += e.v;
      } else {
        Pi.push_back(e.i);
        Px.push_back(e.v);
      }
      dest[by_column[q]] = static_cast<int>(Px.size()) - 1;
    }
    Pp[j + 1] = static_cast<int>(Pi.size());
  }
  for (int k = 0; k < nt; k++) kept_ij[k] = pack(t[k]);
}

void ClusterSolver::SchurWork::active_times(const double *x, double *out) const
{
  const int na = chol.size();
  for (int k = 0; k < na; k++) out[k] = 0.0;
  for (int k = 0; k < na; k++)
    for (int p = Pp[k]; p < Pp[k + 1]; p++) {
      const int i = Pi[p];
      out[i] += Ax[p] * x[k];
      if (i != k) out[k] += Ax[p] * x[i];
    }
}

// the joint rows of one fiber (joints between consecutive bodies), W_K = J_K
// M J_K^T + C_K and its block-tridiagonal factor
struct ClusterSolver::Chain {
  std::vector<int> joint;    // ClusterJoint of each joint, in order
  int first = 0, nbody = 0;
  int B = 3;                 // block size: 3, or 6 with implicit hinges
  int n = 0, off = 0;        // rows, and their offset in the joint vectors
  std::vector<LinkPieces> pieces;
  std::vector<Eigen::Matrix3d> C;
  std::vector<Block<3>> d3, l3;
  std::vector<Block<6>> d6, l6;
  std::vector<TridiagonalFactor<3>> f3;
  std::vector<TridiagonalFactor<6>> f6;
  template <int BB> void assemble(std::vector<Block<BB>> &d, std::vector<Block<BB>> &l, std::vector<TridiagonalFactor<BB>> &f)
  {
    const int nj = nbody - 1;
    d.resize(nj);
    l.resize(nj);
    if (static_cast<int>(f.size()) < nj) f.resize(nj);
    assemble_chain_matrix<BB>(nbody, pieces.data(), C.data(), d.data(), l.data());
  }
  void assemble()    // W_K, ready for factor
  {
    if (B == 6) assemble<6>(d6, l6, f6);
    else assemble<3>(d3, l3, f3);
  }
  bool factor()
  {
    if (B == 6) return factor_block_tridiagonal<6>(nbody - 1, d6.data(), l6.data(), f6.data());
    return factor_block_tridiagonal<3>(nbody - 1, d3.data(), l3.data(), f3.data());
  }
  static bool factor4(Chain *const *c)    // four assembled chains of one length and block size
  {
    const int nj = c[0]->nbody - 1;
    if (c[0]->B == 6) {
      const Block<6> *d[4] = {c[0]->d6.data(), c[1]->d6.data(), c[2]->d6.data(), c[3]->d6.data()};
      const Block<6> *l[4] = {c[0]->l6.data(), c[1]->l6.data(), c[2]->l6.data(), c[3]->l6.data()};
      TridiagonalFactor<6> *f[4] = {c[0]->f6.data(), c[1]->f6.data(), c[2]->f6.data(), c[3]->f6.data()};
      return factor_block_tridiagonal4<6>(nj, d, l, f);
    }
    const Block<3> *d[4] = {c[0]->d3.data(), c[1]->d3.data(), c[2]->d3.data(), c[3]->d3.data()};
    const Block<3> *l[4] = {c[0]->l3.data(), c[1]->l3.data(), c[2]->l3.data(), c[3]->l3.data()};
    TridiagonalFactor<3> *f[4] = {c[0]->f3.data(), c[1]->f3.data(), c[2]->f3.data(), c[3]->f3.data()};
    return factor_block_tridiagonal4<3>(nj, d, l, f);
  }
  void solve(double *x) const
  {
    if (B == 6) solve_block_tridiagonal<6>(nbody - 1, f6.data(), x);
    else solve_block_tridiagonal<3>(nbody - 1, f3.data(), x);
  }
  void forward(double *x, int j0) const
  {
    if (B == 6) forward_block_tridiagonal<6>(nbody - 1, f6.data(), x, j0);
    else forward_block_tridiagonal<3>(nbody - 1, f3.data(), x, j0);
  }
  static void solve4(const Chain *const *c, double *const *x)    // four chains of one length and block size
  {
    const int nj = c[0]->nbody - 1;
    if (c[0]->B == 6) {
      const TridiagonalFactor<6> *f[4] = {c[0]->f6.data(), c[1]->f6.data(), c[2]->f6.data(), c[3]->f6.data()};
      solve_block_tridiagonal4<6>(nj, f, x);
    } else {
      const TridiagonalFactor<3> *f[4] = {c[0]->f3.data(), c[1]->f3.data(), c[2]->f3.data(), c[3]->f3.data()};
      solve_block_tridiagonal4<3>(nj, f, x);
    }
  }
  void forward4(double *const *x, int j0) const    // four at once, each zero before block j0
  {
    if (B == 6) forward_block_tridiagonal4<6>(nbody - 1, f6.data(), x, j0);
    else forward_block_tridiagonal4<3>(nbody - 1, f3.data(), x, j0);
  }
  // u^T D^-1 v_k of forward sweeps (u zero before block j0), w: workspace of n
  void weighted_dots(const double *u, int j0, const double *const *v, int m, double *out, double *w) const
  {
    if (B == 6) FiberNumerics::weighted_dots<6>(nbody - 1, f6.data(), u, j0, v, m, out, w);
    else FiberNumerics::weighted_dots<3>(nbody - 1, f3.data(), u, j0, v, m, out, w);
  }
};

ClusterSolver::ClusterSolver() : schur(new SchurWork), schurs(1, schur) {}

ClusterSolver::~ClusterSolver()
{
  for (Chain *c : chains) delete c;
  for (SchurWork *w : schurs) delete w;
}

// the workspaces of clusters not solved since the last call (merged, split
// or gone: a cluster's key is its smallest tag) go, the others stay with
// their factors. Called before each round of solves (VelocitySolve::solve):
// a cluster that reappears later starts afresh on whichever rank solves it
void ClusterSolver::drop_idle()
{
  size_t keep = 1;
  for (size_t k = 1; k < schurs.size(); k++) {
    if (schurs[k]->used <= idle_since) {
      delete schurs[k];
      continue;
    }
    schurs[keep++] = schurs[k];
  }
  schurs.resize(keep);
  idle_since = calls;
}

// no kept factor is reused after this; the idle workspaces go as in drop_idle
void ClusterSolver::forget_factors()
{
  drop_idle();
  for (SchurWork *w : schurs) w->forget_factor();
}

// the workspace of a large cluster named key: its own, so that its order,
// assembly positions, factor analysis and factor stay while other large
// clusters are solved in between (several clusters of a floc, each step).
// Every large cluster has one, however many a rank solves: which factors
// are kept does not depend on how the clusters fall on the ranks. Else the
// shared one
void ClusterSolver::select_schur(long long key)
{
  calls++;
  schur = schurs[0];
  if (key > 0 && static_cast<int>(rows.size()) > schur_dense_max) {
    SchurWork *pick = nullptr;
    for (size_t k = 1; k < schurs.size() && !pick; k++)
      if (schurs[k]->key == key) pick = schurs[k];
    if (!pick) pick = schurs.emplace_back(new SchurWork);
    if (pick->key != key) {
      pick->key = key;
      pick->forget_factor();
    }
    schur = pick;
  }
  schur->used = calls;
}

/* ----------------------------------------------------------------------
   helpers: a contact row has two sides, a (sign -1, lever r_a) and b
   (sign +1, lever r_b); G of a side is sign (d, r x d)
------------------------------------------------------------------------- */

double ClusterSolver::row_times(int r, const std::vector<Vec6> &W) const
{
  const Row &R = rows[r];
  return R.d.dot(W[R.b].head<3>()) + R.tb.dot(W[R.b].tail<3>()) - R.d.dot(W[R.a].head<3>()) - R.ta.dot(W[R.a].tail<3>());
}

void ClusterSolver::add_row_force(int r, double l, std::vector<Vec6> &G) const
{
  const Row &R = rows[r];
  G[R.b].head<3>() += l * R.d;
  G[R.b].tail<3>() += l * R.tb;
  G[R.a].head<3>() -= l * R.d;
  G[R.a].tail<3>() -= l * R.ta;
}

void ClusterSolver::chain_rows(int K, const std::vector<Vec6> &W, double *out) const
{
  const Chain &c = *chains[K];
  for (int k = 0; k + 1 < c.nbody; k++) {
    const ClusterBody &a = *body[c.first + k], &b = *body[c.first + k + 1];
    if (c.B == 6)
      Eigen::Map<BlockVec<6>>(out + 6 * k) = joint_rows<6>(a.p, a.l, W[c.first + k], b.p, b.l, W[c.first + k + 1]);
    else
      Eigen::Map<BlockVec<3>>(out + 3 * k) = joint_rows<3>(a.p, a.l, W[c.first + k], b.p, b.l, W[c.first + k + 1]);
  }
}

void ClusterSolver::joint_rhs(int K, const std::vector<Vec6> &W, double *out) const
{
  chain_rows(K, W, out);
  const int off = chains[K]->off;
  for (int i = 0; i < chains[K]->n; i++) out[i] = rhsJ[off + i] - out[i];
}

void ClusterSolver::add_chain_forces(int K, const double *lambda, std::vector<Vec6> &G) const
{
  const Chain &c = *chains[K];
  for (int k = 0; k + 1 < c.nbody; k++) {
    const ClusterBody &a = *body[c.first + k], &b = *body[c.first + k + 1];
    if (c.B == 6) add_joint_forces<6>(a.p, a.l, G[c.first + k], b.p, b.l, G[c.first + k + 1], lambda + 6 * k);
    else add_joint_forces<3>(a.p, a.l, G[c.first + k], b.p, b.l, G[c.first + k + 1], lambda + 3 * k);
  }
}

void ClusterSolver::mobility_times(const std::vector<Vec6> &G, std::vector<Vec6> &out) const
{
  const int nb = static_cast<int>(body.size());
  out.resize(nb);
  for (int s = 0; s < nb; s++) {
    const ClusterBody &B = *body[s];
    out[s].head<3>() = axial_tensor_apply(B.p, B.m.mu_t_par, B.m.mu_t_perp, G[s].head<3>());
    out[s].tail<3>() = axial_tensor_apply(B.p, B.m.mu_r_par, B.m.mu_r_perp, G[s].tail<3>());
  }
}

template <class Select, class One, class Four>
bool ClusterSolver::by_fours(const Select &select, const One &one, const Four &four) const
{
  int pending[4], np = 0;
  const auto flush_singles = [&]() {
    for (int q = 0; q < np; q++)
      if (!one(pending[q])) return false;
    np = 0;
    return true;
  };
  for (int K = 0; K < nchains; K++) {
    if (!select(K)) continue;
    const Chain &c = *chains[K];
    if (np > 0 && (chains[pending[0]]->B != c.B || chains[pending[0]]->nbody != c.nbody) && !flush_singles())
      return false;
    pending[np++] = K;
    if (np < 4) continue;
    if (!four(pending)) return false;
    np = 0;
  }
  return flush_singles();
}

/* x_K = W_K^-1 r_K for the chains with select(K): prepare(K, x) writes r_K
   into x (the chain's rows of a vector at its offset), finish(K, x) reads
   the solution; four chains of one length and block size are solved at
   once (solve_block_tridiagonal4), the others one by one */

template <class Select, class Prepare, class Finish>
void ClusterSolver::solve_chains(double *x, const Select &select, const Prepare &prepare, const Finish &finish) const
{
  const auto one = [&](int K) {
    double *xk = x + chains[K]->off;
    prepare(K, xk);
    chains[K]->solve(xk);
    finish(K, xk);
    return true;
  };
  const auto four = [&](const int *K) {
    const Chain *group[4];
    double *xs[4];
    for (int q = 0; q < 4; q++) {
      group[q] = chains[K[q]];
      xs[q] = x + group[q]->off;
      prepare(K[q], xs[q]);
    }
    Chain::solve4(group, xs);
    for (int q = 0; q < 4; q++) finish(K[q], xs[q]);
    return true;
  };
  by_fours(select, one, four);
}

/* ----------------------------------------------------------------------
   1. free velocities (MODEL.md 2.4); explicit hinge torques are known
   torques (+Y on a, -Y on b)
------------------------------------------------------------------------- */

bool ClusterSolver::set_bodies(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                               const std::vector<ClusterJoint> &joints)
{
  const int nb = static_cast<int>(bodies.size());
  body.resize(nb);
  V0.resize(nb);
  g_hinge.assign(nb, Vec6::Zero());
  for (const ClusterJoint &J : joints) {
    if (J.b != J.a + 1 || J.a < 0 || J.b >= nb) return false;    // joints form chains of consecutive bodies
    if (!J.implicit) {
      g_hinge[J.a].tail<3>() += J.Y;
      g_hinge[J.b].tail<3>() -= J.Y;
    }
  }
  for (int s = 0; s < nb; s++) {
    const ClusterBody &B = bodies[s];
    body[s] = &B;
    Eigen::Vector3d v, w;
    segment_velocity(flow, B.m, B.x, B.p, B.F, B.T, v, w);
    V0[s] << v, w;
  }
  return true;
}

/* ----------------------------------------------------------------------
   2. the chains (runs of consecutive jointed bodies), their factors and
   their right-hand sides: joint image velocity, C Y^n of implicit hinges
------------------------------------------------------------------------- */

bool ClusterSolver::factor_chains(const std::vector<ClusterBody> &bodies, const std::vector<ClusterJoint> &joints)
{
  const int nb = static_cast<int>(bodies.size()), nj = static_cast<int>(joints.size());
  joint_after.assign(nb, -1);
  for (int k = 0; k < nj; k++) {
    if (joint_after[joints[k].a] >= 0) return false;    // two joints on one + end
    joint_after[joints[k].a] = k;
  }
  body_chain.assign(nb, -1);
  nchains = 0;
  int rows_total = 0;
  for (int s = 0; s < nb; s++) {
    if (joint_after[s] < 0 || (s > 0 && joint_after[s - 1] >= 0)) continue;    // not the head of a chain
    if (nchains == static_cast<int>(chains.size())) chains.push_back(new Chain);
    Chain &K = *chains[nchains];
    K.joint.clear();
    K.first = s;
    K.B = joints[joint_after[s]].implicit ? 6 : 3;
    int e = s;
    while (joint_after[e] >= 0) {
      if ((joints[joint_after[e]].implicit ? 6 : 3) != K.B) return false;    // one hinge mode per fiber
      K.joint.push_back(joint_after[e]);
      e++;
    }
    K.nbody = e - s + 1;
    K.n = K.B * (K.nbody - 1);
    K.off = rows_total;
    rows_total += K.n;
    K.pieces.resize(K.nbody);
    K.C.resize(K.nbody - 1);
    for (int i = 0; i < K.nbody; i++) {
      const ClusterBody &b = bodies[s + i];
      K.pieces[i].set(b.p, b.l, b.m);
      body_chain[s + i] = nchains;
      if (i + 1 < K.nbody) K.C[i] = joints[K.joint[i]].C;
    }
    K.assemble();
    nchains++;
  }
  // the factors, four chains of one length and block size at once
  const bool factored = by_fours(
      [](int) { return true; }, [this](int K) { return chains[K]->factor(); },
      [this](const int *K) {
        Chain *group[4] = {chains[K[0]], chains[K[1]], chains[K[2]], chains[K[3]]};
        return Chain::factor4(group);
      });
  if (!factored) return false;
  rhsJ.assign(rows_total, 0.0);
  zJ.resize(rows_total);
  lamJ.resize(rows_total);
  for (int K = 0; K < nchains; K++) {
    const Chain &c = *chains[K];
    for (int k = 0; k + 1 < c.nbody; k++) {
      const ClusterJoint &J = joints[c.joint[k]];
      double *r = &rhsJ[c.off + c.B * k];
      for (int i = 0; i < 3; i++) r[i] = J.image_velocity[i];
      if (c.B == 6) Eigen::Map<Eigen::Vector3d>(r + 3) = J.C * J.Y;    // omega_a - omega_b + C Y = C Y^n (7.2)
    }
  }
  return true;
}

/* ----------------------------------------------------------------------
   3. contact rows, all candidates: the implicit normal n (compliance c)
   and the friction tangents t1, t2
------------------------------------------------------------------------- */

void ClusterSolver::set_rows(const std::vector<ClusterContact> &contacts)
{
  const int nc = static_cast<int>(contacts.size());
  tangents.resize(nc);
  rows.clear();
  contact_normal.assign(nc, -1);
  contact_friction.assign(nc, -1);
  for (int c = 0; c < nc; c++) {
    const ClusterContact &C = contacts[c];
    const Eigen::Vector3d t1 = C.n.unitOrthogonal();
    tangents[c].col(0) = t1;
    tangents[c].col(1) = C.n.cross(t1);
    if (C.compliance > 0.0) {
      contact_normal[c] = static_cast<int>(rows.size());
      rows.push_back({c, true, C.n, C.compliance, -C.n.dot(C.image_velocity), false});
    }
    if (C.mu_s > 0.0) {
      contact_friction[c] = static_cast<int>(rows.size());
      for (int t = 0; t < 2; t++)
        rows.push_back({c, false, tangents[c].col(t), 0.0, -tangents[c].col(t).dot(C.image_velocity), false});
    }
  }
  // each row's torque arms and the velocities M G^T of its sides, used by
  // every product of the solve
  const int nr = static_cast<int>(rows.size());
  row_u.resize(2 * static_cast<size_t>(nr));
  for (int r = 0; r < nr; r++) {
    Row &R = rows[r];
    const ClusterContact &C = contacts[R.contact];
    R.a = C.a;
    R.b = C.b;
    R.ta = C.ra.cross(R.d);
    R.tb = C.rb.cross(R.d);
    for (int side = 0; side < 2; side++) {
      const ClusterBody &B = *body[side ? C.b : C.a];
      const double sign = side ? 1.0 : -1.0;
      Vec6 &u = row_u[2 * static_cast<size_t>(r) + side];
      u.head<3>() = sign * axial_tensor_apply(B.p, B.m.mu_t_par, B.m.mu_t_perp, R.d);
      u.tail<3>() = sign * axial_tensor_apply(B.p, B.m.mu_r_par, B.m.mu_r_perp, side ? R.tb : R.ta);
    }
  }
}

/* ----------------------------------------------------------------------
   4. couplings of contact rows to the chains of their bodies: B(:, r) =
   J_K (u_a + u_b) with the body velocities u of the row's sides on K, and
   Yt = L_K^-1 B(:, r) (W_K = L D L^T), swept forward from the first joint it
   touches
------------------------------------------------------------------------- */

void ClusterSolver::set_couplings(const std::vector<ClusterContact> &contacts)
{
  const int nr = static_cast<int>(rows.size());
  couplings.clear();
  // never shrunk: the lists keep their memory from one cluster to the next
  // (a step solves clusters of many sizes)
  if (static_cast<int>(chain_couplings.size()) < nchains) chain_couplings.resize(nchains);
  for (int K = 0; K < nchains; K++) chain_couplings[K].clear();
  field.assign(body.size(), Vec6::Zero());
  size_t used = 0;
  // J_K u for a velocity u of body s alone: the joints before and after s
  auto add_body_rows = [this](const Chain &c, int s, const Vec6 &u, double *y) {
    const int k = s - c.first;
    const Vec6 zero = Vec6::Zero();
    for (const int j : {k - 1, k}) {
      if (j < 0 || j + 1 >= c.nbody) continue;
      const ClusterBody &pa = *body[c.first + j], &pb = *body[c.first + j + 1];
      const Vec6 &ua = j == k ? u : zero, &ub = j == k ? zero : u;
      if (c.B == 6) Eigen::Map<BlockVec<6>>(y + 6 * j) += joint_rows<6>(pa.p, pa.l, ua, pb.p, pb.l, ub);
      else Eigen::Map<BlockVec<3>>(y + 3 * j) += joint_rows<3>(pa.p, pa.l, ua, pb.p, pb.l, ub);
    }
  };
  for (int r = 0; r < nr; r++) {
    const ClusterContact &C = contacts[rows[r].contact];
    for (int side = 0; side < 2; side++) {
      const int s = side ? C.b : C.a, K = body_chain[s];
      if (K < 0) continue;
      if (side == 1 && body_chain[C.a] == K) continue;    // both sides on one fiber: done with side a
      const Chain &c = *chains[K];
      const size_t at = used;
      used += c.n;
      if (pool.size() < used) pool.resize(2 * used);
      double *y = &pool[at];
      std::fill(y, y + c.n, 0.0);
      add_body_rows(c, s, row_velocity(r, side == 1), y);
      int lo = s - c.first;
      if (side == 0 && body_chain[C.b] == K) {    // the other side on the same fiber
        add_body_rows(c, C.b, row_velocity(r, true), y);
        lo = std::min(lo, C.b - c.first);
      }
      chain_couplings[K].push_back(static_cast<int>(couplings.size()));
      couplings.push_back({K, r, at, std::max(lo - 1, 0)});
    }
  }
  // Yt = L_K^-1 B_K(:, r): a chain's couplings four at a time, in the order
  // of the joint they start at (a group sweeps from its first one's: the
  // others are zero there, and stay so, exactly)
  for (int K = 0; K < nchains; K++) {
    const Chain &c = *chains[K];
    sweep_order = chain_couplings[K];
    const int m = static_cast<int>(sweep_order.size());
    for (int i = 1; i < m; i++) {    // insertion sort: a dozen couplings, no buffer
      const int u = sweep_order[i];
      int j = i;
      for (; j > 0 && couplings[sweep_order[j - 1]].from > couplings[u].from; j--) sweep_order[j] = sweep_order[j - 1];
      sweep_order[j] = u;
    }
    int k = 0;
    for (; k + 4 <= m; k += 4) {
      double *x[4];
      for (int q = 0; q < 4; q++) x[q] = &pool[couplings[sweep_order[k + q]].pool];
      c.forward4(x, couplings[sweep_order[k]].from);
    }
    for (; k < m; k++) c.forward(&pool[couplings[sweep_order[k]].pool], couplings[sweep_order[k]].from);
  }
}

/* ----------------------------------------------------------------------
   5. Schur complement over all candidate contact rows:
   S = J_c M J_c^T + C_c - sum_K Yt^T D_K^-1 Yt; dense for moderate clusters,
   triplets (and a sparse factorisation per pass) for flocs
------------------------------------------------------------------------- */

/* the sparse path's order first: S's pattern follows from the contacts'
   fibers (and their rows), so it is known before S; true if it is the
   pattern of the last assembly of this workspace */

bool ClusterSolver::order_schur(const std::vector<ClusterContact> &contacts)
{
  const int nr = static_cast<int>(rows.size());
  auto &SW = *schur;
  {
    const int nc = static_cast<int>(contacts.size());
    SW.nr = nr;
    SW.friction_row.resize(nr);
    SW.row_start.assign(nc + 1, 0);
    for (int r = 0; r < nr; r++) {    // rows are in the order of their contacts (set_rows)
      SW.friction_row[r] = !rows[r].normal;
      SW.row_start[rows[r].contact + 1]++;
    }
    for (int c = 0; c < nc; c++) SW.row_start[c + 1] += SW.row_start[c];
    // a fiber is its chain, an unjointed body its own group; a contact
    // without rows in none (group -1 is dropped by set_order)
    const int nchain = nchains;
    auto group = [&](int s) { return body_chain[s] >= 0 ? body_chain[s] : nchain + s; };
    contact_group.resize(2 * nc);
    for (int c = 0; c < nc; c++) {
      const bool has_rows = SW.row_start[c + 1] > SW.row_start[c];
      contact_group[2 * c] = has_rows ? group(contacts[c].a) : -1;
      contact_group[2 * c + 1] = has_rows ? group(contacts[c].b) : -1;
    }
    // the pattern's signature: which groups each contact joins, its rows
    // (their number says which rows a contact has: normal, friction, both)
    SW.signature.assign({nr, static_cast<int>(body.size()), nchains});
    SW.signature.insert(SW.signature.end(), contact_group.begin(), contact_group.end());
    SW.signature.insert(SW.signature.end(), SW.row_start.begin(), SW.row_start.end());
    // the order is a function of the signature alone: the same signature as
    // at the last ordering leaves it (and the rows' positions) as it is
    if (SW.signature != SW.ordered_signature) {
      SW.set_order(nc, contact_group);
      SW.ordered_signature = SW.signature;
      SW.order_stamp++;    // the positions of the rows change
    }
  }
  return SW.signature == SW.assembled_signature;
}

void ClusterSolver::build_schur(const std::vector<ClusterContact> &contacts)
{
  const int nr = static_cast<int>(rows.size());
  const bool sparse_S = nr > schur_dense_max;
  auto &SW = *schur;
  schur_built = true;
  SW.t.clear();
  if (!sparse_S) S.assign(static_cast<size_t>(nr) * nr, 0.0);
  auto add = [&](int r, int q, double v) {    // lower triangle r >= q
    if (r < q) std::swap(r, q);
    if (sparse_S) SW.add(r, q, v);
    else S[static_cast<size_t>(r) * nr + q] += v;
  };
  // direct mobility: rows sharing a body (each pair once), found through the
  // rows of each body (body_rows[body_row_start[s] ..], ascending)
  const int nb = static_cast<int>(body.size());
  body_row_start.assign(nb + 1, 0);
  for (int r = 0; r < nr; r++) {
    const ClusterContact &C = contacts[rows[r].contact];
    body_row_start[C.a + 1]++;
    if (C.b != C.a) body_row_start[C.b + 1]++;
  }
  for (int s = 0; s < nb; s++) body_row_start[s + 1] += body_row_start[s];
  body_rows.resize(body_row_start[nb]);
  row_seen.assign(nr, -1);
  {
    std::vector<int> &fill = body_row_fill;
    fill.assign(body_row_start.begin(), body_row_start.end() - 1);
    for (int r = 0; r < nr; r++) {
      const ClusterContact &C = contacts[rows[r].contact];
      body_rows[fill[C.a]++] = r;
      if (C.b != C.a) body_rows[fill[C.b]++] = r;
    }
  }
  for (int r = 0; r < nr; r++) {
    const ClusterContact &Cr = contacts[rows[r].contact];
    const Vec6 &ua = row_velocity(r, false), &ub = row_velocity(r, true);
    field[Cr.a] += ua;
    field[Cr.b] += ub;
    for (const int s : {Cr.a, Cr.b})
      for (int k = body_row_start[s]; k < body_row_start[s + 1]; k++) {
        const int q = body_rows[k];
        if (q > r) break;
        if (row_seen[q] == r) continue;    // shares both bodies with r: once
        row_seen[q] = r;
        add(r, q, row_times(q, field));
      }
    field[Cr.a].setZero();
    field[Cr.b].setZero();
    if (rows[r].compliance > 0.0) add(r, r, rows[r].compliance);
  }
  // through the joints of each chain: a chain's couplings are in the order
  // of their rows, one per row (set_couplings), so those with rows up to
  // that of the i-th are the first i + 1
  for (int K = 0; K < nchains; K++) {
    const Chain &c = *chains[K];
    if (static_cast<int>(dot_w.size()) < c.n) dot_w.resize(c.n);
    const std::vector<int> &list = chain_couplings[K];
    const int m = static_cast<int>(list.size());
    dot_v.resize(m);
    dot_out.resize(m);
    for (int k = 0; k < m; k++) dot_v[k] = &pool[couplings[list[k]].pool];
    for (int i = 0; i < m; i++) {
      const Coupling &P = couplings[list[i]];
      c.weighted_dots(&pool[P.pool], P.from, dot_v.data(), i + 1, dot_out.data(), dot_w.data());
      for (int k = 0; k <= i; k++) add(P.row, couplings[list[k]].row, -dot_out[k]);
    }
  }
  if (sparse_S) {
    SW.assemble();
    SW.assembled_signature = SW.signature;
  }
}

/* known forces: explicit hinges, kinetic forces of sliding contacts, and
   the removal of the normal force of separated implicit contacts */

void ClusterSolver::known_forces(const std::vector<ClusterContact> &contacts)
{
  g = g_hinge;
  for (int c = 0; c < static_cast<int>(contacts.size()); c++) {
    const ClusterContact &C = contacts[c];
    Eigen::Vector3d fb = Eigen::Vector3d::Zero();
    if (!stick[c]) fb += slip_force[c];
    if (C.compliance > 0.0 && !pressed[c]) fb -= C.fn * C.n;
    if (fb.isZero(0.0)) continue;
    g[C.a].head<3>() -= fb;
    g[C.a].tail<3>() -= C.ra.cross(fb);
    g[C.b].head<3>() += fb;
    g[C.b].tail<3>() += C.rb.cross(fb);
  }
}

/* S_AA lam_A = b_A over the active rows (regularised friction rows, with
   two refinement steps); false if S_AA is not positive definite */

bool ClusterSolver::solve_active(int na)
{
  const int nr = static_cast<int>(rows.size());
  const bool dense = nr <= schur_dense_max;
  // dense: the active rows alone; sparse: all candidate rows in the order of
  // S, so that the pattern (and with it the factor's analysis) stays while
  // the contacts do, an inactive row an identity row (unit diagonal, zero
  // couplings, zero right-hand side), which leaves the active rows' factor as
  // it is and its lambda exactly 0
  const int n = dense ? na : nr;
  auto &SW = *schur;
  if (!dense) SW.active.assign(nr, 0);
  b_active.assign(n, 0.0);
  reg_active.assign(n, 0.0);
  lambda_active.resize(n);
  work.resize(n);
  for (int r = 0; r < nr; r++) {
    if (active_index[r] < 0) continue;
    if (!dense) {
      active_index[r] = SW.rank[r];
      SW.active[SW.rank[r]] = 1;
    }
    b_active[active_index[r]] = b_contact[r];
  }
  const VecMap b(b_active.data(), n), reg(reg_active.data(), n);
  VecMap x(lambda_active.data(), n), res(work.data(), n);
  if (dense) {
    S_active.resize(static_cast<size_t>(na) * na);
    S_factor.resize(static_cast<size_t>(na) * na);
    MatMap A(S_active.data(), na, na);
    for (int i = 0; i < nr; i++) {
      if (active_index[i] < 0) continue;
      for (int j = 0; j <= i; j++)
        if (active_index[j] >= 0) A(active_index[i], active_index[j]) = S[static_cast<size_t>(i) * nr + j];
      if (!rows[i].normal) reg_active[active_index[i]] = REGULARISE * S[static_cast<size_t>(i) * nr + i];
    }
    A.diagonal() += reg;
    MatMap F(S_factor.data(), na, na);
    F = A;
    dense_active = na;
    Eigen::LLT<Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>, Eigen::Lower> llt(F);
    if (llt.info() != Eigen::Success) return false;
    x = b;
    llt.solveInPlace(x);
    for (int it = 0; it < 2; it++) {    // remove the bias of the regularisation
      res.noalias() = b - A.selfadjointView<Eigen::Lower>() * x;
      res += reg.cwiseProduct(x);
      llt.solveInPlace(res);
      x += res;
    }
    return true;
  }
  // not built yet (the passes may iterate on the kept factor): try that
  // first, else build S now
  sparse_solved = true;    // on a kept factor or a new one (a failure ends the solve)
  const bool tried = !schur_built;
  if (!schur_built) {
    if (solve_on_kept_factor(n)) return true;
    set_couplings(*contacts_now);
    build_schur(*contacts_now);
  }
  // S over all rows, the inactive ones as identity rows
  SW.Ax.resize(SW.Px.size());
  for (int k = 0; k < nr; k++) {
    const bool on = SW.active[k];
    for (int p = SW.Pp[k]; p < SW.Pp[k + 1]; p++) {
      const int i = SW.Pi[p];
      SW.Ax[p] = on && SW.active[i] ? SW.Px[p] : 0.0;
    }
    if (!on) SW.Ax[SW.Pp[k + 1] - 1] = 1.0;    // the diagonal: the last entry of each column
  }
  // rows that depend on others: the friction rows regularised on the
  // diagonal, so that they share the force
  const auto regularise = [&]() {
    for (int k = 0; k < nr; k++) {
      const int d = SW.Pp[k + 1] - 1;
      if (SW.active[k] && SW.friction_diag[k]) {
        reg_active[k] = REGULARISE * SW.Px[d];
        SW.Ax[d] += reg_active[k];
      }
    }
  };
  bool independent;
  if (released_on_factor()) {
    // a later pass of this solve: the factor is of this S with more rows
    // active; those released since are made identity rows on it (exact,
    // and far cheaper than factorising again). Pivots only grow by that,
    // so independent rows stay independent
    for (int k = 0; k < nr; k++)
      if (SW.factor_active[k] && !SW.active[k]) SW.chol.make_identity_row(k);
    independent = !SW.factor_regularised;
    if (!independent) regularise();
  } else {
    if (!tried && solve_on_kept_factor(n)) return true;
    // S_AA itself first: where no active row's pivot falls below PIVOT_MIN
    // of its diagonal (no contact row depends on the others), its factor
    // solves the rows to round-off, better than the regularised one would
    // after its refinement ((REGULARISE / pivot ratio)^3), in one solve
    // instead of three and two products with S
    factorisations++;    // tried or done: the work is spent either way
    independent = SW.chol.factor(nr, SW.Pp.data(), SW.Pi.data(), SW.Ax.data());
    for (int k = 0; k < nr && independent; k++) {
      const double l = SW.chol.diagonal(k);
      independent = !SW.active[k] || l * l >= PIVOT_MIN * SW.Ax[SW.Pp[k + 1] - 1];
    }
    if (!independent) {    // (nearly) dependent rows: redundant sticking contacts
      regularise();
      factorisations++;
      if (!SW.chol.factor(nr, SW.Pp.data(), SW.Pi.data(), SW.Ax.data())) return false;
    }
    SW.factor_call = calls;
    SW.factor_regularised = !independent;
  }
  SW.cg_last = SW.cg_before = 0;
  SW.factor_active = SW.active;
  x = b;
  SW.chol.solve(x.data());
  for (int it = 0; !independent && it < 2; it++) {    // remove the bias of the regularisation
    SW.active_times(x.data(), res.data());
    res = b - res + reg.cwiseProduct(x);
    SW.chol.solve(res.data());
    x += res;
  }
  SW.keep_solution(lambda_active, calls);
  return true;
}

/* the factor is of this solve's S (an earlier pass factorised it), every
   row active now was active in it, and making the released ones identity
   rows costs less than a factorisation: each costs the entries of L on
   its path in the elimination tree, at the speed of an iteration's
   scattered loops */

bool ClusterSolver::released_on_factor() const
{
  const auto &SW = *schur;
  const int n = static_cast<int>(rows.size());
  if (SW.factor_call != calls) return false;    // S is built once per call: then the factor is of its pattern
  const double factorisation = SW.chol.factor_multiply_adds() / reuse_break_even;
  double cost = 0.0;
  for (int k = 0; k < n; k++) {
    if (SW.active[k] && !SW.factor_active[k]) return false;
    if (SW.factor_active[k] && !SW.active[k] && (cost += SW.chol.identity_row_cost(k)) >= factorisation) return false;
  }
  return true;
}

/* the sparse pass on the factor kept from an earlier pass of this cluster
   (the same pattern of S): conjugate gradients on the active rows, S_AA
   itself (no regularisation), preconditioned by that factor restricted to
   them; its iterations limited to what a factorisation and building S
   cost, and not
   tried when the last two solves on this factor both took more than half
   of that (the factor has aged: factorise again), when more rows changed activity
   since the factor than half of that, or for a while after failed tries;
   false: factorise */

int ClusterSolver::kept_factor_limit() const
{
  const auto &SW = *schur;
  const int n = static_cast<int>(rows.size());
  if (reuse_tolerance <= 0.0 || SW.key <= 0 || !SW.chol.factor_of(n, SW.Pp.data(), SW.Pi.data())) return -1;
  const double iteration = 2.0 * SW.chol.factor_nonzeros() + 2.0 * SW.Pp[n] + 10.0 * n;
  const double factorisation = SW.chol.factor_multiply_adds() / reuse_break_even;
  // below MIN_ITERATIONS it rarely pays: the helices' floc at mu_s 5 (its
  // contacts sliding, so S moves more per step), limit ~3, failed in 197 of
  // 207 tries, and a solve near the break-even saves nothing
  if (factorisation < MIN_ITERATIONS * iteration) return -1;
  // a solve that only iterates also saves building S: one weighted dot
  // along its fiber's joint rows per contribution of the joint terms (the
  // contributions of the last assembly of this pattern)
  const double rows_per_chain = nchains > 0 ? static_cast<double>(zJ.size()) / nchains : 0.0;
  const double build = 2.0 * rows_per_chain * static_cast<double>(SW.kept_ij.size());
  const int limit = static_cast<int>((factorisation + build) / iteration);
  // the factor has aged when the last two solves on it both took more than
  // half the limit: one slow solve alone is not age (in a floc with a
  // contact whose point jumps between the ends of a near-parallel overlap
  // from one force evaluation to the next, every solve after a force
  // evaluation is slow, and the next one, on the same records, fast)
  return 2 * std::min(SW.cg_last, SW.cg_before) > limit ? -1 : limit;
}

bool ClusterSolver::solve_on_kept_factor(int n)
{
  auto &SW = *schur;
  const int limit = kept_factor_limit();
  if (limit < 0) return false;
  if (SW.skip > 0) {    // the last tries failed: back off, 1, 2, 4 ... 1024 passes
    SW.skip--;
    return false;
  }
  // each row active now and not in the factor (or the reverse) is a change
  // of rank one that the iterations must make up, one iteration or so each
  // (a floc whose contacts slide and stick again from pass to pass): more
  // such rows than the limit cannot pay
  int changed = 0;
  for (int k = 0; k < n; k++) changed += SW.active[k] != SW.factor_active[k];
  if (changed > limit / 2) return false;
  const auto times = [&](const double *u, double *out) {
    if (!schur_built) {    // S itself, through the bodies
      schur_times_through_bodies(u, out);
      return;
    }
    SW.active_times(u, out);    // S with the inactive rows as identity rows, plus the regularisation
    for (int k = 0; k < n; k++) out[k] -= reg_active[k] * u[k];
  };
  const auto precondition = [&](double *u) {
    SW.chol.solve(u);
    for (int k = 0; k < n; k++)
      if (!SW.active[k]) u[k] = 0.0;
  };
  // from the last solution of this cluster (the last pass, or the other
  // solve of the heun step: S and b have moved by a step or less), its
  // rows released since at 0; it saves about one iteration in three on a
  // settled floc (bench/README.md, part 1d). A call's first pass starts
  // from the last three calls' solutions extrapolated where they are in
  // this order: a quarter of the iterations fewer again on that floc. Both
  // carry an implicit normal row's end-of-step force over, not its change
  // relative to the last records' force (SchurWork::extrapolates)
  const bool start = static_cast<int>(SW.x_last.size()) == n;
  const std::vector<double> &b0 = SW.base_now, &b1 = SW.base_last, &b2 = SW.base_prev1, &b3 = SW.base_prev2;
  if (start && extrapolate_start && SW.extrapolates(n, calls))
    for (int k = 0; k < n; k++)
      lambda_active[k] = SW.active[k] ? (SW.x_last[k] + b1[k]) + ((SW.x_prev1[k] + b2[k]) - (SW.x_prev2[k] + b3[k])) - b0[k] : 0.0;
  else if (start)
    for (int k = 0; k < n; k++) lambda_active[k] = SW.active[k] ? (SW.x_last[k] + b1[k]) - b0[k] : 0.0;
  const int it = conjugate_gradients(n, times, precondition, b_active.data(), lambda_active.data(), reuse_tolerance,
                                     limit, SW.cg, start);
  if (it < 0) {
    SW.skip = 1 << std::min(SW.failures++, 10);
    return false;
  }
  SW.failures = 0;
  cg_iterations += it;
  if (SW.cg_call != calls) {    // a later pass of the same call replaces its count
    SW.cg_before = SW.cg_last;
    SW.cg_call = calls;
  }
  SW.cg_last = it;
  SW.keep_solution(lambda_active, calls);
  return true;
}

/* S x over the active rows by positions, the inactive ones as identity
   rows, without S: the rows' forces on the bodies u = M J_c^T x, the joints
   that they load, y_K = W_K^-1 J_K u, and the rows of what moves,
   J_c (u - M J_K^T y_K) + C_c x (S = J_c M J_c^T + C_c - B^T W_jj^-1 B,
   B = J_j M J_c^T) */

void ClusterSolver::schur_times_through_bodies(const double *x, double *out) const
{
  const auto &SW = *schur;
  const int nr = static_cast<int>(rows.size()), nb = static_cast<int>(body.size());
  free_g.assign(nb, Vec6::Zero());
  for (int r = 0; r < nr; r++)
    if (SW.active[SW.rank[r]]) add_row_force(r, x[SW.rank[r]], free_g);
  mobility_times(free_g, free_u);
  std::fill(free_g.begin(), free_g.end(), Vec6::Zero());
  free_y.resize(zJ.size());
  solve_chains(
      free_y.data(), [this](int K) { return chain_has_rows[K] != 0; },
      [&](int K, double *y) { chain_rows(K, free_u, y); }, [&](int K, const double *y) { add_chain_forces(K, y, free_g); });
  mobility_times(free_g, free_w);
  for (int s = 0; s < nb; s++) free_u[s] -= free_w[s];
  for (int r = 0; r < nr; r++) {
    const int k = SW.rank[r];
    out[k] = SW.active[k] ? row_times(r, free_u) + rows[r].compliance * x[k] : x[k];
  }
}

/* ----------------------------------------------------------------------
   6. one active-set pass: solve with the current stick/pressed sets, then
   release implicit normals that would pull apart and sticking contacts
   outside the Coulomb disc (never back within a step)
------------------------------------------------------------------------- */

bool ClusterSolver::active_set_pass(const std::vector<ClusterContact> &contacts, ClusterResult &out, bool &changed)
{
  const int nc = static_cast<int>(contacts.size()), nr = static_cast<int>(rows.size());
  const int nb = static_cast<int>(body.size());
  if (known_changed) {
    known_forces(contacts);
    g_known = g;
    mobility_times(g, Vk);
    for (int s = 0; s < nb; s++) Vk[s] += V0[s];
    // joints alone: z_K = W_K^-1 (rhs_K - J_K Vk); their velocities M J^T z
    gen.assign(nb, Vec6::Zero());
    solve_chains(
        zJ.data(), [](int) { return true; },
        [&](int K, double *z) { joint_rhs(K, Vk, z); },
        [&](int K, const double *z) { add_chain_forces(K, z, gen); });
    mobility_times(gen, V);
    for (int s = 0; s < nb; s++) V[s] += Vk[s];
    // contacts: b_r = rhs_r - J_r Vk - B(:, r)^T z = rhs_r - J_r (Vk + M J^T z)
    b_contact.resize(nr);
    for (int r = 0; r < nr; r++) b_contact[r] = rows[r].rhs - row_times(r, V);
    known_changed = false;
  } else {
    g = g_known;    // Vk, zJ and b_contact are the last pass's
  }
  int na = 0;
  active_index.assign(nr, -1);
  for (int r = 0; r < nr; r++) {
    Row &R = rows[r];
    R.active = R.normal ? pressed[R.contact] : stick[R.contact];
    if (R.active) active_index[r] = na++;
  }
  lambda_contact.assign(nr, 0.0);
  if (na > 0) {
    if (!solve_active(na)) {
      out.ok = false;
      V = Vk;
      return false;
    }
    for (int r = 0; r < nr; r++)
      if (active_index[r] >= 0) lambda_contact[r] = lambda_active[active_index[r]];
  }
  changed = false;
  for (int c = 0; c < nc; c++)
    if (contact_normal[c] >= 0 && pressed[c]) {
      dfn[c] = lambda_contact[contact_normal[c]];
      if (contacts[c].fn + dfn[c] < 0.0) {
        pressed[c] = 0;
        changed = true;
        known_changed = true;    // its normal force is now a known force
      }
    }
  for (int c = 0; c < nc; c++) {
    if (contact_friction[c] < 0 || !stick[c]) continue;
    const ClusterContact &C = contacts[c];
    const int r = contact_friction[c];
    const Eigen::Vector3d f = tangents[c].col(0) * lambda_contact[r] + tangents[c].col(1) * lambda_contact[r + 1];
    out.contacts[c].f = f;
    const double fnow = C.compliance > 0.0 ? (pressed[c] ? C.fn + dfn[c] : 0.0) : C.fn;
    if (f.norm() > C.mu_s * fnow) {
      stick[c] = 0;
      changed = true;
      // kinetic force: along the stick force (which opposed the sliding it
      // prevented), at the kinetic bound; mu_k = 0 (the paper) drops it
      slip_force[c] = C.mu_k * std::max(fnow, 0.0) * f.normalized();
      if (!slip_force[c].isZero(0.0)) known_changed = true;
    }
  }
  return true;
}

/* the constraint forces of the last pass's contact forces: the joints again
   with them, lam_K = W_K^-1 (rhs_K - J_K (Vk + M gc)), which is z_K - W_K^-1
   B_K lam_c; the generalised forces and the velocities. Only the pass that
   ends the solve needs them (the Coulomb and release tests read the
   contact forces alone), so a pass that changes the active set skips them */

void ClusterSolver::constraint_forces()
{
  const int nb = static_cast<int>(body.size()), nr = static_cast<int>(rows.size());
  gen.assign(nb, Vec6::Zero());
  for (int r = 0; r < nr; r++)
    if (rows[r].active) add_row_force(r, lambda_contact[r], gen);
  mobility_times(gen, V);
  for (int s = 0; s < nb; s++) V[s] += Vk[s];
  for (int K = 0; K < nchains; K++) {
    if (chain_has_rows[K]) continue;
    const Chain &c = *chains[K];
    double *l = &lamJ[c.off];
    std::copy(&zJ[c.off], &zJ[c.off] + c.n, l);
    add_chain_forces(K, l, gen);
  }
  solve_chains(
      lamJ.data(), [this](int K) { return chain_has_rows[K] != 0; },
      [&](int K, double *l) { joint_rhs(K, V, l); },
      [&](int K, const double *l) { add_chain_forces(K, l, gen); });
  // generalised constraint forces and the velocities
  for (int s = 0; s < nb; s++) g[s] += gen[s];
  mobility_times(gen, V);
  for (int s = 0; s < nb; s++) V[s] += Vk[s];
}

/* largest violation of the solved rows (joints, hinges, active contact
   rows) by the final velocities: a diagnostic, once per solve */

double ClusterSolver::residual()
{
  double res = 0.0;
  for (int K = 0; K < nchains; K++) {
    const Chain &c = *chains[K];
    work.resize(c.n);
    chain_rows(K, V, work.data());
    for (int k = 0; k + 1 < c.nbody; k++) {
      double *w = &work[c.B * k];
      const double *l = &lamJ[c.off + c.B * k];
      if (c.B == 6) Eigen::Map<Eigen::Vector3d>(w + 3) += c.C[k] * Eigen::Map<const Eigen::Vector3d>(l + 3);
    }
    for (int i = 0; i < c.n; i++) res = std::max(res, std::fabs(work[i] - rhsJ[c.off + i]));
  }
  for (int r = 0; r < static_cast<int>(rows.size()); r++)
    if (rows[r].active)
      res = std::max(res, std::fabs(row_times(r, V) + rows[r].compliance * lambda_contact[r] - rows[r].rhs));
  return res;
}

/* ----------------------------------------------------------------------
   7. constraint forces on the bodies (J^T lambda plus the known forces) and
   the state of every contact
------------------------------------------------------------------------- */

void ClusterSolver::finish(const std::vector<ClusterContact> &contacts, ClusterResult &out)
{
  if (out.ok) out.residual = residual();
  out.schur_builds = schur_built ? 1 : 0;
  out.factorisations = factorisations;
  out.cg_iterations = cg_iterations;
  const int nb = static_cast<int>(body.size()), nc = static_cast<int>(contacts.size());
  out.Fc.resize(nb);
  out.Tc.resize(nb);
  for (int s = 0; s < nb; s++) {
    out.Fc[s] = g[s].head<3>();
    out.Tc[s] = g[s].tail<3>();
  }
  for (int c = 0; c < nc; c++) {
    const ClusterContact &C = contacts[c];
    ContactState &st = out.contacts[c];
    st.stick = stick[c] != 0;
    if (!stick[c]) st.f = slip_force[c];
    st.separated = C.compliance > 0.0 && !pressed[c];
    st.dfn = C.compliance > 0.0 ? (pressed[c] ? dfn[c] : -C.fn) : 0.0;
    const Eigen::Vector3d u = (V[C.b].head<3>() + V[C.b].tail<3>().cross(C.rb) + C.image_velocity) -
        (V[C.a].head<3>() + V[C.a].tail<3>().cross(C.ra));
    st.hdot = C.n.dot(u);
    st.slip = u - st.hdot * C.n;
  }
}

void ClusterSolver::solve(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                          const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                          ClusterResult &out, const ContactState *start, long long key)
{
  const int nc = static_cast<int>(contacts.size());
  out.contacts.assign(nc, {false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.0, false});
  out.ok = true;
  out.residual = 0.0;
  out.iterations = 0;
  out.factorisations = out.cg_iterations = 0;
  out.contact_rows = 0;
  out.factor_entries = out.factor_multiply_adds = 0.0;
  factorisations = cg_iterations = dense_active = 0;
  sparse_solved = false;
  if (!set_bodies(flow, bodies, joints) || !factor_chains(bodies, joints)) {
    out.ok = false;
    return;
  }
  stick.resize(nc);
  pressed.resize(nc);
  slip_force.assign(nc, Eigen::Vector3d::Zero());    // known kinetic forces on b
  dfn.assign(nc, 0.0);
  for (int c = 0; c < nc; c++) {
    const ClusterContact &C = contacts[c];
    stick[c] = C.mu_s > 0.0;    // mu_s = 0: no friction row at all
    pressed[c] = C.compliance > 0.0;
    if (!start) continue;
    pressed[c] = pressed[c] && !start[c].separated;
    if (stick[c] && !start[c].stick) {
      stick[c] = 0;
      const double fnow = C.compliance > 0.0 ? (pressed[c] ? C.fn : 0.0) : C.fn;
      if (start[c].f.squaredNorm() > 0.0) slip_force[c] = C.mu_k * fnow * start[c].f.normalized();
    }
  }
  set_rows(contacts);
  select_schur(key);
  contacts_now = &contacts;
  chain_has_rows.assign(nchains, 0);
  for (const Row &R : rows)
    for (const int s : {contacts[R.contact].a, contacts[R.contact].b})
      if (body_chain[s] >= 0) chain_has_rows[body_chain[s]] = 1;
  // S is built now unless the passes may iterate on a kept factor of the
  // same pattern: then the first pass that factorises builds it
  schur_built = false;
  const bool same_pattern = static_cast<int>(rows.size()) > schur_dense_max && order_schur(contacts);
  if (static_cast<int>(rows.size()) > schur_dense_max) {    // the records' normal forces, by position
    std::vector<double> &base = schur->base_now;
    base.assign(rows.size(), 0.0);
    if (carry_normal_force)
      for (int r = 0; r < static_cast<int>(rows.size()); r++)
        if (rows[r].normal) base[schur->rank[r]] = contacts[rows[r].contact].fn;
  }
  if (!same_pattern || kept_factor_limit() < 0 || schur->skip > 0) {
    set_couplings(contacts);
    build_schur(contacts);
  }
  known_changed = true;
  for (int pass = 0; pass <= 2 * nc; pass++) {
    out.iterations = pass + 1;
    bool changed = false;
    if (!active_set_pass(contacts, out, changed)) break;
    if (!changed || pass == 2 * nc) constraint_forces();
    if (!changed) break;
  }
  finish(contacts, out);
  const int nr = static_cast<int>(rows.size());
  out.contact_rows = nr;
  if (sparse_solved) {
    out.factor_entries = static_cast<double>(schur->chol.factor_nonzeros());
    out.factor_multiply_adds = schur->chol.factor_multiply_adds();
  } else {    // a full lower triangle; its column j costs (n - j)^2 / 2, as SparseCholesky counts
    const double n = dense_active;
    out.factor_entries = 0.5 * n * (n + 1.0);
    out.factor_multiply_adds = n * (n + 1.0) * (2.0 * n + 1.0) / 12.0;
  }
}

void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out)
{
  ClusterSolver solver;
  solver.solve(flow, bodies, joints, contacts, out);
}

}    // namespace FiberNumerics
