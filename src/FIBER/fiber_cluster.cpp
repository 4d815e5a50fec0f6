// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_cluster.h"

#include "fiber_hinge.h"
#include "fiber_small_matrix.h"

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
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
using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using Sparse = Eigen::SparseMatrix<double>;
}    // namespace

// the Schur complement of a large cluster: triplets of S (lower), its
// diagonal, and the sparse factorisation of its active rows
struct ClusterSolver::SchurWork {
  std::vector<Eigen::Triplet<double>> t, ta;
  Eigen::VectorXd diag;
  Sparse SA;
  Eigen::SimplicialLDLT<Sparse, Eigen::Lower> ldlt;
};

// the joint rows of one fiber: W_K = J_K M J_K^T + C_K and its factorisation
struct ClusterSolver::Component {
  std::vector<int> rows;    // indices into jrows
  int n = 0;                // number of rows
  bool dense = true;
  Eigen::MatrixXd W;
  Eigen::LLT<Eigen::MatrixXd> llt;
  std::vector<Eigen::Triplet<double>> t;
  Sparse Ws;
  Eigen::SimplicialLDLT<Sparse, Eigen::Lower> ldlt;
  Eigen::MatrixXd solve(const Eigen::MatrixXd &b) const { return dense ? Eigen::MatrixXd(llt.solve(b)) : Eigen::MatrixXd(ldlt.solve(b)); }
};

ClusterSolver::ClusterSolver() : schur(new SchurWork), schur_work(*schur) {}

ClusterSolver::~ClusterSolver()
{
  for (Component *c : comps) delete c;
  delete schur;
}

int ClusterSolver::find(int c)
{
  while (comp_parent[c] != c) c = comp_parent[c] = comp_parent[comp_parent[c]];
  return c;
}

void ClusterSolver::mobility_times(const Eigen::VectorXd &gen, Eigen::VectorXd &out) const
{
  const int nb = static_cast<int>(Mt.size());
  out.resize(6 * nb);
  for (int s = 0; s < nb; s++) {
    out.segment<3>(6 * s) = Mt[s] * gen.segment<3>(6 * s);
    out.segment<3>(6 * s + 3) = Mr[s] * gen.segment<3>(6 * s + 3);
  }
}

/* G M of rows R on body s (G = Ga or Gb): the body's piece of J M */

void ClusterSolver::piece(const Rows &R, bool side_b, int s, Eigen::Matrix<double, 6, 6> &GM) const
{
  const Mat6 &G = side_b ? R.Gb : R.Ga;
  GM.topLeftCorner(R.k, 3) = G.topLeftCorner(R.k, 3) * Mt[s];
  GM.topRightCorner(R.k, 3) = G.topRightCorner(R.k, 3) * Mr[s];
}

namespace {
/* x = A^-1 b from the factorisation of A_reg = A + diag(reg) (reg: the
   regularised friction rows; A_reg given by its lower triangle), with two
   refinement steps x += A_reg^-1 (b - A x) that remove the bias of reg */

template <class Factor, class Matrix>
void refined_solve(const Factor &factor, const Matrix &A_reg, const Eigen::VectorXd &reg, const Eigen::VectorXd &b,
                   Eigen::VectorXd &x)
{
  x = factor.solve(b);
  for (int it = 0; it < 2; it++) {
    const Eigen::VectorXd r = b - A_reg.template selfadjointView<Eigen::Lower>() * x + reg.cwiseProduct(x);
    x += factor.solve(r);
  }
}
}    // namespace

