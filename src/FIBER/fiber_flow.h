// SPDX-License-Identifier: GPL-2.0-only
// Ambient linear flow of a deforming periodic box (MODEL.md 1.2, 7.6).
// LAMMPS-free: built from the box vectors h = (xprd, yprd, zprd, yz, xz, xy),
// their rates h_rate and the rate of the lower corner h_ratelo, exactly as
// LAMMPS's streaming velocity (compute temp/deform, fix nvt/sllod):
//   U(x) = Hdot H^-1 (x - lo) + h_ratelo,  Gamma = Hdot H^-1.
#ifndef FIBER_FLOW_H
#define FIBER_FLOW_H

#include <Eigen/Core>

namespace FiberNumerics {

struct AmbientFlow {
  Eigen::Matrix3d Gamma = Eigen::Matrix3d::Zero();    // velocity gradient, U_i = Gamma_ij x_j
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();        // rate of strain (Gamma + Gamma^T)/2
  Eigen::Vector3d Omega = Eigen::Vector3d::Zero();    // fluid rotation rate, W v = Omega x v
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();       // box lower corner
  Eigen::Vector3d u_lo = Eigen::Vector3d::Zero();     // streaming velocity at lo

  Eigen::Vector3d velocity(const Eigen::Vector3d &x) const { return Gamma * (x - lo) + u_lo; }
  bool is_zero() const { return Gamma.isZero(0.0) && u_lo.isZero(0.0); }
};

// h, h_rate: LAMMPS order (0 xprd, 1 yprd, 2 zprd, 3 yz, 4 xz, 5 xy)
AmbientFlow ambient_flow(const double h[6], const double h_rate[6], const double h_ratelo[3],
                         const double boxlo[3]);

}    // namespace FiberNumerics

#endif
