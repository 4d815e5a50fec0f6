// SPDX-License-Identifier: GPL-2.0-only
// Cluster solve with static friction (MODEL.md 7.5 algorithm A): stick holds
// the contact, slip obeys the Coulomb bound, mu_s = 0 is frictionless, the
// result does not depend on the order of the contacts, joints alone match the
// chain solve.
#include "fiber_chain.h"
#include "fiber_cluster.h"
#include "fiber_resistance.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

using namespace FiberNumerics;

namespace {
const AmbientFlow still;

// simple shear of rate 1 in a box of 100 (x velocity grows along z)
AmbientFlow shear_flow()
{
  const double h[6] = {100, 100, 100, 0, 0, 0}, hr[6] = {0, 0, 0, 0, 100, 0}, z[3] = {0, 0, 0};
  return ambient_flow(h, hr, z, z);
}

ClusterBody body(const Eigen::Vector3d &x, const Eigen::Vector3d &p, const Eigen::Vector3d &F = Eigen::Vector3d::Zero())
{
  return {x, p.normalized(), 1.0, segment_mobility(1.0, 10.0, 1.0), F, Eigen::Vector3d::Zero()};
}

// two crossed segments touching: a along x at the origin, b along y above
// it; contact 0.3 along a and -0.2 along b; b pushed along x
struct Pair2 {
  std::vector<ClusterBody> bodies;
  std::vector<ClusterContact> contacts;
  Pair2(double mu_s, double mu_k, double push)
  {
    bodies = {body({0, 0, 0}, {1, 0, 0}), body({0.3, 0.2, 0.2}, {0, 1, 0}, {push, 0, 0})};
    contacts = {{0, 1, {0.3, 0, 0}, {0, -0.2, 0}, {0, 0, 1}, 1.0, mu_s, mu_k, Eigen::Vector3d::Zero()}};
  }
};
}    // namespace

TEST(Cluster, StickHoldsTheContactPoint)
{
  Pair2 s(5.0, 0.0, 0.3);
  ClusterResult r;
  solve_cluster(still, s.bodies, {}, s.contacts, r);
  ASSERT_TRUE(r.contacts[0].stick);
  EXPECT_LT(r.contacts[0].slip.norm(), 1e-13);
  EXPECT_LE(r.contacts[0].f.norm(), 5.0 * 1.0);
  EXPECT_LT(std::fabs(r.contacts[0].f.dot(s.contacts[0].n)), 1e-13);    // tangential
  // the friction pair is equal and opposite: total constraint force zero
  EXPECT_LT((r.Fc[0] + r.Fc[1]).norm(), 1e-13);
  EXPECT_LT(r.residual, 1e-13);
  EXPECT_EQ(r.iterations, 1);
}

TEST(Cluster, SlipObeysTheCoulombBound)
{
  // the stick force needed exceeds mu_s F_N: the contact slides; with
  // mu_k = 0 (the paper) there is no friction force at all
  Pair2 s0(5.0, 0.0, 0.3);
  ClusterResult r0;
  solve_cluster(still, s0.bodies, {}, s0.contacts, r0);
  const double needed = r0.contacts[0].f.norm();
  ASSERT_GT(needed, 0.0);
  Pair2 s(0.5 * needed, 0.0, 0.3);
  ClusterResult r;
  solve_cluster(still, s.bodies, {}, s.contacts, r);
  EXPECT_FALSE(r.contacts[0].stick);
  EXPECT_EQ(r.contacts[0].f.norm(), 0.0);
  EXPECT_GT(r.contacts[0].slip.norm(), 1e-6);
  EXPECT_EQ(r.iterations, 2);
  // mu_k > 0: kinetic force at the bound, opposing the sliding of b
  Pair2 k(0.5 * needed, 0.25 * needed, 0.3);
  ClusterResult rk;
  solve_cluster(still, k.bodies, {}, k.contacts, rk);
  EXPECT_FALSE(rk.contacts[0].stick);
  EXPECT_NEAR(rk.contacts[0].f.norm(), 0.25 * needed, 1e-14);
  EXPECT_LT(rk.contacts[0].f.dot(rk.contacts[0].slip), 0.0);
  // ... which slows the sliding: the pass after the release solves with it
  // (its known forces changed, so the joints and contact rows are solved again)
  EXPECT_LT(rk.contacts[0].slip.norm(), r.contacts[0].slip.norm() - 1e-9);
}

TEST(Cluster, ZeroStaticFrictionIsFrictionless)
{
  // alone, a mu_s = 0 contact makes no rows
  Pair2 s(0.0, 0.0, 0.3);
  ClusterResult r;
  solve_cluster(still, s.bodies, {}, s.contacts, r);
  for (int b = 0; b < 2; b++) {
    EXPECT_EQ(r.Fc[b].norm(), 0.0);
    EXPECT_EQ(r.Tc[b].norm(), 0.0);
  }
  // next to a sticking contact, in the same solve: the mu_s = 0 contact
  // carries no force, and the solve is the one without it
  Pair2 p(5.0, 0.0, 0.3);
  std::vector<ClusterBody> bodies = p.bodies;
  bodies.push_back(body({0.5, -0.1, -0.2}, {0, 1, 0}, {-0.2, 0.1, 0}));
  std::vector<ClusterContact> with = p.contacts;
  with.push_back({0, 2, {0.5, 0, 0}, {0, 0.1, 0}, {0, 0, -1}, 1.0, 0.0, 0.0, Eigen::Vector3d::Zero()});
  ClusterResult r1, r0;
  solve_cluster(still, bodies, {}, with, r1);
  solve_cluster(still, bodies, {}, p.contacts, r0);
  ASSERT_TRUE(r1.contacts[0].stick);
  EXPECT_GT(r1.Fc[1].norm(), 1e-3);                 // the sticking contact does work
  EXPECT_EQ(r1.contacts[1].f.norm(), 0.0);
  EXPECT_GT(r1.contacts[1].slip.norm(), 1e-3);      // body 2 slides freely over body 0
  for (int b = 0; b < 3; b++) {
    EXPECT_LT((r1.Fc[b] - r0.Fc[b]).norm(), 1e-14);
    EXPECT_LT((r1.Tc[b] - r0.Tc[b]).norm(), 1e-14);
  }
  EXPECT_EQ(r1.Fc[2].norm(), 0.0);
}