void ClusterSolver::solve(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                          const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                          ClusterResult &out)
{
  const int nb = static_cast<int>(bodies.size()), nc = static_cast<int>(contacts.size()), nv = 6 * nb;
  const int nj = static_cast<int>(joints.size());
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
  out.contacts.assign(nc, {false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.0, false});
  out.ok = true;
  out.residual = 0.0;
  out.iterations = 0;

  // components of the joint graph (fibers)
  comp_parent.resize(nb);
  for (int s = 0; s < nb; s++) comp_parent[s] = s;
  for (const ClusterJoint &J : joints) {
    const int ra = find(J.a), rb = find(J.b);
    if (ra != rb) comp_parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  body_comp.assign(nb, -1);
  std::vector<int> &root_comp = active_index;    // scratch
  root_comp.assign(nb, -1);
  int ncomp = 0;
  for (const ClusterJoint &J : joints) {
    const int r = find(J.a);
    if (root_comp[r] < 0) root_comp[r] = ncomp++;
  }
  for (int s = 0; s < nb; s++)
    if (root_comp[find(s)] >= 0) body_comp[s] = root_comp[find(s)];
  while (static_cast<int>(comps.size()) < ncomp) comps.push_back(new Component);
  for (int K = 0; K < ncomp; K++) {
    comps[K]->rows.clear();
    comps[K]->n = 0;
  }

  // joint rows: 3, or 6 with implicit hinges; offsets within the component
  jrows.resize(nj);
  jbody.resize(nb);
  cbody.resize(nb);
  for (int s = 0; s < nb; s++) {
    jbody[s].clear();
    cbody[s].clear();
  }
  for (int k = 0; k < nj; k++) {
    const ClusterJoint &J = joints[k];
    const ClusterBody &A = bodies[J.a], &B = bodies[J.b];
    Rows &R = jrows[k];
    Component &Kc = *comps[body_comp[J.a]];
    R.a = J.a;
    R.b = J.b;
    R.k = J.implicit ? 6 : 3;
    R.off = Kc.n;
    R.src = k;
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
    Kc.n += R.k;
    Kc.rows.push_back(k);
    jbody[J.a].emplace_back(k, false);
    jbody[J.b].emplace_back(k, true);
  }
  // factorise every component once: W_K = J_K M J_K^T + C_K
  Eigen::Matrix<double, 6, 6> GM;
  for (int K = 0; K < ncomp; K++) {
    Component &Kc = *comps[K];
    Kc.dense = Kc.n <= COMP_DENSE_MAX;
    if (Kc.dense) Kc.W.setZero(Kc.n, Kc.n);
    Kc.t.clear();
    for (const int k : Kc.rows) {
      const Rows &R1 = jrows[k];
      for (const int s : {R1.a, R1.b})
        for (const auto &e2 : jbody[s]) {
          const Rows &R2 = jrows[e2.first];
          if (!Kc.dense && R1.off < R2.off) continue;    // lower triangle only
          piece(R1, s == R1.b, s, GM);
          const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> Bk =
              GM.topRows(R1.k) * (e2.second ? R2.Gb : R2.Ga).topRows(R2.k).transpose();
          if (Kc.dense) Kc.W.block(R1.off, R2.off, R1.k, R2.k) += Bk;
          else
            for (int i = 0; i < R1.k; i++)
              for (int j = 0; j < R2.k; j++)
                if (R1.off + i >= R2.off + j) Kc.t.emplace_back(R1.off + i, R2.off + j, Bk(i, j));
        }
      for (int i = 0; i < R1.k; i++)
        for (int j = 0; j < R1.k; j++) {
          if (R1.C(i, j) == 0.0) continue;
          if (Kc.dense) Kc.W(R1.off + i, R1.off + j) += R1.C(i, j);
          else if (i >= j) Kc.t.emplace_back(R1.off + i, R1.off + j, R1.C(i, j));
        }
    }
    bool ok;
    if (Kc.dense) {
      Kc.llt.compute(Kc.W);
      ok = Kc.llt.info() == Eigen::Success;
    } else {
      Kc.Ws.resize(Kc.n, Kc.n);
      Kc.Ws.setFromTriplets(Kc.t.begin(), Kc.t.end());
      Kc.ldlt.compute(Kc.Ws);
      ok = Kc.ldlt.info() == Eigen::Success;
    }
    if (!ok) {
      out.ok = false;
      return;
    }
  }

  // contact rows, all candidates: implicit normals (1) and friction (2)
  crows.clear();
  crow_normal.assign(nc, -1);
  crow_friction.assign(nc, -1);
  int ncr = 0;
  auto fold = [](Rows &R) {    // a contact of a body with its own image
    if (R.a == R.b) {
      R.Ga += R.Gb;
      R.Gb.setZero();
      R.b = -1;
    }
  };
  for (int c = 0; c < nc; c++) {
    const ClusterContact &C = contacts[c];
    Rows R;
    R.a = C.a;
    R.b = C.b;
    R.src = c;
    R.Ga.setZero();
    R.Gb.setZero();
    R.C.setZero();
    R.rhs.setZero();
    if (C.compliance > 0.0) {
      // n.[(v_b + w_b x r_b + u_img) - (v_a + w_a x r_a)] + c dF = 0
      Rows N = R;
      N.k = 1;
      N.off = ncr;
      N.kind = 2;
      N.Gb.block<1, 3>(0, 0) = C.n.transpose();
      N.Gb.block<1, 3>(0, 3) = -C.n.transpose() * cross_matrix(C.rb);
      N.Ga.block<1, 3>(0, 0) = -C.n.transpose();
      N.Ga.block<1, 3>(0, 3) = C.n.transpose() * cross_matrix(C.ra);
      N.C(0, 0) = C.compliance;
      N.rhs(0) = -C.n.dot(C.image_velocity);
      fold(N);
      crow_normal[c] = static_cast<int>(crows.size());
      crows.push_back(N);
      ncr += 1;
    }
    if (C.mu_s > 0.0) {
      // T^T [(v_b + w_b x r_b + u_img) - (v_a + w_a x r_a)] = 0
      const Eigen::Matrix<double, 2, 3> Tt = Tb[c].transpose();
      Rows F = R;
      F.k = 2;
      F.off = ncr;
      F.kind = 1;
      F.Gb.block<2, 3>(0, 0) = Tt;
      F.Gb.block<2, 3>(0, 3) = -Tt * cross_matrix(C.rb);
      F.Ga.block<2, 3>(0, 0) = -Tt;
      F.Ga.block<2, 3>(0, 3) = Tt * cross_matrix(C.ra);
      F.rhs.head<2>() = -Tt * C.image_velocity;
      fold(F);
      crow_friction[c] = static_cast<int>(crows.size());
      crows.push_back(F);
      ncr += 2;
    }
  }
  const int nrc = static_cast<int>(crows.size());
  for (int r = 0; r < nrc; r++) {
    cbody[crows[r].a].emplace_back(r, false);
    if (crows[r].b >= 0) cbody[crows[r].b].emplace_back(r, true);
  }

  // couplings of contact rows to the components of their bodies:
  // B = J_K M J_r^T (n_K x k), Y = W_K^-1 B
  couplings.clear();
  comp_couplings.resize(ncomp);
  for (int K = 0; K < ncomp; K++) comp_couplings[K].clear();
  crow_couplings.resize(nrc);
  size_t used = 0;
  for (int r = 0; r < nrc; r++) {
    crow_couplings[r].clear();
    const Rows &R = crows[r];
    for (int side = 0; side < 2; side++) {
      const int s = side ? R.b : R.a;
      if (s < 0 || body_comp[s] < 0) continue;
      const int K = body_comp[s];
      int cp = -1;
      for (const int q : crow_couplings[r])
        if (couplings[q].comp == K) cp = q;
      if (cp < 0) {
        cp = static_cast<int>(couplings.size());
        couplings.push_back({K, r, used});
        used += 2 * static_cast<size_t>(comps[K]->n) * R.k;
        if (pool.size() < used) pool.resize(2 * used);
        Eigen::Map<Eigen::MatrixXd>(pool.data() + couplings[cp].pool, comps[K]->n, R.k).setZero();
        crow_couplings[r].push_back(cp);
        comp_couplings[K].push_back(cp);
      }
      Eigen::Map<Eigen::MatrixXd> B(pool.data() + couplings[cp].pool, comps[K]->n, R.k);
      for (const auto &e : jbody[s]) {
        const Rows &Rj = jrows[e.first];
        piece(Rj, e.second, s, GM);
        B.block(Rj.off, 0, Rj.k, R.k) += GM.topRows(Rj.k) * (side ? R.Gb : R.Ga).topRows(R.k).transpose();
      }
    }
  }
  for (const Coupling &cp : couplings) {
    const int n = comps[cp.comp]->n, k = crows[cp.row].k;
    const Eigen::Map<const Eigen::MatrixXd> B(pool.data() + cp.pool, n, k);
    Eigen::Map<Eigen::MatrixXd>(pool.data() + cp.pool + static_cast<size_t>(n) * k, n, k) = comps[cp.comp]->solve(B);
  }
  // Schur complement over all candidate contact rows (lower triangle):
  // S = J_c M J_c^T + C_c - sum_K B_K^T W_K^-1 B_K; dense for moderate
  // clusters, triplets (and a sparse factorisation per pass) for flocs
  const bool sparse_S = ncr > schur_dense_max;
  auto &SW = schur_work;
  SW.t.clear();
  SW.diag.setZero(ncr);
  if (!sparse_S) S.setZero(ncr, ncr);
  auto add_S = [&](int r0, int c0, const Eigen::Ref<const Eigen::MatrixXd> &Bk) {
    for (int i = 0; i < Bk.rows(); i++)
      for (int j = 0; j < Bk.cols(); j++) {
        if (r0 + i < c0 + j) continue;    // lower triangle
        if (r0 + i == c0 + j) SW.diag(r0 + i) += Bk(i, j);
        if (sparse_S) SW.t.emplace_back(r0 + i, c0 + j, Bk(i, j));
        else S(r0 + i, c0 + j) += Bk(i, j);
      }
  };
  for (int s = 0; s < nb; s++)
    for (const auto &e1 : cbody[s]) {
      const Rows &R1 = crows[e1.first];
      piece(R1, e1.second, s, GM);
      for (const auto &e2 : cbody[s]) {
        const Rows &R2 = crows[e2.first];
        if (R1.off < R2.off) continue;
        add_S(R1.off, R2.off, GM.topRows(R1.k) * (e2.second ? R2.Gb : R2.Ga).topRows(R2.k).transpose());
      }
    }
  for (const Rows &R : crows) add_S(R.off, R.off, R.C.topLeftCorner(R.k, R.k));
  for (int K = 0; K < ncomp; K++) {
    const int n = comps[K]->n;
    for (const int q1 : comp_couplings[K])
      for (const int q2 : comp_couplings[K]) {
        const Rows &R1 = crows[couplings[q1].row], &R2 = crows[couplings[q2].row];
        if (R1.off < R2.off) continue;
        const Eigen::Map<const Eigen::MatrixXd> B1(pool.data() + couplings[q1].pool, n, R1.k);
        const Eigen::Map<const Eigen::MatrixXd> Y2(pool.data() + couplings[q2].pool + static_cast<size_t>(n) * R2.k, n, R2.k);
        add_S(R1.off, R2.off, -(B1.transpose() * Y2));
      }
  }

  zK.resize(ncomp);
  active.resize(nrc);
  lamc.setZero(ncr);
  bc.resize(ncr);
  for (int pass = 0; pass <= 2 * nc; pass++) {
    out.iterations = pass + 1;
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
    auto row_times = [&](const Rows &R, const Eigen::VectorXd &v) {
      Small r = R.Ga.topRows(R.k) * v.segment<6>(6 * R.a);
      if (R.b >= 0) r += R.Gb.topRows(R.k) * v.segment<6>(6 * R.b);
      return r;
    };
    // joints alone: z_K = W_K^-1 (rhs_K - J_K Vk)
    for (int K = 0; K < ncomp; K++) {
      Eigen::VectorXd b(comps[K]->n);
      for (const int k : comps[K]->rows) b.segment(jrows[k].off, jrows[k].k) = jrows[k].rhs.head(jrows[k].k) - row_times(jrows[k], Vk);
      zK[K] = comps[K]->solve(b);
    }
    // contacts: b_c = rhs_c - J_c Vk - sum_K B_K^T z_K, then S_AA lam_A = b_A
    int na = 0;
    for (int r = 0; r < nrc; r++) {
      const Rows &R = crows[r];
      active[r] = R.kind == 2 ? pressed[R.src] : stick[R.src];
      Small b = R.rhs.head(R.k) - row_times(R, Vk);
      for (const int q : crow_couplings[r]) {
        const Coupling &cp = couplings[q];
        b -= Eigen::Map<const Eigen::MatrixXd>(pool.data() + cp.pool, comps[cp.comp]->n, R.k).transpose() * zK[cp.comp];
      }
      bc.segment(R.off, R.k) = b;
      if (active[r]) na += R.k;
    }
    lamc.setZero();
    if (na > 0) {
      bA.resize(na);
      regA.setZero(na);
      active_index.assign(ncr, -1);
      int o = 0;
      for (int r = 0; r < nrc; r++)
        if (active[r])
          for (int i = 0; i < crows[r].k; i++) active_index[crows[r].off + i] = o++;
      for (int i = 0; i < ncr; i++)
        if (active_index[i] >= 0) bA(active_index[i]) = bc(i);
      for (int r = 0; r < nrc; r++)
        if (active[r] && crows[r].kind == 1)
          for (int i = 0; i < 2; i++) regA(active_index[crows[r].off + i]) = REGULARISE * SW.diag(crows[r].off + i);
      bool ok;
      if (!sparse_S) {
        SA.resize(na, na);
        for (int i = 0; i < ncr; i++) {
          if (active_index[i] < 0) continue;
          for (int j = 0; j <= i; j++)
            if (active_index[j] >= 0) SA(active_index[i], active_index[j]) = S(i, j);
        }
        SA.diagonal() += regA;
        const Eigen::LLT<Eigen::MatrixXd> llt(SA);
        ok = llt.info() == Eigen::Success;
        if (ok) refined_solve(llt, SA, regA, bA, lamA);
      } else {
        SW.ta.clear();
        for (const auto &t : SW.t)
          if (active_index[t.row()] >= 0 && active_index[t.col()] >= 0)
            SW.ta.emplace_back(active_index[t.row()], active_index[t.col()], t.value());
        for (int a = 0; a < na; a++)
          if (regA(a) != 0.0) SW.ta.emplace_back(a, a, regA(a));
        SW.SA.resize(na, na);
        SW.SA.setFromTriplets(SW.ta.begin(), SW.ta.end());
        SW.ldlt.compute(SW.SA);
        ok = SW.ldlt.info() == Eigen::Success;
        if (ok) refined_solve(SW.ldlt, SW.SA, regA, bA, lamA);
      }
      if (!ok) {
        out.ok = false;
        V = Vk;
        break;
      }
      for (int i = 0; i < ncr; i++)
        if (active_index[i] >= 0) lamc(i) = lamA(active_index[i]);
    }
    // joints: lam_K = z_K - sum Y_K lam_r over the active contact rows
    for (int K = 0; K < ncomp; K++)
      for (const int q : comp_couplings[K]) {
        const Coupling &cp = couplings[q];
        const Rows &R = crows[cp.row];
        if (!active[cp.row]) continue;
        const int n = comps[K]->n;
        zK[K] -= Eigen::Map<const Eigen::MatrixXd>(pool.data() + cp.pool + static_cast<size_t>(n) * R.k, n, R.k) *
            lamc.segment(R.off, R.k);
      }
    // generalised constraint forces and the velocities
    Eigen::VectorXd gl = Eigen::VectorXd::Zero(nv);
    auto add_force = [&](const Rows &R, const Small &l) {
      gl.segment<6>(6 * R.a) += R.Ga.topRows(R.k).transpose() * l;
      if (R.b >= 0) gl.segment<6>(6 * R.b) += R.Gb.topRows(R.k).transpose() * l;
    };
    for (const Rows &R : jrows) add_force(R, zK[body_comp[R.a]].segment(R.off, R.k));
    for (int r = 0; r < nrc; r++)
      if (active[r]) add_force(crows[r], lamc.segment(crows[r].off, crows[r].k));
    g += gl;
    mobility_times(gl, V);
    V += Vk;
    double res = 0.0;
    for (const Rows &R : jrows) {
      const Small l = zK[body_comp[R.a]].segment(R.off, R.k);
      res = std::max(res, (row_times(R, V) + R.C.topLeftCorner(R.k, R.k) * l - R.rhs.head(R.k)).cwiseAbs().maxCoeff());
    }
    for (int r = 0; r < nrc; r++) {
      if (!active[r]) continue;
      const Rows &R = crows[r];
      const Small l = lamc.segment(R.off, R.k);
      res = std::max(res, (row_times(R, V) + R.C.topLeftCorner(R.k, R.k) * l - R.rhs.head(R.k)).cwiseAbs().maxCoeff());
    }
    out.residual = res;

    // active set: implicit normals that would pull separate; sticking
    // contacts outside the Coulomb disc start to slide (never back in a step)
    bool changed = false;
    for (int c = 0; c < nc; c++)
      if (crow_normal[c] >= 0 && pressed[c]) {
        dfn[c] = lamc(crows[crow_normal[c]].off);
        if (contacts[c].fn + dfn[c] < 0.0) {
          pressed[c] = 0;
          changed = true;
        }
      }
    for (int c = 0; c < nc; c++) {
      if (crow_friction[c] < 0 || !stick[c]) continue;
      const ClusterContact &C = contacts[c];
      const Eigen::Vector3d f = Tb[c] * lamc.segment<2>(crows[crow_friction[c]].off);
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
    st.hdot = C.n.dot(u);
    st.slip = u - st.hdot * C.n;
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
