// SPDX-License-Identifier: GPL-2.0-only
// Constraint solve of a cluster of segments coupled by ball joints (with
// their hinges) and by static-friction contacts (MODEL.md 2.5, 2.7, 7.2,
// 7.5 algorithm A): unknowns are the joint forces (and, with implicit hinges,
// the hinge torques) and the tangential forces of the sticking contacts; rows
// are joint closure, the linearly implicit hinge law, and zero tangential
// relative velocity at the contact points. Contacts whose force leaves the
// Coulomb disc |f| <= mu_s F_N slide with the kinetic force mu_k F_N against
// the sliding. W = J M J^T is sparse SPD: one sparse LDL^T per active-set
// pass. LAMMPS-free: the caller gives bodies in any periodic frame and the
// image velocities (Gamma times the lattice shift) that make rows across a
// sheared boundary consistent.
#ifndef FIBER_CLUSTER_H
#define FIBER_CLUSTER_H

#include "fiber_flow.h"
#include "fiber_resistance.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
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
  // velocity to add to b's: b is stored at x_b, its joint partner is its
  // image at x_b + S (S a lattice vector), moving at Gamma S more
  Eigen::Vector3d image_velocity = Eigen::Vector3d::Zero();
  // hinge (MODEL.md 4.3, 7.2): torque Y^n (+Y on a, -Y on b); implicit: rows
  // omega_a - omega_b + C (Y^(n+1) - Y^n) = 0 with compliance C = (dt K)^-1
  bool implicit = false;
  Eigen::Vector3d Y = Eigen::Vector3d::Zero();
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
};

// hinge of joint J from the orientations of its bodies, the rest rotation
// and the stiffnesses (infinite: rigid, implicit only), as ChainSolver does
void set_hinge(ClusterJoint &J, const Eigen::Quaterniond &qa, const Eigen::Quaterniond &qb,
               const Eigen::Quaterniond &rest, double kb, double kt, bool implicit, double dt);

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
  std::vector<Eigen::Vector3d> Fc, Tc;    // constraint forces/torques on the bodies (hinges included)
  std::vector<ContactState> contacts;
  int iterations = 0;                     // active-set passes
  double residual = 0.0;                  // largest violation of the solved rows
  bool ok = true;                         // false: W was not positive definite
};

void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out);

}    // namespace FiberNumerics

#endif