namespace {
// k crossing segments on one (a star: every contact shares body 0), or a
// stack of k + 1 crossed segments, each touching the next (a path: contact
// i shares a body with i - 1 and i + 1 only); every contact sticks
struct ContactGraph {
  std::vector<ClusterBody> bodies;
  std::vector<ClusterContact> contacts;
  ContactGraph(int k, bool star)
  {
    bodies.push_back(body({0, 0, 0}, {1, 0, 0}));
    for (int i = 1; i <= k; i++) {
      const double x = star ? -0.4 + 0.8 * (i - 1) / (k - 1) : 0.0;
      const Eigen::Vector3d p = star || i % 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
      bodies.push_back(body({x, 0.01 * i, star ? 0.2 : 0.2 * i}, p, {0.01 * std::sin(i), 0.01 * std::cos(i), 0}));
      const int a = star ? 0 : i - 1;
      contacts.push_back({a, i, {x, 0, 0.1}, {0, -0.01 * i, -0.1}, {0, 0, 1}, 1.0, 20.0, 0.0, Eigen::Vector3d::Zero()});
    }
  }
};
}    // namespace

TEST(Cluster, FactorSizeOfAStarAndOfAPath)
{
  // contact rows couple in S where their contacts share a body. A star makes
  // S dense: its factor is the full lower triangle, n (n + 1) / 2 entries
  // and sum_j (n - j)^2 / 2 = n (n + 1) (2n + 1) / 12 multiply-adds, on the
  // dense and the sparse path alike. A path makes S block-tridiagonal
  // (2 x 2 blocks of friction rows), which the fill-reducing order
  // factorises without fill: k lower diagonal blocks of 3 entries and k - 1
  // off-diagonal ones of 4, and columns of 4 and 3 entries for every contact
  // but the last (2 and 1)
  const int k = 8, n = 2 * k;
  // every contact of a graph sticks, on its 2k friction rows
  const auto solve_sticking = [&](ClusterSolver &solver, const ContactGraph &g, ClusterResult &r) {
    solver.solve(still, g.bodies, {}, g.contacts, r);
    ASSERT_TRUE(r.ok);
    for (const auto &c : r.contacts) ASSERT_TRUE(c.stick);
    EXPECT_EQ(r.contact_rows, n);
  };
  for (const int dense_max : {1 << 30, 0}) {
    ClusterSolver solver;
    solver.schur_dense_max = dense_max;
    ClusterResult r;
    solve_sticking(solver, ContactGraph(k, true), r);
    EXPECT_EQ(r.factor_entries, n * (n + 1) / 2.0) << dense_max;
    EXPECT_EQ(r.factor_multiply_adds, n * (n + 1) * (2 * n + 1) / 12.0) << dense_max;
  }
  ClusterSolver sparse;
  sparse.schur_dense_max = 0;
  const ContactGraph path(k, false);
  ClusterResult r;
  solve_sticking(sparse, path, r);
  EXPECT_EQ(r.factor_entries, 3.0 * k + 4.0 * (k - 1));
  EXPECT_EQ(r.factor_multiply_adds, (k - 1) * (16.0 + 9.0) / 2.0 + (4.0 + 1.0) / 2.0);
  // no contact row: no factor
  ClusterResult none;
  sparse.solve(still, path.bodies, {}, {}, none);
  EXPECT_EQ(none.contact_rows, 0);
  EXPECT_EQ(none.factor_entries, 0.0);
}

TEST(Cluster, OrderOfContactsDoesNotMatter)
{
  std::vector<ClusterBody> bodies = {body({0, 0, 0}, {1, 0, 0}), body({0.3, 0.2, 0.2}, {0, 1, 0}, {0.3, 0.1, 0}),
                                     body({-0.4, 0.1, -0.2}, {0.2, 1, 0.1}, {-0.2, 0.3, 0})};
  std::vector<ClusterContact> c = {
      {0, 1, {0.3, 0, 0}, {0, -0.2, 0}, {0, 0, 1}, 1.0, 0.4, 0.1, Eigen::Vector3d::Zero()},
      {0, 2, {-0.4, 0, 0}, {0, -0.1, 0}, {0, 0, -1}, 0.7, 2.0, 0.0, Eigen::Vector3d::Zero()}};
  ClusterResult r1, r2;
  solve_cluster(still, bodies, {}, c, r1);
  std::swap(c[0], c[1]);
  solve_cluster(still, bodies, {}, c, r2);
  for (int b = 0; b < 3; b++) {
    EXPECT_LT((r1.Fc[b] - r2.Fc[b]).norm(), 1e-13);
    EXPECT_LT((r1.Tc[b] - r2.Tc[b]).norm(), 1e-13);
  }
  EXPECT_EQ(r1.contacts[0].stick, r2.contacts[1].stick);
  EXPECT_EQ(r1.contacts[1].stick, r2.contacts[0].stick);
}

TEST(Cluster, JointsAloneMatchTheChainSolve)
{
  // a three-segment chain in shear with ball joints only (no hinge torque)
  const AmbientFlow flow = shear_flow();
  const Eigen::Vector3d p0 = Eigen::Vector3d(0.3, 0.4, 0.8).normalized(), p1 = Eigen::Vector3d(0.2, 0.5, 0.8).normalized(),
                        p2 = Eigen::Vector3d(0.1, 0.5, 0.85).normalized();
  const Eigen::Vector3d x0(1, 2, 3), x1 = x0 + p0 + p1, x2 = x1 + p1 + p2;
  std::vector<ClusterBody> bodies = {body(x0, p0, {0.1, 0, 0}), body(x1, p1), body(x2, p2, {0, -0.2, 0.1})};
  ClusterResult r;
  solve_cluster(flow, bodies, {{0, 1}, {1, 2}}, {}, r);
  std::vector<ChainLink> links;
  for (const auto &b : bodies)
    links.push_back({b.x, b.p, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b.p), b.l, b.m, b.F, b.T});
  std::vector<ChainJoint> joints(2, {Eigen::Quaterniond::Identity(), 0.0, 0.0});
  // zero stiffness with rest = relative rotation: no hinge torque at all
  for (int k = 0; k < 2; k++) joints[k].rest = links[k].q.conjugate() * links[k + 1].q;
  ChainSolver solver;
  std::vector<Eigen::Vector3d> Fc, Tc;
  ChainDiagnostics d;
  solver.solve(flow, links, joints, HingeMode::Explicit, 0.01, Fc, Tc, d);
  for (int s = 0; s < 3; s++) {
    EXPECT_LT((Fc[s] - r.Fc[s]).norm(), 1e-11) << s;
    EXPECT_LT((Tc[s] - r.Tc[s]).norm(), 1e-11) << s;
  }
}

