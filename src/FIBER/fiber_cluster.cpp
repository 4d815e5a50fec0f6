// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_cluster.h"

#include "fiber_chain.h"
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

/* x = A^-1 b from the factorisation of A_reg = A + diag(reg) (reg: the
   regularised friction rows; A_reg given by its lower triangle), with two
   refinement steps x += A_reg^-1 (b - A x) that remove the bias of reg */
template <class Factor, class Matrix>
void refined_solve(const Factor &factor, const Matrix &A_reg, const Eigen::VectorXd &reg, const Eigen::VectorXd &b,
                   Eigen::VectorXd &x, Eigen::VectorXd &r)
{
  x = factor.solve(b);
  for (int it = 0; it < 2; it++) {
    r.noalias() = b - A_reg.template selfadjointView<Eigen::Lower>() * x;
    r += reg.cwiseProduct(x);
    x += factor.solve(r);
  }
}
}    // namespace

// the Schur complement of a large cluster: triplets of S (lower), its
// diagonal, and the sparse factorisation of its active rows
struct ClusterSolver::SchurWork {
  std::vector<Eigen::Triplet<double>> t, ta;
  Eigen::VectorXd diag;
  Sparse SA;
  Eigen::SimplicialLDLT<Sparse, Eigen::Lower> ldlt;
  Eigen::LLT<Eigen::MatrixXd> llt;
};

// the joint rows of one fiber (joints between consecutive bodies), W_K = J_K
// M J_K^T + C_K and its block-tridiagonal factor
struct ClusterSolver::Chain {
  std::vector<int> rows;    // jrows of the chain, in order
  int first_body = 0, nbody = 0;
  int B = 3;                // block size: 3, or 6 with implicit hinges
  int n = 0;                // number of rows
  std::vector<LinkPieces> pieces;
  std::vector<Eigen::Matrix3d> C;
  std::vector<Block<3>> d3, l3;
  std::vector<Block<6>> d6, l6;
  std::vector<TridiagonalFactor<3>> f3;
  std::vector<TridiagonalFactor<6>> f6;
  template <int BB> bool factor(std::vector<Block<BB>> &d, std::vector<Block<BB>> &l, std::vector<TridiagonalFactor<BB>> &f)
  {
    const int nj = nbody - 1;
    d.resize(nj);
    l.resize(nj);
    if (static_cast<int>(f.size()) < nj) f.resize(nj);
    assemble_chain_matrix<BB>(nbody, pieces.data(), C.data(), d.data(), l.data());
    return factor_block_tridiagonal<BB>(nj, d.data(), l.data(), f.data());
  }
  bool factor() { return B == 6 ? factor<6>(d6, l6, f6) : factor<3>(d3, l3, f3); }
  void solve(double *x) const
  {
    if (B == 6) solve_block_tridiagonal<6>(nbody - 1, f6.data(), x);
    else solve_block_tridiagonal<3>(nbody - 1, f3.data(), x);
  }
};

ClusterSolver::ClusterSolver() : schur(new SchurWork) {}

