// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_chain.h"

#include "fiber_hinge.h"
#include "fiber_segment_velocity.h"

#include <algorithm>
#include <cmath>

namespace FiberNumerics {

void LinkPieces::set(const Eigen::Vector3d &axis, double l, const SegmentMobility &m)
{
  p = axis;
  const double A = l * l * m.mu_r_perp;
  plus_a = m.mu_t_perp + A;
  plus_c = m.mu_t_par - m.mu_t_perp - A;
  minus_a = A - m.mu_t_perp;
  minus_c = m.mu_t_perp - m.mu_t_par - A;
  rot_a = m.mu_r_perp;
  rot_c = m.mu_r_par - m.mu_r_perp;
  lever = l * m.mu_r_perp;
}

namespace {

// M(r0.., c0..) += s (a 1 + c pp) in the 3x3 block at (r0, c0)
template <class Mat> inline void add_axial(Mat &M, int r0, int c0, double a, double c, const Eigen::Vector3d &p)
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) M(r0 + i, c0 + j) += c * p[i] * p[j] + (i == j ? a : 0.0);
}

// M(r0.., c0..) += s [p]x
template <class Mat> inline void add_cross(Mat &M, int r0, int c0, double s, const Eigen::Vector3d &p)
{
  M(r0 + 0, c0 + 1) -= s * p[2];
  M(r0 + 0, c0 + 2) += s * p[1];
  M(r0 + 1, c0 + 0) += s * p[2];
  M(r0 + 1, c0 + 2) -= s * p[0];
  M(r0 + 2, c0 + 0) -= s * p[1];
  M(r0 + 2, c0 + 1) += s * p[0];
}

// G_a V and G_b V of one joint (MODEL.md 2.5, see fiber_chain.h), B rows
template <int B> inline BlockVec<B> joint_rows(const ChainLink &a, const Vec6 &Va, const ChainLink &b, const Vec6 &Vb)
{
  BlockVec<B> r;
  r.template head<3>() = (Va.head<3>() - a.l * a.p.cross(Va.tail<3>())) - (Vb.head<3>() + b.l * b.p.cross(Vb.tail<3>()));
  if constexpr (B == 6) r.template tail<3>() = Va.tail<3>() - Vb.tail<3>();
  return r;
}
}    // namespace

template <int B>
void assemble_chain_matrix(int n, const LinkPieces *pc, const Eigen::Matrix3d *C, Block<B> *diag, Block<B> *lower)
{
  for (int k = 0; k + 1 < n; k++) {
    const LinkPieces &a = pc[k], &b = pc[k + 1];
    Block<B> &D = diag[k];
    D.setZero();
    add_axial(D, 0, 0, a.plus_a, a.plus_c, a.p);
    add_axial(D, 0, 0, b.plus_a, b.plus_c, b.p);
    if constexpr (B == 6) {
      add_cross(D, 0, 3, -a.lever, a.p);
      add_cross(D, 0, 3, b.lever, b.p);
      add_cross(D, 3, 0, a.lever, a.p);
      add_cross(D, 3, 0, -b.lever, b.p);
      add_axial(D, 3, 3, a.rot_a, a.rot_c, a.p);
      add_axial(D, 3, 3, b.rot_a, b.rot_c, b.p);
      D.template bottomRightCorner<3, 3>() += C[k];
    }
    if (k == 0) continue;
    Block<B> &Lw = lower[k];    // through the shared link k
    Lw.setZero();
    add_axial(Lw, 0, 0, a.minus_a, a.minus_c, a.p);
    if constexpr (B == 6) {
      add_cross(Lw, 0, 3, a.lever, a.p);
      add_cross(Lw, 3, 0, a.lever, a.p);
      add_axial(Lw, 3, 3, -a.rot_a, -a.rot_c, a.p);
    }
  }
}

template void assemble_chain_matrix<3>(int, const LinkPieces *, const Eigen::Matrix3d *, Block<3> *, Block<3> *);
template void assemble_chain_matrix<6>(int, const LinkPieces *, const Eigen::Matrix3d *, Block<6> *, Block<6> *);

/* ---------------------------------------------------------------------- */