namespace {
// a three-segment bent chain in shear, with hinge stiffness and a rest shape
// different from the current one
struct BentChain {
  AmbientFlow flow;
  std::vector<ClusterBody> bodies;
  std::vector<ChainLink> links;
  std::vector<ChainJoint> joints;
  BentChain()
  {
    flow = shear_flow();
    const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 0.2, 0).normalized()));
    const Eigen::Quaterniond q1 = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
    const Eigen::Quaterniond q2 = q1 * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(0, 1, 0.3).normalized()));
    const Eigen::Quaterniond q[3] = {q0, q1, q2};
    Eigen::Vector3d x(1, 2, 3);
    for (int s = 0; s < 3; s++) {
      const Eigen::Vector3d p = q[s] * Eigen::Vector3d::UnitZ();
      if (s > 0) x += links[s - 1].p + p;
      const Eigen::Vector3d F = s == 0 ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d(0, -0.2, 0.1 * s);
      links.push_back({x, p, q[s], 1.0, segment_mobility(1.0, 10.0, 1.0), F, Eigen::Vector3d(0, 0.05 * s, 0)});
      bodies.push_back({x, p, 1.0, links.back().m, F, links.back().T});
    }
    const Eigen::Quaterniond rest(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
    joints = {{rest, 7.0, 4.0}, {rest, 7.0, 4.0}};
  }
  std::vector<ClusterJoint> cluster_joints(bool implicit, double dt) const
  {
    std::vector<ClusterJoint> cj(2);
    for (int k = 0; k < 2; k++) {
      cj[k].a = k;
      cj[k].b = k + 1;
      set_hinge(cj[k], links[k].q, links[k + 1].q, joints[k].rest, joints[k].kb, joints[k].kt, implicit, dt);
    }
    return cj;
  }
};
}    // namespace

TEST(Cluster, HingesMatchTheChainSolve)
{
  // explicit and linearly implicit hinges: same forces and torques as the
  // block-tridiagonal chain solve (round-off of two different factorisations)
  BentChain c;
  for (const bool implicit : {false, true}) {
    ClusterResult r;
    solve_cluster(c.flow, c.bodies, c.cluster_joints(implicit, 0.01), {}, r);
    ASSERT_TRUE(r.ok);
    ChainSolver solver;
    std::vector<Eigen::Vector3d> Fc, Tc;
    ChainDiagnostics d;
    solver.solve(c.flow, c.links, c.joints, implicit ? HingeMode::Implicit : HingeMode::Explicit, 0.01, Fc, Tc, d);
    for (int s = 0; s < 3; s++) {
      EXPECT_LT((Fc[s] - r.Fc[s]).norm(), 1e-10 * (1 + Fc[s].norm())) << s << " implicit " << implicit;
      EXPECT_LT((Tc[s] - r.Tc[s]).norm(), 1e-10 * (1 + Tc[s].norm())) << s << " implicit " << implicit;
    }
    EXPECT_LT(r.residual, 1e-11);
  }
}

TEST(Cluster, JointAcrossAShearedBoundary)
{
  // the last body stored one period up in z (S = (xz, 0, Lz)): with the image
  // velocity Gamma S of its joint partner the forces are those of the
  // unwrapped chain; without it they are not
  BentChain c;
  const Eigen::Vector3d S(7.0, 0.0, 100.0);
  std::vector<ClusterBody> shifted = c.bodies;
  shifted[2].x += S;
  ClusterResult r0, r1, r2;
  solve_cluster(c.flow, c.bodies, c.cluster_joints(true, 0.01), {}, r0);
  std::vector<ClusterJoint> cj = c.cluster_joints(true, 0.01);
  solve_cluster(c.flow, shifted, cj, {}, r2);
  cj[1].image_velocity = -(c.flow.Gamma * S);    // b's partner is at x_b - S
  solve_cluster(c.flow, shifted, cj, {}, r1);
  for (int s = 0; s < 3; s++) {
    EXPECT_LT((r0.Fc[s] - r1.Fc[s]).norm(), 1e-9 * (1 + r0.Fc[s].norm())) << s;
    EXPECT_LT((r0.Tc[s] - r1.Tc[s]).norm(), 1e-9 * (1 + r0.Tc[s].norm())) << s;
  }
  EXPECT_GT((r0.Fc[2] - r2.Fc[2]).norm(), 1.0);
}

TEST(Cluster, LongChainMatchesTheChainSolve)
{
  // 40 segments with implicit hinges: 234 joint rows in one chain
  const AmbientFlow flow = shear_flow();
  std::vector<ChainLink> links;
  std::vector<ClusterBody> bodies;
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 0.3, 0.2).normalized()));
  const Eigen::Quaterniond step(Eigen::AngleAxisd(0.15, Eigen::Vector3d(0.4, 1, 0).normalized()));
  Eigen::Vector3d x(0, 0, 0);
  for (int s = 0; s < 40; s++) {
    const Eigen::Vector3d p = q * Eigen::Vector3d::UnitZ();
    if (s > 0) x += links.back().p + p;
    const Eigen::Vector3d F(0.01 * std::sin(s), 0.02 * std::cos(s), 0.0);
    links.push_back({x, p, q, 1.0, segment_mobility(1.0, 10.0, 1.0), F, Eigen::Vector3d::Zero()});
    bodies.push_back({x, p, 1.0, links.back().m, F, Eigen::Vector3d::Zero()});
    q = (q * step).normalized();
  }
  const Eigen::Quaterniond rest(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  std::vector<ChainJoint> joints(39, {rest, 3.0, 2.0});
  std::vector<ClusterJoint> cj(39);
  for (int k = 0; k < 39; k++) {
    cj[k].a = k;
    cj[k].b = k + 1;
    set_hinge(cj[k], links[k].q, links[k + 1].q, rest, 3.0, 2.0, true, 0.01);
  }
  ClusterResult r;
  solve_cluster(flow, bodies, cj, {}, r);
  ChainSolver solver;
  std::vector<Eigen::Vector3d> Fc, Tc;
  ChainDiagnostics d;
  solver.solve(flow, links, joints, HingeMode::Implicit, 0.01, Fc, Tc, d);
  for (int s = 0; s < 40; s++) {
    EXPECT_LT((Fc[s] - r.Fc[s]).norm(), 1e-9 * (1 + Fc[s].norm())) << s;
    EXPECT_LT((Tc[s] - r.Tc[s]).norm(), 1e-9 * (1 + Tc[s].norm())) << s;
  }
}

