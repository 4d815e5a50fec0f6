// SPDX-License-Identifier: GPL-2.0-only
// Unit quaternions (w, x, y, z), body -> lab, body axis e3 = segment axis p.
// MODEL.md 2.8 (kinematics) and 7.4 (exponential-map update). LAMMPS-free.
#ifndef FIBER_QUATERNION_H
#define FIBER_QUATERNION_H

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace FiberNumerics {

// p = R(q) e3
inline Eigen::Vector3d quat_axis(const double q[4])
{
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {2.0 * (x * z + w * y), 2.0 * (y * z - w * x), w * w - x * x - y * y + z * z};
}

// q <- exp(dt/2 omega) (x) q, renormalised; omega in the lab frame.
// exp(theta/2 n) = (cos(theta/2), sin(theta/2) n), theta = |omega| dt.
inline void quat_advance(double q[4], const double omega[3], double dt)
{
  const double wx = omega[0] * dt, wy = omega[1] * dt, wz = omega[2] * dt;
  const double theta = std::sqrt(wx * wx + wy * wy + wz * wz);
  if (theta == 0.0) return;    // no rotation: q stays exactly as it is
  const double half = 0.5 * theta, h2 = half * half;
  // s = sin(half)/theta and c = cos(half). A step rotates by |omega| dt << 1,
  // where the Taylor series to h^8 is exact to round-off (truncation
  // < h^10/4e7 < 1e-19 for half < 0.05) and avoids two transcendental calls
  double s, c;
  if (half < 0.05) {
    s = 0.5 * (1.0 - h2 / 6.0 * (1.0 - h2 / 20.0 * (1.0 - h2 / 42.0 * (1.0 - h2 / 72.0))));
    c = 1.0 - h2 / 2.0 * (1.0 - h2 / 12.0 * (1.0 - h2 / 30.0 * (1.0 - h2 / 56.0)));
  } else {
    s = std::sin(half) / theta;
    c = std::cos(half);
  }
  const double dw = c, dx = s * wx, dy = s * wy, dz = s * wz;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  double r[4] = {dw * w - dx * x - dy * y - dz * z, dw * x + dx * w + dy * z - dz * y,
                 dw * y - dx * z + dy * w + dz * x, dw * z + dx * y - dy * x + dz * w};
  // the update of a unit q is unit to round-off: one Newton step for
  // 1/sqrt(n2) near 1, (3 - n2)/2, is then exact (error (n2 - 1)^2) and
  // spares the square root and the division of every segment and step
  const double n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
  const double inv = std::fabs(n2 - 1.0) < 1e-6 ? 0.5 * (3.0 - n2) : 1.0 / std::sqrt(n2);
  for (int k = 0; k < 4; ++k) q[k] = r[k] * inv;
}

}    // namespace FiberNumerics

#endif
