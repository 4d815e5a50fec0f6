// SPDX-License-Identifier: GPL-2.0-only
// Periodic images in a (sheared) triclinic box, LAMMPS's h = (xprd, yprd,
// zprd, yz, xz, xy): lattice vectors S = h n. Images of a segment across a
// sheared boundary move at Gamma S relative to it (MODEL.md 7.6). LAMMPS-free.
#ifndef FIBER_LATTICE_H
#define FIBER_LATTICE_H

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace FiberNumerics {

using LatticeImage = std::array<int, 3>;

inline Eigen::Vector3d lattice_vector(const double *h, const LatticeImage &n)
{
  return {h[0] * n[0] + h[5] * n[1] + h[4] * n[2], h[1] * n[1] + h[3] * n[2], h[2] * n[2]};
}

// the image n whose lattice vector is nearest to d (exact for |d| well
// below half the box, the case of joints and contacts)
inline LatticeImage nearest_image(const double *h_inv, const int *periodic, const Eigen::Vector3d &d)
{
  const double l[3] = {h_inv[0] * d[0] + h_inv[5] * d[1] + h_inv[4] * d[2], h_inv[1] * d[1] + h_inv[3] * d[2],
                       h_inv[2] * d[2]};
  LatticeImage n;
  for (int k = 0; k < 3; k++) n[k] = periodic[k] ? static_cast<int>(std::lround(l[k])) : 0;
  return n;
}

inline Eigen::Vector3d lattice_shift(const double *h, const double *h_inv, const int *periodic, const Eigen::Vector3d &d)
{
  return lattice_vector(h, nearest_image(h_inv, periodic, d));
}

}    // namespace FiberNumerics

#endif