TEST(Cluster, RedundantStickingContactsShareTheForce)
{
  // four sticking contacts between two bodies: 8 rows on 6 relative degrees
  // of freedom (J M J^T singular). The regularised, refined solve holds every
  // contact point and gives a finite, balanced force
  std::vector<ClusterBody> bodies = {body({0, 0, 0}, {1, 0, 0}), body({0, 0, 0.2}, {1, 0, 0}, {0.3, 0.1, 0})};
  std::vector<ClusterContact> c;
  for (const double s : {-0.9, -0.3, 0.3, 0.9})
    c.push_back({0, 1, {s, 0, 0.1}, {s, 0, -0.1}, {0, 0, 1}, 1.0, 50.0, 0.0, Eigen::Vector3d::Zero()});
  // dense S, and the sparse path, which factorises S_AA unregularised first
  // and must find the dependent rows by their pivots
  for (const int dense_max : {ClusterSolver::SCHUR_DENSE_MAX, 0}) {
    ClusterSolver solver;
    solver.schur_dense_max = dense_max;
    ClusterResult r;
    solver.solve(still, bodies, {}, c, r);
    ASSERT_TRUE(r.ok) << dense_max;
    if (dense_max == 0) EXPECT_EQ(r.factorisations, 2) << "S_AA itself (not positive definite or rejected by its pivots), then regularised";
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (const auto &st : r.contacts) {
      EXPECT_TRUE(st.stick);
      EXPECT_LT(st.slip.norm(), 1e-12) << dense_max;
      EXPECT_LT(st.f.norm(), 1.0) << dense_max;
      total += st.f;
    }
    // internal forces: the pair's constraint forces cancel, and the friction
    // on body 1 drags body 0 along (some of the push, not all of it)
    EXPECT_LT((r.Fc[0] + r.Fc[1]).norm(), 1e-12) << dense_max;
    EXPECT_LT((total + r.Fc[0]).norm(), 1e-12) << dense_max;
    EXPECT_GT(total.norm(), 0.0);
    EXPECT_LT(total.norm(), Eigen::Vector3d(0.3, 0.1, 0).norm());
    EXPECT_LT(r.residual, 1e-12) << dense_max;
  }
}

// a fifth contact beside the four redundant ones slides: the second pass
// releases its rows on the regularised factor of the first (at any cost,
// as above) and solves with the refinement of the regularised factor,
// like the dense path, which factorises again
TEST(Cluster, ReleasedRowsOnARegularisedFactor)
{
  std::vector<ClusterBody> bodies = {body({0, 0, 0}, {1, 0, 0}), body({0, 0, 0.2}, {1, 0, 0}, {0.3, 0.1, 0})};
  std::vector<ClusterContact> c;
  for (const double s : {-0.9, -0.3, 0.3, 0.9, 0.0})
    c.push_back({0, 1, {s, 0, 0.1}, {s, 0, -0.1}, {0, 0, 1}, 1.0, s == 0.0 ? 0.01 : 50.0, 0.0, Eigen::Vector3d::Zero()});
  ClusterSolver dense, sparse;
  sparse.schur_dense_max = 0;
  sparse.reuse_break_even = 1e-6;
  ClusterResult rd, rs;
  dense.solve(still, bodies, {}, c, rd);
  sparse.solve(still, bodies, {}, c, rs);
  ASSERT_TRUE(rd.ok && rs.ok);
  ASSERT_EQ(rs.iterations, 2);
  EXPECT_EQ(rd.iterations, 2);
  EXPECT_EQ(rs.factorisations, 2) << "S_AA itself, then regularised; the second pass on that factor";
  EXPECT_FALSE(rs.contacts[4].stick);
  for (int k = 0; k < 2; k++) {
    EXPECT_LT((rd.Fc[k] - rs.Fc[k]).norm(), 1e-10) << k;
    EXPECT_LT((rd.Tc[k] - rs.Tc[k]).norm(), 1e-10) << k;
  }
  for (int k = 0; k < 4; k++) EXPECT_LT(rs.contacts[k].slip.norm(), 1e-12) << k;
  EXPECT_LT(rs.residual, 1e-12);
}