void ChainSolver::measure(const ChainLink *links, int n, const ChainJoint *joints, ChainDiagnostics &diag)
{
  const int nj = n - 1;
  if (nj < 1) return;
  rep.resize(nj);
  for (int k = 0; k < nj; k++) {
    const Eigen::Quaterniond Q = links[k].q.conjugate() * links[k + 1].q;
    double th, ph, th0, ph0;
    bend_twist(Q, th, ph);
    bend_twist(joints[k].rest, th0, ph0);
    double dph = ph - ph0;
    if (dph > M_PI) dph -= 2 * M_PI;
    if (dph < -M_PI) dph += 2 * M_PI;
    const Eigen::Vector3d g =
        (links[k].x + links[k].l * links[k].p) - (links[k + 1].x - links[k + 1].l * links[k + 1].p);
    rep[k] = {std::fabs(th - th0), std::fabs(dph), g.norm(), 0.0, hinge_deviation(Q, joints[k].rest).norm()};
    diag.sum_dtheta += rep[k].dtheta;
    diag.sum_dphi += rep[k].dphi;
    diag.max_psi = std::max(diag.max_psi, rep[k].psi);
    diag.max_gap = std::max(diag.max_gap, rep[k].gap);
  }
  diag.njoints += nj;
}

/* hinge torques Y^n (MODEL.md 4.3) and, implicit, compliances (dt K)^-1
   with K = R diag(kb, kb, kt) R^T of link k+1 (7.2); gaps */

void ChainSolver::hinge_terms(const ChainLink *links, int n, const ChainJoint *joints, bool implicit, double dt,
                              ChainDiagnostics &diag)
{
  const int nj = n - 1;
  Y.resize(nj);
  C.resize(nj);
  for (int k = 0; k < nj; k++) {
    const ChainJoint &J = joints[k];
    const Eigen::Vector3d psi = hinge_deviation(links[k].q.conjugate() * links[k + 1].q, J.rest);
    const double kb = std::isinf(J.kb) ? 0.0 : J.kb;    // rigid: all in the multiplier
    const double kt = std::isinf(J.kt) ? 0.0 : J.kt;
    Y[k] = hinge_torque(links[k + 1].q, psi, kb, kt);
    if (implicit) {
      const Eigen::Matrix3d R = links[k + 1].q.toRotationMatrix();
      const Eigen::Vector3d inv(1.0 / (J.kb * dt), 1.0 / (J.kb * dt), 1.0 / (J.kt * dt));
      C[k].noalias() = R * inv.asDiagonal() * R.transpose();
    }
    const Eigen::Vector3d g =
        (links[k].x + links[k].l * links[k].p) - (links[k + 1].x - links[k + 1].l * links[k + 1].p);
    diag.max_gap = std::max(diag.max_gap, g.norm());
    diag.max_psi = std::max(diag.max_psi, psi.norm());
  }
  diag.njoints += nj;
}

/* free velocities (MODEL.md 2.4); explicit hinges enter as known torques */

void ChainSolver::free_velocities(const AmbientFlow &flow, const ChainLink *links, int n, bool implicit)
{
  V0.resize(n);
  const int nj = n - 1;
  for (int s = 0; s < n; s++) {
    const ChainLink &L = links[s];
    Eigen::Vector3d T = L.T;
    if (!implicit) {
      if (s < nj) T += Y[s];
      if (s > 0) T -= Y[s - 1];
    }
    Eigen::Vector3d v, w;
    segment_velocity(flow, L.m, L.x, L.p, L.F, T, v, w);
    V0[s] << v, w;
  }
}

/* b_k = -(G_a V0_k + G_b V0_(k+1)) (+ C Y^n, implicit) */

template <int B> void ChainSolver::rhs(const ChainLink *links, int n, BlockVec<B> *b) const
{
  for (int k = 0; k + 1 < n; k++) {
    b[k] = -joint_rows<B>(links[k], V0[k], links[k + 1], V0[k + 1]);
    if constexpr (B == 6) b[k].template tail<3>() += C[k] * Y[k];
  }
}

/* out = W lambda = J M J^T lambda + C lambda, matrix-free: the generalised
   forces J^T lambda (kept in gen), their velocities, the rows */

