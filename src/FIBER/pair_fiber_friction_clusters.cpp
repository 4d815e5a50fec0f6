/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "pair_fiber_friction_clusters.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fiber_hinge.h"
#include "fiber_quaternion.h"
#include "fix_fiber_inertialess.h"
#include "fix_fiber_joint.h"
#include "fmt/format.h"
#include "memory.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace LAMMPS_NS;

namespace {
// contact record: 0 tag a, 1 tag b, 2 fiber a, 3 fiber b, 4-6 lever on a,
// 7-9 lever on b (from its image's centre), 10-12 normal a -> b, 13 F_N,
// 14 mu_s, 15 mu_k, 16-18 image of b minus a (centres), 19 compliance of
// the implicit normal row (0: explicit normal force)
constexpr int NREC = 20;
// segment record: 0 tag, 1 fiber, 2 next tag (0: none), 3-5 x, 6-9 quat,
// 10 half-length, 11 radius, 12-14 force, 15-17 torque, 18-21 rest rotation
constexpr int NBODY = 22;

Eigen::Vector3d vec(const double *v)
{
  return Eigen::Vector3d(v[0], v[1], v[2]);
}
}    // namespace

FrictionClusters::FrictionClusters(LAMMPS *lmp) : Pointers(lmp), cforce(nullptr), ffric(nullptr), nmax(0)
{
  for (double &v : virial) v = 0.0;
  for (double &s : stats) s = 0.0;
}

FrictionClusters::~FrictionClusters()
{
  memory->destroy(cforce);
  memory->destroy(ffric);
}

void FrictionClusters::add_record(tagint ta, tagint tb, tagint ma, tagint mb, const double *ra, const double *rb,
                                  const double *n, double fn, double mu_s, double mu_k, const double *dx,
                                  double compliance)
{
  const double r[NREC] = {static_cast<double>(ta), static_cast<double>(tb), static_cast<double>(ma),
                          static_cast<double>(mb), ra[0], ra[1], ra[2], rb[0], rb[1], rb[2], n[0], n[1], n[2],
                          fn, mu_s, mu_k, dx[0], dx[1], dx[2], compliance};
  records.insert(records.end(), r, r + NREC);
}

void FrictionClusters::allgather(const std::vector<double> &mine, std::vector<double> &all)
{
  const int nprocs = comm->nprocs;
  int n = static_cast<int>(mine.size());
  counts.resize(nprocs);
  displs.resize(nprocs);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int total = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = total;
    total += counts[p];
  }
  all.resize(total);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, world);
}

int FrictionClusters::find(int s)
{
  while (parent[s] != s) s = parent[s] = parent[parent[s]];
  return s;
}

/* ----------------------------------------------------------------------
   1. contacts of all ranks, in one order; clusters of fibers (union-find)
------------------------------------------------------------------------- */

void FrictionClusters::prepare()
{
  allgather(records, all_records);
  const int nrec = static_cast<int>(all_records.size() / NREC);
  const double *R = all_records.data();
  order.resize(nrec);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [R](int u, int v) {
    const double *a = R + NREC * u, *b = R + NREC * v;
    if (a[0] != b[0]) return a[0] < b[0];
    if (a[1] != b[1]) return a[1] < b[1];
    for (int k = 16; k < 19; k++)
      if (a[k] != b[k]) return a[k] < b[k];
    return false;
  });
  for (const tagint m : slot_mol) fiber_slot[m] = -1;
  slot_mol.clear();
  parent.clear();
  std::fill(clustered_mol.begin(), clustered_mol.end(), 0);
  auto slot = [this](double mol) {
    const tagint m = static_cast<tagint>(mol);
    if (m <= 0)
      error->all(FLERR, "Pair fiber/friction: friction and implicit normal rows need a fiber ID (molecule) > 0 on "
                        "every segment: fibers are the bodies of the friction clusters");
    if (static_cast<size_t>(m) >= fiber_slot.size()) {
      fiber_slot.resize(m + 1, -1);
      clustered_mol.resize(m + 1, 0);
    }
    if (fiber_slot[m] < 0) {
      fiber_slot[m] = static_cast<int>(slot_mol.size());
      parent.push_back(fiber_slot[m]);
      slot_mol.push_back(m);
      clustered_mol[m] = 1;
    }
    return fiber_slot[m];
  };
  for (const int r : order) {
    const int a = find(slot(R[NREC * r + 2])), b = find(slot(R[NREC * r + 3]));
    if (a != b) parent[std::max(a, b)] = std::min(a, b);    // the root is the first fiber met
  }
}

