/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   Static friction of pair_style fiber/friction inside the velocity solve of
   fix fiber/inertialess (MODEL.md 2.7, 7.5 algorithm A, 7.9 step 4).

   Algorithm: the pair's force evaluation records every contact of a type pair
   with mu_s > 0 (tags, contact levers, normal, F_N, and the displacement to
   the image of the partner). At each solve
     1. the records of all ranks are gathered on every rank (allgatherv) and
        sorted by (tag, tag, image): fibers linked by such contacts form
        clusters (union-find over fiber IDs);
     2. the segments of clustered fibers (position, orientation, forces,
        rest rotations) are gathered on every rank, sorted by tag;
     3. every rank solves every cluster with the same sparse active-set solve
        (fiber_cluster.h) on the same data, so all ranks agree and the result
        does not depend on the number of ranks or the order of the contacts;
        joints and contacts across a (sheared) periodic boundary get the
        image velocity Gamma S of their lattice shift S;
     4. each rank keeps the constraint forces of the segments it owns.
   Fibers outside clusters keep the per-fiber chain solve of fix fiber/joint.
   Convergence: the active set stops when no sticking contact needs more than
   mu_s F_N (at most one pass per contact, MODEL.md 7.5); each pass is a
   direct sparse LDL^T solve, its residual is round-off and is reported.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_FIBER_FRICTION_CLUSTERS_H
#define LMP_PAIR_FIBER_FRICTION_CLUSTERS_H

#include "pointers.h"
#include "fiber_cluster.h"

#include <vector>

namespace LAMMPS_NS {

class FrictionClusters : protected Pointers {
 public:
  explicit FrictionClusters(class LAMMPS *);
  ~FrictionClusters() override;

  // the pair's force evaluation: forget, then record the contacts
  void clear_records() { records.clear(); }
  void add_record(tagint ta, tagint tb, tagint ma, tagint mb, const double *ra, const double *rb,
                  const double *n, double fn, double mu_s, double mu_k, const double *dx, double compliance);

  // 1: gather the records and find the clusters (before the joint solve,
  // which then skips clustered fibers), 2-4: solve them
  void prepare();
  const std::vector<char> &clustered_fibers() const { return clustered_mol; }
  void solve(const FiberNumerics::AmbientFlow &flow, class FixFiberInertialess *integ, class FixFiberJoint *joint);

  // per owned atom after solve(): in a cluster, and then its constraint force
  // and torque (joints, hinges, friction); friction force and sticking
  // contacts (for the contact stress and compute fiber/contact/atom)
  bool in_cluster(int i) const { return member[i] != 0; }
  double **cforce;      // nmax x 6: F, T
  double **ffric;       // nmax x 4: contact force of the solve (friction and the change of
                        // implicit normal forces), number of sticking contacts
  double virial[6];     // friction part of the contact virial (rank 0 holds it all)
  // 1 sticking, 2 sliding contacts, 3 active-set passes (max over clusters),
  // 4 max residual, 5 clusters, 6 segments in the largest cluster, 7 contacts
  // with an implicit normal row, 8 largest |dh/dt| dt over the solved contacts
  double stats[8];

 private:
  std::vector<double> records, all_records, bodies_local, all_bodies;
  std::vector<int> counts, displs, order, body_order, cluster_of_body, local_index, by_cluster, rec_by_cluster;
  std::vector<tagint> body_tags;
  std::vector<int> fiber_slot, parent;    // per fiber ID: slot in the union-find; per slot: parent
  std::vector<tagint> slot_mol;
  std::vector<char> clustered_mol, member;
  int nmax;
  std::vector<FiberNumerics::ClusterBody> cb;
  std::vector<FiberNumerics::ClusterJoint> cj;
  std::vector<FiberNumerics::ClusterContact> cc;
  std::vector<int> cc_record;
  FiberNumerics::ClusterResult result;
  FiberNumerics::ClusterSolver solver;

  void allgather(const std::vector<double> &mine, std::vector<double> &all);
  int find(int s);
  Eigen::Vector3d lattice_shift(const Eigen::Vector3d &d) const;
  int body_of(tagint tag) const;
};

}    // namespace LAMMPS_NS

#endif
