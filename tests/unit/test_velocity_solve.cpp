// SPDX-License-Identifier: GPL-2.0-only
// VelocitySolve: the heun predictor starts each contact from the state it
// had in the step's first (Full) solve, found by its identity (atom IDs and
// image), not by its place in the list (the predictor's force evaluation
// gives another contact set, in another order); a contact new in the
// predictor starts sticking.
#include "fiber_velocity_solve.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

using namespace FiberNumerics;

namespace {
const AmbientFlow still;

// three free segments: a along x at the origin, b along y above it pushed
// along +x, c along y below it pushed along -x
void three_segments(VelocitySolve &s, double push)
{
  s.begin(0, 0);
  const Eigen::Vector3d x[3] = {{0, 0, 0}, {0.3, 0.2, 0.2}, {-0.3, -0.2, -0.2}};
  const Eigen::Vector3d p[3] = {{1, 0, 0}, {0, 1, 0}, {0, 1, 0}};
  const double F[3] = {0.0, push, -push};
  for (int k = 0; k < 3; k++) {
    const int b = s.add_chain(1);
    ChainLink &L = s.body(b);
    L.x = x[k];
    L.p = p[k];
    L.q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p[k]);
    L.l = 1.0;
    L.m = segment_mobility(1.0, 10.0, 1.0);
    L.F = Eigen::Vector3d(F[k], 0, 0);
    L.T = Eigen::Vector3d::Zero();
  }
}

ClusterContact contact(int a, int b, std::int64_t ta, std::int64_t tb, const Eigen::Vector3d &ra,
                       const Eigen::Vector3d &rb, const Eigen::Vector3d &n, double mu_s)
{
  ClusterContact c{a, b, ra, rb, n, 1.0, mu_s, 0.0, Eigen::Vector3d::Zero()};
  c.tag_a = ta;
  c.tag_b = tb;
  return c;
}
}    // namespace

TEST(VelocitySolve, PredictorFindsEachContactByIdentity)
{
  VelocitySolve s;
  s.dt = 0.01;
  // Full: X = a-b (atoms 1-2) slides (mu_s small), Z = a-c (1-3) sticks
  three_segments(s, 0.3);
  const ClusterContact X = contact(0, 1, 1, 2, {0.3, 0, 0}, {0, -0.2, 0}, {0, 0, 1}, 1e-3);
  const ClusterContact Z = contact(0, 2, 1, 3, {-0.3, 0, 0}, {0, 0.2, 0}, {0, 0, -1}, 50.0);
  s.add_contact(X);
  s.add_contact(Z);
  ASSERT_TRUE(s.solve(still, VelocitySolve::Stage::Full));
  ASSERT_FALSE(s.contact(0).stick);
  ASSERT_TRUE(s.contact(1).stick);
  // predictor: Y = b-c (2-3) is new and first, X second, now with a large
  // mu_s, Z gone. X must start (and so stay) sliding, Y start sticking
  three_segments(s, 0.3);
  ClusterContact X2 = X;
  X2.mu_s = 50.0;
  s.add_contact(contact(1, 2, 2, 3, {0, 0.1, 0}, {0, -0.1, 0}, {0, 0, -1}, 50.0));
  s.add_contact(X2);
  ASSERT_TRUE(s.solve(still, VelocitySolve::Stage::Predictor));
  EXPECT_TRUE(s.contact(0).stick);
  EXPECT_FALSE(s.contact(1).stick);
  // the same predictor from a cold start: X sticks with the large mu_s
  three_segments(s, 0.3);
  s.add_contact(contact(1, 2, 2, 3, {0, 0.1, 0}, {0, -0.1, 0}, {0, 0, -1}, 50.0));
  s.add_contact(X2);
  ASSERT_TRUE(s.solve(still, VelocitySolve::Stage::Full));
  EXPECT_TRUE(s.contact(1).stick);
}

namespace {
// fiber k of six: three segments of its own length along its own axis, a
// force on its ends (so that no fiber's joint system is a rotated copy of
// another's)
void add_fiber(VelocitySolve &s, int k, int keep_slot)
{
  const Eigen::Vector3d p = Eigen::Vector3d(1.0, 0.3 * k - 0.7, 0.2 * (k % 3) - 0.2).normalized();
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p);
  const int b0 = s.add_chain(3, keep_slot);
  for (int i = 0; i < 3; i++) {
    ChainLink &L = s.body(b0 + i);
    L.p = p;
    L.q = q;
    L.l = 1.0 + 0.15 * k;
    L.x = Eigen::Vector3d(0, 8.0 * k, 0) + 2.0 * L.l * i * p;
    L.m = segment_mobility(1.0, 10.0, 1.0);
    L.F = i == 1 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.1 * (i - 1), 0.2, -0.05 * k);
    L.T = Eigen::Vector3d::Zero();
    if (i < 2) s.joint(b0 + i) = {Eigen::Quaterniond::Identity(), 2.0, 3.0};
  }
}

// the predictor's input: fibers 1-4 alone (keep slots as in the Full solve),
// fibers 0 and 5 after them in contact (a cluster, as the exchange adds them)
void predictor_input(VelocitySolve &s)
{
  s.begin(1, 18);
  for (int k = 1; k <= 4; k++) add_fiber(s, k, 3 * k);
  add_fiber(s, 0, -1);
  add_fiber(s, 5, -1);
  s.add_contact(contact(12, 15, 1, 16, {0.5, 0, 0}, {-0.5, 0, 0}, {0, 1, 0}, 5.0));
}
}    // namespace

TEST(VelocitySolve, PredictorBatchesFollowTheirFibers)
{
  // Full: six fibers alone, 0-3 solved as a batch of four, 4-5 one by one
  VelocitySolve s;
  s.dt = 0.01;
  s.begin(1, 18);
  for (int k = 0; k < 6; k++) add_fiber(s, k, 3 * k);
  ASSERT_TRUE(s.solve(still, VelocitySolve::Stage::Full));
  // predictor: fiber 0 joined a cluster, so fibers 1-4 are now chains 0-3;
  // the batch of the Full solve must not be refined on them
  predictor_input(s);
  ASSERT_TRUE(s.solve(still, VelocitySolve::Stage::Predictor));
  VelocitySolve ref;
  ref.dt = 0.01;
  predictor_input(ref);
  ASSERT_TRUE(ref.solve(still, VelocitySolve::Stage::Full));
  double worst = 0.0, scale = 0.0;
  for (int b = 0; b < 12; b++) {
    worst = std::max({worst, (s.force(b) - ref.force(b)).norm(), (s.torque(b) - ref.torque(b)).norm()});
    scale = std::max(scale, ref.force(b).norm());
  }
  ASSERT_GT(scale, 1e-3);
  EXPECT_LT(worst, 1e-12 * scale);
}