/* lattice vector nearest to d (the image shift between two copies) */

Eigen::Vector3d FrictionClusters::lattice_shift(const Eigen::Vector3d &d) const
{
  const double *h = domain->h, *hi = domain->h_inv;
  const int *per = domain->periodicity;
  const double l[3] = {hi[0] * d[0] + hi[5] * d[1] + hi[4] * d[2], hi[1] * d[1] + hi[3] * d[2], hi[2] * d[2]};
  double n[3];
  for (int k = 0; k < 3; k++) n[k] = per[k] ? std::round(l[k]) : 0.0;
  return Eigen::Vector3d(h[0] * n[0] + h[5] * n[1] + h[4] * n[2], h[1] * n[1] + h[3] * n[2], h[2] * n[2]);
}

int FrictionClusters::body_of(tagint tag) const
{
  const auto it = std::lower_bound(body_tags.begin(), body_tags.end(), tag);
  return (it != body_tags.end() && *it == tag) ? static_cast<int>(it - body_tags.begin()) : -1;
}

/* ----------------------------------------------------------------------
   2-4. gather the clustered segments, solve every cluster, keep our share
------------------------------------------------------------------------- */

void FrictionClusters::solve(const FiberNumerics::AmbientFlow &flow, FixFiberInertialess *integ, FixFiberJoint *joint)
{
  const int nlocal = atom->nlocal;
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->grow(cforce, nmax, 6, "fiber/friction:cforce");
    memory->grow(ffric, nmax, 4, "fiber/friction:ffric");
  }
  member.assign(nlocal, 0);
  for (int i = 0; i < nlocal; i++) ffric[i][0] = ffric[i][1] = ffric[i][2] = ffric[i][3] = 0.0;
  for (double &v : virial) v = 0.0;
  for (double &s : stats) s = 0.0;
  const int nrec = static_cast<int>(order.size());
  if (nrec == 0) return;

  // 2. the segments of clustered fibers, sorted by tag
  const tagint *tag = atom->tag, *mol = atom->molecule;
  const tagint *next = AtomVecFiberSeg::next_of(atom);
  double **x = atom->x, **f = atom->f, **torque = atom->torque;
  double **quat = AtomVecFiberSeg::quat_of(atom), **rest = AtomVecFiberSeg::rest_of(atom);
  const double *radius = atom->radius, *halflen = AtomVecFiberSeg::halflen_of(atom);
  bodies_local.clear();
  for (int i = 0; i < nlocal; i++) {
    const tagint m = mol[i];
    if (m <= 0 || static_cast<size_t>(m) >= clustered_mol.size() || !clustered_mol[m]) continue;
    const double b[NBODY] = {static_cast<double>(tag[i]), static_cast<double>(m),
                             static_cast<double>(joint ? next[i] : 0), x[i][0], x[i][1], x[i][2],
                             quat[i][0], quat[i][1], quat[i][2], quat[i][3], halflen[i], radius[i],
                             f[i][0], f[i][1], f[i][2], torque[i][0], torque[i][1], torque[i][2],
                             rest[i][0], rest[i][1], rest[i][2], rest[i][3]};
    bodies_local.insert(bodies_local.end(), b, b + NBODY);
  }
  allgather(bodies_local, all_bodies);
  const int nb = static_cast<int>(all_bodies.size() / NBODY);
  const double *B = all_bodies.data(), *R = all_records.data();
  body_order.resize(nb);
  std::iota(body_order.begin(), body_order.end(), 0);
  std::sort(body_order.begin(), body_order.end(), [B](int u, int v) { return B[NBODY * u] < B[NBODY * v]; });
  body_tags.resize(nb);
  cluster_of_body.resize(nb);
  for (int k = 0; k < nb; k++) {
    const double *b = B + NBODY * body_order[k];
    body_tags[k] = static_cast<tagint>(b[0]);
    cluster_of_body[k] = find(fiber_slot[static_cast<tagint>(b[1])]);
  }
  // bodies and contacts grouped by cluster (root slot), tag order inside
  by_cluster.resize(nb);
  rec_by_cluster = order;
  std::iota(by_cluster.begin(), by_cluster.end(), 0);
  std::stable_sort(by_cluster.begin(), by_cluster.end(),
                   [this](int u, int v) { return cluster_of_body[u] < cluster_of_body[v]; });
  auto root_of_record = [&](int r) { return find(fiber_slot[static_cast<tagint>(R[NREC * r + 2])]); };
  std::stable_sort(rec_by_cluster.begin(), rec_by_cluster.end(),
                   [&](int u, int v) { return root_of_record(u) < root_of_record(v); });
  local_index.assign(nb, -1);

  const double dt = update->dt;
  const bool implicit = joint && joint->hinges_implicit();
  const bool rank0 = comm->me == 0;
  int kb0 = 0, kr0 = 0, nclusters = 0;
  while (kb0 < nb) {
    const int root = cluster_of_body[by_cluster[kb0]];
    int kb1 = kb0;
    while (kb1 < nb && cluster_of_body[by_cluster[kb1]] == root) kb1++;
    if (kr0 >= nrec || root_of_record(rec_by_cluster[kr0]) != root)
      error->one(FLERR, "Pair fiber/friction: a friction cluster without contacts (inconsistent gather)");
    int kr1 = kr0;
    while (kr1 < nrec && root_of_record(rec_by_cluster[kr1]) == root) kr1++;

    cb.resize(kb1 - kb0);
    for (int k = kb0; k < kb1; k++) {
      const double *b = B + NBODY * body_order[by_cluster[k]];
      local_index[by_cluster[k]] = k - kb0;
      FiberNumerics::ClusterBody &Q = cb[k - kb0];
      Q.x = vec(b + 3);
      Q.p = FiberNumerics::quat_axis(b + 6);
      Q.l = b[10];
      Q.m = integ->mobility(b[11], b[10]);
      Q.F = vec(b + 12);
      Q.T = vec(b + 15);
    }
    // joints of the clustered fibers (fix fiber/joint), MODEL.md 2.5, 4.3
    cj.clear();
    for (int k = kb0; k < kb1 && joint; k++) {
      const double *a = B + NBODY * body_order[by_cluster[k]];
      if (a[2] == 0.0) continue;
      const int jb = body_of(static_cast<tagint>(a[2]));
      if (jb < 0 || local_index[jb] < 0)
        error->one(FLERR, fmt::format("Pair fiber/friction: segment {} of a friction cluster has no joint "
                                      "partner {} in the cluster", body_tags[by_cluster[k]], static_cast<tagint>(a[2])));
      const double *b = B + NBODY * body_order[jb];
      FiberNumerics::ClusterJoint J;
      J.a = k - kb0;
      J.b = local_index[jb];
      const FiberNumerics::ClusterBody &A = cb[J.a], &Bb = cb[J.b];
      const Eigen::Vector3d S = lattice_shift(A.x + A.l * A.p + Bb.l * Bb.p - Bb.x);
      J.image_velocity = flow.Gamma * S;
      const double kb = joint->kappa_bend(static_cast<int>(a[1]), 0.5 * (A.l + Bb.l));
      FiberNumerics::set_hinge(J, FiberNumerics::to_eigen(a + 6), FiberNumerics::to_eigen(b + 6),
                               FiberNumerics::to_eigen(b + 18), kb, joint->twist() * kb, implicit, dt);
      cj.push_back(J);
    }
    // contacts with their Lees-Edwards image velocities
    cc.resize(kr1 - kr0);
    for (int q = kr0; q < kr1; q++) {
      const double *r = R + NREC * rec_by_cluster[q];
      const int ia = body_of(static_cast<tagint>(r[0])), ib = body_of(static_cast<tagint>(r[1]));
      if (ia < 0 || ib < 0 || local_index[ia] < 0 || local_index[ib] < 0)
        error->one(FLERR, "Pair fiber/friction: a friction contact refers to a segment outside its cluster");
      FiberNumerics::ClusterContact &C = cc[q - kr0];
      C.a = local_index[ia];
      C.b = local_index[ib];
      C.ra = vec(r + 4);
      C.rb = vec(r + 7);
      C.n = vec(r + 10);
      C.fn = r[13];
      C.mu_s = r[14];
      C.mu_k = r[15];
      C.image_velocity = flow.Gamma * lattice_shift(cb[C.a].x + vec(r + 16) - cb[C.b].x);
      C.compliance = r[19];
    }
    solver.solve(flow, cb, cj, cc, result);
    if (!result.ok)
      error->all(FLERR, "Pair fiber/friction: the constraint system of a friction cluster is not positive "
                        "definite (degenerate segments, or two joints on one segment?)");

    // 4. our segments' constraint forces; friction forces and their virial
    for (int k = kb0; k < kb1; k++) {
      const int m = atom->map(body_tags[by_cluster[k]]);
      if (m < 0 || m >= nlocal) continue;
      const int s = k - kb0;
      for (int d = 0; d < 3; d++) {
        cforce[m][d] = result.Fc[s][d];
        cforce[m][3 + d] = result.Tc[s][d];
      }
      member[m] = 1;
    }
    for (int q = kr0; q < kr1; q++) {
      const double *r = R + NREC * rec_by_cluster[q];
      const FiberNumerics::ContactState &st = result.contacts[q - kr0];
      if (r[14] > 0.0) stats[st.stick ? 0 : 1] += 1.0;
      if (r[19] > 0.0) stats[6] += 1.0;
      // change of the gap per step, the accuracy control of MODEL.md 7.1
      // (|dh| small against b); in units of the gap's distance
      stats[7] = std::max(stats[7], std::fabs(st.hdot) * dt);
      // contact force on b from the solve: friction + change of an implicit
      // normal force
      const Eigen::Vector3d fb = st.f + st.dfn * vec(r + 10), dx = vec(r + 16);
      // (x_a - x_b) F_a with F_a = -f: dx f, symmetrised (MODEL.md 5.4 c)
      if (rank0) {
        virial[0] += dx[0] * fb[0];
        virial[1] += dx[1] * fb[1];
        virial[2] += dx[2] * fb[2];
        virial[3] += 0.5 * (dx[0] * fb[1] + dx[1] * fb[0]);
        virial[4] += 0.5 * (dx[0] * fb[2] + dx[2] * fb[0]);
        virial[5] += 0.5 * (dx[1] * fb[2] + dx[2] * fb[1]);
      }
      const int ma = atom->map(static_cast<tagint>(r[0])), mb = atom->map(static_cast<tagint>(r[1]));
      if (ma >= 0 && ma < nlocal) {
        for (int d = 0; d < 3; d++) ffric[ma][d] -= fb[d];
        ffric[ma][3] += st.stick && r[14] > 0.0;
      }
      if (mb >= 0 && mb < nlocal) {
        for (int d = 0; d < 3; d++) ffric[mb][d] += fb[d];
        ffric[mb][3] += st.stick && r[14] > 0.0;
      }
    }
    stats[2] = std::max(stats[2], static_cast<double>(result.iterations));
    stats[3] = std::max(stats[3], result.residual);
    stats[5] = std::max(stats[5], static_cast<double>(kb1 - kb0));
    nclusters++;
    kb0 = kb1;
    kr0 = kr1;
  }
  stats[4] = nclusters;
}
