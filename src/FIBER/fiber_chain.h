// SPDX-License-Identifier: GPL-2.0-only
// Constraint solve of one fiber (a chain of segments joined by ball-and-socket
// joints with bending/twisting hinges), MODEL.md 2.5, 4.3, 7.2, 7.3.
// LAMMPS-free: the caller gathers the segments in one unwrapped frame.
#ifndef FIBER_CHAIN_H
#define FIBER_CHAIN_H

#include "fiber_chain_solver.h"
#include "fiber_flow.h"
#include "fiber_resistance.h"

#include <Eigen/Geometry>
#include <vector>

namespace FiberNumerics {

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

struct JointReport {              // per joint of the last solve
  double dtheta, dphi, gap, residual, psi;
};

class ChainSolver {
 public:
  const std::vector<JointReport> &report() const { return rep; }
  // hinge torques Y^n and the angle/gap diagnostics of every joint, without
  // the solve (for fibers whose joints another solve handles); residual 0
  void measure(const std::vector<ChainLink> &links, const std::vector<ChainJoint> &joints, ChainDiagnostics &diag);
  // Constraint (joint) forces and torques, including the hinge torques, on
  // every link: Fc[s], Tc[s]. Explicit hinges add Y^n to the free torques and
  // solve the 3x3-block ball-joint system; implicit hinges solve the 6x6-block
  // system of MODEL.md 7.2 with compliance (dt K)^-1 for Y^(n+1).
  void solve(const AmbientFlow &flow, const std::vector<ChainLink> &links,
             const std::vector<ChainJoint> &joints, HingeMode mode, double dt,
             std::vector<Eigen::Vector3d> &Fc, std::vector<Eigen::Vector3d> &Tc, ChainDiagnostics &diag);

 private:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  std::vector<Mat6> M, C;    // per link mobility; per joint hinge compliance
  std::vector<Vec6> V0, lam, gf;    // free velocities, multipliers, J^T Lambda
  std::vector<JointReport> rep;
  std::vector<Eigen::Vector3d> Y;
  BlockTridiagonal<6> W6;
  BlockTridiagonal<3> W3;
  std::vector<BlockTridiagonal<6>::Vec> b6;
  std::vector<BlockTridiagonal<3>::Vec> b3;
  std::vector<SmallCholesky<6>> work6;
  std::vector<SmallCholesky<3>> work3;
};

// Post-step projection (MODEL.md 7.3b): centres rebuilt from the orientations,
// r_(k+1) = r_k + l_k p_k + l_(k+1) p_(k+1), then translated so the centroid is
// unchanged. Returns the displacement of every link in dx.
void project_chain(const std::vector<ChainLink> &links, std::vector<Eigen::Vector3d> &dx);

}    // namespace FiberNumerics

#endif
