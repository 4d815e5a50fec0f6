// SPDX-License-Identifier: GPL-2.0-only
// Closest points of the axes of two spherocylinder segments and their gap
// (MODEL.md 2.6). LAMMPS-free.
#ifndef FIBER_SEGMENT_CONTACT_H
#define FIBER_SEGMENT_CONTACT_H

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace FiberNumerics {

struct SegmentContact {
  double s, t;           // axial coordinates of the closest points on i and j
  Eigen::Vector3d ci, cj;    // the closest points r_i + s p_i, r_j + t p_j
  double d;              // their distance
  Eigen::Vector3d n;     // unit normal from i to j (arbitrary but fixed if d = 0)
};

// Segments {ri + s pi : |s| <= li} and {rj + t pj : |t| <= lj}, unit axes.
// Exact minimiser (two-stage clamp, Ericson 2005 5.1.9). For (nearly)
// parallel axes, D = 1 - (pi.pj)^2 < PARALLEL, the minimiser is not unique
// and jumps between the ends as the axes turn; there the midpoint of the
// overlap of the two projections is used, blended smoothly into the exact
// point over PARALLEL < D < 2 PARALLEL, so the contact point is continuous.
SegmentContact segment_contact(const Eigen::Vector3d &ri, const Eigen::Vector3d &pi, double li,
                               const Eigen::Vector3d &rj, const Eigen::Vector3d &pj, double lj);

constexpr double PARALLEL = 1.0e-10;

}    // namespace FiberNumerics

#endif