template <int B> void ChainSolver::apply_W(const ChainLink *links, int n, const BlockVec<B> *lambda, BlockVec<B> *out)
{
  gen.resize(n);
  for (int s = 0; s < n; s++) gen[s].setZero();
  for (int k = 0; k + 1 < n; k++) {
    const Eigen::Vector3d X = lambda[k].template head<3>();
    gen[k].head<3>() += X;
    gen[k].tail<3>() += links[k].l * links[k].p.cross(X);
    gen[k + 1].head<3>() -= X;
    gen[k + 1].tail<3>() += links[k + 1].l * links[k + 1].p.cross(X);
    if constexpr (B == 6) {
      gen[k].tail<3>() += lambda[k].template tail<3>();
      gen[k + 1].tail<3>() -= lambda[k].template tail<3>();
    }
  }
  Vec6 ua, ub;
  for (int k = 0; k + 1 < n; k++) {
    const ChainLink &a = links[k], &b = links[k + 1];
    if (k == 0) {
      ua.head<3>() = axial_tensor_apply(a.p, a.m.mu_t_par, a.m.mu_t_perp, gen[k].head<3>());
      ua.tail<3>() = axial_tensor_apply(a.p, a.m.mu_r_par, a.m.mu_r_perp, gen[k].tail<3>());
    }
    ub.head<3>() = axial_tensor_apply(b.p, b.m.mu_t_par, b.m.mu_t_perp, gen[k + 1].head<3>());
    ub.tail<3>() = axial_tensor_apply(b.p, b.m.mu_r_par, b.m.mu_r_perp, gen[k + 1].tail<3>());
    out[k] = joint_rows<B>(a, ua, b, ub);
    if constexpr (B == 6) out[k].template tail<3>() += C[k] * lambda[k].template tail<3>();
    ua = ub;
  }
}

/* Fc, Tc = J^T lambda (explicit hinge torques: add_explicit_hinges) */

template <int B>
void ChainSolver::forces(const ChainLink *links, int n, const BlockVec<B> *lambda, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc)
{
  const int nj = n - 1;
  for (int s = 0; s < n; s++) {
    Fc[s].setZero();
    Tc[s].setZero();
  }
  for (int k = 0; k < nj; k++) {
    const Eigen::Vector3d X = lambda[k].template head<3>();
    Fc[k] += X;
    Tc[k] += links[k].l * links[k].p.cross(X);
    Fc[k + 1] -= X;
    Tc[k + 1] += links[k + 1].l * links[k + 1].p.cross(X);
    if constexpr (B == 6) {
      Tc[k] += lambda[k].template tail<3>();
      Tc[k + 1] -= lambda[k].template tail<3>();
    }
  }
}

template <int B> void ChainSolver::Work<B>::resize(int nj)
{
  diag.resize(nj);
  lower.resize(nj);
  b.resize(nj);
  r.resize(nj);
  lambda.resize(nj);
  if (static_cast<int>(f.size()) < nj) f.resize(nj);
}

template <int B>
void ChainSolver::solve_impl(const ChainLink *links, int n, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc,
                             ChainDiagnostics &diag, TridiagonalFactor<B> *f, BlockVec<B> *lambda)
{
  const int nj = n - 1;
  Work<B> &w = work<B>();
  w.resize(nj);
  if (!f) f = w.f.data();
  if (!lambda) lambda = w.lambda.data();
  pieces.resize(n);
  for (int s = 0; s < n; s++) pieces[s].set(links[s].p, links[s].l, links[s].m);
  assemble_chain_matrix<B>(n, pieces.data(), C.data(), w.diag.data(), w.lower.data());
  if (!factor_block_tridiagonal<B>(nj, w.diag.data(), w.lower.data(), f)) {
    diag.ok = false;
    for (int s = 0; s < n; s++) Fc[s].setZero(), Tc[s].setZero();
    return;
  }
  rhs<B>(links, n, w.b.data());
  for (int k = 0; k < nj; k++) lambda[k] = w.b[k];
  solve_block_tridiagonal<B>(nj, f, lambda);
  forces<B>(links, n, lambda, Fc, Tc);
  // residual of the rows just solved
  apply_W<B>(links, n, lambda, w.r.data());
  for (int k = 0; k < nj; k++) diag.max_residual = std::max(diag.max_residual, (w.r[k] - w.b[k]).cwiseAbs().maxCoeff());
}

