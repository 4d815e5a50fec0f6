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

// the 6 products of the axis p: xx yy zz xy xz yz
struct AxisProducts {
  double v[6];
  explicit AxisProducts(const Eigen::Vector3d &p) :
      v{p[0] * p[0], p[1] * p[1], p[2] * p[2], p[0] * p[1], p[0] * p[2], p[1] * p[2]}
  {
  }
};

// block (r0, c0) = (a1 + a2) 1 + c1 p1p1 + c2 p2p2 (symmetric)
template <class Mat>
inline void set_axial(Mat &M, int r0, int c0, double a1, double c1, const AxisProducts &q1, double a2, double c2,
                      const AxisProducts &q2)
{
  const double *u = q1.v, *w = q2.v, a = a1 + a2;
  M(r0, c0) = a + c1 * u[0] + c2 * w[0];
  M(r0 + 1, c0 + 1) = a + c1 * u[1] + c2 * w[1];
  M(r0 + 2, c0 + 2) = a + c1 * u[2] + c2 * w[2];
  M(r0, c0 + 1) = M(r0 + 1, c0) = c1 * u[3] + c2 * w[3];
  M(r0, c0 + 2) = M(r0 + 2, c0) = c1 * u[4] + c2 * w[4];
  M(r0 + 1, c0 + 2) = M(r0 + 2, c0 + 1) = c1 * u[5] + c2 * w[5];
}

// block (r0, c0) = [v]x, and at (c0, r0) its transpose (mirror = true) or
// the same block again
template <class Mat> inline void set_cross(Mat &M, int r0, int c0, const Eigen::Vector3d &v, bool mirror)
{
  M(r0, c0) = M(r0 + 1, c0 + 1) = M(r0 + 2, c0 + 2) = 0.0;
  M(r0, c0 + 1) = -v[2];
  M(r0, c0 + 2) = v[1];
  M(r0 + 1, c0) = v[2];
  M(r0 + 1, c0 + 2) = -v[0];
  M(r0 + 2, c0) = -v[1];
  M(r0 + 2, c0 + 1) = v[0];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) M(c0 + k, r0 + i) = mirror ? M(r0 + i, c0 + k) : M(r0 + k, c0 + i);
}

template <int B> inline BlockVec<B> joint_rows(const ChainLink &a, const Vec6 &Va, const ChainLink &b, const Vec6 &Vb)
{
  return FiberNumerics::joint_rows<B>(a.p, a.l, Va, b.p, b.l, Vb);
}
}    // namespace

