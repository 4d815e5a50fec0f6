// SPDX-License-Identifier: GPL-2.0-only
// Constraint solve of a cluster of segments coupled by ball joints and by
// static-friction contacts (MODEL.md 2.7, 7.5 algorithm A): unknowns are the
// joint forces and the tangential forces of the sticking contacts, rows are
// joint closure and zero tangential relative velocity at the contact points;
// contacts whose force leaves the Coulomb disc |f| <= mu_s F_N slide with the
// kinetic force mu_k F_N against the sliding direction. LAMMPS-free;
// groundwork for the friction rows of pair fiber/friction (dense solve:
// moderate clusters).
#ifndef FIBER_CLUSTER_H
#define FIBER_CLUSTER_H

#include "fiber_flow.h"
#include "fiber_resistance.h"

#include <Eigen/Core>
#include <vector>

namespace FiberNumerics {

struct ClusterBody {              // one segment, in the cluster's frame
  Eigen::Vector3d x, p;
  double l;
  SegmentMobility m;
  Eigen::Vector3d F, T;           // known forces and torques (normal contact forces included)
};

struct ClusterJoint {             // + end of body a meets - end of body b
  int a, b;
};

struct ClusterContact {
  int a, b;                       // bodies; the friction force +f acts on b, -f on a
  Eigen::Vector3d ra, rb;         // contact point relative to each body's centre
  Eigen::Vector3d n;              // unit normal (from a to b)
  double fn;                      // normal force magnitude (bound of the Coulomb disc)
  double mu_s, mu_k;
  Eigen::Vector3d image_velocity; // velocity to add to b's (Lees-Edwards image of b), else 0
};

struct ContactState {
  bool stick;
  Eigen::Vector3d f;              // friction force on b (tangential)
  Eigen::Vector3d slip;           // tangential relative velocity of b against a
};

struct ClusterResult {
  std::vector<Eigen::Vector3d> Fc, Tc;    // constraint forces/torques on the bodies
  std::vector<ContactState> contacts;
  int iterations = 0;                     // active-set passes
  double residual = 0.0;                  // largest violation of the solved rows
};

void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out);

}    // namespace FiberNumerics

#endif