ClusterSolver::~ClusterSolver()
{
  for (Chain *c : chains) delete c;
  delete schur;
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

void ClusterSolver::piece(const Rows &R, bool side_b, int s, Mat6 &GM) const
{
  const Mat6 &G = side_b ? R.Gb : R.Ga;
  GM.topLeftCorner(R.k, 3) = G.topLeftCorner(R.k, 3) * Mt[s];
  GM.topRightCorner(R.k, 3) = G.topRightCorner(R.k, 3) * Mr[s];
}

Eigen::Map<Eigen::MatrixXd> ClusterSolver::coupling_B(const Coupling &cp)
{
  return {pool.data() + cp.pool, chains[cp.chain]->n, crows[cp.row].k};
}

Eigen::Map<Eigen::MatrixXd> ClusterSolver::coupling_Y(const Coupling &cp)
{
  const int n = chains[cp.chain]->n, k = crows[cp.row].k;
  return {pool.data() + cp.pool + static_cast<size_t>(n) * k, n, k};
}

/* ----------------------------------------------------------------------
   1. mobilities and free velocities (MODEL.md 2.4); explicit hinge torques
   are known torques (+Y on a, -Y on b); the joint rows
------------------------------------------------------------------------- */

bool ClusterSolver::set_bodies(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                               const std::vector<ClusterJoint> &joints)
{
  const int nb = static_cast<int>(bodies.size()), nj = static_cast<int>(joints.size());
  Mt.resize(nb);
  Mr.resize(nb);
  V0.resize(6 * nb);
  g_hinge.setZero(6 * nb);
  for (const ClusterJoint &J : joints) {
    if (J.b != J.a + 1 || J.a < 0 || J.b >= nb) return false;    // joints form chains of consecutive bodies
    if (!J.implicit) {
      g_hinge.segment<3>(6 * J.a + 3) += J.Y;
      g_hinge.segment<3>(6 * J.b + 3) -= J.Y;
    }
  }
  for (int s = 0; s < nb; s++) {
    const ClusterBody &B = bodies[s];
    Mt[s] = axial(B.p, B.m.mu_t_par, B.m.mu_t_perp);
    Mr[s] = axial(B.p, B.m.mu_r_par, B.m.mu_r_perp);
    V0.segment<3>(6 * s) = flow.velocity(B.x) + Mt[s] * B.F;
    V0.segment<3>(6 * s + 3) = flow.Omega + B.m.lambda * B.p.cross(flow.E * B.p) + Mr[s] * B.T;
  }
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
    R.a = J.a;
    R.b = J.b;
    R.k = J.implicit ? 6 : 3;
    R.src = k;
    R.kind = Rows::Joint;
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
    jbody[J.a].emplace_back(k, false);
    jbody[J.b].emplace_back(k, true);
  }
  return true;
}

/* ----------------------------------------------------------------------
   2. the chains (runs of consecutive jointed bodies) and their factors
------------------------------------------------------------------------- */

bool ClusterSolver::factor_chains(const std::vector<ClusterBody> &bodies, const std::vector<ClusterJoint> &joints)
{
  const int nb = static_cast<int>(bodies.size()), nj = static_cast<int>(joints.size());
  std::vector<int> &joint_after = active_index;    // scratch: joint from body s to s+1
  joint_after.assign(nb, -1);
  for (int k = 0; k < nj; k++) {
    if (joint_after[joints[k].a] >= 0) return false;    // two joints on one + end
    joint_after[joints[k].a] = k;
  }
  body_chain.assign(nb, -1);
  nchains = 0;
  for (int s = 0; s < nb; s++) {
    if (joint_after[s] < 0 || (s > 0 && joint_after[s - 1] >= 0)) continue;    // not the head of a chain
    if (nchains == static_cast<int>(chains.size())) chains.push_back(new Chain);
    Chain &K = *chains[nchains];
    K.rows.clear();
    K.first_body = s;
    K.B = joints[joint_after[s]].implicit ? 6 : 3;
    int e = s;
    while (joint_after[e] >= 0) {
      const int k = joint_after[e];
      if ((joints[k].implicit ? 6 : 3) != K.B) return false;    // one hinge mode per fiber
      jrows[k].off = K.B * static_cast<int>(K.rows.size());
      K.rows.push_back(k);
      e++;
    }
    K.nbody = e - s + 1;
    K.n = K.B * (K.nbody - 1);
    K.pieces.resize(K.nbody);
    K.C.resize(K.nbody - 1);
    for (int i = 0; i < K.nbody; i++) {
      const ClusterBody &b = bodies[s + i];
      K.pieces[i].set(b.p, b.l, b.m);
      body_chain[s + i] = nchains;
      if (i + 1 < K.nbody) K.C[i] = joints[K.rows[i]].C;
    }
    if (!K.factor()) return false;
    nchains++;
  }
  return true;
}

/* ----------------------------------------------------------------------
   3. contact rows, all candidates: implicit normals and friction
------------------------------------------------------------------------- */

void ClusterSolver::set_contact_rows(const std::vector<ClusterContact> &contacts)
{
  const int nc = static_cast<int>(contacts.size());
  tangents.resize(nc);
  for (int c = 0; c < nc; c++) {
    const Eigen::Vector3d t1 = contacts[c].n.unitOrthogonal();
    tangents[c].col(0) = t1;
    tangents[c].col(1) = contacts[c].n.cross(t1);
  }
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
      N.kind = Rows::Normal;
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
      const Eigen::Matrix<double, 2, 3> Tt = tangents[c].transpose();
      Rows F = R;
      F.k = 2;
      F.off = ncr;
      F.kind = Rows::Friction;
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
  nrows_contact = ncr;
  for (int r = 0; r < static_cast<int>(crows.size()); r++) {
    cbody[crows[r].a].emplace_back(r, false);
    if (crows[r].b >= 0) cbody[crows[r].b].emplace_back(r, true);
  }
}