TEST(Cluster, ImplicitNormalForce)
{
  // a compliant normal row (MODEL.md 7.2): the force change dF and the gap
  // rate hdot satisfy hdot + c dF = 0; a large compliance is the explicit
  // force; pulling the bodies apart harder than F_N releases the contact
  auto pressed = [](double compliance, double pull) {
    // the explicit normal force F_N = 1 is in the bodies' forces and torques
    std::vector<ClusterBody> b = {body({0, 0, 0}, {1, 0, 0}, {0, 0, -1}), body({0.3, 0.2, 0.2}, {0, 1, 0}, {0, 0, 1 + pull})};
    std::vector<ClusterContact> c = {{0, 1, {0.3, 0, 0}, {0, -0.2, 0}, {0, 0, 1}, 1.0, 0.0, 0.0, Eigen::Vector3d::Zero()}};
    b[0].T = c[0].ra.cross(Eigen::Vector3d(0, 0, -1));
    b[1].T = c[0].rb.cross(Eigen::Vector3d(0, 0, 1));
    c[0].compliance = compliance;
    ClusterResult r;
    solve_cluster(still, b, {}, c, r);
    return r;
  };
  const ClusterResult r = pressed(3.0, -0.5);
  ASSERT_FALSE(r.contacts[0].separated);
  // hdot from the bodies' velocities at the contact: the residual of the row
  EXPECT_LT(r.residual, 1e-14);
  // pressed by 0.5 < F_N = 1 the gap opens and the force relaxes toward the
  // load, F_N + dF = 0.5 + (F_N - 0.5)/(1 + rate dt): never past it
  EXPECT_LT(r.contacts[0].dfn, 0.0);
  EXPECT_GT(1.0 + r.contacts[0].dfn, 0.5);
  const ClusterResult e = pressed(1e12, -0.5);
  EXPECT_LT(std::fabs(e.contacts[0].dfn), 1e-9);
  const ClusterResult s = pressed(1e-3, 5.0);    // a stiff contact pulled apart
  EXPECT_TRUE(s.contacts[0].separated);
  EXPECT_EQ(s.contacts[0].dfn, -1.0);
  EXPECT_LT((s.Fc[1] + Eigen::Vector3d(0, 0, 1.0)).norm(), 1e-14);    // its normal force is removed
  EXPECT_EQ(s.iterations, 2);
}

namespace {
// the sparse path for every cluster, iterating on kept factors to 1e-12
// however many iterations it takes (the default asks for wide panels)
void iterate_on_kept_factors(ClusterSolver &solver)
{
  solver.schur_dense_max = 0;
  solver.reuse_tolerance = 1e-12;
  solver.reuse_break_even = 1e-6;
}

// five parallel 12-segment chains side by side, each segment touching its
// neighbours in the next chain: 48 contacts with implicit normal and
// friction rows; shift moves the bodies across the flow a little
struct ChainRaft {
  std::vector<ClusterBody> bodies;
  std::vector<ClusterJoint> joints;
  std::vector<ClusterContact> contacts;
  explicit ChainRaft(double shift = 0.0)
  {
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
    for (int c = 0; c < 5; c++)
      for (int s = 0; s < 12; s++) {
        const Eigen::Vector3d x(2.0 * s, shift * c, 0.21 * c);
        bodies.push_back(body(x, Eigen::Vector3d::UnitX(), Eigen::Vector3d(0.01 * c, 0.02 * std::sin(s), 0.0)));
        if (s > 0) {
          ClusterJoint J;
          J.a = 12 * c + s - 1;
          J.b = 12 * c + s;
          set_hinge(J, q, q, Eigen::Quaterniond::Identity(), 5.0, 3.0, true, 0.01);
          joints.push_back(J);
        }
        if (c > 0) {
          ClusterContact C{12 * (c - 1) + s, 12 * c + s, {0.3, shift, 0.105}, {0.3, 0, -0.105}, {0, 0, 1}, 0.5, 20.0, 0.0,
                           Eigen::Vector3d::Zero()};
          C.compliance = 0.1;
          contacts.push_back(C);
        }
      }
  }
};

// the raft solved by solver (a cluster named key) and by a fresh solver of
// the sparse path, which has nothing kept
void solve_beside_a_fresh_solver(ClusterSolver &solver, const ChainRaft &raft, long long key, ClusterResult &r,
                                 ClusterResult &fresh_result)
{
  const AmbientFlow flow = shear_flow();
  ClusterSolver fresh;
  fresh.schur_dense_max = 0;
  solver.solve(flow, raft.bodies, raft.joints, raft.contacts, r, nullptr, key);
  fresh.solve(flow, raft.bodies, raft.joints, raft.contacts, fresh_result);
}

void expect_bitwise_the_same_forces(const ClusterResult &a, const ClusterResult &b, double shift)
{
  ASSERT_EQ(a.Fc.size(), b.Fc.size());
  for (size_t s = 0; s < a.Fc.size(); s++) {
    EXPECT_EQ(a.Fc[s], b.Fc[s]) << shift << " " << s;
    EXPECT_EQ(a.Tc[s], b.Tc[s]) << shift << " " << s;
  }
}
}    // namespace

TEST(Cluster, SparseSchurComplementEqualsTheDenseOne)
{
  // the same solve of a chain raft with S dense and sparse
  const AmbientFlow flow = shear_flow();
  const ChainRaft raft;
  const auto &bodies = raft.bodies;
  const auto &joints = raft.joints;
  const auto &contacts = raft.contacts;
  ClusterSolver dense, sparse;
  dense.schur_dense_max = 1 << 30;
  sparse.schur_dense_max = 0;
  ClusterResult rd, rs;
  dense.solve(flow, bodies, joints, contacts, rd);
  sparse.solve(flow, bodies, joints, contacts, rs);
  ASSERT_TRUE(rd.ok && rs.ok);
  EXPECT_EQ(rd.iterations, rs.iterations);
  for (size_t s = 0; s < bodies.size(); s++) {
    EXPECT_LT((rd.Fc[s] - rs.Fc[s]).norm(), 1e-10 * (1 + rd.Fc[s].norm())) << s;
    EXPECT_LT((rd.Tc[s] - rs.Tc[s]).norm(), 1e-10 * (1 + rd.Tc[s].norm())) << s;
  }
  int nstick = 0;
  for (size_t c = 0; c < contacts.size(); c++) {
    EXPECT_EQ(rd.contacts[c].stick, rs.contacts[c].stick);
    nstick += rd.contacts[c].stick;
    if (rd.contacts[c].stick) EXPECT_LT(rs.contacts[c].slip.norm(), 1e-11);
  }
  EXPECT_GT(nstick, 0);
  EXPECT_LT(rs.residual, 1e-11);
}

