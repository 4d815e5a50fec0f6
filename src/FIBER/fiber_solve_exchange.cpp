/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fiber_solve_exchange.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fiber_hinge.h"
#include "fiber_quaternion.h"
#include "fix.h"
#include "fix_fiber_joint.h"
#include "fmt/format.h"
#include "memory.h"
#include "pair_fiber_friction.h"

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <numeric>

using namespace LAMMPS_NS;
using FiberNumerics::ChainLink;
using FiberNumerics::ContactRecord;
using FiberNumerics::VelocitySolve;

namespace {
double seconds()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
Eigen::Vector3d vec(const double *v)
{
  return {v[0], v[1], v[2]};
}
}    // namespace

FiberSolveExchange::FiberSolveExchange(LAMMPS *lmp, Fix *fix) :
    Pointers(lmp), result(nullptr), friction(nullptr), owner(fix), joint(nullptr), pair(nullptr), nmax(0),
    forward_projection(false), picks_version(-1), picking(false), sparse_forward(false), have_clusters(false),
    barrier_before_solve(getenv("FIBER_BARRIER") != nullptr), ghost_dx(nullptr)
{
  for (double &v : virial) v = 0.0;
  wall[0] = wall[1] = 0.0;
}

FiberSolveExchange::~FiberSolveExchange()
{
  memory->destroy(result);
  memory->destroy(friction);
  memory->destroy(ghost_dx);
}

void FiberSolveExchange::connect(FixFiberJoint *j, PairFiberFriction *p)
{
  joint = j;
  pair = p;
}

/* per-atom buffers; ghost slots stay zero between solves (only the copies a
   solve writes are non-zero, and they are reset at the next one) */

void FiberSolveExchange::grow()
{
  if (atom->nmax <= nmax) return;
  memory->grow(result, atom->nmax, RESULT_WIDTH, "fiber/inertialess:result");
  memory->grow(friction, atom->nmax, FRICTION_WIDTH, "fiber/inertialess:friction");
  memory->grow(ghost_dx, atom->nmax, 3, "fiber/inertialess:ghost_dx");
  for (int i = nmax; i < atom->nmax; i++) {
    for (int k = 0; k < RESULT_WIDTH; k++) result[i][k] = 0.0;
    for (int k = 0; k < FRICTION_WIDTH; k++) friction[i][k] = 0.0;
  }
  nmax = atom->nmax;
}

template <class T> void FiberSolveExchange::allgather(const std::vector<T> &in, std::vector<T> &out)
{
  const int nprocs = comm->nprocs;
  int n = static_cast<int>(in.size() * sizeof(T));
  counts.resize(nprocs);
  displs.resize(nprocs);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int total = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = total;
    total += counts[p];
  }
  out.resize(total / sizeof(T));
  MPI_Allgatherv(in.data(), n, MPI_BYTE, out.data(), counts.data(), displs.data(), MPI_BYTE, world);
}

/* items in[..] sorted by destination rank, count[p] of them for rank p;
   out: what the ranks sent here, by source rank; got[p] items from p */

template <class T>
void FiberSolveExchange::alltoallv(const std::vector<T> &in, const std::vector<int> &count, std::vector<T> &out,
                                   std::vector<int> &got)
{
  const int nprocs = comm->nprocs;
  got.resize(nprocs);
  MPI_Alltoall(count.data(), 1, MPI_INT, got.data(), 1, MPI_INT, world);
  scount.resize(nprocs);
  sdispl.resize(nprocs);
  rcount.resize(nprocs);
  rdispl.resize(nprocs);
  int st = 0, rt = 0;
  for (int p = 0; p < nprocs; p++) {
    scount[p] = count[p] * static_cast<int>(sizeof(T));
    rcount[p] = got[p] * static_cast<int>(sizeof(T));
    sdispl[p] = st;
    rdispl[p] = rt;
    st += scount[p];
    rt += rcount[p];
  }
  out.resize(rt / sizeof(T));
  MPI_Alltoallv(in.data(), scount.data(), sdispl.data(), MPI_BYTE, out.data(), rcount.data(), rdispl.data(), MPI_BYTE,
                world);
}

int FiberSolveExchange::find(int s)
{
  while (parent[s] != s) s = parent[s] = parent[parent[s]];
  return s;
}

