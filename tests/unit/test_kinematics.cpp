// SPDX-License-Identifier: GPL-2.0-only
// Quaternion exponential map, ambient flow of the deforming box, segment velocity.
#include "fiber_flow.h"
#include "fiber_quaternion.h"
#include "fiber_segment_velocity.h"

#include <Eigen/Geometry>
#include <cmath>
#include <gtest/gtest.h>

using namespace FiberNumerics;

TEST(Quaternion, AxisOfIdentityIsE3)
{
  const double q[4] = {1, 0, 0, 0};
  EXPECT_TRUE(quat_axis(q).isApprox(Eigen::Vector3d(0, 0, 1)));
}

TEST(Quaternion, ExpMapIsExactRotationForConstantOmega)
{
  // constant omega: n steps of exp(dt w/2) equal one rotation by |w| n dt
  double q[4] = {std::cos(0.3), std::sin(0.3) / std::sqrt(2.0), 0.0, std::sin(0.3) / std::sqrt(2.0)};
  const Eigen::Quaterniond q0(q[0], q[1], q[2], q[3]);
  const double w[3] = {0.4, -1.1, 0.7};
  const double dt = 1e-3;
  const int n = 5000;
  for (int k = 0; k < n; k++) quat_advance(q, w, dt);
  const Eigen::Vector3d wv(w[0], w[1], w[2]);
  const Eigen::Quaterniond R(Eigen::AngleAxisd(wv.norm() * n * dt, wv.normalized()));
  const Eigen::Quaterniond expect = R * q0;
  const double dot = std::fabs(expect.w() * q[0] + expect.x() * q[1] + expect.y() * q[2] + expect.z() * q[3]);
  EXPECT_NEAR(dot, 1.0, 1e-12);
  EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-15);
}

TEST(Quaternion, AxisFollowsOmegaCrossP)
{
  // p(t+dt) - p(t) = dt w x p + O(dt^2): the lab-frame convention of 2.8
  double q[4] = {0.9, 0.1, -0.3, 0.2};
  const double n = std::sqrt(0.81 + 0.01 + 0.09 + 0.04);
  for (double &c : q) c /= n;
  const Eigen::Vector3d p0 = quat_axis(q);
  const double w[3] = {0.3, 0.5, -0.2};
  const double dt = 1e-6;
  quat_advance(q, w, dt);
  const Eigen::Vector3d dp = (quat_axis(q) - p0) / dt;
  EXPECT_TRUE(dp.isApprox(Eigen::Vector3d(w[0], w[1], w[2]).cross(p0), 1e-5));
}

TEST(Quaternion, SeriesBranchMatchesTrigonometry)
{
  // below half-angle 0.05 the update uses Taylor series; compare both sides
  // of the switch and deep inside it with the trigonometric values
  for (double theta : {1e-9, 1e-4, 0.02, 0.0999999, 0.1000001, 0.5}) {
    double q[4] = {1, 0, 0, 0};
    const double w[3] = {theta, 0, 0};
    quat_advance(q, w, 1.0);
    EXPECT_NEAR(q[0], std::cos(0.5 * theta), 4.5e-16) << theta;    // 2 ulp: normalisation
    EXPECT_NEAR(q[1], std::sin(0.5 * theta), 4.5e-16) << theta;
  }
}

TEST(Flow, SimpleShearFromXzTilt)
{
  // fix deform xz erate g: h_rate[4] = g * zprd, U = (g (z - zlo), 0, 0)
  const double g = 0.7, h[6] = {10, 12, 8, 0, 3.0, 0}, hr[6] = {0, 0, 0, 0, g * 8, 0};
  const double hlo[3] = {0, 0, 0}, lo[3] = {-1, -2, -4};
  const AmbientFlow f = ambient_flow(h, hr, hlo, lo);
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  G(0, 2) = g;
  EXPECT_TRUE(f.Gamma.isApprox(G, 1e-15));
  EXPECT_TRUE(f.Omega.isApprox(Eigen::Vector3d(0, g / 2, 0), 1e-15));
  EXPECT_NEAR(f.E(0, 2), g / 2, 1e-15);
  EXPECT_TRUE(f.velocity(Eigen::Vector3d(1, 1, 0)).isApprox(Eigen::Vector3d(4 * g, 0, 0), 1e-15));
}

TEST(Flow, GeneralDeformationMatchesStreamingVelocity)
{
  // U(x) = Hdot lamda + h_ratelo with lamda = H^-1 (x - lo), as LAMMPS does
  const double h[6] = {10, 12, 8, 1.5, -2.0, 0.5}, hr[6] = {0.3, -0.2, 0.1, 0.4, 0.9, -0.6};
  const double hlo[3] = {-0.15, 0.1, -0.05}, lo[3] = {-5, -6, -4};
  const AmbientFlow f = ambient_flow(h, hr, hlo, lo);
  const Eigen::Vector3d x(1.0, -2.0, 3.0);
  const Eigen::Vector3d d = x - Eigen::Vector3d(lo[0], lo[1], lo[2]);
  const double l2 = d[2] / h[2], l1 = (d[1] - h[3] * l2) / h[1], l0 = (d[0] - h[5] * l1 - h[4] * l2) / h[0];
  const Eigen::Vector3d u(hr[0] * l0 + hr[5] * l1 + hr[4] * l2 + hlo[0], hr[1] * l1 + hr[3] * l2 + hlo[1],
                          hr[2] * l2 + hlo[2]);
  EXPECT_TRUE(f.velocity(x).isApprox(u, 1e-14));
}

TEST(SegmentVelocity, TorqueFreeRotationIsJeffery)
{
  // pdot = Omega x p + lambda (E p - (p.E.p) p)   (MODEL.md 3.3)
  const double h[6] = {10, 10, 10, 0, 0, 0}, hr[6] = {0, 0, 0, 0, 10, 0}, z[3] = {0, 0, 0};
  const AmbientFlow f = ambient_flow(h, hr, z, z);
  const SegmentMobility m = segment_mobility(1.0, 10.5, 1.0);
  const Eigen::Vector3d p = Eigen::Vector3d(0.3, 0.5, 0.8).normalized();
  Eigen::Vector3d v, w;
  segment_velocity(f, m, Eigen::Vector3d(1, 2, 3), p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), v, w);
  const Eigen::Vector3d Ep = f.E * p;
  const Eigen::Vector3d pdot = f.Omega.cross(p) + m.lambda * (Ep - p.dot(Ep) * p);
  EXPECT_TRUE(w.cross(p).isApprox(pdot, 1e-14));
  EXPECT_TRUE(v.isApprox(Eigen::Vector3d(3, 0, 0), 1e-14));
}
