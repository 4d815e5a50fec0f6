// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_velocity_solve.h"

#include "fiber_hinge.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

namespace FiberNumerics {

namespace {
double seconds()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}    // namespace

void VelocitySolve::begin(int layout_id, int keep_size)
{
  layout = layout_id;
  bodies.clear();
  joints.clear();
  contacts.clear();
  chain_first.clear();
  chain_keep.clear();
  chain_of_body.clear();
  if (static_cast<int>(keep_ok.size()) < keep_size) {
    keep_ok.resize(keep_size, 0);
    keep_f3.resize(keep_size);
    keep_l3.resize(keep_size);
    keep_f6.resize(keep_size);
    keep_l6.resize(keep_size);
    keep_q.resize(keep_size);
  }
}

int VelocitySolve::add_chain(int n, int keep_slot)
{
  const int first = static_cast<int>(bodies.size());
  const int c = static_cast<int>(chain_first.size());
  chain_first.push_back(first);
  chain_keep.push_back(keep_slot);
  bodies.resize(first + n);
  joints.resize(first + n);
  chain_of_body.resize(first + n, c);
  return first;
}

int VelocitySolve::find(int c)
{
  while (chain_parent[c] != c) c = chain_parent[c] = chain_parent[chain_parent[c]];
  return c;
}

/* chains linked by contacts (union-find); cluster_of_chain = the first
   chain of its cluster, -1 for chains solved alone */

void VelocitySolve::find_clusters()
{
  const int nch = chain_count();
  chain_parent.resize(nch);
  for (int c = 0; c < nch; c++) chain_parent[c] = c;
  for (const ClusterContact &C : contacts) {
    const int a = find(chain_of_body[C.a]), b = find(chain_of_body[C.b]);
    if (a != b) chain_parent[std::max(a, b)] = std::min(a, b);
  }
  cluster_of_chain.assign(nch, -1);
  for (const ClusterContact &C : contacts) {
    cluster_of_chain[chain_of_body[C.a]] = 0;
    cluster_of_chain[chain_of_body[C.b]] = 0;
  }
  for (int c = 0; c < nch; c++)
    if (cluster_of_chain[c] >= 0) cluster_of_chain[c] = find(c);
}

/* one chain alone (MODEL.md 2.5, 7.2): full solve into its keep slot, or the
   heun predictor's refinement of the kept factor */

bool VelocitySolve::solve_chain(const AmbientFlow &flow, int c, Stage stage)
{
  const int first = chain_first[c], n = chain_length(c);
  const int slot = chain_keep[c];
  ChainKeep keep;
  if (slot >= 0) keep = {&keep_f3[slot], &keep_l3[slot], &keep_f6[slot], &keep_l6[slot], &keep_q[slot]};
  ChainDiagnostics d;
  const bool reuse = stage == Stage::Predictor && slot >= 0 && keep_ok[slot] && kept_layout == layout &&
      kept_hinges == hinges && kept_dt == dt;
  if (reuse) chain_solver.refine(flow, &bodies[first], n, &joints[first], hinges, dt, &Fc[first], &Tc[first], d, keep);
  else {
    chain_solver.solve(flow, &bodies[first], n, &joints[first], hinges, dt, &Fc[first], &Tc[first], d,
                       slot >= 0 ? &keep : nullptr);
    if (slot >= 0) keep_ok[slot] = d.ok;
  }
  add_diagnostics(d);
  return d.ok;
}

void VelocitySolve::add_diagnostics(const ChainDiagnostics &d)
{
  st.joint_gap = std::max(st.joint_gap, d.max_gap);
  st.joint_residual = std::max(st.joint_residual, d.max_residual);
  st.hinge_psi = std::max(st.hinge_psi, d.max_psi);
  st.joints += d.njoints;
}

bool VelocitySolve::solve_batch(const AmbientFlow &flow, int b, bool refine)
{
  const int *ch = &batch_chains[LANES * b];
  const int n = chain_length(ch[0]);
  const ChainLink *lp[LANES];
  const ChainJoint *jp[LANES];
  Eigen::Vector3d *Fp[LANES], *Tp[LANES];
  for (int c = 0; c < LANES; c++) {
    const int first = chain_first[ch[c]];
    lp[c] = &bodies[first], jp[c] = &joints[first], Fp[c] = &Fc[first], Tp[c] = &Tc[first];
  }
  ChainDiagnostics d[LANES];
  if (refine) batch_solver.refine(flow, lp, jp, n, dt, Fp, Tp, d, batch_keep[b]);
  else if (!batch_solver.solve(flow, lp, jp, n, dt, Fp, Tp, d, &batch_keep[b])) return false;
  for (int c = 0; c < LANES; c++) {
    add_diagnostics(d[c]);
    chain_done[ch[c]] = 1;
  }
  return true;
}

/* the chains touched by no contact: the heun predictor refines the batches of
   the Full solve whose four chains are still alone; the other chains with
   implicit hinges and more than one link go in batches of four of the same
   length (a Full solve keeps them), the rest one by one */

bool VelocitySolve::solve_chains(const AmbientFlow &flow, Stage stage)
{
  const int nch = chain_count();
  chain_done.assign(nch, 0);
  const bool same = kept_layout == layout && kept_hinges == hinges && kept_dt == dt;
  const bool batches = hinges == HingeMode::Implicit;
  if (stage == Stage::Predictor && same && batches) {
    // the batches of the Full solve by their chains' keep slots: a chain's
    // index in this solve differs when the set of clustered fibers changed
    chain_of_slot.assign(keep_ok.size(), -1);
    for (int c = 0; c < nch; c++)
      if (chain_keep[c] >= 0) chain_of_slot[chain_keep[c]] = c;
    const int nb = static_cast<int>(batch_slots.size()) / LANES;
    batch_chains.resize(batch_slots.size());
    for (int b = 0; b < nb; b++) {
      bool alone = true;
      for (int k = 0; k < LANES; k++) {
        const int c = chain_of_slot[batch_slots[LANES * b + k]];
        batch_chains[LANES * b + k] = c;
        alone = alone && c >= 0 && cluster_of_chain[c] < 0;
      }
      if (alone) solve_batch(flow, b, true);
    }
  } else if (batches) {
    batch_chains.clear();
    batch_slots.clear();
    for (auto &w : waiting) w.clear();
    for (int c = 0; c < nch; c++) {
      const int n = chain_length(c);
      if (cluster_of_chain[c] >= 0 || n < 2 || chain_keep[c] < 0) continue;
      if (static_cast<int>(waiting.size()) <= n) waiting.resize(n + 1);
      std::vector<int> &w = waiting[n];
      w.push_back(c);
      if (static_cast<int>(w.size()) < LANES) continue;
      const int b = static_cast<int>(batch_chains.size()) / LANES;
      batch_chains.insert(batch_chains.end(), w.begin(), w.end());
      for (const int k : w) batch_slots.push_back(chain_keep[k]);
      w.clear();
      if (static_cast<int>(batch_keep.size()) <= b) batch_keep.resize(b + 1);
      if (!solve_batch(flow, b, false)) {    // one by one below
        batch_chains.resize(LANES * b);
        batch_slots.resize(LANES * b);
      }
    }
  }
  for (int c = 0; c < nch; c++) {
    if (cluster_of_chain[c] >= 0) {
      if (chain_keep[c] >= 0) keep_ok[chain_keep[c]] = 0;
      continue;
    }
    if (chain_done[c]) {
      if (chain_keep[c] >= 0) keep_ok[chain_keep[c]] = 0;    // kept in its batch instead
      continue;
    }
    if (!solve_chain(flow, c, stage)) {
      st.ok = false;
      st.failed_chain = c;
      return false;
    }
  }
  return true;
}

/* the cluster whose first chain is c0: its chains' bodies and joints (with
   their hinges), its contacts, one ClusterSolver call */

bool VelocitySolve::solve_cluster(const AmbientFlow &flow, int k0, int k1, int q0, int q1, Stage stage)
{
  const bool implicit = hinges == HingeMode::Implicit;
  cbodies.clear();
  cjoints.clear();
  ccontacts.clear();
  cbody_of.clear();
  if (cbody_index.size() < bodies.size()) cbody_index.resize(bodies.size(), -1);
  for (int k = k0; k < k1; k++) {
    const int c = cluster_chains[k];
    const int first = chain_first[c], n = chain_length(c);
    const int base = static_cast<int>(cbodies.size());
    for (int s = 0; s < n; s++) {
      const ChainLink &L = bodies[first + s];
      cbody_index[first + s] = static_cast<int>(cbody_of.size());
      cbody_of.push_back(first + s);
      cbodies.push_back({L.x, L.p, L.l, L.m, L.F, L.T});
      if (s == 0) continue;
      ClusterJoint J;
      J.a = base + s - 1;
      J.b = base + s;
      const ChainJoint &K = joints[first + s - 1];
      const ChainLink &A = bodies[first + s - 1];
      const double psi = set_hinge(J, A.q, L.q, K.rest, K.kb, K.kt, implicit, dt);
      cjoints.push_back(J);
      const Eigen::Vector3d gap = (A.x + A.l * A.p) - (L.x - L.l * L.p);
      st.joint_gap = std::max(st.joint_gap, gap.norm());
      st.hinge_psi = std::max(st.hinge_psi, psi);
      st.joints++;
    }
  }
  // each contact's bodies by their index in the cluster (cbody_index)
  ccontact_of.clear();
  for (int k = q0; k < q1; k++) {
    const int q = cluster_contacts[k];
    const ClusterContact &C = contacts[q];
    ClusterContact L = C;
    L.a = cbody_index[C.a];
    L.b = cbody_index[C.b];
    ccontacts.push_back(L);
    ccontact_of.push_back(q);
  }
  for (const int b : cbody_of) cbody_index[b] = -1;
  // the heun predictor starts from the active set of the step's first solve:
  // within a step contacts only leave it (MODEL.md 7.5, algorithm A); each
  // contact by its identity (the contact set of the predictor's force
  // evaluation differs), a new one sticking
  const bool warm = stage == Stage::Predictor && kept_layout == layout;
  if (warm) {
    cstart.resize(ccontact_of.size());
    for (size_t k = 0; k < ccontact_of.size(); k++) {
      const ContactState *kept = kept_state_of(ccontacts[k]);
      cstart[k] = kept ? *kept : ContactState{true, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.0, false};
    }
  }
  // the cluster's name, the same on any number of ranks: its smallest
  // segment tag (0 if a contact has no identity: no kept factor)
  long long key = 0;
  for (const ClusterContact &C : ccontacts) {
    if (C.tag_a <= 0 || C.tag_b <= 0) {
      key = 0;
      break;
    }
    const long long t = std::min(C.tag_a, C.tag_b);
    key = key == 0 ? t : std::min(key, t);
  }
  cluster_solver.solve(flow, cbodies, cjoints, ccontacts, cresult, warm ? cstart.data() : nullptr, key);
  if (!cresult.ok) return false;
  for (size_t k = 0; k < cbody_of.size(); k++) {
    Fc[cbody_of[k]] = cresult.Fc[k];
    Tc[cbody_of[k]] = cresult.Tc[k];
  }
  for (size_t k = 0; k < ccontact_of.size(); k++) {
    const ContactState &s = cresult.contacts[k];
    const ClusterContact &C = ccontacts[k];
    states[ccontact_of[k]] = s;
    if (C.mu_s > 0.0) (s.stick ? st.sticking : st.sliding)++;
    if (count_changes && C.mu_s > 0.0 && stage == Stage::Full) {    // none kept yet: none found
      const ContactState *before = kept_state_of(C);
      if (before && !before->stick) st.slid_before++;
      if (before && before->stick != s.stick) (s.stick ? st.restuck : st.released)++;
    }
    if (C.compliance > 0.0) st.implicit_normals++;
    st.gap_change = std::max(st.gap_change, std::fabs(s.hdot) * dt);
    st.gap_efolds = std::max(st.gap_efolds, C.decay * std::fabs(s.hdot) * dt);
  }
  st.passes = std::max(st.passes, cresult.iterations);
  st.factorisations += cresult.factorisations;
  st.cg_iterations += cresult.cg_iterations;
  st.contact_rows = std::max(st.contact_rows, cresult.contact_rows);
  st.factor_entries = std::max(st.factor_entries, cresult.factor_entries);
  st.factor_multiply_adds = std::max(st.factor_multiply_adds, cresult.factor_multiply_adds);
  st.cluster_residual = std::max(st.cluster_residual, cresult.residual);
  st.joint_residual = std::max(st.joint_residual, cresult.residual);
  st.largest_cluster = std::max(st.largest_cluster, static_cast<int>(cbodies.size()));
  st.clusters++;
  return true;
}

bool VelocitySolve::kept_before(const KeptContact &u, const KeptContact &v)
{
  return std::tie(u.tag_a, u.tag_b, u.image[0], u.image[1], u.image[2]) <
      std::tie(v.tag_a, v.tag_b, v.image[0], v.image[1], v.image[2]);
}

const ContactState *VelocitySolve::kept_state_of(const ClusterContact &c) const
{
  if (c.tag_a == 0 && c.tag_b == 0) return nullptr;    // no identity: a cold start
  const KeptContact key{c.tag_a, c.tag_b, {c.image[0], c.image[1], c.image[2]}, -1};
  const auto it = std::lower_bound(kept_contacts.begin(), kept_contacts.end(), key, kept_before);
  if (it == kept_contacts.end() || kept_before(key, *it)) return nullptr;
  return &kept_states[it->index];
}

bool VelocitySolve::solve(const AmbientFlow &flow, Stage stage)
{
  st = SolveStats();
  const int nb = body_count(), nch = chain_count();
  Fc.resize(nb);
  Tc.resize(nb);
  states.assign(contacts.size(), {false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.0, false});
  const double t0 = seconds();
  cluster_solver.drop_idle();    // clusters of the last round that are gone
  find_clusters();
  if (!solve_chains(flow, stage)) return false;
  cluster_chains.clear();
  for (int c = 0; c < nch; c++)
    if (cluster_of_chain[c] >= 0) cluster_chains.push_back(c);
  const double t1 = seconds();
  st.chain_seconds = t1 - t0;
  // chains and contacts grouped by cluster (its first chain), each group in
  // its own order
  auto root_of_contact = [this](int q) { return cluster_of_chain[chain_of_body[contacts[q].a]]; };
  std::stable_sort(cluster_chains.begin(), cluster_chains.end(),
                   [this](int u, int v) { return cluster_of_chain[u] < cluster_of_chain[v]; });
  cluster_contacts.resize(contacts.size());
  for (int q = 0; q < contact_count(); q++) cluster_contacts[q] = q;
  std::stable_sort(cluster_contacts.begin(), cluster_contacts.end(),
                   [&](int u, int v) { return root_of_contact(u) < root_of_contact(v); });
  const int nk = static_cast<int>(cluster_chains.size()), nq = contact_count();
  for (int k0 = 0, q0 = 0; k0 < nk;) {
    const int root = cluster_of_chain[cluster_chains[k0]];
    int k1 = k0, q1 = q0;
    while (k1 < nk && cluster_of_chain[cluster_chains[k1]] == root) k1++;
    while (q1 < nq && root_of_contact(cluster_contacts[q1]) == root) q1++;
    if (!solve_cluster(flow, k0, k1, q0, q1, stage)) {
      st.ok = false;
      st.failed_chain = root;
      return false;
    }
    k0 = k1;
    q0 = q1;
  }
  st.cluster_seconds = seconds() - t1;
  if (stage == Stage::Full) {
    kept_states = states;
    kept_contacts.resize(contacts.size());
    for (size_t q = 0; q < contacts.size(); q++) {
      const ClusterContact &c = contacts[q];
      kept_contacts[q] = {c.tag_a, c.tag_b, {c.image[0], c.image[1], c.image[2]}, static_cast<int>(q)};
    }
    std::sort(kept_contacts.begin(), kept_contacts.end(), kept_before);
    kept_layout = layout;
    kept_hinges = hinges;
    kept_dt = dt;
  }
  return true;
}

}    // namespace FiberNumerics
