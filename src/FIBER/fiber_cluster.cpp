// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_cluster.h"

#include "fiber_hinge.h"
#include "fiber_small_matrix.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>

namespace FiberNumerics {

namespace {
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Triplet = Eigen::Triplet<double>;
using Sparse = Eigen::SparseMatrix<double>;

void add_block(std::vector<Triplet> &t, int r0, int c0, const Eigen::MatrixXd &B)
{
  for (int i = 0; i < B.rows(); i++)
    for (int j = 0; j < B.cols(); j++)
      if (B(i, j) != 0.0) t.emplace_back(r0 + i, c0 + j, B(i, j));
}
}    // namespace

void set_hinge(ClusterJoint &J, const Eigen::Quaterniond &qa, const Eigen::Quaterniond &qb,
               const Eigen::Quaterniond &rest, double kb, double kt, bool implicit, double dt)
{
  // MODEL.md 4.3: Y = R_b diag(kb, kb, kt) psi; rigid (infinite) constants put
  // everything in the multiplier (C = 0, Y^n = 0), as in ChainSolver
  const Eigen::Vector3d psi = hinge_deviation(qa.conjugate() * qb, rest);
  const double kbf = std::isinf(kb) ? 0.0 : kb, ktf = std::isinf(kt) ? 0.0 : kt;
  J.Y = hinge_torque(qb, psi, kbf, ktf);
  J.implicit = implicit;
  J.C.setZero();
  if (implicit) {
    const Eigen::Matrix3d R = qb.toRotationMatrix();
    const Eigen::Vector3d inv(1.0 / kb, 1.0 / kb, 1.0 / kt);
    J.C = R * inv.asDiagonal() * R.transpose() / dt;
  }
}

void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out)
{
  const int nb = static_cast<int>(bodies.size()), nj = static_cast<int>(joints.size());
  const int nc = static_cast<int>(contacts.size()), nv = 6 * nb;
  // block-diagonal mobility and the free velocities (MODEL.md 2.4); explicit
  // hinge torques are known torques (+Y on a, -Y on b)
  std::vector<Triplet> tM;
  tM.reserve(18 * nb);
  Eigen::VectorXd gknown = Eigen::VectorXd::Zero(nv), V0(nv);
  for (const ClusterJoint &J : joints)
    if (!J.implicit) {
      gknown.segment<3>(6 * J.a + 3) += J.Y;
      gknown.segment<3>(6 * J.b + 3) -= J.Y;
    }
  const Eigen::VectorXd gY = gknown;
  std::vector<Eigen::Matrix3d> Mt(nb), Mr(nb);
  for (int s = 0; s < nb; s++) {
    const ClusterBody &B = bodies[s];
    Mt[s] = axial(B.p, B.m.mu_t_par, B.m.mu_t_perp);
    Mr[s] = axial(B.p, B.m.mu_r_par, B.m.mu_r_perp);
    add_block(tM, 6 * s, 6 * s, Mt[s]);
    add_block(tM, 6 * s + 3, 6 * s + 3, Mr[s]);
    V0.segment<3>(6 * s) = flow.velocity(B.x) + Mt[s] * B.F;
    V0.segment<3>(6 * s + 3) = flow.Omega + B.m.lambda * B.p.cross(flow.E * B.p) + Mr[s] * B.T;
  }
  Sparse M(nv, nv);
  M.setFromTriplets(tM.begin(), tM.end());
  auto mobility_times = [&](const Eigen::VectorXd &g) {
    Eigen::VectorXd r(nv);
    for (int s = 0; s < nb; s++) {
      r.segment<3>(6 * s) = Mt[s] * g.segment<3>(6 * s);
      r.segment<3>(6 * s + 3) = Mr[s] * g.segment<3>(6 * s + 3);
    }
    return r;
  };

  // tangent bases of the contacts (fixed for the whole solve)
  std::vector<Eigen::Matrix<double, 3, 2>> Tb(nc);
  for (int c = 0; c < nc; c++) {
    const Eigen::Vector3d t1 = contacts[c].n.unitOrthogonal();
    Tb[c].col(0) = t1;
    Tb[c].col(1) = contacts[c].n.cross(t1);
  }
  std::vector<char> stick(nc);
  for (int c = 0; c < nc; c++) stick[c] = contacts[c].mu_s > 0.0;    // mu_s = 0: no row at all
  std::vector<Eigen::Vector3d> slip_force(nc, Eigen::Vector3d::Zero());    // known kinetic forces on b
  out.contacts.assign(nc, {false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  out.ok = true;

  // joint rows (fixed): 3 closure rows, + 3 hinge rows if implicit
  std::vector<int> jrow(nj);
  int njrow = 0;
  for (int k = 0; k < nj; k++) {
    jrow[k] = njrow;
    njrow += joints[k].implicit ? 6 : 3;
  }
  std::vector<Triplet> tJ, tC;
  Eigen::VectorXd V, lam, g;
  std::vector<int> rows_c;
  for (int pass = 0; pass <= nc; pass++) {
    rows_c.clear();
    for (int c = 0; c < nc; c++)
      if (stick[c]) rows_c.push_back(c);
    const int nrow = njrow + 2 * static_cast<int>(rows_c.size());
    tJ.clear();
    tC.clear();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nrow);
    for (int k = 0; k < nj; k++) {
      const ClusterJoint &J = joints[k];
      const ClusterBody &A = bodies[J.a], &B = bodies[J.b];
      const int r = jrow[k];
      // (v_a + w_a x l p_a) - (v_b - w_b x l p_b + u_img) = 0
      add_block(tJ, r, 6 * J.a, Eigen::Matrix3d::Identity());
      add_block(tJ, r, 6 * J.a + 3, -A.l * cross_matrix(A.p));
      add_block(tJ, r, 6 * J.b, -Eigen::Matrix3d::Identity());
      add_block(tJ, r, 6 * J.b + 3, -B.l * cross_matrix(B.p));
      rhs.segment<3>(r) = J.image_velocity;
      if (J.implicit) {
        // omega_a - omega_b + C Y^(n+1) = C Y^n (MODEL.md 7.2)
        add_block(tJ, r + 3, 6 * J.a + 3, Eigen::Matrix3d::Identity());
        add_block(tJ, r + 3, 6 * J.b + 3, -Eigen::Matrix3d::Identity());
        add_block(tC, r + 3, r + 3, J.C);
        rhs.segment<3>(r + 3) = J.C * J.Y;
      }
    }
    for (size_t q = 0; q < rows_c.size(); q++) {
      const ClusterContact &C = contacts[rows_c[q]];
      const int r = njrow + 2 * static_cast<int>(q);
      // T^T [(v_b + w_b x r_b + u_img) - (v_a + w_a x r_a)] = 0
      const Eigen::Matrix<double, 2, 3> Tt = Tb[rows_c[q]].transpose();
      add_block(tJ, r, 6 * C.b, Tt);
      add_block(tJ, r, 6 * C.b + 3, -Tt * cross_matrix(C.rb));
      add_block(tJ, r, 6 * C.a, -Tt);
      add_block(tJ, r, 6 * C.a + 3, Tt * cross_matrix(C.ra));
      rhs.segment<2>(r) = -Tt * C.image_velocity;
    }
    // known forces: explicit hinges and the kinetic forces of sliding contacts
    g = gY;
    for (int c = 0; c < nc; c++) {
      if (stick[c] || slip_force[c].isZero(0.0)) continue;
      const ClusterContact &C = contacts[c];
      g.segment<3>(6 * C.a) -= slip_force[c];
      g.segment<3>(6 * C.a + 3) -= C.ra.cross(slip_force[c]);
      g.segment<3>(6 * C.b) += slip_force[c];
      g.segment<3>(6 * C.b + 3) += C.rb.cross(slip_force[c]);
    }
    const Eigen::VectorXd Vk = V0 + mobility_times(g);
    out.iterations = pass + 1;
    if (nrow == 0) {
      V = Vk;
      out.residual = 0.0;
      break;
    }
    Sparse J(nrow, nv), Cm(nrow, nrow);
    J.setFromTriplets(tJ.begin(), tJ.end());
    Cm.setFromTriplets(tC.begin(), tC.end());
    const Sparse MJt = M * J.transpose();
    const Sparse W = Sparse(J * MJt) + Cm;
    Eigen::SimplicialLDLT<Sparse> ldlt(W);
    if (ldlt.info() != Eigen::Success) {
      out.ok = false;
      V = Vk;
      break;
    }
    lam = ldlt.solve(rhs - J * Vk);
    V = Vk + MJt * lam;
    g += J.transpose() * lam;
    out.residual = (J * V + Cm * lam - rhs).cwiseAbs().maxCoeff();

    // Coulomb check: sticking contacts outside the disc start to slide
    bool changed = false;
    for (size_t q = 0; q < rows_c.size(); q++) {
      const int c = rows_c[q];
      const Eigen::Vector3d f = Tb[c] * lam.segment<2>(njrow + 2 * static_cast<int>(q));
      out.contacts[c].f = f;
      if (f.norm() > contacts[c].mu_s * contacts[c].fn) {
        stick[c] = 0;
        changed = true;
        // kinetic force: along the stick force (which opposed the sliding it
        // prevented), at the kinetic bound; mu_k = 0 (the paper) drops it
        slip_force[c] = contacts[c].mu_k * contacts[c].fn * f.normalized();
      }
    }
    if (!changed) break;
  }
  // constraint forces on the bodies: J^T lambda plus the known forces
  out.Fc.resize(nb);
  out.Tc.resize(nb);
  for (int s = 0; s < nb; s++) {
    out.Fc[s] = g.segment<3>(6 * s);
    out.Tc[s] = g.segment<3>(6 * s + 3);
  }
  for (int c = 0; c < nc; c++) {
    const ClusterContact &C = contacts[c];
    out.contacts[c].stick = stick[c] != 0;
    if (!stick[c]) out.contacts[c].f = slip_force[c];
    const Eigen::Vector3d u = (V.segment<3>(6 * C.b) + V.segment<3>(6 * C.b + 3).cross(C.rb) + C.image_velocity) -
        (V.segment<3>(6 * C.a) + V.segment<3>(6 * C.a + 3).cross(C.ra));
    out.contacts[c].slip = u - C.n.dot(u) * C.n;
  }
}

}    // namespace FiberNumerics