/* ----------------------------------------------------------------------
   2. the contact graph: the fiber pairs of every rank's records (two IDs per
   contact: all the global communication a solve needs besides a few counts);
   fibers linked by it form clusters, named by their smallest fiber ID
------------------------------------------------------------------------- */

bool FiberSolveExchange::find_clusters()
{
  for (const std::int64_t m : slot_fiber) fiber_slot[m] = -1;
  slot_fiber.clear();
  parent.clear();
  std::fill(clustered.begin(), clustered.end(), 0);
  if (!pair || !pair->records_contacts()) return false;
  const std::vector<ContactRecord> &own = pair->contact_records();
  local_edges.resize(own.size());
  for (size_t r = 0; r < own.size(); r++) local_edges[r] = {own[r].fiber_a, own[r].fiber_b};
  allgather(local_edges, edges);
  auto slot = [this](std::int64_t m) {
    if (m <= 0)
      error->all(FLERR, "Pair fiber/friction: friction and implicit normal rows need a fiber ID (molecule) > 0 on "
                        "every segment: fibers are the bodies of the friction clusters");
    if (static_cast<size_t>(m) >= fiber_slot.size()) {
      fiber_slot.resize(m + 1, -1);
      clustered.resize(m + 1, 0);
    }
    if (fiber_slot[m] < 0) {
      fiber_slot[m] = static_cast<int>(slot_fiber.size());
      parent.push_back(fiber_slot[m]);
      slot_fiber.push_back(m);
      clustered[m] = 1;
    }
    return fiber_slot[m];
  };
  for (const Edge &e : edges) {
    const int a = find(slot(e.fa)), b = find(slot(e.fb));
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  // the name of each cluster: its smallest fiber ID, at the root's slot
  slot_key.assign(slot_fiber.size(), 0);
  for (int s = 0; s < static_cast<int>(slot_fiber.size()); s++) {
    const int r = find(s);
    if (slot_key[r] == 0 || slot_fiber[s] < slot_key[r]) slot_key[r] = slot_fiber[s];
  }
  return !edges.empty();
}

/* ---------------------------------------------------------------------- */

/* ---------------------------------------------------------------------- */

void FiberSolveExchange::fill_link(VelocitySolve &solve, ChainLink &L, int i, const Eigen::Vector3d &x) const
{
  const double *q = a.quat[i];
  L.x = x;
  L.q = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  L.p = FiberNumerics::quat_axis(q);
  L.l = a.halflen[i];
  L.m = solve.mobility.of(a.radius[i], a.halflen[i]);
  L.F = vec(a.f[i]);
  L.T = vec(a.torque[i]);
}

/* a segment of a clustered fiber as it is gathered: its link in the
   fiber's frame, the rest rotation of the joint before it, the hinge
   constants of the joint after it */

FiberSolveExchange::Segment FiberSolveExchange::segment_of(const ChainLink &K, int i, std::int64_t fiber,
                                                           std::int64_t head, int position, int length,
                                                           const double *rest, double kb, double kt) const
{
  Segment g;
  g.tag = atom->tag[i];
  g.fiber = fiber;
  g.head = head;
  g.position = position;
  g.length = length;
  for (int k = 0; k < 3; k++) {
    g.x[k] = K.x[k];
    g.F[k] = K.F[k];
    g.T[k] = K.T[k];
  }
  g.q[0] = K.q.w(), g.q[1] = K.q.x(), g.q[2] = K.q.y(), g.q[3] = K.q.z();
  g.l = K.l;
  g.radius = a.radius[i];
  for (int k = 0; k < 4; k++) g.rest[k] = rest[k];
  g.kb = kb;
  g.kt = kt;
  return g;
}

/* ----------------------------------------------------------------------
   3. this rank's fibers (fix fiber/joint's list): unwrapped, projected at
   the end of a step; unclustered ones become chains of the solve, clustered
   ones segments to gather. Returns the largest joint gap before projection.
------------------------------------------------------------------------- */

double FiberSolveExchange::add_local_chains(VelocitySolve &solve, bool project)
{
  mine.clear();
  mine_atom.clear();
  if (!joint) return 0.0;
  const FiberNumerics::FiberChainList &L = joint->chains();
  double **x = a.x, **rest = a.rest;
  const double *h = domain->h;
  double gap2 = 0.0;
  for (int c = 0; c < L.size(); c++) {
    const int e0 = L.first[c], n = L.length(c);
    const bool clustered = fiber_clustered(L.fiber[c]);
    // unclustered fibers straight into the solve, clustered ones to gather
    ChainLink *lk;
    if (clustered) {
      links.resize(n);
      lk = links.data();
    } else {
      const int b0 = solve.add_chain(n, e0);
      chain_fiber.push_back(L.fiber[c]);
      lk = &solve.body(b0);
      for (int s = 0; s + 1 < n; s++) solve.joint(b0 + s) = {FiberNumerics::to_eigen(rest[L.atom[e0 + s + 1]]), L.kb[e0 + s], L.kt[e0 + s]};
    }
    for (int s = 0; s < n; s++)
      fill_link(solve, lk[s], L.atom[e0 + s], vec(x[L.atom[e0 + s]]) + FiberNumerics::lattice_vector(h, L.image[e0 + s]));
    for (int s = 0; s + 1 < n; s++)
      gap2 = std::max(gap2, ((lk[s].x + lk[s].l * lk[s].p) - (lk[s + 1].x - lk[s + 1].l * lk[s + 1].p)).squaredNorm());
    if (project) {
      dx.resize(n);
      FiberNumerics::project_chain(lk, n, dx.data());
      for (int s = 0; s < n; s++) {
        double *r = result[L.atom[e0 + s]];
        lk[s].x += dx[s];
        r[6] += dx[s][0];
        r[7] += dx[s][1];
        r[8] += dx[s][2];
      }
    }
    if (!clustered) continue;
    for (int s = 0; s < n; s++) {
      const int i = L.atom[e0 + s];
      mine.push_back(segment_of(lk[s], i, L.fiber[c], L.head[c], s, n, rest[i], L.kb[e0 + s], L.kt[e0 + s]));
      mine_atom.push_back(i);
    }
  }
  return std::sqrt(gap2);
}

/* ----------------------------------------------------------------------
   3b. each cluster is solved by one rank, the one that sends the fiber with
   the cluster's name (smallest fiber ID) when the cluster appears, and the
   same rank while it keeps that name: this rank's clustered fibers (and
   its unjointed segments of clustered fibers) and its contact records go
   there; the solver adds its clusters' fibers in the order of their first
   tags and their contacts in the order of (tag, tag, image), so that the
   result does not depend on the number of ranks
------------------------------------------------------------------------- */

int FiberSolveExchange::solver_of(std::int64_t fiber)
{
  const std::int64_t key = slot_key[find(fiber_slot[fiber])];
  const auto it = std::lower_bound(solver.begin(), solver.end(), Solver{key, -1},
                                   [](const Solver &u, const Solver &v) { return u.key < v.key; });
  if (it == solver.end() || it->key != key)
    error->one(FLERR, fmt::format("Fix fiber/inertialess: no rank solves the friction cluster of fiber {} (a "
                                  "fiber of a friction contact is not in fix fiber/joint's group?)", fiber));
  return it->rank;
}

void FiberSolveExchange::send_clusters(VelocitySolve &solve)
{
  const tagint *prev = a.prev, *next = a.next;
  double **x = a.x;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!fiber_clustered(atom->molecule[i]) || (joint && (prev[i] || next[i]))) continue;
    ChainLink K;
    fill_link(solve, K, i, vec(x[i]));
    const double none[4] = {0.0, 0.0, 0.0, 0.0};
    mine.push_back(segment_of(K, i, atom->molecule[i], atom->tag[i], 0, 1, none, 0.0, 0.0));
    mine_atom.push_back(i);
  }
  // the solver of each cluster
  named.clear();
  for (const Segment &g : mine)
    if (g.position == 0 && slot_key[find(fiber_slot[g.fiber])] == g.fiber) named.push_back({g.fiber, comm->me});
  allgather(named, solver);
  const auto by_key = [](const Solver &u, const Solver &v) { return u.key < v.key; };
  std::sort(solver.begin(), solver.end(), by_key);
  // a cluster stays with the rank that solved it in the last round while it
  // keeps its name, wherever its fibers have moved: its kept factor
  // (reuse_factor) is there, so which solves reuse a factor does not
  // depend on the number of ranks (the lists are the same on every rank)
  for (Solver &s : solver) {
    const auto it = std::lower_bound(last_solver.begin(), last_solver.end(), s, by_key);
    if (it != last_solver.end() && it->key == s.key) s.rank = it->rank;
  }
  last_solver = solver;
  // segments and records to the solvers of their clusters
  seg_dest.resize(mine.size());
  for (size_t k = 0; k < mine.size(); k++) seg_dest[k] = solver_of(mine[k].fiber);
  send_to(mine, seg_dest, seg_send, seg_send_index, seg_send_counts, gathered, seg_recv_counts);
  const std::vector<ContactRecord> &own = pair->contact_records();
  rec_dest.resize(own.size());
  for (size_t r = 0; r < own.size(); r++) rec_dest[r] = solver_of(own[r].fiber_a);
  send_to(own, rec_dest, rec_send, rec_send_index, rec_send_counts, records, rec_recv_counts);
  add_solved_clusters(solve);
}

