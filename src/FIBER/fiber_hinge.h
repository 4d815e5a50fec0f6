// SPDX-License-Identifier: GPL-2.0-only
// Bending/twisting hinge between consecutive segments (MODEL.md 4.2-4.3).
// Quaternions (w, x, y, z), body -> lab. LAMMPS-free.
#ifndef FIBER_HINGE_H
#define FIBER_HINGE_H

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace FiberNumerics {

inline Eigen::Quaterniond to_eigen(const double q[4])
{
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

// relative rotation Q_j = q_(j-1)^* (x) q_j (rotation of j in the frame of j-1)
inline Eigen::Quaterniond relative_rotation(const double qa[4], const double qb[4])
{
  return to_eigen(qa).conjugate() * to_eigen(qb);
}

// Q_eq = R_e1(theta) R_e3(phi): bend about body e1, then twist (MODEL.md 4.2)
inline Eigen::Quaterniond rest_rotation(double theta, double phi)
{
  const double ct = std::cos(0.5 * theta), st = std::sin(0.5 * theta);
  const double cp = std::cos(0.5 * phi), sp = std::sin(0.5 * phi);
  return Eigen::Quaterniond(ct * cp, st * cp, -st * sp, ct * sp);
}

// swing-twist angles of a relative rotation: theta = bend angle in [0, pi]
// (angle between the two axes), phi = twist 2 atan2(z, w) in (-pi, pi]
inline void bend_twist(const Eigen::Quaterniond &Q, double &theta, double &phi)
{
  const Eigen::Vector3d pz = Q * Eigen::Vector3d::UnitZ();
  theta = std::acos(std::max(-1.0, std::min(1.0, pz.z())));
  Eigen::Quaterniond q = Q;
  if (q.w() < 0) q.coeffs() *= -1.0;
  phi = 2.0 * std::atan2(q.z(), q.w());
  if (phi > M_PI) phi -= 2.0 * M_PI;
}

// rotation vector psi = Log(D), D = Q_eq^* Q (deviation in the body frame of
// segment j), with the sign of D chosen so that w >= 0 (MODEL.md 4.3, 7.4)
inline Eigen::Vector3d hinge_deviation(const Eigen::Quaterniond &Q, const Eigen::Quaterniond &Qeq)
{
  Eigen::Quaterniond D = Qeq.conjugate() * Q;
  if (D.w() < 0) D.coeffs() *= -1.0;
  const Eigen::Vector3d v = D.vec();
  const double s2 = v.squaredNorm(), w = D.w();
  // psi = 2 atan(s/w)/s v: for the small deviations of every step (t = s/w
  // < 0.1, rotations below 0.2 rad) the series of atan(t)/t to t^16 is exact
  // to round-off (next term < 1e-17) and saves the atan2 call
  const double t2 = s2 / (w * w);
  if (t2 < 0.01) {
    const double a = 1.0 - t2 * (1.0 / 3 - t2 * (1.0 / 5 - t2 * (1.0 / 7 - t2 * (1.0 / 9 - t2 * (1.0 / 11 -
                     t2 * (1.0 / 13 - t2 * (1.0 / 15 - t2 / 17)))))));
    return (2.0 * a / w) * v;
  }
  const double s = std::sqrt(s2);
  return (2.0 * std::atan2(s, w) / s) * v;
}

// Y_j = R_j diag(kb, kb, kt) psi_j, lab frame: torque +Y on segment j-1, -Y on j
inline Eigen::Vector3d hinge_torque(const Eigen::Quaterniond &qj, const Eigen::Vector3d &psi, double kb,
                                    double kt)
{
  return qj * Eigen::Vector3d(kb * psi.x(), kb * psi.y(), kt * psi.z());
}

}    // namespace FiberNumerics

#endif