template <int B>
void assemble_chain_matrix(int n, const LinkPieces *pc, const Eigen::Matrix3d *C, Block<B> *diag, Block<B> *lower)
{
  AxisProducts qa(pc[0].p);
  for (int k = 0; k + 1 < n; k++) {
    const LinkPieces &a = pc[k], &b = pc[k + 1];
    const AxisProducts qb(b.p);
    Block<B> &D = diag[k];
    set_axial(D, 0, 0, a.plus_a, a.plus_c, qa, b.plus_a, b.plus_c, qb);
    if constexpr (B == 6) {
      // lower left B_a - B_b, upper right its transpose (MODEL.md 2.5)
      set_cross(D, 3, 0, Eigen::Vector3d(a.lever * a.p - b.lever * b.p), true);
      set_axial(D, 3, 3, a.rot_a, a.rot_c, qa, b.rot_a, b.rot_c, qb);
      D.template bottomRightCorner<3, 3>() += C[k];
    }
    if (k > 0) {
      Block<B> &Lw = lower[k];    // through the shared link k
      set_axial(Lw, 0, 0, a.minus_a, a.minus_c, qa, 0.0, 0.0, qa);
      if constexpr (B == 6) {
        set_cross(Lw, 0, 3, Eigen::Vector3d(a.lever * a.p), false);    // B in both off-diagonal blocks
        set_axial(Lw, 3, 3, -a.rot_a, -a.rot_c, qa, 0.0, 0.0, qa);
      }
    }
    qa = qb;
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
   with K = R diag(kb, kb, kt) R^T of link k+1 (7.2): its body axis e3 is the
   segment axis p, so (dt K)^-1 = cb (1 - pp) + ct pp, cb = 1/(dt kb),
   ct = 1/(dt kt); gaps */

void ChainSolver::hinge_terms(const ChainLink *links, int n, const ChainJoint *joints, bool implicit, double dt,
                              ChainDiagnostics &diag)
{
  const int nj = n - 1;
  Y.resize(nj);
  C.resize(nj);
  double gap2 = 0.0, psi2 = 0.0;
  for (int k = 0; k < nj; k++) {
    const ChainJoint &J = joints[k];
    const ChainLink &a = links[k], &b = links[k + 1];
    const Eigen::Vector3d psi = hinge_deviation(a.q.conjugate() * b.q, J.rest);
    const double kb = std::isinf(J.kb) ? 0.0 : J.kb;    // rigid: all in the multiplier
    const double kt = std::isinf(J.kt) ? 0.0 : J.kt;
    Y[k] = hinge_torque(b.q, psi, kb, kt);
    if (implicit) {
      const double cb = 1.0 / (J.kb * dt), ct = 1.0 / (J.kt * dt);
      C[k].noalias() = (ct - cb) * b.p * b.p.transpose();
      C[k].diagonal().array() += cb;
    }
    gap2 = std::max(gap2, ((a.x + a.l * a.p) - (b.x - b.l * b.p)).squaredNorm());
    psi2 = std::max(psi2, psi.squaredNorm());
  }
  diag.max_gap = std::max(diag.max_gap, std::sqrt(gap2));
  diag.max_psi = std::max(diag.max_psi, std::sqrt(psi2));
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

/* gen = J^T lambda: the generalised constraint forces on the links */

template <int B> void ChainSolver::generalised_forces(const ChainLink *links, int n, const BlockVec<B> *lambda)
{
  gen.resize(n);
  for (int s = 0; s < n; s++) gen[s].setZero();
  for (int k = 0; k + 1 < n; k++)
    add_joint_forces<B>(links[k].p, links[k].l, gen[k], links[k + 1].p, links[k + 1].l, gen[k + 1], lambda[k].data());
}

/* out = W lambda = J M gen + C lambda with gen = J^T lambda (matrix-free) */

template <int B> void ChainSolver::rows_of(const ChainLink *links, int n, const BlockVec<B> *lambda, BlockVec<B> *out) const
{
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

/* Fc, Tc = gen (explicit hinge torques: add_explicit_hinges) */

void ChainSolver::forces(int n, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc) const
{
  for (int s = 0; s < n; s++) {
    Fc[s] = gen[s].head<3>();
    Tc[s] = gen[s].tail<3>();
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
  generalised_forces<B>(links, n, lambda);
  forces(n, Fc, Tc);
  // residual of the rows just solved
  rows_of<B>(links, n, lambda, w.r.data());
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
  generalised_forces<B>(links, n, w.lambda.data());
  rows_of<B>(links, n, w.lambda.data(), w.r.data());
  for (int k = 0; k < nj; k++) {
    w.r[k] = w.b[k] - w.r[k];
    rotate<B>(R, w.r[k], true);
  }
  solve_block_tridiagonal<B>(nj, f, w.r.data());
  for (int k = 0; k < nj; k++) {
    rotate<B>(R, w.r[k], false);
    w.r[k] += w.lambda[k];
  }
  generalised_forces<B>(links, n, w.r.data());
  forces(n, Fc, Tc);
}

/* explicit hinges: the known torques Y^n act on the links as well */

static void add_explicit_hinges(const std::vector<Eigen::Vector3d> &Y, int n, Eigen::Vector3d *Tc)
{
  for (int s = 0; s < n; s++) {
    if (s + 1 < n) Tc[s] += Y[s];
    if (s > 0) Tc[s] -= Y[s - 1];
  }
}

/* the common start of solve and refine: hinge terms and free velocities;
   false for a segment alone (no joint: zero constraint force) */

bool ChainSolver::set_up(const AmbientFlow &flow, const ChainLink *links, int n, const ChainJoint *joints,
                         bool implicit, double dt, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc, ChainDiagnostics &diag)
{
  if (n < 2) {
    if (n == 1) Fc[0].setZero(), Tc[0].setZero();
    return false;
  }
  hinge_terms(links, n, joints, implicit, dt, diag);
  free_velocities(flow, links, n, implicit);
  return true;
}

void ChainSolver::solve(const AmbientFlow &flow, const ChainLink *links, int n, const ChainJoint *joints,
                        HingeMode mode, double dt, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc, ChainDiagnostics &diag,
                        const ChainKeep *keep)
{
  const bool implicit = mode == HingeMode::Implicit;
  if (!set_up(flow, links, n, joints, implicit, dt, Fc, Tc, diag)) return;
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
  if (!set_up(flow, links, n, joints, implicit, dt, Fc, Tc, diag)) return;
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