/* items[k] to rank dest[k]: sent in the order of destinations (index: the
   item of each sent one, count: how many to each rank); out: what this rank
   received, got: how many from each rank */

template <class T>
void FiberSolveExchange::send_to(const std::vector<T> &items, const std::vector<int> &dest, std::vector<T> &send,
                                 std::vector<int> &index, std::vector<int> &count, std::vector<T> &out,
                                 std::vector<int> &got)
{
  by_destination(dest, index, count);
  send.resize(items.size());
  for (size_t j = 0; j < items.size(); j++) send[j] = items[index[j]];
  alltoallv(send, count, out, got);
}

/* the clusters this rank solves: their fibers in the order of first tags,
   their contacts in the order of (tag, tag, image) */

void FiberSolveExchange::add_solved_clusters(VelocitySolve &solve)
{
  block_order.clear();
  for (int k = 0; k < static_cast<int>(gathered.size()); k++)
    if (gathered[k].position == 0) block_order.push_back(k);
  std::sort(block_order.begin(), block_order.end(), [this](int u, int v) { return gathered[u].head < gathered[v].head; });
  cluster_body.clear();
  gathered_body.resize(gathered.size());
  for (const int k0 : block_order) {
    const int n = gathered[k0].length;
    const int b0 = solve.add_chain(n, -1);
    chain_fiber.push_back(gathered[k0].fiber);
    for (int s = 0; s < n; s++) {
      const Segment &g = gathered[k0 + s];
      ChainLink &L = solve.body(b0 + s);
      L.x = vec(g.x);
      L.q = Eigen::Quaterniond(g.q[0], g.q[1], g.q[2], g.q[3]);
      L.p = FiberNumerics::quat_axis(g.q);
      L.l = g.l;
      L.m = solve.mobility.of(g.radius, g.l);
      L.F = vec(g.F);
      L.T = vec(g.T);
      if (s + 1 < n) solve.joint(b0 + s) = {FiberNumerics::to_eigen(gathered[k0 + s + 1].rest), g.kb, g.kt};
      cluster_body.emplace_back(g.tag, b0 + s);
      gathered_body[k0 + s] = b0 + s;
    }
  }
  std::sort(cluster_body.begin(), cluster_body.end());
  const int nrec = static_cast<int>(records.size());
  order.resize(nrec);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [this](int u, int v) {
    const ContactRecord &p = records[u], &q = records[v];
    if (p.tag_a != q.tag_a) return p.tag_a < q.tag_a;
    if (p.tag_b != q.tag_b) return p.tag_b < q.tag_b;
    for (int k = 0; k < 3; k++)
      if (p.dx[k] != q.dx[k]) return p.dx[k] < q.dx[k];
    return false;
  });
}

