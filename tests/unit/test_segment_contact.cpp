// SPDX-License-Identifier: GPL-2.0-only
// Closest points of two segment axes (MODEL.md 2.6) against brute force.
#include "fiber_segment_contact.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <random>

using namespace FiberNumerics;

namespace {
// minimum over a grid of (s, t): an upper bound of the true minimum, within
// the grid's Lipschitz error 2 h of it
double grid_min(const Eigen::Vector3d &ri, const Eigen::Vector3d &pi, double li, const Eigen::Vector3d &rj,
                const Eigen::Vector3d &pj, double lj, int m, double &h)
{
  double best = 1e300;
  h = 2.0 * std::max(li, lj) / m;
  for (int a = 0; a <= m; a++)
    for (int b = 0; b <= m; b++) {
      const double s = -li + 2.0 * li * a / m, t = -lj + 2.0 * lj * b / m;
      best = std::min(best, ((rj + t * pj) - (ri + s * pi)).norm());
    }
  return best;
}
}    // namespace

TEST(SegmentContact, MatchesBruteForceOnRandomPairs)
{
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.3, 1.5);
  for (int k = 0; k < 150; k++) {
    const Eigen::Vector3d ri(g(rng), g(rng), g(rng)), rj(g(rng), g(rng), g(rng));
    const Eigen::Vector3d pi = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    Eigen::Vector3d pj = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    if (k % 5 == 0) pj = (k % 10 == 0 ? 1.0 : -1.0) * pi;    // exactly parallel
    const double li = u(rng), lj = u(rng);
    const SegmentContact c = segment_contact(ri, pi, li, rj, pj, lj);
    double h;
    const double ref = grid_min(ri, pi, li, rj, pj, lj, 600, h);
    EXPECT_LE(c.d, ref + 1e-12) << k;
    EXPECT_GE(c.d, ref - 2 * h) << k;
    EXPECT_LE(std::fabs(c.s), li + 1e-15);
    EXPECT_LE(std::fabs(c.t), lj + 1e-15);
    EXPECT_NEAR((c.cj - c.ci).norm(), c.d, 1e-14);
    if (c.d > 0) EXPECT_LT((c.n - (c.cj - c.ci) / c.d).norm(), 1e-14);
  }
}

TEST(SegmentContact, SpecialConfigurations)
{
  const Eigen::Vector3d ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1);
  // parallel side by side, overlapping by [0, 1] along x: midpoint of the overlap
  SegmentContact c = segment_contact({0, 0, 0}, ex, 1.0, {1.0, 0.3, 0}, ex, 1.0);
  EXPECT_NEAR(c.d, 0.3, 1e-15);
  EXPECT_NEAR(c.s, 0.5, 1e-15);
  EXPECT_NEAR(c.t, -0.5, 1e-15);
  EXPECT_TRUE(c.n.isApprox(ey, 1e-15));
  // antiparallel, same geometry
  c = segment_contact({0, 0, 0}, ex, 1.0, {1.0, 0.3, 0}, -ex, 1.0);
  EXPECT_NEAR(c.s, 0.5, 1e-15);
  EXPECT_NEAR(c.t, 0.5, 1e-15);
  // collinear, ends touching: contact at the shared end
  c = segment_contact({0, 0, 0}, ex, 1.0, {2.0, 0, 0}, ex, 1.0);
  EXPECT_NEAR(c.d, 0.0, 1e-15);
  EXPECT_NEAR(c.s, 1.0, 1e-15);
  EXPECT_NEAR(c.t, -1.0, 1e-15);
  // collinear with a gap: nearest ends
  c = segment_contact({0, 0, 0}, ex, 1.0, {2.5, 0, 0}, ex, 1.0);
  EXPECT_NEAR(c.d, 0.5, 1e-15);
  EXPECT_TRUE(c.n.isApprox(ex, 1e-15));
  // T-shape, end of j touching the middle of i
  c = segment_contact({0, 0, 0}, ex, 1.0, {0.2, 0, 1.0}, ez, 1.0);
  EXPECT_NEAR(c.d, 0.0, 1e-15);
  EXPECT_NEAR(c.s, 0.2, 1e-15);
  // crossing axes: d = 0, normal perpendicular to both
  c = segment_contact({0, 0, 0}, ex, 1.0, {0, 0, 0}, ey, 1.0);
  EXPECT_EQ(c.d, 0.0);
  EXPECT_NEAR(std::fabs(c.n.dot(ez)), 1.0, 1e-15);
}

TEST(SegmentContact, ContactPointIsContinuousThroughParallel)
{
  // turn j through the parallel position in small steps: the contact point
  // must not jump (MODEL.md 2.6), distances stay within the force range
  const Eigen::Vector3d ri(0, 0, 0), pi(1, 0, 0), rj(0.4, 0.2, 0.0);
  double prev_s = 0, max_jump = 0;
  bool first = true;
  // coplanar and nearly parallel: the exact minimiser sits at one end for
  // ang < 0 and at the other for ang > 0; the blend over D in [1e-10, 2e-10]
  // (|ang| in [1e-5, 1.4e-5]) must carry it across without a jump
  for (int k = -3000; k <= 3000; k++) {
    const double ang = 1e-8 * k;
    const Eigen::Vector3d pj(std::cos(ang), std::sin(ang), 0.0);
    const SegmentContact c = segment_contact(ri, pi, 1.0, rj, pj, 1.0);
    if (!first) max_jump = std::max(max_jump, std::fabs(c.s - prev_s));
    prev_s = c.s;
    first = false;
    EXPECT_LE(std::fabs(c.d - 0.2), std::fabs(std::sin(ang)) + 1e-12);    // ends move by l sin(ang)
  }
  // over 4e-6 rad the point moves by half the overlap (0.3): ~1e-3 per 1e-8 rad
  // step for the smoothstep; a jump would show as one step of ~0.3-0.6
  EXPECT_LT(max_jump, 5e-3);
}