// the raft with a third of its contacts sliding takes more than one
// active-set pass: the later passes make the released rows identity rows on
// the first pass's factor instead of factorising again (here at any cost:
// the raft's factor is so small that a factorisation is cheaper, which the
// default break-even sees), and the forces are those of the dense path,
// which factorises the active rows anew in every pass
TEST(Cluster, LaterPassesReleaseRowsOnTheFactor)
{
  const AmbientFlow flow = shear_flow();
  for (const double shift : {0.0, 0.02}) {
    ChainRaft raft(shift);
    for (size_t c = 0; c < raft.contacts.size(); c += 3) raft.contacts[c].mu_s = 0.01;    // these slide
    ClusterSolver dense, sparse, by_default;
    dense.schur_dense_max = 1 << 30;
    sparse.schur_dense_max = by_default.schur_dense_max = 0;
    sparse.reuse_break_even = 1e-6;
    ClusterResult rd, rs, r0;
    dense.solve(flow, raft.bodies, raft.joints, raft.contacts, rd);
    sparse.solve(flow, raft.bodies, raft.joints, raft.contacts, rs);
    by_default.solve(flow, raft.bodies, raft.joints, raft.contacts, r0);
    ASSERT_TRUE(rd.ok && rs.ok && r0.ok);
    ASSERT_GE(rs.iterations, 2) << shift;
    EXPECT_EQ(rs.iterations, rd.iterations) << shift;
    EXPECT_EQ(rs.factorisations, 1) << shift;
    EXPECT_EQ(r0.factorisations, r0.iterations) << shift;
    for (size_t s = 0; s < raft.bodies.size(); s++) {
      EXPECT_LT((rd.Fc[s] - rs.Fc[s]).norm(), 1e-10 * (1 + rd.Fc[s].norm())) << shift << " " << s;
      EXPECT_LT((rd.Tc[s] - rs.Tc[s]).norm(), 1e-10 * (1 + rd.Tc[s].norm())) << shift << " " << s;
    }
    for (size_t c = 0; c < raft.contacts.size(); c++) EXPECT_EQ(rd.contacts[c].stick, rs.contacts[c].stick);
    EXPECT_LT(rs.residual, 1e-11) << shift;
  }
}

TEST(Cluster, KeptSparseAssemblyIsTheFreshOne)
{
  // a solver that solved these contacts before fills S through the positions
  // it kept and its factor through the kept analysis: the same bits as a
  // fresh solver's, for the same configuration and for a moved one (the
  // same contacts, new values)
  ClusterSolver kept;
  kept.schur_dense_max = 0;
  for (const double shift : {0.0, 0.0, 0.01}) {
    const ChainRaft raft(shift);
    ClusterResult rk, rf;
    solve_beside_a_fresh_solver(kept, raft, 0, rk, rf);
    ASSERT_TRUE(rk.ok && rf.ok);
    EXPECT_EQ(rk.iterations, rf.iterations);
    expect_bitwise_the_same_forces(rk, rf, shift);
  }
}

TEST(Cluster, KeptFactorSolvesLikeANewFactorisation)
{
  // a cluster solved again with the same contacts at moved positions: every
  // pass on the factor of the first solve (conjugate gradients to a relative
  // residual of 1e-12), the forces those of a new factorisation to that
  // tolerance times the condition of S (below 1e3 here)
  ClusterSolver reuse;
  iterate_on_kept_factors(reuse);
  for (const double shift : {0.0, 0.002, 0.004}) {
    const ChainRaft raft(shift);
    ClusterResult rk, rf;
    solve_beside_a_fresh_solver(reuse, raft, 7, rk, rf);
    ASSERT_TRUE(rk.ok && rf.ok);
    EXPECT_GE(rf.factorisations, 1);
    EXPECT_EQ(rf.cg_iterations, 0);
    if (shift == 0.0) {
      EXPECT_EQ(rk.factorisations, rf.factorisations) << "nothing to reuse yet";
    } else {
      EXPECT_EQ(rk.factorisations, 0) << shift;
      EXPECT_GT(rk.cg_iterations, 0) << shift;
      EXPECT_EQ(rk.schur_builds, 0) << shift << ": the products with S through the bodies";
    }
    EXPECT_EQ(rf.schur_builds, 1);
    EXPECT_EQ(rk.iterations, rf.iterations);
    for (size_t s = 0; s < raft.bodies.size(); s++) {
      EXPECT_LT((rk.Fc[s] - rf.Fc[s]).norm(), 1e-9 * (1 + rf.Fc[s].norm())) << shift << " " << s;
      EXPECT_LT((rk.Tc[s] - rf.Tc[s]).norm(), 1e-9 * (1 + rf.Tc[s].norm())) << shift << " " << s;
    }
    for (size_t c = 0; c < raft.contacts.size(); c++) EXPECT_EQ(rk.contacts[c].stick, rf.contacts[c].stick);
    EXPECT_LT(rk.residual, 1e-9);
  }
}

TEST(Cluster, KeptFactorStartsFromTheLastSolutionsExtrapolated)
{
  // a raft moved by the same shift from solve to solve: from the fourth
  // solve on, the iterations start from the last three solutions
  // extrapolated (exact for a linear motion, to O(shift^2) here) and take
  // fewer of them than from the last solution alone; the forces are those
  // of a new factorisation to the tolerance times the condition of S
  ClusterSolver extrapolating, from_last;
  iterate_on_kept_factors(extrapolating);
  iterate_on_kept_factors(from_last);
  from_last.extrapolate_start = false;
  int fewer = 0;
  for (int k = 0; k < 7; k++) {
    const double shift = 0.002 * k;
    const ChainRaft raft(shift);
    ClusterResult re, rl, rf;
    solve_beside_a_fresh_solver(extrapolating, raft, 7, re, rf);
    from_last.solve(shear_flow(), raft.bodies, raft.joints, raft.contacts, rl, nullptr, 7);
    ASSERT_TRUE(re.ok && rl.ok && rf.ok);
    EXPECT_EQ(re.iterations, 1) << "every contact sticks: one pass";
    if (k > 0) {
      EXPECT_EQ(re.factorisations, 0) << k;
      EXPECT_EQ(rl.factorisations, 0) << k;
    }
    if (k < 3) EXPECT_EQ(re.cg_iterations, rl.cg_iterations) << k << ": nothing to extrapolate from yet";
    else fewer += re.cg_iterations < rl.cg_iterations;
    for (size_t s = 0; s < raft.bodies.size(); s++) {
      EXPECT_LT((re.Fc[s] - rf.Fc[s]).norm(), 1e-9 * (1 + rf.Fc[s].norm())) << k << " " << s;
      EXPECT_LT((re.Tc[s] - rf.Tc[s]).norm(), 1e-9 * (1 + rf.Tc[s].norm())) << k << " " << s;
    }
    EXPECT_LT(re.residual, 1e-9);
  }
  EXPECT_EQ(fewer, 4) << "fewer iterations in every extrapolated solve";
}

