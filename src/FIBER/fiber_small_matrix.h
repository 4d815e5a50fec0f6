// SPDX-License-Identifier: GPL-2.0-only
// Small 3x3 helpers of the constraint solves. LAMMPS-free.
#ifndef FIBER_SMALL_MATRIX_H
#define FIBER_SMALL_MATRIX_H

#include <Eigen/Core>

namespace FiberNumerics {

// [a]x with [a]x b = a x b
inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d &a)
{
  Eigen::Matrix3d m;
  m << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  return m;
}

// par pp + perp (1 - pp): a mobility (or resistance) of an axisymmetric body
inline Eigen::Matrix3d axial(const Eigen::Vector3d &p, double par, double perp)
{
  return perp * Eigen::Matrix3d::Identity() + (par - perp) * p * p.transpose();
}

}    // namespace FiberNumerics

#endif