/* ----------------------------------------------------------------------
   4. couplings of contact rows to the chains of their bodies:
   B = J_K M J_r^T (n_K x k), Y = W_K^-1 B
------------------------------------------------------------------------- */

void ClusterSolver::set_couplings()
{
  const int nrc = static_cast<int>(crows.size());
  couplings.clear();
  chain_couplings.resize(nchains);
  for (int K = 0; K < nchains; K++) chain_couplings[K].clear();
  crow_couplings.resize(nrc);
  size_t used = 0;
  Mat6 GM;
  for (int r = 0; r < nrc; r++) {
    crow_couplings[r].clear();
    const Rows &R = crows[r];
    for (int side = 0; side < 2; side++) {
      const int s = side ? R.b : R.a;
      if (s < 0 || body_chain[s] < 0) continue;
      const int K = body_chain[s];
      int cp = -1;
      for (const int q : crow_couplings[r])
        if (couplings[q].chain == K) cp = q;
      if (cp < 0) {
        cp = static_cast<int>(couplings.size());
        couplings.push_back({K, r, used});
        used += 2 * static_cast<size_t>(chains[K]->n) * R.k;
        if (pool.size() < used) pool.resize(2 * used);
        coupling_B(couplings[cp]).setZero();
        crow_couplings[r].push_back(cp);
        chain_couplings[K].push_back(cp);
      }
      Eigen::Map<Eigen::MatrixXd> B = coupling_B(couplings[cp]);
      for (const auto &e : jbody[s]) {
        const Rows &Rj = jrows[e.first];
        piece(Rj, e.second, s, GM);
        B.block(Rj.off, 0, Rj.k, R.k) += GM.topRows(Rj.k) * (side ? R.Gb : R.Ga).topRows(R.k).transpose();
      }
    }
  }
  for (const Coupling &cp : couplings) {
    Eigen::Map<Eigen::MatrixXd> Y = coupling_Y(cp);
    Y = coupling_B(cp);
    for (int c = 0; c < Y.cols(); c++) chains[cp.chain]->solve(Y.col(c).data());
  }
}

/* ----------------------------------------------------------------------
   5. Schur complement over all candidate contact rows (lower triangle):
   S = J_c M J_c^T + C_c - sum_K B_K^T W_K^-1 B_K; dense for moderate
   clusters, triplets (and a sparse factorisation per pass) for flocs
------------------------------------------------------------------------- */

void ClusterSolver::build_schur()
{
  const int ncr = nrows_contact, nb = static_cast<int>(Mt.size());
  const bool sparse_S = ncr > schur_dense_max;
  auto &SW = *schur;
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
  Mat6 GM;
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
  for (int K = 0; K < nchains; K++)
    for (const int q1 : chain_couplings[K])
      for (const int q2 : chain_couplings[K]) {
        const Rows &R1 = crows[couplings[q1].row], &R2 = crows[couplings[q2].row];
        if (R1.off < R2.off) continue;
        add_S(R1.off, R2.off, -(coupling_B(couplings[q1]).transpose() * coupling_Y(couplings[q2])));
      }
}

/* known forces: explicit hinges, kinetic forces of sliding contacts, and
   the removal of the normal force of separated implicit contacts */

