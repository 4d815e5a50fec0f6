// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_chain.h"

#include "fiber_hinge.h"
#include "fiber_small_matrix.h"

#include <cmath>

namespace FiberNumerics {

void ChainSolver::measure(const std::vector<ChainLink> &links, const std::vector<ChainJoint> &joints,
                          ChainDiagnostics &diag)
{
  const int nj = static_cast<int>(links.size()) - 1;
  if (nj < 1) return;
  Y.resize(nj);
  rep.resize(nj);
  // hinge torques Y^n (MODEL.md 4.3) and angle diagnostics
  for (int k = 0; k < nj; k++) {
    const Eigen::Quaterniond Q = links[k].q.conjugate() * links[k + 1].q;
    const Eigen::Vector3d psi = hinge_deviation(Q, joints[k].rest);
    const double kb = std::isinf(joints[k].kb) ? 0.0 : joints[k].kb;    // rigid: all in the multiplier
    const double kt = std::isinf(joints[k].kt) ? 0.0 : joints[k].kt;
    Y[k] = hinge_torque(links[k + 1].q, psi, kb, kt);
    double th, ph, th0, ph0;
    bend_twist(Q, th, ph);
    bend_twist(joints[k].rest, th0, ph0);
    double dph = ph - ph0;
    if (dph > M_PI) dph -= 2 * M_PI;
    if (dph < -M_PI) dph += 2 * M_PI;
    const Eigen::Vector3d g = (links[k].x + links[k].l * links[k].p) - (links[k + 1].x - links[k + 1].l * links[k + 1].p);
    rep[k] = {std::fabs(th - th0), std::fabs(dph), g.norm(), 0.0, psi.norm()};
    diag.sum_dtheta += rep[k].dtheta;
    diag.sum_dphi += rep[k].dphi;
    diag.max_psi = std::max(diag.max_psi, rep[k].psi);
    diag.max_gap = std::max(diag.max_gap, rep[k].gap);
  }
  diag.njoints += nj;
}

void ChainSolver::solve(const AmbientFlow &flow, const std::vector<ChainLink> &links,
                        const std::vector<ChainJoint> &joints, HingeMode mode, double dt,
                        std::vector<Eigen::Vector3d> &Fc, std::vector<Eigen::Vector3d> &Tc,
                        ChainDiagnostics &diag)
{
  const int n = static_cast<int>(links.size()), nj = n - 1;
  const bool implicit = mode == HingeMode::Implicit;
  Fc.assign(n, Eigen::Vector3d::Zero());
  Tc.assign(n, Eigen::Vector3d::Zero());
  if (nj < 1) return;
  M.resize(n);
  V0.resize(n);
  C.resize(nj);

  measure(links, joints, diag);

  // free velocities (MODEL.md 2.4); explicit hinges enter as known torques
  for (int s = 0; s < n; s++) {
    const ChainLink &L = links[s];
    Eigen::Vector3d T = L.T;
    if (!implicit) {
      if (s < nj) T += Y[s];
      if (s > 0) T -= Y[s - 1];
    }
    M[s].setZero();
    M[s].topLeftCorner<3, 3>() = axial(L.p, L.m.mu_t_par, L.m.mu_t_perp);
    M[s].bottomRightCorner<3, 3>() = axial(L.p, L.m.mu_r_par, L.m.mu_r_perp);
    V0[s].head<3>() = flow.velocity(L.x) + M[s].topLeftCorner<3, 3>() * L.F;
    V0[s].tail<3>() = flow.Omega + L.m.lambda * L.p.cross(flow.E * L.p) + M[s].bottomRightCorner<3, 3>() * T;
  }

  // Joint Jacobian rows w_k = (v_k + w_k x l_k p_k) - (v_(k+1) - w_(k+1) x l p_(k+1))
  // and hinge rows omega_k - omega_(k+1): with respect to (v, omega) of link k
  // G_a = [[I, -l [p]x], [0, I]], of link k+1 G_b = [[-I, -l [p]x], [0, -I]].
  // W = J M J^T in closed 3x3 pieces ([p]x M_r = mu_r_perp [p]x,
  // -[p]x M_r [p]x = mu_r_perp (1 - pp)), MODEL.md 2.5:
  //   G_a M G_a^T = [[Mt + A, -B], [B, Mr]],  G_b M G_b^T = [[Mt + A, B], [-B, Mr]]
  //   G_a(k) M_k G_b(k-1)^T = [[-Mt + A, B], [B, -Mr]]
  // with A = l^2 mu_r_perp (1 - pp), B = l mu_r_perp [p]x of the shared link.
  for (int k = 0; k < nj; k++) {
    C[k].setZero();
    if (implicit) {
      // compliance (dt K)^-1 with K = R diag(kb, kb, kt) R^T of link k+1 (7.2)
      const Eigen::Matrix3d R = links[k + 1].q.toRotationMatrix();
      const Eigen::Vector3d inv(1.0 / joints[k].kb, 1.0 / joints[k].kb, 1.0 / joints[k].kt);
      C[k].bottomRightCorner<3, 3>() = R * inv.asDiagonal() * R.transpose() / dt;
    }
  }
  auto pieces = [&](int s, Eigen::Matrix3d &Mt, Eigen::Matrix3d &Mr, Eigen::Matrix3d &A, Eigen::Matrix3d &B) {
    const ChainLink &L = links[s];
    Mt = M[s].topLeftCorner<3, 3>();
    Mr = M[s].bottomRightCorner<3, 3>();
    A = L.l * L.l * L.m.mu_r_perp * (Eigen::Matrix3d::Identity() - L.p * L.p.transpose());
    B = L.l * L.m.mu_r_perp * cross_matrix(L.p);
  };
  // G_a V (joint k, link k) and G_b V (link k+1), for the right-hand side
  auto Ga_v = [&](int s, const Vec6 &V) {
    Vec6 r;
    r.head<3>() = V.head<3>() - links[s].l * links[s].p.cross(V.tail<3>());
    r.tail<3>() = V.tail<3>();
    return r;
  };
  auto Gb_v = [&](int s, const Vec6 &V) {
    Vec6 r;
    r.head<3>() = -V.head<3>() - links[s].l * links[s].p.cross(V.tail<3>());
    r.tail<3>() = -V.tail<3>();
    return r;
  };
  Eigen::Matrix3d Mt0, Mr0, A0, B0, Mt1, Mr1, A1, B1;

  std::vector<Vec6> &lambda6 = lam;
  if (implicit) {
    W6.resize(nj);
    b6.resize(nj);
    for (int k = 0; k < nj; k++) {
      pieces(k, Mt0, Mr0, A0, B0);
      pieces(k + 1, Mt1, Mr1, A1, B1);
      Mat6 &D = W6.diag[k];
      D.topLeftCorner<3, 3>() = Mt0 + A0 + Mt1 + A1;
      D.topRightCorner<3, 3>() = -B0 + B1;
      D.bottomLeftCorner<3, 3>() = B0 - B1;
      D.bottomRightCorner<3, 3>() = Mr0 + Mr1 + C[k].bottomRightCorner<3, 3>();
      if (k > 0) {
        Mat6 &Lw = W6.lower[k];
        Lw.topLeftCorner<3, 3>() = -Mt0 + A0;
        Lw.topRightCorner<3, 3>() = B0;
        Lw.bottomLeftCorner<3, 3>() = B0;
        Lw.bottomRightCorner<3, 3>() = -Mr0;
      }
      b6[k] = -(Ga_v(k, V0[k]) + Gb_v(k + 1, V0[k + 1]));
      b6[k].tail<3>() += C[k].bottomRightCorner<3, 3>() * Y[k];
    }
    diag.ok = solve_block_tridiagonal<6>(W6, b6, work6) && diag.ok;
    lambda6.assign(b6.begin(), b6.end());
  } else {
    W3.resize(nj);
    b3.resize(nj);
    for (int k = 0; k < nj; k++) {
      pieces(k, Mt0, Mr0, A0, B0);
      pieces(k + 1, Mt1, Mr1, A1, B1);
      W3.diag[k] = Mt0 + A0 + Mt1 + A1;
      if (k > 0) W3.lower[k] = -Mt0 + A0;
      b3[k] = -(Ga_v(k, V0[k]) + Gb_v(k + 1, V0[k + 1])).head<3>();
    }
    diag.ok = solve_block_tridiagonal<3>(W3, b3, work3) && diag.ok;
    lambda6.assign(nj, Vec6::Zero());
    for (int k = 0; k < nj; k++) lambda6[k].head<3>() = b3[k];
  }

  // generalised constraint forces on the links, J^T Lambda: link k gets
  // (X, l p x X + Y), link k+1 gets (-X, l p x X - Y)  (Lambda = (X, Y))
  std::vector<Vec6> &f = gf;
  f.assign(n, Vec6::Zero());
  for (int k = 0; k < nj; k++) {
    const Eigen::Vector3d X = lambda6[k].head<3>(), Yn = lambda6[k].tail<3>();
    f[k].head<3>() += X;
    f[k].tail<3>() += links[k].l * links[k].p.cross(X) + Yn;
    f[k + 1].head<3>() -= X;
    f[k + 1].tail<3>() += links[k + 1].l * links[k + 1].p.cross(X) - Yn;
  }
  for (int s = 0; s < n; s++) {
    Fc[s] = f[s].head<3>();
    Tc[s] = f[s].tail<3>();
    if (!implicit) {
      if (s < nj) Tc[s] += Y[s];
      if (s > 0) Tc[s] -= Y[s - 1];
    }
  }
  // residual of the rows just solved, with the final velocities
  for (int k = 0; k < nj; k++) {
    const Vec6 va = V0[k] + M[k] * f[k], vb = V0[k + 1] + M[k + 1] * f[k + 1];
    const Vec6 r = Ga_v(k, va) + Gb_v(k + 1, vb);
    double res = r.head<3>().norm();
    if (implicit) res = std::max(res, (r.tail<3>() + C[k].bottomRightCorner<3, 3>() * (lambda6[k].tail<3>() - Y[k])).norm());
    rep[k].residual = res;
    diag.max_residual = std::max(diag.max_residual, res);
  }
}

void project_chain(const std::vector<ChainLink> &links, std::vector<Eigen::Vector3d> &dx)
{
  const int n = static_cast<int>(links.size());
  dx.assign(n, Eigen::Vector3d::Zero());
  if (n < 2) return;
  Eigen::Vector3d r = links[0].x, shift = Eigen::Vector3d::Zero();
  dx[0].setZero();
  for (int s = 1; s < n; s++) {
    r += links[s - 1].l * links[s - 1].p + links[s].l * links[s].p;
    dx[s] = r - links[s].x;
    shift += dx[s];
  }
  shift /= n;
  for (int s = 0; s < n; s++) dx[s] -= shift;
}

}    // namespace FiberNumerics