/* the permutation that sorts items by destination rank (stable), and the
   count per rank */

void FiberSolveExchange::by_destination(const std::vector<int> &dest, std::vector<int> &index, std::vector<int> &count)
{
  const int nprocs = comm->nprocs;
  count.assign(nprocs, 0);
  for (const int d : dest) count[d]++;
  std::vector<int> &at = displs;
  at.assign(nprocs, 0);
  for (int p = 1; p < nprocs; p++) at[p] = at[p - 1] + count[p - 1];
  index.resize(dest.size());
  for (size_t k = 0; k < dest.size(); k++) index[at[dest[k]]++] = static_cast<int>(k);
}

/* contacts with their Lees-Edwards image velocities Gamma S */

void FiberSolveExchange::add_contacts(VelocitySolve &solve, const FiberNumerics::AmbientFlow &flow)
{
  auto body_of = [this](std::int64_t tag) {
    const auto it = std::lower_bound(cluster_body.begin(), cluster_body.end(), std::make_pair(tag, -1));
    if (it == cluster_body.end() || it->first != tag)
      error->one(FLERR, fmt::format("Pair fiber/friction: segment {} of a friction contact is not in the "
                                    "gathered cluster (inconsistent fiber data)", tag));
    return it->second;
  };
  for (const int r : order) {
    const ContactRecord &R = records[r];
    FiberNumerics::ClusterContact C;
    C.a = body_of(R.tag_a);
    C.b = body_of(R.tag_b);
    C.ra = vec(R.ra);
    C.rb = vec(R.rb);
    C.n = vec(R.n);
    C.fn = R.fn;
    C.mu_s = R.mu_s;
    C.mu_k = R.mu_k;
    C.compliance = R.compliance;
    C.decay = R.decay;
    const FiberNumerics::LatticeImage n = FiberNumerics::nearest_image(
        domain->h_inv, domain->periodicity, solve.body(C.a).x + vec(R.dx) - solve.body(C.b).x);
    C.image_velocity = flow.Gamma * FiberNumerics::lattice_vector(domain->h, n);
    C.tag_a = R.tag_a;
    C.tag_b = R.tag_b;
    for (int k = 0; k < 3; k++) C.image[k] = n[k];
    solve.add_contact(C);
  }
}

