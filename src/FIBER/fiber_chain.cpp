// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_chain.h"

#include "fiber_hinge.h"

#include <cmath>

namespace FiberNumerics {

namespace {
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d &a)
{
  Eigen::Matrix3d m;
  m << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  return m;
}
Eigen::Matrix3d axial(const Eigen::Vector3d &p, double par, double perp)
{
  return perp * Eigen::Matrix3d::Identity() + (par - perp) * p * p.transpose();
}
}    // namespace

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
  Ga.resize(nj);
  Gb.resize(nj);
  C.resize(nj);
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

  // joint Jacobian rows: w_k = (v_k + w_k x l_k p_k) - (v_(k+1) - w_(k+1) x l p_(k+1)),
  // hinge rows omega_k - omega_(k+1); forces J^T Lambda
  for (int k = 0; k < nj; k++) {
    const ChainLink &a = links[k], &b = links[k + 1];
    Ga[k].setZero();
    Gb[k].setZero();
    Ga[k].topLeftCorner<3, 3>().setIdentity();
    Ga[k].topRightCorner<3, 3>() = -a.l * cross_matrix(a.p);
    Ga[k].bottomRightCorner<3, 3>().setIdentity();
    Gb[k].topLeftCorner<3, 3>() = -Eigen::Matrix3d::Identity();
    Gb[k].topRightCorner<3, 3>() = -b.l * cross_matrix(b.p);
    Gb[k].bottomRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
    C[k].setZero();
    if (implicit) {
      // compliance (dt K)^-1 with K = R diag(kb, kb, kt) R^T of link k+1 (7.2)
      const Eigen::Matrix3d R = b.q.toRotationMatrix();
      const Eigen::Vector3d inv(1.0 / joints[k].kb, 1.0 / joints[k].kb, 1.0 / joints[k].kt);
      C[k].bottomRightCorner<3, 3>() = R * inv.asDiagonal() * R.transpose() / dt;
    }
  }

  std::vector<Vec6> &lambda6 = lam;
  if (implicit) {
    W6.resize(nj);
    b6.resize(nj);
    for (int k = 0; k < nj; k++) {
      W6.diag[k] = Ga[k] * M[k] * Ga[k].transpose() + Gb[k] * M[k + 1] * Gb[k].transpose() + C[k];
      if (k > 0) W6.lower[k] = Ga[k] * M[k] * Gb[k - 1].transpose();
      b6[k] = -(Ga[k] * V0[k] + Gb[k] * V0[k + 1]);
      b6[k].tail<3>() += C[k].bottomRightCorner<3, 3>() * Y[k];
    }
    diag.ok = solve_block_tridiagonal<6>(W6, b6, work6) && diag.ok;
    lambda6.assign(b6.begin(), b6.end());
  } else {
    W3.resize(nj);
    b3.resize(nj);
    for (int k = 0; k < nj; k++) {
      const auto ga = Ga[k].topRows<3>(), gb = Gb[k].topRows<3>();
      W3.diag[k] = ga * M[k] * ga.transpose() + gb * M[k + 1] * gb.transpose();
      if (k > 0) W3.lower[k] = ga * M[k] * Gb[k - 1].topRows<3>().transpose();
      b3[k] = -(ga * V0[k] + gb * V0[k + 1]);
    }
    diag.ok = solve_block_tridiagonal<3>(W3, b3, work3) && diag.ok;
    lambda6.assign(nj, Vec6::Zero());
    for (int k = 0; k < nj; k++) lambda6[k].head<3>() = b3[k];
  }

  // generalised constraint forces on the links, J^T Lambda
  std::vector<Vec6> &f = gf;
  f.assign(n, Vec6::Zero());
  for (int k = 0; k < nj; k++) {
    f[k] += Ga[k].transpose() * lambda6[k];
    f[k + 1] += Gb[k].transpose() * lambda6[k];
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
    Vec6 r = Ga[k] * va + Gb[k] * vb;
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
