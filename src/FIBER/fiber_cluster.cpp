// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_cluster.h"

#include "fiber_hinge.h"
#include "fiber_small_matrix.h"

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>

namespace FiberNumerics {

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

namespace {
// small blocks of at most 6 rows: on the stack, no allocation
using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
// the sparse factorisation and its storage, kept between calls
struct SparseWork {
  std::vector<Eigen::Triplet<double>> t;
  Eigen::SparseMatrix<double> W;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
};
thread_local SparseWork sparse_work;
thread_local Eigen::LLT<Eigen::MatrixXd> dense_llt;
}    // namespace

void ClusterSolver::mobility_times(const Eigen::VectorXd &gen, Eigen::VectorXd &out) const
{
  const int nb = static_cast<int>(Mt.size());
  out.resize(6 * nb);
  for (int s = 0; s < nb; s++) {
    out.segment<3>(6 * s) = Mt[s] * gen.segment<3>(6 * s);
    out.segment<3>(6 * s + 3) = Mr[s] * gen.segment<3>(6 * s + 3);
  }
}

void ClusterSolver::multiply_J(const Eigen::VectorXd &v, Eigen::VectorXd &out) const
{
  for (const Rows &R : rows) {
    Small r = R.Ga.topRows(R.k) * v.segment<6>(6 * R.a);
    if (R.b >= 0) r += R.Gb.topRows(R.k) * v.segment<6>(6 * R.b);
    out.segment(R.off, R.k) = r;
  }
}

void ClusterSolver::add_Jt(const Eigen::VectorXd &l, Eigen::VectorXd &out) const
{
  for (const Rows &R : rows) {
    out.segment<6>(6 * R.a) += R.Ga.topRows(R.k).transpose() * l.segment(R.off, R.k);
    if (R.b >= 0) out.segment<6>(6 * R.b) += R.Gb.topRows(R.k).transpose() * l.segment(R.off, R.k);
  }
}

/* W = J M J^T + C from the bodies' pieces, then lam = W^-1 rhs */

bool ClusterSolver::factor_solve(int nrow, int nb)
{
  const bool dense = nrow <= DENSE_MAX;
  if (dense) Wd.setZero(nrow, nrow);
  auto &sw = sparse_work;
  sw.t.clear();
  Eigen::Matrix<double, 6, 6> GM;
  for (int s = 0; s < nb; s++) {
    for (const auto &e1 : on_body[s]) {
      const Rows &R1 = rows[e1.first];
      const Mat6 &G1 = e1.second ? R1.Gb : R1.Ga;
      GM.topLeftCorner(R1.k, 3) = G1.topLeftCorner(R1.k, 3) * Mt[s];
      GM.topRightCorner(R1.k, 3) = G1.topRightCorner(R1.k, 3) * Mr[s];
      for (const auto &e2 : on_body[s]) {
        const Rows &R2 = rows[e2.first];
        if (!dense && R1.off < R2.off) continue;    // lower triangle only
        const Mat6 &G2 = e2.second ? R2.Gb : R2.Ga;
        const Block B = GM.topRows(R1.k) * G2.topRows(R2.k).transpose();
        if (dense) {
          Wd.block(R1.off, R2.off, R1.k, R2.k) += B;
          continue;
        }
        for (int i = 0; i < R1.k; i++)
          for (int j = 0; j < R2.k; j++)
            if (R1.off + i >= R2.off + j) sw.t.emplace_back(R1.off + i, R2.off + j, B(i, j));
      }
    }
  }
  // compliances, and the regularisation of the friction rows
  for (const Rows &R : rows) {
    for (int i = 0; i < R.k; i++)
      for (int j = 0; j <= i || (dense && j < R.k); j++) {
        if (j >= R.k) break;
        if (R.C(i, j) == 0.0) continue;
        if (dense) Wd(R.off + i, R.off + j) += R.C(i, j);
        else if (i >= j) sw.t.emplace_back(R.off + i, R.off + j, R.C(i, j));
      }
  }
  // regularised diagonal D (friction rows), then two steps of iterative
  // refinement toward W lam = rhs (the bias of D drops to O(|D W^-1|^3); in
  // redundant directions lam stays bounded)
  reg.setZero(nrow);
  auto regularise = [&](auto &&diag) {
    for (const Rows &R : rows)
      if (R.kind == 1)
        for (int i = 0; i < R.k; i++) {
          double &d = diag(R.off + i);
          reg(R.off + i) = REGULARISE * d;
          d += reg(R.off + i);
        }
  };
  // lam += (W + D)^-1 (rhs - W lam), W = (W + D) - D
  auto refine = [&](auto &&factor, auto &&Wreg) {
    lam = factor.solve(rhs);
    for (int it = 0; it < 2; it++) {
      const Eigen::VectorXd r = rhs - Wreg.template selfadjointView<Eigen::Lower>() * lam + reg.cwiseProduct(lam);
      lam += factor.solve(r);
    }
  };


  if (dense) {
    regularise([&](int i) -> double & { return Wd(i, i); });
    dense_llt.compute(Wd);
    if (dense_llt.info() != Eigen::Success) return false;
    refine(dense_llt, Wd);
    return true;
  }
  sw.W.resize(nrow, nrow);
  sw.W.setFromTriplets(sw.t.begin(), sw.t.end());
  regularise([&](int i) -> double & { return sw.W.coeffRef(i, i); });
  sw.ldlt.compute(sw.W);
  if (sw.ldlt.info() != Eigen::Success) return false;
  refine(sw.ldlt, sw.W);
  return true;
}

void ClusterSolver::solve(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                          const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                          ClusterResult &out)
{
  const int nb = static_cast<int>(bodies.size()), nc = static_cast<int>(contacts.size()), nv = 6 * nb;
  // mobilities and free velocities (MODEL.md 2.4); explicit hinge torques are
  // known torques (+Y on a, -Y on b)
  Mt.resize(nb);
  Mr.resize(nb);
  V0.resize(nv);
  gY.setZero(nv);
  for (const ClusterJoint &J : joints)
    if (!J.implicit) {
      gY.segment<3>(6 * J.a + 3) += J.Y;
      gY.segment<3>(6 * J.b + 3) -= J.Y;
    }
  for (int s = 0; s < nb; s++) {
    const ClusterBody &B = bodies[s];
    Mt[s] = axial(B.p, B.m.mu_t_par, B.m.mu_t_perp);
    Mr[s] = axial(B.p, B.m.mu_r_par, B.m.mu_r_perp);
    V0.segment<3>(6 * s) = flow.velocity(B.x) + Mt[s] * B.F;
    V0.segment<3>(6 * s + 3) = flow.Omega + B.m.lambda * B.p.cross(flow.E * B.p) + Mr[s] * B.T;
  }
  Tb.resize(nc);
  for (int c = 0; c < nc; c++) {
    const Eigen::Vector3d t1 = contacts[c].n.unitOrthogonal();
    Tb[c].col(0) = t1;
    Tb[c].col(1) = contacts[c].n.cross(t1);
  }
  stick.resize(nc);
  pressed.resize(nc);
  for (int c = 0; c < nc; c++) {
    stick[c] = contacts[c].mu_s > 0.0;    // mu_s = 0: no friction row at all
    pressed[c] = contacts[c].compliance > 0.0;
  }
  slip_force.assign(nc, Eigen::Vector3d::Zero());    // known kinetic forces on b
  dfn.assign(nc, 0.0);
  out.contacts.assign(nc, {false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, false});
  out.ok = true;
  out.residual = 0.0;
  on_body.resize(nb);

  auto fold = [](Rows &R) {    // a contact of a body with its own image
    if (R.a == R.b) {
      R.Ga += R.Gb;
      R.b = -1;
    }
  };
  for (int pass = 0; pass <= 2 * nc; pass++) {
    // rows: joints (3, or 6 with implicit hinges), implicit normals (1),
    // sticking contacts (2)
    rows.clear();
    int off = 0;
    for (size_t k = 0; k < joints.size(); k++) {
      const ClusterJoint &J = joints[k];
      const ClusterBody &A = bodies[J.a], &B = bodies[J.b];
      Rows R;
      R.a = J.a;
      R.b = J.b;
      R.k = J.implicit ? 6 : 3;
      R.off = off;
      R.src = static_cast<int>(k);
      R.kind = 0;
      R.Ga.setZero();
      R.Gb.setZero();
      R.C.setZero();
      R.rhs.setZero();
      // (v_a + w_a x l p_a) - (v_b - w_b x l p_b + u_img) = 0
      R.Ga.block<3, 3>(0, 0).setIdentity();
      R.Ga.block<3, 3>(0, 3) = -A.l * cross_matrix(A.p);
      R.Gb.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
      R.Gb.block<3, 3>(0, 3) = -B.l * cross_matrix(B.p);
      R.rhs.head<3>() = J.image_velocity;
      if (J.implicit) {
        // omega_a - omega_b + C Y^(n+1) = C Y^n (MODEL.md 7.2)
        R.Ga.block<3, 3>(3, 3).setIdentity();
        R.Gb.block<3, 3>(3, 3) = -Eigen::Matrix3d::Identity();
        R.C.block<3, 3>(3, 3) = J.C;
        R.rhs.tail<3>() = J.C * J.Y;
      }
      rows.push_back(R);
      off += R.k;
    }
    for (int c = 0; c < nc; c++) {
      const ClusterContact &C = contacts[c];
      if (!pressed[c] && !stick[c]) continue;
      Rows R;
      R.a = C.a;
      R.b = C.b;
      R.src = c;
      R.Ga.setZero();
      R.Gb.setZero();
      R.C.setZero();
      R.rhs.setZero();
      if (pressed[c]) {
        // n.[(v_b + w_b x r_b + u_img) - (v_a + w_a x r_a)] + c dF = 0
        R.k = 1;
        R.off = off;
        R.kind = 2;
        R.Gb.block<1, 3>(0, 0) = C.n.transpose();
        R.Gb.block<1, 3>(0, 3) = -C.n.transpose() * cross_matrix(C.rb);
        R.Ga.block<1, 3>(0, 0) = -C.n.transpose();
        R.Ga.block<1, 3>(0, 3) = C.n.transpose() * cross_matrix(C.ra);
        R.C(0, 0) = C.compliance;
        R.rhs(0) = -C.n.dot(C.image_velocity);
        fold(R);
        rows.push_back(R);
        off += 1;
      }
      if (stick[c]) {
        // T^T [(v_b + w_b x r_b + u_img) - (v_a + w_a x r_a)] = 0
        const Eigen::Matrix<double, 2, 3> Tt = Tb[c].transpose();
        Rows F;
        F.a = C.a;
        F.b = C.b;
        F.src = c;
        F.k = 2;
        F.off = off;
        F.kind = 1;
        F.Ga.setZero();
        F.Gb.setZero();
        F.C.setZero();
        F.rhs.setZero();
        F.Gb.block<2, 3>(0, 0) = Tt;
        F.Gb.block<2, 3>(0, 3) = -Tt * cross_matrix(C.rb);
        F.Ga.block<2, 3>(0, 0) = -Tt;
        F.Ga.block<2, 3>(0, 3) = Tt * cross_matrix(C.ra);
        F.rhs.head<2>() = -Tt * C.image_velocity;
        fold(F);
        rows.push_back(F);
        off += 2;
      }
    }
    const int nrow = off;
    // known forces: explicit hinges, kinetic forces of sliding contacts, and
    // the removal of the normal force of separated implicit contacts
    g = gY;
    for (int c = 0; c < nc; c++) {
      const ClusterContact &C = contacts[c];
      Eigen::Vector3d fb = Eigen::Vector3d::Zero();
      if (!stick[c]) fb += slip_force[c];
      if (C.compliance > 0.0 && !pressed[c]) fb -= C.fn * C.n;
      if (fb.isZero(0.0)) continue;
      g.segment<3>(6 * C.a) -= fb;
      g.segment<3>(6 * C.a + 3) -= C.ra.cross(fb);
      g.segment<3>(6 * C.b) += fb;
      g.segment<3>(6 * C.b + 3) += C.rb.cross(fb);
    }
    mobility_times(g, Vk);
    Vk += V0;
    out.iterations = pass + 1;
    if (nrow == 0) {
      V = Vk;
      break;
    }
    for (int s = 0; s < nb; s++) on_body[s].clear();
    for (size_t r = 0; r < rows.size(); r++) {
      on_body[rows[r].a].emplace_back(static_cast<int>(r), false);
      if (rows[r].b >= 0) on_body[rows[r].b].emplace_back(static_cast<int>(r), true);
    }
    Jv.resize(nrow);
    multiply_J(Vk, Jv);
    rhs.resize(nrow);
    for (const Rows &R : rows) rhs.segment(R.off, R.k) = R.rhs.head(R.k);
    rhs -= Jv;
    if (!factor_solve(nrow, nb)) {
      out.ok = false;
      V = Vk;
      break;
    }
    Eigen::VectorXd gl = Eigen::VectorXd::Zero(nv);
    add_Jt(lam, gl);
    g += gl;
    mobility_times(gl, V);
    V += Vk;
    multiply_J(V, Jv);
    double res = 0.0;
    for (const Rows &R : rows) {
      const Small r = Jv.segment(R.off, R.k) + R.C.topLeftCorner(R.k, R.k) * lam.segment(R.off, R.k) -
          R.rhs.head(R.k);
      res = std::max(res, r.cwiseAbs().maxCoeff());
    }
    out.residual = res;

    // active set: implicit normals that would pull separate; sticking
    // contacts outside the Coulomb disc start to slide (never back in a step)
    bool changed = false;
    for (const Rows &R : rows)
      if (R.kind == 2) {
        dfn[R.src] = lam(R.off);
        if (contacts[R.src].fn + dfn[R.src] < 0.0) {
          pressed[R.src] = 0;
          changed = true;
        }
      }
    for (const Rows &R : rows) {
      if (R.kind != 1) continue;
      const int c = R.src;
      const ClusterContact &C = contacts[c];
      const Eigen::Vector3d f = Tb[c] * lam.segment<2>(R.off);
      out.contacts[c].f = f;
      const double fnow = C.compliance > 0.0 ? (pressed[c] ? C.fn + dfn[c] : 0.0) : C.fn;
      if (f.norm() > C.mu_s * fnow) {
        stick[c] = 0;
        changed = true;
        // kinetic force: along the stick force (which opposed the sliding it
        // prevented), at the kinetic bound; mu_k = 0 (the paper) drops it
        slip_force[c] = C.mu_k * std::max(fnow, 0.0) * f.normalized();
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
    ContactState &st = out.contacts[c];
    st.stick = stick[c] != 0;
    if (!stick[c]) st.f = slip_force[c];
    st.separated = C.compliance > 0.0 && !pressed[c];
    st.dfn = C.compliance > 0.0 ? (pressed[c] ? dfn[c] : -C.fn) : 0.0;
    const Eigen::Vector3d u = (V.segment<3>(6 * C.b) + V.segment<3>(6 * C.b + 3).cross(C.rb) + C.image_velocity) -
        (V.segment<3>(6 * C.a) + V.segment<3>(6 * C.a + 3).cross(C.ra));
    st.slip = u - C.n.dot(u) * C.n;
  }
}

void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out)
{
  ClusterSolver solver;
  solver.solve(flow, bodies, joints, contacts, out);
}

}    // namespace FiberNumerics
