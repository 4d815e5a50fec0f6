// SPDX-License-Identifier: GPL-2.0-only
// Constraint solve of one fiber (a chain of segments joined by ball-and-socket
// joints with bending/twisting hinges), MODEL.md 2.5, 4.3, 7.2, 7.3.
// LAMMPS-free: the caller gathers the segments in one unwrapped frame.
//
// Joint k joins the + end of link k to the - end of link k+1. Its rows act on
// the velocities V = (v, w) of the two links through
//   G_a V_k = (v_k - l_k p_k x w_k, w_k),  G_b V_(k+1) = (-v_(k+1) - l_(k+1) p_(k+1) x w_(k+1), -w_(k+1))
// (the second half only with implicit hinges, MODEL.md 7.2), and its
// multiplier Lambda_k = (X_k, Y_k) puts J^T Lambda on the links: link k gets
// (X, l p_k x X + Y), link k+1 gets (-X, l p_(k+1) x X - Y).
#ifndef FIBER_CHAIN_H
#define FIBER_CHAIN_H

#include "fiber_block_tridiagonal.h"
#include "fiber_flow.h"
#include "fiber_resistance.h"

#include <Eigen/Geometry>
#include <vector>

namespace FiberNumerics {

using Vec6 = Eigen::Matrix<double, 6, 1>;

struct ChainLink {
  Eigen::Vector3d x, p;           // centre (unwrapped frame of the chain), axis
  Eigen::Quaterniond q;           // orientation
  double l;                       // half-length
  SegmentMobility m;              // of its spheroid (fiber_resistance.h)
  Eigen::Vector3d F, T;           // non-hydrodynamic force/torque except joints and hinges
};

struct ChainJoint {               // joint k joins the + end of link k to the - end of k+1
  Eigen::Quaterniond rest;        // rest relative rotation Q_eq = q_k^* q_(k+1)
  double kb, kt;                  // bending and twisting constants (inf: rigid)
};

enum class HingeMode { Explicit, Implicit };

struct ChainDiagnostics {
  double max_gap = 0.0;           // largest |g| of the position-level joint constraint
  double max_residual = 0.0;      // largest violation of the velocity-level rows after the solve
  double sum_dtheta = 0.0, sum_dphi = 0.0, max_psi = 0.0;
  int njoints = 0;
  bool ok = true;                 // false if the joint system was not positive definite
};

struct JointReport {              // per joint of measure()
  double dtheta, dphi, gap, residual, psi;
};

// G_a V_k + G_b V_(k+1) of joint k (B = 3: ball joint; 6: with the hinge
// rows), for the segments a = k, b = k+1 with axes pa, pb and half-lengths
template <int B>
inline BlockVec<B> joint_rows(const Eigen::Vector3d &pa, double la, const Vec6 &Va, const Eigen::Vector3d &pb, double lb,
                              const Vec6 &Vb)
{
  BlockVec<B> r;
  r.template head<3>() = (Va.head<3>() - la * pa.cross(Va.tail<3>())) - (Vb.head<3>() + lb * pb.cross(Vb.tail<3>()));
  if constexpr (B == 6) r.template tail<3>() = Va.tail<3>() - Vb.tail<3>();
  return r;
}

// J^T Lambda of joint k: (X, l pa x X + Y) on a, (-X, l pb x X - Y) on b
template <int B>
inline void add_joint_forces(const Eigen::Vector3d &pa, double la, Vec6 &ga, const Eigen::Vector3d &pb, double lb, Vec6 &gb,
                             const double *lambda)
{
  const Eigen::Vector3d X(lambda[0], lambda[1], lambda[2]);
  ga.head<3>() += X;
  ga.tail<3>() += la * pa.cross(X);
  gb.head<3>() -= X;
  gb.tail<3>() += lb * pb.cross(X);
  if constexpr (B == 6) {
    const Eigen::Vector3d Y(lambda[3], lambda[4], lambda[5]);
    ga.tail<3>() += Y;
    gb.tail<3>() -= Y;
  }
}

// What a link contributes to the blocks of W = J M J^T (MODEL.md 2.5): with
// A = l^2 mu_r_perp (1 - pp) and B = l mu_r_perp [p]x,
//   G_a M G_a^T = [[Mt + A, -B], [B, Mr]],  G_b M G_b^T = [[Mt + A, B], [-B, Mr]],
//   G_a(k) M_k G_b(k-1)^T = [[-Mt + A, B], [B, -Mr]];
// Mt + A, -Mt + A and Mr are all of the form a 1 + c pp.
struct LinkPieces {
  Eigen::Vector3d p;
  double plus_a, plus_c;      // Mt + A
  double minus_a, minus_c;    // -Mt + A
  double rot_a, rot_c;        // Mr
  double lever;               // l mu_r_perp (B = lever [p]x)
  void set(const Eigen::Vector3d &axis, double l, const SegmentMobility &m);
};

// diag[k], lower[k] of the chain's W from the pieces of its n links and, with
// B = 6, the hinge compliances C[k] (MODEL.md 7.2); lower[0] is not set
template <int B>
void assemble_chain_matrix(int n, const LinkPieces *pieces, const Eigen::Matrix3d *C, Block<B> *diag, Block<B> *lower);

// Kept between calls for one chain: the factor of its W, its multipliers
// (arrays of nj = n - 1 entries, owned by the caller; only the pair of the
// hinge mode used is needed) and the orientation of its middle link.
struct ChainKeep {
  TridiagonalFactor<3> *f3 = nullptr;
  BlockVec<3> *lambda3 = nullptr;
  TridiagonalFactor<6> *f6 = nullptr;
  BlockVec<6> *lambda6 = nullptr;
  Eigen::Quaterniond *orientation = nullptr;
};

class ChainSolver {
 public:
  const std::vector<JointReport> &report() const { return rep; }
  // hinge angles and gaps of every joint, without a solve (diagnostics);
  // residual 0
  void measure(const ChainLink *links, int n, const ChainJoint *joints, ChainDiagnostics &diag);
  // Constraint (joint) forces and torques, including the hinge torques, on
  // every link: Fc[s], Tc[s]. Explicit hinges add Y^n to the free torques and
  // solve the 3x3-block ball-joint system; implicit hinges solve the 6x6-block
  // system of MODEL.md 7.2 with compliance (dt K)^-1 for Y^(n+1). With keep,
  // the factor and the multipliers stay there for refine(). Diagnostics:
  // max_gap, max_residual, max_psi, njoints (not the angles: measure()).
  void solve(const AmbientFlow &flow, const ChainLink *links, int n, const ChainJoint *joints, HingeMode mode,
             double dt, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc, ChainDiagnostics &diag, const ChainKeep *keep = nullptr);
  // The same chain at a configuration near that of the solve() that filled
  // keep (the predictor of heun): one step of iterative refinement from the
  // kept multipliers with the kept factor, both turned by the rotation R of
  // the middle link since then (W is covariant: a rigid rotation R of the
  // chain gives R W R^T, exactly):
  //   Lambda = R Lambda_0 + R W_0^-1 R^T (b - W R Lambda_0),
  // W and b at the new configuration (matrix-free). What R does not capture,
  // the bending and twisting since, is O(dt) in W and in Lambda: the error is
  // O(dt^2) relative, as heun's stage needs for second order. (Without R the
  // rotation of the whole fiber, amplified by the ratio of axial to
  // transverse rotational mobility of a slender segment, makes the step
  // inaccurate.)
  void refine(const AmbientFlow &flow, const ChainLink *links, int n, const ChainJoint *joints, HingeMode mode,
              double dt, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc, ChainDiagnostics &diag, const ChainKeep &keep);