namespace {
// v <- R v (transpose: R^T v) on each 3-vector of a multiplier block
template <int B> inline void rotate(const Eigen::Matrix3d &R, BlockVec<B> &v, bool transpose)
{
  for (int o = 0; o < B; o += 3) {
    const Eigen::Vector3d a = v.template segment<3>(o);
    v.template segment<3>(o) = transpose ? Eigen::Vector3d(R.transpose() * a) : Eigen::Vector3d(R * a);
  }
}
}    // namespace

template <int B>
void ChainSolver::refine_impl(const ChainLink *links, int n, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc,
                              const TridiagonalFactor<B> *f, const BlockVec<B> *lambda0, const Eigen::Matrix3d &R)
{
  const int nj = n - 1;
  Work<B> &w = work<B>();
  w.resize(nj);
  for (int k = 0; k < nj; k++) {
    w.lambda[k] = lambda0[k];
    rotate<B>(R, w.lambda[k], false);
  }
  rhs<B>(links, n, w.b.data());
  apply_W<B>(links, n, w.lambda.data(), w.r.data());
  for (int k = 0; k < nj; k++) {
    w.r[k] = w.b[k] - w.r[k];
    rotate<B>(R, w.r[k], true);
  }
  solve_block_tridiagonal<B>(nj, f, w.r.data());
  for (int k = 0; k < nj; k++) {
    rotate<B>(R, w.r[k], false);
    w.r[k] += w.lambda[k];
  }
  forces<B>(links, n, w.r.data(), Fc, Tc);
}

/* explicit hinges: the known torques Y^n act on the links as well */

static void add_explicit_hinges(const std::vector<Eigen::Vector3d> &Y, int n, Eigen::Vector3d *Tc)
{
  for (int s = 0; s < n; s++) {
    if (s + 1 < n) Tc[s] += Y[s];
    if (s > 0) Tc[s] -= Y[s - 1];
  }
}

void ChainSolver::solve(const AmbientFlow &flow, const ChainLink *links, int n, const ChainJoint *joints,
                        HingeMode mode, double dt, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc, ChainDiagnostics &diag,
                        const ChainKeep *keep)
{
  const bool implicit = mode == HingeMode::Implicit;
  if (n < 2) {
    if (n == 1) Fc[0].setZero(), Tc[0].setZero();
    return;
  }
  hinge_terms(links, n, joints, implicit, dt, diag);
  free_velocities(flow, links, n, implicit);
  if (keep && keep->orientation) *keep->orientation = links[n / 2].q;
  if (implicit) solve_impl<6>(links, n, Fc, Tc, diag, keep ? keep->f6 : nullptr, keep ? keep->lambda6 : nullptr);
  else {
    solve_impl<3>(links, n, Fc, Tc, diag, keep ? keep->f3 : nullptr, keep ? keep->lambda3 : nullptr);
    if (diag.ok) add_explicit_hinges(Y, n, Tc);
  }
}

void ChainSolver::refine(const AmbientFlow &flow, const ChainLink *links, int n, const ChainJoint *joints,
                         HingeMode mode, double dt, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc, ChainDiagnostics &diag,
                         const ChainKeep &keep)
{
  const bool implicit = mode == HingeMode::Implicit;
  if (n < 2) {
    if (n == 1) Fc[0].setZero(), Tc[0].setZero();
    return;
  }
  hinge_terms(links, n, joints, implicit, dt, diag);
  free_velocities(flow, links, n, implicit);
  const Eigen::Matrix3d R = keep.orientation ? (links[n / 2].q * keep.orientation->conjugate()).toRotationMatrix()
                                             : Eigen::Matrix3d::Identity();
  if (implicit) refine_impl<6>(links, n, Fc, Tc, keep.f6, keep.lambda6, R);
  else {
    refine_impl<3>(links, n, Fc, Tc, keep.f3, keep.lambda3, R);
    add_explicit_hinges(Y, n, Tc);
  }
}

void project_chain(const ChainLink *links, int n, Eigen::Vector3d *dx)
{
  for (int s = 0; s < n; s++) dx[s].setZero();
  if (n < 2) return;
  Eigen::Vector3d r = links[0].x, shift = Eigen::Vector3d::Zero();
  for (int s = 1; s < n; s++) {
    r += links[s - 1].l * links[s - 1].p + links[s].l * links[s].p;
    dx[s] = r - links[s].x;
    shift += dx[s];
  }
  shift /= n;
  for (int s = 0; s < n; s++) dx[s] -= shift;
}

}    // namespace FiberNumerics