/* ----------------------------------------------------------------------
   5. results to the owners: the chains of this rank and, back from the
   solvers of the clusters, its clustered fibers, through their copies; the
   contact forces of the solve back to the rank of each record
------------------------------------------------------------------------- */

void FiberSolveExchange::scatter(const VelocitySolve &solve)
{
  const int nlocal = atom->nlocal;
  int b = 0;
  if (joint) {
    const FiberNumerics::FiberChainList &L = joint->chains();
    for (int c = 0; c < L.size(); c++) {
      if (fiber_clustered(L.fiber[c])) continue;
      for (int e = L.first[c]; e < L.first[c + 1]; e++, b++) {
        const int i = L.atom[e];
        const Eigen::Vector3d &F = solve.force(b), &T = solve.torque(b);
        for (int k = 0; k < 3; k++) {
          result[i][k] += F[k];
          result[i][3 + k] += T[k];
        }
      }
    }
  }
  const int nzero = comm->nprocs > 1 ? nlocal + atom->nghost : nlocal;
  for (int i = 0; i < nzero; i++) friction[i][0] = friction[i][1] = friction[i][2] = friction[i][3] = 0.0;
  for (double &v : virial) v = 0.0;
  if (have_clusters) return_cluster_results(solve, nzero);    // the same on every rank
  if (comm->nprocs > 1) comm->reverse_comm_fix(owner, COMM_REVERSE);
}

/* the solvers' results back to the ranks that sent the fibers and records:
   constraint forces onto the copies of the segments, contact forces into
   the contact virial and, per atom, onto the (copies of the) two segments */