void ClusterSolver::known_forces(const std::vector<ClusterContact> &contacts)
{
  g = g_hinge;
  for (int c = 0; c < static_cast<int>(contacts.size()); c++) {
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
}

/* S_AA lam_A = b_A over the active contact rows (regularised friction
   rows, refined); false if S_AA is not positive definite */

bool ClusterSolver::solve_active(int na)
{
  const int ncr = nrows_contact;
  auto &SW = *schur;
  b_active.resize(na);
  reg_active.setZero(na);
  for (int i = 0; i < ncr; i++)
    if (active_index[i] >= 0) b_active(active_index[i]) = b_contact(i);
  for (const Rows &R : crows)
    if (R.kind == Rows::Friction && active_index[R.off] >= 0)
      for (int i = 0; i < 2; i++) reg_active(active_index[R.off + i]) = REGULARISE * SW.diag(R.off + i);
  if (ncr <= schur_dense_max) {
    S_active.resize(na, na);
    for (int i = 0; i < ncr; i++) {
      if (active_index[i] < 0) continue;
      for (int j = 0; j <= i; j++)
        if (active_index[j] >= 0) S_active(active_index[i], active_index[j]) = S(i, j);
    }
    S_active.diagonal() += reg_active;
    SW.llt.compute(S_active);
    if (SW.llt.info() != Eigen::Success) return false;
    refined_solve(SW.llt, S_active, reg_active, b_active, lambda_active, work);
    return true;
  }
  SW.ta.clear();
  for (const auto &t : SW.t)
    if (active_index[t.row()] >= 0 && active_index[t.col()] >= 0)
      SW.ta.emplace_back(active_index[t.row()], active_index[t.col()], t.value());
  for (int a = 0; a < na; a++)
    if (reg_active(a) != 0.0) SW.ta.emplace_back(a, a, reg_active(a));
  SW.SA.resize(na, na);
  SW.SA.setFromTriplets(SW.ta.begin(), SW.ta.end());
  SW.ldlt.compute(SW.SA);
  if (SW.ldlt.info() != Eigen::Success) return false;
  refined_solve(SW.ldlt, SW.SA, reg_active, b_active, lambda_active, work);
  return true;
}

/* ----------------------------------------------------------------------
   6. one active-set pass: solve with the current stick/pressed sets, then
   release implicit normals that would pull apart and sticking contacts
   outside the Coulomb disc (never back within a step)
------------------------------------------------------------------------- */

bool ClusterSolver::active_set_pass(const std::vector<ClusterContact> &contacts, ClusterResult &out, bool &changed)
{
  const int nc = static_cast<int>(contacts.size()), nrc = static_cast<int>(crows.size()), ncr = nrows_contact;
  const int nv = static_cast<int>(V0.size());
  known_forces(contacts);
  mobility_times(g, Vk);
  Vk += V0;
  auto row_times = [&](const Rows &R, const Eigen::VectorXd &v) {
    Small r = R.Ga.topRows(R.k) * v.segment<6>(6 * R.a);
    if (R.b >= 0) r += R.Gb.topRows(R.k) * v.segment<6>(6 * R.b);
    return r;
  };
  // joints alone: z_K = W_K^-1 (rhs_K - J_K Vk)
  z_chain.resize(nchains);
  for (int K = 0; K < nchains; K++) {
    Eigen::VectorXd &z = z_chain[K];
    z.resize(chains[K]->n);
    for (const int k : chains[K]->rows) z.segment(jrows[k].off, jrows[k].k) = jrows[k].rhs.head(jrows[k].k) - row_times(jrows[k], Vk);
    chains[K]->solve(z.data());
  }
  // contacts: b_c = rhs_c - J_c Vk - sum_K B_K^T z_K, then S_AA lam_A = b_A
  int na = 0;
  for (int r = 0; r < nrc; r++) {
    const Rows &R = crows[r];
    active[r] = R.kind == Rows::Normal ? pressed[R.src] : stick[R.src];
    Small b = R.rhs.head(R.k) - row_times(R, Vk);
    for (const int q : crow_couplings[r]) b -= coupling_B(couplings[q]).transpose() * z_chain[couplings[q].chain];
    b_contact.segment(R.off, R.k) = b;
    if (active[r]) na += R.k;
  }
  lambda_contact.setZero(ncr);
  if (na > 0) {
    active_index.assign(ncr, -1);
    int o = 0;
    for (int r = 0; r < nrc; r++)
      if (active[r])
        for (int i = 0; i < crows[r].k; i++) active_index[crows[r].off + i] = o++;
    if (!solve_active(na)) {
      out.ok = false;
      V = Vk;
      return false;
    }
    for (int i = 0; i < ncr; i++)
      if (active_index[i] >= 0) lambda_contact(i) = lambda_active(active_index[i]);
  }
  // joints: lam_K = z_K - sum Y_K lam_r over the active contact rows
  for (int K = 0; K < nchains; K++)
    for (const int q : chain_couplings[K]) {
      const Coupling &cp = couplings[q];
      if (!active[cp.row]) continue;
      const Rows &R = crows[cp.row];
      z_chain[K].noalias() -= coupling_Y(cp) * lambda_contact.segment(R.off, R.k);
    }
  // generalised constraint forces and the velocities
  gl.setZero(nv);
  auto add_force = [&](const Rows &R, const Small &l) {
    gl.segment<6>(6 * R.a) += R.Ga.topRows(R.k).transpose() * l;
    if (R.b >= 0) gl.segment<6>(6 * R.b) += R.Gb.topRows(R.k).transpose() * l;
  };
  for (const Rows &R : jrows) add_force(R, z_chain[body_chain[R.a]].segment(R.off, R.k));
  for (int r = 0; r < nrc; r++)
    if (active[r]) add_force(crows[r], lambda_contact.segment(crows[r].off, crows[r].k));
  g += gl;
  mobility_times(gl, V);
  V += Vk;
  double res = 0.0;
  for (const Rows &R : jrows) {
    const Small l = z_chain[body_chain[R.a]].segment(R.off, R.k);
    res = std::max(res, (row_times(R, V) + R.C.topLeftCorner(R.k, R.k) * l - R.rhs.head(R.k)).cwiseAbs().maxCoeff());
  }
  for (int r = 0; r < nrc; r++) {
    if (!active[r]) continue;
    const Rows &R = crows[r];
    const Small l = lambda_contact.segment(R.off, R.k);
    res = std::max(res, (row_times(R, V) + R.C.topLeftCorner(R.k, R.k) * l - R.rhs.head(R.k)).cwiseAbs().maxCoeff());
  }
  out.residual = res;

  changed = false;
  for (int c = 0; c < nc; c++)
    if (crow_normal[c] >= 0 && pressed[c]) {
      dfn[c] = lambda_contact(crows[crow_normal[c]].off);
      if (contacts[c].fn + dfn[c] < 0.0) {
        pressed[c] = 0;
        changed = true;
      }
    }
  for (int c = 0; c < nc; c++) {
    if (crow_friction[c] < 0 || !stick[c]) continue;
    const ClusterContact &C = contacts[c];
    const Eigen::Vector3d f = tangents[c] * lambda_contact.segment<2>(crows[crow_friction[c]].off);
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
  return true;
}

/* ----------------------------------------------------------------------
   7. constraint forces on the bodies (J^T lambda plus the known forces) and
   the state of every contact
------------------------------------------------------------------------- */

void ClusterSolver::finish(const std::vector<ClusterContact> &contacts, ClusterResult &out)
{
  const int nb = static_cast<int>(Mt.size()), nc = static_cast<int>(contacts.size());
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

void ClusterSolver::solve(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                          const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                          ClusterResult &out)
{
  const int nc = static_cast<int>(contacts.size());
  out.contacts.assign(nc, {false, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.0, false});
  out.ok = true;
  out.residual = 0.0;
  out.iterations = 0;
  if (!set_bodies(flow, bodies, joints) || !factor_chains(bodies, joints)) {
    out.ok = false;
    return;
  }
  stick.resize(nc);
  pressed.resize(nc);
  for (int c = 0; c < nc; c++) {
    stick[c] = contacts[c].mu_s > 0.0;    // mu_s = 0: no friction row at all
    pressed[c] = contacts[c].compliance > 0.0;
  }
  slip_force.assign(nc, Eigen::Vector3d::Zero());    // known kinetic forces on b
  dfn.assign(nc, 0.0);
  set_contact_rows(contacts);
  set_couplings();
  build_schur();
  active.resize(crows.size());
  b_contact.resize(nrows_contact);
  for (int pass = 0; pass <= 2 * nc; pass++) {
    out.iterations = pass + 1;
    bool changed = false;
    if (!active_set_pass(contacts, out, changed)) break;
    if (!changed) break;
  }
  finish(contacts, out);
}

void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out)
{
  ClusterSolver solver;
  solver.solve(flow, bodies, joints, contacts, out);
}

}    // namespace FiberNumerics