  // vector forms
  void measure(const std::vector<ChainLink> &links, const std::vector<ChainJoint> &joints, ChainDiagnostics &diag)
  {
    measure(links.data(), static_cast<int>(links.size()), joints.data(), diag);
  }
  void solve(const AmbientFlow &flow, const std::vector<ChainLink> &links, const std::vector<ChainJoint> &joints,
             HingeMode mode, double dt, std::vector<Eigen::Vector3d> &Fc, std::vector<Eigen::Vector3d> &Tc,
             ChainDiagnostics &diag)
  {
    Fc.resize(links.size());
    Tc.resize(links.size());
    solve(flow, links.data(), static_cast<int>(links.size()), joints.data(), mode, dt, Fc.data(), Tc.data(), diag);
  }

 private:
  // workspace (grown, reused: no allocation per call once grown)
  template <int B> struct Work {
    std::vector<Block<B>> diag, lower;
    std::vector<BlockVec<B>> b, r, lambda;    // lambda, f: used when nothing is kept
    std::vector<TridiagonalFactor<B>> f;
    void resize(int nj);
  };
  std::vector<LinkPieces> pieces;
  std::vector<Vec6> V0, gen;
  std::vector<Eigen::Vector3d> Y;
  std::vector<Eigen::Matrix3d> C;
  Work<3> work3;
  Work<6> work6;
  std::vector<JointReport> rep;
  template <int B> Work<B> &work()
  {
    if constexpr (B == 6) return work6;
    else return work3;
  }

  bool set_up(const AmbientFlow &flow, const ChainLink *links, int n, const ChainJoint *joints, bool implicit, double dt,
              Eigen::Vector3d *Fc, Eigen::Vector3d *Tc, ChainDiagnostics &diag);
  void hinge_terms(const ChainLink *links, int n, const ChainJoint *joints, bool implicit, double dt, ChainDiagnostics &diag);
  void free_velocities(const AmbientFlow &flow, const ChainLink *links, int n, bool implicit);
  template <int B> void solve_impl(const ChainLink *links, int n, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc,
                                   ChainDiagnostics &diag, TridiagonalFactor<B> *f, BlockVec<B> *lambda);
  template <int B> void refine_impl(const ChainLink *links, int n, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc,
                                    const TridiagonalFactor<B> *f, const BlockVec<B> *lambda0, const Eigen::Matrix3d &R);
  template <int B> void rhs(const ChainLink *links, int n, BlockVec<B> *b) const;
  template <int B> void generalised_forces(const ChainLink *links, int n, const BlockVec<B> *lambda);
  template <int B> void rows_of(const ChainLink *links, int n, const BlockVec<B> *lambda, BlockVec<B> *out) const;
  void forces(int n, Eigen::Vector3d *Fc, Eigen::Vector3d *Tc) const;
};

// Post-step projection (MODEL.md 7.3b): centres rebuilt from the orientations,
// r_(k+1) = r_k + l_k p_k + l_(k+1) p_(k+1), then translated so the centroid is
// unchanged. Returns the displacement of every link in dx.
void project_chain(const ChainLink *links, int n, Eigen::Vector3d *dx);
inline void project_chain(const std::vector<ChainLink> &links, std::vector<Eigen::Vector3d> &dx)
{
  dx.resize(links.size());
  project_chain(links.data(), static_cast<int>(links.size()), dx.data());
}

}    // namespace FiberNumerics

#endif