void FiberSolveExchange::return_cluster_results(const VelocitySolve &solve, int nzero)
{
  // constraint forces of the solved clusters' bodies, in the order received
  body_back.resize(gathered.size());
  for (size_t g = 0; g < gathered.size(); g++) {
    const Eigen::Vector3d &F = solve.force(gathered_body[g]), &T = solve.torque(gathered_body[g]);
    for (int k = 0; k < 3; k++) {
      body_back[g].v[k] = F[k];
      body_back[g].v[3 + k] = T[k];
    }
  }
  // contact forces of the solve (friction, change of the implicit normal
  // force) on b, and whether it sticks, in the order received
  contact_back.resize(records.size());
  for (size_t q = 0; q < order.size(); q++) {
    const ContactRecord &R = records[order[q]];
    const FiberNumerics::ContactState &st = solve.contact(static_cast<int>(q));
    const Eigen::Vector3d fb = st.f + st.dfn * vec(R.n);
    Back &B = contact_back[order[q]];
    for (int k = 0; k < 3; k++) B.v[k] = fb[k];
    B.v[3] = st.stick && R.mu_s > 0.0 ? 1.0 : 0.0;
  }
  alltoallv(body_back, seg_recv_counts, body_ret, seg_send_counts);
  alltoallv(contact_back, rec_recv_counts, contact_ret, rec_send_counts);
  for (size_t j = 0; j < body_ret.size(); j++) {
    double *r = result[mine_atom[seg_send_index[j]]];
    for (int k = 0; k < 6; k++) r[k] += body_ret[j].v[k];
  }
  // this rank's records: contact stress (MODEL.md 5.4 c) and per atom
  const std::vector<ContactRecord> &own = pair->contact_records();
  for (size_t j = 0; j < contact_ret.size(); j++) {
    const ContactRecord &R = own[rec_send_index[j]];
    const double *fb = contact_ret[j].v, *d = R.dx;
    // (x_a - x_b) F_a with F_a = -f: dx f, symmetrised
    virial[0] += d[0] * fb[0];
    virial[1] += d[1] * fb[1];
    virial[2] += d[2] * fb[2];
    virial[3] += 0.5 * (d[0] * fb[1] + d[1] * fb[0]);
    virial[4] += 0.5 * (d[0] * fb[2] + d[2] * fb[0]);
    virial[5] += 0.5 * (d[1] * fb[2] + d[2] * fb[1]);
    const int ma = atom->map(R.tag_a), mb = atom->map(R.tag_b);
    if (ma >= 0 && ma < nzero) {
      for (int k = 0; k < 3; k++) friction[ma][k] -= fb[k];
      friction[ma][3] += fb[3];
    }
    if (mb >= 0 && mb < nzero) {
      for (int k = 0; k < 3; k++) friction[mb][k] += fb[k];
      friction[mb][3] += fb[3];
    }
  }
}

/* ---------------------------------------------------------------------- */

void FiberSolveExchange::run(VelocitySolve &solve, const FiberNumerics::AmbientFlow &flow, VelocitySolve::Stage stage,
                             bool project)
{
  grow();
  // owned slots; with more than one rank also the ghost slots, which the
  // chains write and the reverse communication adds into (also into the
  // intermediate images it passes on)
  const int nzero = comm->nprocs > 1 ? atom->nlocal + atom->nghost : atom->nlocal;
  for (int i = 0; i < nzero; i++)
    for (int k = 0; k < RESULT_WIDTH; k++) result[i][k] = 0.0;

  a = {atom->x, atom->f, atom->torque, AtomVecFiberSeg::quat_of(atom), AtomVecFiberSeg::rest_of(atom), atom->radius,
       AtomVecFiberSeg::halflen_of(atom), AtomVecFiberSeg::prev_of(atom), AtomVecFiberSeg::next_of(atom)};
  if (barrier_before_solve) MPI_Barrier(world);
  const double t0 = seconds();
  // 1. ghosts carry their owners' total force and torque
  if (comm->nprocs > 1 && joint) {
    pick_ghosts();
    ghost_picks.next = 0;
    comm->forward_comm_fix(owner, COMM_FORWARD);
  }
  // 2-3.
  const bool contacts = have_clusters = find_clusters();
  const FiberNumerics::FiberChainList *L = joint ? &joint->chains() : nullptr;
  solve.begin(L ? L->version : 0, L ? static_cast<int>(L->atom.size()) : 0);
  chain_fiber.clear();
  const double gap = add_local_chains(solve, project);
  if (contacts) {
    send_clusters(solve);
    add_contacts(solve, flow);
  } else {
    last_solver.clear();    // no cluster in this round
    cluster_body.clear();
    gathered.clear();
    records.clear();
    order.clear();
    seg_send_index.clear();
    rec_send_index.clear();
    seg_send_counts.assign(comm->nprocs, 0);
    seg_recv_counts.assign(comm->nprocs, 0);
    rec_send_counts.assign(comm->nprocs, 0);
    rec_recv_counts.assign(comm->nprocs, 0);
  }
  const double t1 = seconds();
  // 4.
  if (!solve.solve(flow, stage)) {
    const int c = solve.stats().failed_chain;
    error->one(FLERR, fmt::format("Fix fiber/inertialess: the constraint system of fiber {}{} is not positive "
                                  "definite (degenerate segments?)", c >= 0 ? chain_fiber[c] : 0,
                                  c >= 0 && solve.clustered(solve.chain_first_body(c)) ? " and its friction cluster" : ""));
  }
  const double t2 = seconds();
  // 5.
  scatter(solve);
  const FiberNumerics::SolveStats &st = solve.stats();
  if (joint) joint->record_solve(gap, st.joint_residual, st.hinge_psi, project);
  const double t3 = seconds();
  wall[0] += st.chain_seconds;
  wall[1] += (t1 - t0) + (t2 - t1 - st.chain_seconds) + (t3 - t2);
}