TEST(Cluster, KeptFactorCarriesTheNormalForceOverToNewRecords)
{
  // the raft a little later, after a new force evaluation that found other
  // normal forces F_N' = F_N + d (records and the segments' pair forces):
  // the iterations on the kept factor start from the end-of-step forces
  // F_N + dF carried over (multipliers dF - d). One row alone (mobility m
  // along n, compliance c) has dF' = dF - d m / (m + c): the carried start
  // is off by d c / (m + c), the last multipliers by d m / (m + c), so the
  // carried one is the better for stiff rows (c < m; the extrapolated
  // starts of a Fig. 6 helix floc 10-25 times closer, bench/README.md)
  // and no worse on this raft (a wrong sign of the carried
  // forces takes one iteration more); the forces are those of a new
  // factorisation to the tolerance times the condition of S
  const AmbientFlow flow = shear_flow();
  ClusterSolver carrying, from_multipliers;
  iterate_on_kept_factors(carrying);
  iterate_on_kept_factors(from_multipliers);
  from_multipliers.carry_normal_force = false;
  const ChainRaft raft;
  ClusterResult first, first_m;
  carrying.solve(flow, raft.bodies, raft.joints, raft.contacts, first, nullptr, 7);
  from_multipliers.solve(flow, raft.bodies, raft.joints, raft.contacts, first_m, nullptr, 7);
  ASSERT_TRUE(first.ok && first_m.ok);
  EXPECT_GT(first.factorisations, 0);
  ChainRaft next(0.002);    // the kept factor is of a nearby S
  for (size_t c = 0; c < next.contacts.size(); c++) {
    ClusterContact &C = next.contacts[c];
    const double d = 0.1 * C.fn * static_cast<double>(1 + c % 3);
    const Eigen::Vector3d f = d * C.n;    // on b, -f on a
    C.fn += d;
    next.bodies[C.a].F -= f;
    next.bodies[C.a].T -= C.ra.cross(f);
    next.bodies[C.b].F += f;
    next.bodies[C.b].T += C.rb.cross(f);
  }
  ClusterResult rc, rm, rf;
  solve_beside_a_fresh_solver(carrying, next, 7, rc, rf);
  from_multipliers.solve(flow, next.bodies, next.joints, next.contacts, rm, nullptr, 7);
  ASSERT_TRUE(rc.ok && rm.ok && rf.ok);
  EXPECT_EQ(rc.factorisations, 0);
  EXPECT_EQ(rm.factorisations, 0);
  EXPECT_LE(rc.cg_iterations, rm.cg_iterations);
  for (size_t s = 0; s < next.bodies.size(); s++) {
    EXPECT_LT((rc.Fc[s] - rf.Fc[s]).norm(), 1e-9 * (1 + rf.Fc[s].norm())) << s;
    EXPECT_LT((rc.Tc[s] - rf.Tc[s]).norm(), 1e-9 * (1 + rf.Tc[s].norm())) << s;
  }
  EXPECT_LT(rc.residual, 1e-9);
}

TEST(Cluster, KeptFactorAgesOnlyWithTwoSlowSolvesInARow)
{
  // after a factorisation of the raft, solves of far configurations (slow:
  // ~40 iterations) and of the factor's own (fast: one) alternate. With the
  // iteration limit just above the slow solves' (so that one slow solve
  // takes more than half of it), one slow solve alone is not age: none of
  // the alternating solves factorises again; two slow solves in a row are,
  // and the next solve factorises. The limit is set through
  // reuse_break_even: the largest at which a slow solve right after the
  // factorisation (whatever the ageing rule) still iterates within it
  const AmbientFlow flow = shear_flow();
  const ChainRaft near(0.0), far(0.05), other_far(-0.05);
  auto run = [&](double break_even, const std::vector<const ChainRaft *> &seq, std::vector<ClusterResult> &out) {
    ClusterSolver solver;
    iterate_on_kept_factors(solver);
    solver.reuse_break_even = break_even;
    out.assign(seq.size(), ClusterResult());
    for (size_t k = 0; k < seq.size(); k++) {
      solver.solve(flow, seq[k]->bodies, seq[k]->joints, seq[k]->contacts, out[k], nullptr, 7);
      ASSERT_TRUE(out[k].ok);
    }
  };
  std::vector<ClusterResult> r, q;
  double break_even = 0.0;
  int slow = 0;
  for (double be = 1e-2; be < 1e2; be *= 1.1) {
    run(be, {&near, &far}, r);
    run(be, {&near, &other_far}, q);
    if (r[1].factorisations > 0 || q[1].factorisations > 0) break;    // a slow solve above the limit
    break_even = be;
    slow = std::min(r[1].cg_iterations, q[1].cg_iterations);
  }
  ASSERT_GT(break_even, 0.0);
  EXPECT_GT(slow, 20) << "the far solves are slow";
  run(break_even, {&near, &far, &other_far, &near}, r);
  EXPECT_EQ(r[0].factorisations, 1);
  EXPECT_EQ(r[1].factorisations, 0);
  EXPECT_EQ(r[2].factorisations, 0) << "one slow solve alone is not age";
  EXPECT_GT(r[3].factorisations, 0) << "two slow solves in a row are";
  run(break_even, {&near, &far, &near, &other_far, &near, &far, &near}, r);
  for (size_t k = 1; k < r.size(); k++) {
    EXPECT_EQ(r[k].factorisations, 0) << k;
    EXPECT_GT(r[k].cg_iterations, 0) << k;
  }
}

TEST(Cluster, KeptFactorThatFailsBuildsSAndFactorises)
{
  // iterations that cannot reach their tolerance (1e-30) in the limit: the
  // pass builds S after all and factorises it, bit for bit as a fresh solver
  ClusterSolver reuse;
  iterate_on_kept_factors(reuse);
  reuse.reuse_tolerance = 1e-30;
  for (const double shift : {0.0, 0.002}) {
    const ChainRaft raft(shift);
    ClusterResult rk, rf;
    solve_beside_a_fresh_solver(reuse, raft, 7, rk, rf);
    ASSERT_TRUE(rk.ok && rf.ok);
    EXPECT_EQ(rk.schur_builds, 1) << shift;
    EXPECT_EQ(rk.cg_iterations, 0) << shift << ": a failed try counts no iterations";
    EXPECT_EQ(rk.factorisations, rf.factorisations) << shift;
    expect_bitwise_the_same_forces(rk, rf, shift);
  }
}

