// SPDX-License-Identifier: GPL-2.0-only
// Velocity of one inertialess segment from its force/torque balance
// (MODEL.md 2.2-2.4): v = U(r) + M^t F,  w = Omega + lambda p x (E p) + M^r T.
// LAMMPS-free and allocation-free; the integrator calls it per segment.
#ifndef FIBER_SEGMENT_VELOCITY_H
#define FIBER_SEGMENT_VELOCITY_H

#include "fiber_flow.h"
#include "fiber_resistance.h"

#include <Eigen/Core>
#include <Eigen/Geometry>    // cross products

namespace FiberNumerics {

// apply mu_par pp + mu_perp (1 - pp) to a
inline Eigen::Vector3d axial_tensor_apply(const Eigen::Vector3d &p, double mu_par, double mu_perp,
                                          const Eigen::Vector3d &a)
{
  const double pa = p.dot(a);
  return mu_perp * a + (mu_par - mu_perp) * pa * p;
}

inline void segment_velocity(const AmbientFlow &flow, const SegmentMobility &m,
                             const Eigen::Vector3d &x, const Eigen::Vector3d &p,
                             const Eigen::Vector3d &F, const Eigen::Vector3d &T,
                             Eigen::Vector3d &v, Eigen::Vector3d &w)
{
  v = flow.velocity(x) + axial_tensor_apply(p, m.mu_t_par, m.mu_t_perp, F);
  w = flow.Omega + m.lambda * p.cross(flow.E * p) + axial_tensor_apply(p, m.mu_r_par, m.mu_r_perp, T);
}

}    // namespace FiberNumerics

#endif