/* ---------------------------------------------------------------------- */

/* the ghosts this rank's fibers read (fix fiber/joint's chains: those of
   the fibers whose middle segment it owns), marked and made known to the
   senders; again whenever the chains were rebuilt */

void FiberSolveExchange::pick_ghosts()
{
  const FiberNumerics::FiberChainList &L = joint->chains();
  if (L.version == picks_version) return;
  picks_version = L.version;
  sparse_forward = comm->style == 0;
  if (!sparse_forward) return;
  const int nlocal = atom->nlocal;
  ghost_picks.used.assign(nlocal + atom->nghost, 0);
  for (int j : L.atom)
    if (j >= nlocal) ghost_picks.used[j] = 1;
  ghost_picks.picks.clear();
  picking = true;
  comm->reverse_comm_fix(owner, 1);
  picking = false;
}

void FiberSolveExchange::project_ghosts()
{
  if (!joint) return;
  forward_projection = true;
  comm->forward_comm_fix(owner, 3);
  forward_projection = false;
}

int FiberSolveExchange::pack_forward(int n, int *list, double *buf)
{
  double **f = atom->f, **torque = atom->torque;
  int m = 0;
  if (forward_projection) {
    const int nlocal = atom->nlocal;
    for (int i = 0; i < n; i++) {
      const int j = list[i];
      for (int k = 0; k < 3; k++) buf[m++] = j < nlocal ? result[j][6 + k] : ghost_dx[j][k];
    }
    return m;
  }
  const auto put = [&](int j) {
    for (int k = 0; k < 3; k++) buf[m++] = f[j][k];
    for (int k = 0; k < 3; k++) buf[m++] = torque[j][k];
  };
  if (sparse_forward) {
    if (ghost_picks.next >= ghost_picks.picks.size())    // the swaps changed without a rebuild of the chains
      error->one(FLERR, "Fix fiber/inertialess: the ghost communication has more swaps than when its ghosts were "
                        "picked (internal error; please report it)");
    for (int i : ghost_picks.forward_swap()) put(list[i]);
    return m;
  }
  for (int i = 0; i < n; i++) put(list[i]);
  return m;
}

void FiberSolveExchange::unpack_forward(int n, int first, double *buf)
{
  double **f = atom->f, **torque = atom->torque;
  int m = 0;
  if (forward_projection) {
    double **x = atom->x;
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 3; k++) {
        ghost_dx[i][k] = buf[m++];
        x[i][k] += ghost_dx[i][k];
      }
    return;
  }
  for (int i = first; i < first + n; i++) {
    if (sparse_forward && !ghost_picks.used[i]) continue;
    for (int k = 0; k < 3; k++) f[i][k] = buf[m++];
    for (int k = 0; k < 3; k++) torque[i][k] = buf[m++];
  }
}

int FiberSolveExchange::pack_reverse(int n, int first, double *buf)
{
  if (picking) return ghost_picks.pack_marks(n, first, buf);
  return FiberNumerics::pack_rows_with_values<RESULT_WIDTH, FRICTION_WIDTH>(n, first, result, friction, buf);
}

void FiberSolveExchange::unpack_reverse(int n, int *list, double *buf)
{
  if (picking) {
    ghost_picks.unpack_marks(n, list, buf, atom->nlocal);
    return;
  }
  FiberNumerics::add_rows_with_values<RESULT_WIDTH, FRICTION_WIDTH>(n, list, result, friction, buf);
}