TEST(Cluster, KeptFactorOnlyForItsClusterWhileItPays)
{
  const AmbientFlow flow = shear_flow();
  const ChainRaft a(0.0), b(0.003);
  ClusterSolver solver;
  iterate_on_kept_factors(solver);
  ClusterResult r;
  auto reused = [&](const ChainRaft &raft, long long key) {
    solver.solve(flow, raft.bodies, raft.joints, raft.contacts, r, nullptr, key);
    EXPECT_TRUE(r.ok);
    EXPECT_EQ(r.factorisations == 0, r.cg_iterations > 0);
    return r.factorisations == 0;
  };
  EXPECT_FALSE(reused(a, 7));
  EXPECT_TRUE(reused(b, 7));
  EXPECT_FALSE(reused(b, 8)) << "another cluster: a factor of its own";
  EXPECT_TRUE(reused(a, 7)) << "the first cluster kept its factor";
  EXPECT_FALSE(reused(a, 0)) << "no key, no history";
  EXPECT_FALSE(reused(b, 0));
  solver.forget_factors();
  EXPECT_FALSE(reused(b, 7)) << "forgotten";
  EXPECT_TRUE(reused(a, 7));
  solver.reuse_break_even = 1e30;    // a factorisation is cheaper than any iteration
  EXPECT_FALSE(reused(b, 7));
  solver.reuse_break_even = 1e-6;
  solver.reuse_tolerance = 0.0;      // off
  EXPECT_FALSE(reused(a, 7));
  EXPECT_FALSE(reused(b, 7));
}

// every large cluster keeps its own factor however many a rank solves
// (which factors are kept must not depend on how clusters fall on ranks)
TEST(Cluster, EveryLargeClusterKeepsItsFactor)
{
  const AmbientFlow flow = shear_flow();
  const ChainRaft a(0.0), b(0.003);
  ClusterSolver solver;
  iterate_on_kept_factors(solver);
  ClusterResult r;
  const int clusters = 9;
  for (int key = 1; key <= clusters; key++) {
    solver.solve(flow, a.bodies, a.joints, a.contacts, r, nullptr, key);
    EXPECT_GE(r.factorisations, 1) << key;
  }
  for (int round = 0; round < 2; round++)
    for (int key = 1; key <= clusters; key++) {
      const ChainRaft &moved = round ? a : b;
      solver.solve(flow, moved.bodies, moved.joints, moved.contacts, r, nullptr, key);
      EXPECT_TRUE(r.ok);
      EXPECT_EQ(r.factorisations, 0) << "cluster " << key << " of " << clusters << ", round " << round;
    }
  solver.forget_factors();
  solver.solve(flow, b.bodies, b.joints, b.contacts, r, nullptr, 1);
  EXPECT_GE(r.factorisations, 1) << "forgotten";
}

// drop_idle, before each round of solves: a cluster not solved in the round
// before loses its workspace and factor (it may reappear on another rank),
// one that was solved keeps them
TEST(Cluster, AClusterNotSolvedInARoundLosesItsFactor)
{
  const AmbientFlow flow = shear_flow();
  const ChainRaft a(0.0), b(0.003);
  ClusterSolver solver;
  iterate_on_kept_factors(solver);
  ClusterResult r;
  for (const long long key : {1, 2}) {
    solver.solve(flow, a.bodies, a.joints, a.contacts, r, nullptr, key);
    EXPECT_GE(r.factorisations, 1) << key;
  }
  solver.drop_idle();    // both were solved: both keep their factors
  solver.solve(flow, b.bodies, b.joints, b.contacts, r, nullptr, 1);
  EXPECT_EQ(r.factorisations, 0) << "cluster 1 kept its factor";
  solver.drop_idle();    // cluster 2 was not solved in this round
  solver.solve(flow, a.bodies, a.joints, a.contacts, r, nullptr, 1);
  EXPECT_EQ(r.factorisations, 0) << "cluster 1, solved in every round";
  solver.solve(flow, b.bodies, b.joints, b.contacts, r, nullptr, 2);
  EXPECT_GE(r.factorisations, 1) << "cluster 2 lost its factor";
}

TEST(Cluster, StartFromAnEarlierActiveSet)
{
  // heun's predictor starts from the active set of the step's first solve:
  // from the final states of the same solve, the result is the same in one
  // pass; a contact that slid there slides from the start (with mu_k along
  // its old force)
  Pair2 s0(5.0, 0.0, 0.3);
  ClusterResult r0;
  solve_cluster(still, s0.bodies, {}, s0.contacts, r0);
  const double needed = r0.contacts[0].f.norm();
  Pair2 s(0.5 * needed, 0.25 * needed, 0.3);
  ClusterResult r1, r2;
  ClusterSolver solver;
  solver.solve(still, s.bodies, {}, s.contacts, r1);
  ASSERT_FALSE(r1.contacts[0].stick);
  EXPECT_EQ(r1.iterations, 2);
  solver.solve(still, s.bodies, {}, s.contacts, r2, r1.contacts.data());
  EXPECT_EQ(r2.iterations, 1);
  EXPECT_FALSE(r2.contacts[0].stick);
  for (int b = 0; b < 2; b++) {
    EXPECT_LT((r1.Fc[b] - r2.Fc[b]).norm(), 1e-14) << b;
    EXPECT_LT((r1.Tc[b] - r2.Tc[b]).norm(), 1e-14) << b;
  }
  // a sticking start stays the full solve (contacts can still leave the set)
  ClusterResult r3;
  solver.solve(still, s.bodies, {}, s.contacts, r3, r0.contacts.data());
  EXPECT_EQ(r3.iterations, 2);
  EXPECT_LT((r3.Fc[1] - r1.Fc[1]).norm(), 1e-14);
}
