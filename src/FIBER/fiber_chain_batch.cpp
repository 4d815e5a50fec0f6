// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_chain_batch.h"

#include "fiber_hinge.h"

#include <algorithm>
#include <cmath>

namespace FiberNumerics {

namespace {
inline lane4 splat(double v)
{
  return lane4{v, v, v, v};
}

inline lane4 lmax(lane4 a, lane4 b)
{
  return a > b ? a : b;
}

// 3-vectors of lanes
struct V3 {
  lane4 x, y, z;
};
inline V3 operator+(const V3 &a, const V3 &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(const V3 &a, const V3 &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator*(lane4 s, const V3 &a)
{
  return {s * a.x, s * a.y, s * a.z};
}
inline lane4 dot(const V3 &a, const V3 &b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(const V3 &a, const V3 &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// mu_perp a + (mu_par - mu_perp) (p.a) p
inline V3 axial(const V3 &p, lane4 par, lane4 perp, const V3 &a)
{
  return perp * a + ((par - perp) * dot(p, a)) * p;
}

struct Q4 {
  lane4 w, x, y, z;
};
// conj(a) b (Hamilton product)
inline Q4 conj_mul(const Q4 &a, const Q4 &b)
{
  return {a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z, a.w * b.x - b.w * a.x - (a.y * b.z - a.z * b.y),
          a.w * b.y - b.w * a.y - (a.z * b.x - a.x * b.z), a.w * b.z - b.w * a.z - (a.x * b.y - a.y * b.x)};
}
// q v q^*
inline V3 rotate(const Q4 &q, const V3 &v)
{
  const V3 u{q.x, q.y, q.z};
  const V3 t = splat(2.0) * cross(u, v);
  return v + q.w * t + cross(u, t);
}

// 6-vectors of lanes in arrays: head (0-2) and tail (3-5)
inline V3 head(const lane4 *v)
{
  return {v[0], v[1], v[2]};
}
inline V3 tail(const lane4 *v)
{
  return {v[3], v[4], v[5]};
}
inline void put(lane4 *v, const V3 &a)
{
  v[0] = a.x;
  v[1] = a.y;
  v[2] = a.z;
}
inline void add(lane4 *v, const V3 &a)
{
  v[0] += a.x;
  v[1] += a.y;
  v[2] += a.z;
}

// a 6x6 block of lanes, row-major
constexpr int BB = 36;
inline lane4 &at(lane4 *M, int i, int j)
{
  return M[6 * i + j];
}

// block (r0, c0) = a 1 + c1 p1p1 + c2 p2p2
void set_axial(lane4 *M, int r0, int c0, lane4 a, lane4 c1, const V3 &p1, lane4 c2, const V3 &p2)
{
  const lane4 u[3] = {p1.x, p1.y, p1.z}, w[3] = {p2.x, p2.y, p2.z};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) at(M, r0 + i, c0 + j) = c1 * u[i] * u[j] + c2 * w[i] * w[j] + (i == j ? a : splat(0.0));
}

// block (r0, c0) = [v]x; at (c0, r0) its transpose (mirror) or the same block
void set_cross(lane4 *M, int r0, int c0, const V3 &v, bool mirror)
{
  const lane4 z = splat(0.0);
  const lane4 X[3][3] = {{z, -v.z, v.y}, {v.z, z, -v.x}, {-v.y, v.x, z}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      at(M, r0 + i, c0 + j) = X[i][j];
      at(M, c0 + j, r0 + i) = mirror ? X[i][j] : X[j][i];
    }
}

// the factor of one joint: L (unit lower, row-major 6x6), D, 1/D, Z (rows)
constexpr int FAC = 36 + 6 + 6 + 36;
inline lane4 *Lf(lane4 *f) { return f; }
inline lane4 *Df(lane4 *f) { return f + 36; }
inline lane4 *If(lane4 *f) { return f + 42; }
inline lane4 *Zf(lane4 *f) { return f + 48; }
inline const lane4 *Lf(const lane4 *f) { return f; }
inline const lane4 *If(const lane4 *f) { return f + 42; }
inline const lane4 *Zf(const lane4 *f) { return f + 48; }

// LDL^T of one pivot; false if some lane is not positive definite
bool pivot(const lane4 *A, lane4 *f)
{
  lane4 *L = Lf(f), *D = Df(f), *I = If(f);
  mask4 bad = {0, 0, 0, 0};
  for (int j = 0; j < 6; j++) {
    lane4 dl[6];
    lane4 d = A[6 * j + j];
    for (int k = 0; k < j; k++) {
      dl[k] = L[6 * j + k] * D[k];
      d -= L[6 * j + k] * dl[k];
    }
    bad |= !(d > splat(0.0));
    D[j] = d;
    I[j] = splat(1.0) / d;
    for (int i = j + 1; i < 6; i++) {
      lane4 v = A[6 * i + j];
      for (int k = 0; k < j; k++) v -= L[6 * i + k] * dl[k];
      L[6 * i + j] = v * I[j];
    }
  }
  for (int c = 0; c < LANES; c++)
    if (bad[c]) return false;
  return true;
}

inline void forward(const lane4 *f, lane4 *x)    // x <- L^-1 x
{
  const lane4 *L = Lf(f);
  for (int i = 1; i < 6; i++)
    for (int k = 0; k < i; k++) x[i] -= L[6 * i + k] * x[k];
}
inline void backward(const lane4 *f, lane4 *x)    // x <- L^-T x
{
  const lane4 *L = Lf(f);
  for (int i = 4; i >= 0; i--)
    for (int k = i + 1; k < 6; k++) x[i] -= L[6 * k + i] * x[k];
}
inline void scale(const lane4 *f, lane4 *x)
{
  const lane4 *I = If(f);
  for (int i = 0; i < 6; i++) x[i] *= I[i];
}

// per lane: rotation matrix of q_now conj(q_then), as lanes
void rotation_between(const ChainLink *const links[LANES], int mid, const Eigen::Quaterniond then[LANES], lane4 R[9])
{
  for (int c = 0; c < LANES; c++) {
    const Eigen::Matrix3d M = (links[c][mid].q * then[c].conjugate()).toRotationMatrix();
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) R[3 * i + j][c] = M(i, j);
  }
}
inline V3 times(const lane4 R[9], const V3 &v, bool transpose)
{
  if (transpose)
    return {R[0] * v.x + R[3] * v.y + R[6] * v.z, R[1] * v.x + R[4] * v.y + R[7] * v.z,
            R[2] * v.x + R[5] * v.y + R[8] * v.z};
  return {R[0] * v.x + R[1] * v.y + R[2] * v.z, R[3] * v.x + R[4] * v.y + R[5] * v.z,
          R[6] * v.x + R[7] * v.y + R[8] * v.z};
}
inline void rotate6(const lane4 R[9], lane4 *v, bool transpose)
{
  put(v, times(R, head(v), transpose));
  const V3 t = times(R, tail(v), transpose);
  v[3] = t.x;
  v[4] = t.y;
  v[5] = t.z;
}
}    // namespace

struct ChainBatchSolver::Link {
  V3 x, p;
  Q4 q;
  lane4 l, mtpar, mtperp, mrpar, mrperp, lambda;
  V3 F, T;
};

struct ChainBatchSolver::Joint {
  V3 Y;
  lane4 C[9];    // row-major 3x3
};

ChainBatchSolver::ChainBatchSolver() = default;
ChainBatchSolver::~ChainBatchSolver() = default;

/* ----------------------------------------------------------------------
   the links of the four fibers, their hinge terms (ChainSolver::
   hinge_terms) and free velocities (ChainSolver::free_velocities)
------------------------------------------------------------------------- */

void ChainBatchSolver::load(const AmbientFlow &flow, const ChainLink *const links[LANES],
                            const ChainJoint *const joints[LANES], int n, double dt, ChainDiagnostics diag[LANES])
{
  const int nj = n - 1;
  L.resize(n);
  J.resize(nj);
  for (int s = 0; s < n; s++) {
    Link &K = L[s];
    for (int c = 0; c < LANES; c++) {
      const ChainLink &A = links[c][s];
      K.x.x[c] = A.x[0], K.x.y[c] = A.x[1], K.x.z[c] = A.x[2];
      K.p.x[c] = A.p[0], K.p.y[c] = A.p[1], K.p.z[c] = A.p[2];
      K.q.w[c] = A.q.w(), K.q.x[c] = A.q.x(), K.q.y[c] = A.q.y(), K.q.z[c] = A.q.z();
      K.l[c] = A.l;
      K.mtpar[c] = A.m.mu_t_par, K.mtperp[c] = A.m.mu_t_perp;
      K.mrpar[c] = A.m.mu_r_par, K.mrperp[c] = A.m.mu_r_perp, K.lambda[c] = A.m.lambda;
      K.F.x[c] = A.F[0], K.F.y[c] = A.F[1], K.F.z[c] = A.F[2];
      K.T.x[c] = A.T[0], K.T.y[c] = A.T[1], K.T.z[c] = A.T[2];
    }
  }
  lane4 gap2 = splat(0.0), psi2 = splat(0.0);
  for (int k = 0; k < nj; k++) {
    const Link &a = L[k], &b = L[k + 1];
    Q4 rest;
    lane4 kb, kt, cb, ct;
    for (int c = 0; c < LANES; c++) {
      const ChainJoint &Jc = joints[c][k];
      rest.w[c] = Jc.rest.w(), rest.x[c] = Jc.rest.x(), rest.y[c] = Jc.rest.y(), rest.z[c] = Jc.rest.z();
      kb[c] = std::isinf(Jc.kb) ? 0.0 : Jc.kb;    // rigid: all in the multiplier
      kt[c] = std::isinf(Jc.kt) ? 0.0 : Jc.kt;
      cb[c] = 1.0 / (Jc.kb * dt);
      ct[c] = 1.0 / (Jc.kt * dt);
    }
    // psi = Log(Q_eq^* q_a^* q_b), the series of hinge_deviation
    Q4 D = conj_mul(rest, conj_mul(a.q, b.q));
    const lane4 sign = D.w < splat(0.0) ? splat(-1.0) : splat(1.0);
    D = {sign * D.w, sign * D.x, sign * D.y, sign * D.z};
    const lane4 t2 = (D.x * D.x + D.y * D.y + D.z * D.z) / (D.w * D.w);
    const lane4 ser = splat(1.0) - t2 * (1.0 / 3 - t2 * (1.0 / 5 - t2 * (1.0 / 7 - t2 * (1.0 / 9 - t2 * (1.0 / 11 -
                      t2 * (1.0 / 13 - t2 * (1.0 / 15 - t2 / 17)))))));
    const lane4 f = splat(2.0) * ser / D.w;
    V3 psi{f * D.x, f * D.y, f * D.z};
    for (int c = 0; c < LANES; c++)
      if (!(t2[c] < 0.01)) {    // a large deviation: the exact log map of this fiber
        const Eigen::Vector3d ps = hinge_deviation(links[c][k].q.conjugate() * links[c][k + 1].q, joints[c][k].rest);
        psi.x[c] = ps[0], psi.y[c] = ps[1], psi.z[c] = ps[2];
      }
    J[k].Y = rotate(b.q, V3{kb * psi.x, kb * psi.y, kt * psi.z});
    // (dt K)^-1 = cb (1 - pp) + ct pp, p of link k+1
    const lane4 pb[3] = {b.p.x, b.p.y, b.p.z};
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) J[k].C[3 * i + j] = (ct - cb) * pb[i] * pb[j] + (i == j ? cb : splat(0.0));
    const V3 g = (a.x + a.l * a.p) - (b.x - b.l * b.p);
    gap2 = lmax(gap2, dot(g, g));
    psi2 = lmax(psi2, dot(psi, psi));
  }
  for (int c = 0; c < LANES; c++) {
    diag[c].max_gap = std::max(diag[c].max_gap, std::sqrt(gap2[c]));
    diag[c].max_psi = std::max(diag[c].max_psi, std::sqrt(psi2[c]));
    diag[c].njoints += nj;
  }
  // free velocities (MODEL.md 2.4)
  V0.resize(6 * n);
  const Eigen::Matrix3d &G = flow.Gamma, &E = flow.E;
  for (int s = 0; s < n; s++) {
    const Link &K = L[s];
    const V3 d = K.x - V3{splat(flow.lo[0]), splat(flow.lo[1]), splat(flow.lo[2])};
    const V3 U{G(0, 0) * d.x + G(0, 1) * d.y + G(0, 2) * d.z + flow.u_lo[0],
               G(1, 0) * d.x + G(1, 1) * d.y + G(1, 2) * d.z + flow.u_lo[1],
               G(2, 0) * d.x + G(2, 1) * d.y + G(2, 2) * d.z + flow.u_lo[2]};
    const V3 Ep{E(0, 0) * K.p.x + E(0, 1) * K.p.y + E(0, 2) * K.p.z, E(1, 0) * K.p.x + E(1, 1) * K.p.y + E(1, 2) * K.p.z,
                E(2, 0) * K.p.x + E(2, 1) * K.p.y + E(2, 2) * K.p.z};
    const V3 Om{splat(flow.Omega[0]), splat(flow.Omega[1]), splat(flow.Omega[2])};
    put(&V0[6 * s], U + axial(K.p, K.mtpar, K.mtperp, K.F));
    put(&V0[6 * s + 3], Om + K.lambda * cross(K.p, Ep) + axial(K.p, K.mrpar, K.mrperp, K.T));
  }
}

/* W = J M J^T + C in 6x6 blocks (assemble_chain_matrix) */

void ChainBatchSolver::assemble(int n)
{
  const int nj = n - 1;
  diag6.resize(BB * nj);
  lower6.resize(BB * nj);
  for (int k = 0; k < nj; k++) {
    const Link &a = L[k], &b = L[k + 1];
    const lane4 Aa = a.l * a.l * a.mrperp, Ab = b.l * b.l * b.mrperp;
    lane4 *Dk = &diag6[BB * k];
    set_axial(Dk, 0, 0, a.mtperp + Aa + b.mtperp + Ab, a.mtpar - a.mtperp - Aa, a.p, b.mtpar - b.mtperp - Ab, b.p);
    set_cross(Dk, 3, 0, (a.l * a.mrperp) * a.p - (b.l * b.mrperp) * b.p, true);
    set_axial(Dk, 3, 3, a.mrperp + b.mrperp, a.mrpar - a.mrperp, a.p, b.mrpar - b.mrperp, b.p);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) at(Dk, 3 + i, 3 + j) += J[k].C[3 * i + j];
    if (k == 0) continue;
    lane4 *Lk = &lower6[BB * k];    // through the shared link k
    set_axial(Lk, 0, 0, Aa - a.mtperp, a.mtperp - a.mtpar - Aa, a.p, splat(0.0), a.p);
    set_cross(Lk, 0, 3, (a.l * a.mrperp) * a.p, false);
    set_axial(Lk, 3, 3, -a.mrperp, a.mrperp - a.mrpar, a.p, splat(0.0), a.p);
  }
}

/* block LDL^T (factor_block_tridiagonal) */

bool ChainBatchSolver::factor(int n, lane4 *f) const
{
  const int nj = n - 1;
  if (!pivot(&diag6[0], f)) return false;
  lane4 D[BB];
  for (int j = 1; j < nj; j++) {
    const lane4 *P = f + FAC * (j - 1);
    lane4 *fj = f + FAC * j, *Z = Zf(fj);
    const lane4 *W = &lower6[BB * j];
    // row i of Z: (column i of W_(j,j-1))^T - sum_k<i L_ik Z_k
    for (int i = 0; i < 6; i++)
      for (int c = 0; c < 6; c++) {
        lane4 v = W[6 * c + i];
        for (int k = 0; k < i; k++) v -= Lf(P)[6 * i + k] * Z[6 * k + c];
        Z[6 * i + c] = v;
      }
    // D = W_jj - Z^T D^-1 Z
    for (int r = 0; r < 6; r++)
      for (int c = 0; c <= r; c++) {
        lane4 v = diag6[BB * j + 6 * r + c];
        for (int i = 0; i < 6; i++) v -= Z[6 * i + r] * If(P)[i] * Z[6 * i + c];
        D[6 * r + c] = v;
      }
    if (!pivot(D, fj)) return false;
  }
  return true;
}

/* x = W^-1 x with the factor (solve_block_tridiagonal) */

void ChainBatchSolver::solve_factored(int n, const lane4 *f, lane4 *x) const
{
  const int nj = n - 1;
  forward(f, x);
  for (int j = 1; j < nj; j++) {
    const lane4 *P = f + FAC * (j - 1), *Z = Zf(f + FAC * j);
    lane4 t[6];
    for (int i = 0; i < 6; i++) t[i] = x[6 * (j - 1) + i] * If(P)[i];
    for (int c = 0; c < 6; c++)
      for (int i = 0; i < 6; i++) x[6 * j + c] -= Z[6 * i + c] * t[i];
    forward(f + FAC * j, x + 6 * j);
  }
  scale(f + FAC * (nj - 1), x + 6 * (nj - 1));
  backward(f + FAC * (nj - 1), x + 6 * (nj - 1));
  for (int j = nj - 2; j >= 0; j--) {
    const lane4 *Z = Zf(f + FAC * (j + 1));
    for (int i = 0; i < 6; i++)
      for (int c = 0; c < 6; c++) x[6 * j + i] -= Z[6 * i + c] * x[6 * (j + 1) + c];
    scale(f + FAC * j, x + 6 * j);
    backward(f + FAC * j, x + 6 * j);
  }
}

namespace {
// G_a Va + G_b Vb of a joint (joint_rows), 6 rows
void joint_rows6(const V3 &pa, lane4 la, const lane4 *Va, const V3 &pb, lane4 lb, const lane4 *Vb, lane4 *out)
{
  const V3 t = (head(Va) - la * cross(pa, tail(Va))) - (head(Vb) + lb * cross(pb, tail(Vb)));
  put(out, t);
  for (int i = 0; i < 3; i++) out[3 + i] = Va[3 + i] - Vb[3 + i];
}
}    // namespace

/* b_k = -(G_a V0_k + G_b V0_(k+1)) + C Y^n */

void ChainBatchSolver::rhs(int n, lane4 *out) const
{
  for (int k = 0; k + 1 < n; k++) {
    lane4 *o = out + 6 * k;
    joint_rows6(L[k].p, L[k].l, &V0[6 * k], L[k + 1].p, L[k + 1].l, &V0[6 * (k + 1)], o);
    for (int i = 0; i < 6; i++) o[i] = -o[i];
    const V3 &Y = J[k].Y;
    for (int i = 0; i < 3; i++) o[3 + i] += J[k].C[3 * i] * Y.x + J[k].C[3 * i + 1] * Y.y + J[k].C[3 * i + 2] * Y.z;
  }
}

/* gen = J^T lambda */

void ChainBatchSolver::generalised_forces(int n, const lane4 *lambda)
{
  gen.assign(6 * n, splat(0.0));
  for (int k = 0; k + 1 < n; k++) {
    const V3 X = head(lambda + 6 * k), Yk = tail(lambda + 6 * k);
    lane4 *ga = &gen[6 * k], *gb = &gen[6 * (k + 1)];
    add(ga, X);
    add(ga + 3, L[k].l * cross(L[k].p, X) + Yk);
    add(gb, splat(-1.0) * X);
    add(gb + 3, L[k + 1].l * cross(L[k + 1].p, X) - Yk);
  }
}

/* W lambda = J M gen + C lambda (rows_of) */

void ChainBatchSolver::rows_of(int n, const lane4 *lambda, lane4 *out) const
{
  lane4 ua[6], ub[6];
  for (int k = 0; k + 1 < n; k++) {
    const Link &a = L[k], &b = L[k + 1];
    if (k == 0) {
      put(ua, axial(a.p, a.mtpar, a.mtperp, head(&gen[0])));
      put(ua + 3, axial(a.p, a.mrpar, a.mrperp, tail(&gen[0])));
    }
    put(ub, axial(b.p, b.mtpar, b.mtperp, head(&gen[6 * (k + 1)])));
    put(ub + 3, axial(b.p, b.mrpar, b.mrperp, tail(&gen[6 * (k + 1)])));
    lane4 *o = out + 6 * k;
    joint_rows6(a.p, a.l, ua, b.p, b.l, ub, o);
    const lane4 *l = lambda + 6 * k + 3;
    for (int i = 0; i < 3; i++) o[3 + i] += J[k].C[3 * i] * l[0] + J[k].C[3 * i + 1] * l[1] + J[k].C[3 * i + 2] * l[2];
    for (int i = 0; i < 6; i++) ua[i] = ub[i];
  }
}

void ChainBatchSolver::store(int n, Eigen::Vector3d *const Fc[LANES], Eigen::Vector3d *const Tc[LANES]) const
{
  for (int s = 0; s < n; s++)
    for (int c = 0; c < LANES; c++) {
      Fc[c][s] = Eigen::Vector3d(gen[6 * s][c], gen[6 * s + 1][c], gen[6 * s + 2][c]);
      Tc[c][s] = Eigen::Vector3d(gen[6 * s + 3][c], gen[6 * s + 4][c], gen[6 * s + 5][c]);
    }
}

bool ChainBatchSolver::solve(const AmbientFlow &flow, const ChainLink *const links[LANES],
                             const ChainJoint *const joints[LANES], int n, double dt, Eigen::Vector3d *const Fc[LANES],
                             Eigen::Vector3d *const Tc[LANES], ChainDiagnostics diag[LANES], Keep *keep)
{
  const int nj = n - 1;
  ChainDiagnostics d[LANES];
  load(flow, links, joints, n, dt, d);
  assemble(n);
  fac.resize(FAC * nj);
  lane4 *f = keep ? (keep->factor.resize(FAC * nj), keep->factor.data()) : fac.data();
  if (!factor(n, f)) return false;
  b.resize(6 * nj);
  r.resize(6 * nj);
  lam.resize(6 * nj);
  rhs(n, b.data());
  lam = b;
  solve_factored(n, f, lam.data());
  generalised_forces(n, lam.data());
  store(n, Fc, Tc);
  rows_of(n, lam.data(), r.data());
  for (int c = 0; c < LANES; c++) {
    for (int i = 0; i < 6 * nj; i++) d[c].max_residual = std::max(d[c].max_residual, std::fabs(r[i][c] - b[i][c]));
    diag[c].max_gap = std::max(diag[c].max_gap, d[c].max_gap);
    diag[c].max_psi = std::max(diag[c].max_psi, d[c].max_psi);
    diag[c].max_residual = std::max(diag[c].max_residual, d[c].max_residual);
    diag[c].njoints += d[c].njoints;
  }
  if (keep) {
    keep->lambda = lam;
    for (int c = 0; c < LANES; c++) keep->middle[c] = links[c][n / 2].q;
  }
  return true;
}

void ChainBatchSolver::refine(const AmbientFlow &flow, const ChainLink *const links[LANES],
                              const ChainJoint *const joints[LANES], int n, double dt, Eigen::Vector3d *const Fc[LANES],
                              Eigen::Vector3d *const Tc[LANES], ChainDiagnostics diag[LANES], const Keep &keep)
{
  const int nj = n - 1;
  load(flow, links, joints, n, dt, diag);
  lane4 R[9];
  rotation_between(links, n / 2, keep.middle, R);
  b.resize(6 * nj);
  r.resize(6 * nj);
  lam.resize(6 * nj);
  // Lambda = R Lambda_0 + R W_0^-1 R^T (b - W R Lambda_0)
  for (int k = 0; k < nj; k++) {
    for (int i = 0; i < 6; i++) lam[6 * k + i] = keep.lambda[6 * k + i];
    rotate6(R, &lam[6 * k], false);
  }
  rhs(n, b.data());
  generalised_forces(n, lam.data());
  rows_of(n, lam.data(), r.data());
  for (int k = 0; k < nj; k++) {
    for (int i = 0; i < 6; i++) r[6 * k + i] = b[6 * k + i] - r[6 * k + i];
    rotate6(R, &r[6 * k], true);
  }
  solve_factored(n, keep.factor.data(), r.data());
  for (int k = 0; k < nj; k++) {
    rotate6(R, &r[6 * k], false);
    for (int i = 0; i < 6; i++) r[6 * k + i] += lam[6 * k + i];
  }
  generalised_forces(n, r.data());
  store(n, Fc, Tc);
}

}    // namespace FiberNumerics
