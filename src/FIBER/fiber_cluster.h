// SPDX-License-Identifier: GPL-2.0-only
// Constraint solve of a cluster of segments coupled by ball joints (with
// their hinges) and by static-friction contacts (MODEL.md 2.5, 2.7, 7.2,
// 7.5 algorithm A): unknowns are the joint forces (and, with implicit hinges,
// the hinge torques) and the tangential forces of the sticking contacts; rows
// are joint closure, the linearly implicit hinge law, and zero tangential
// relative velocity at the contact points. Contacts whose force leaves the
// Coulomb disc |f| <= mu_s F_N slide with the kinetic force mu_k F_N against
// the sliding. W = J M J^T is sparse SPD: one sparse LDL^T per active-set
// pass. LAMMPS-free: the caller gives bodies in any periodic frame and the
// image velocities (Gamma times the lattice shift) that make rows across a
// sheared boundary consistent.
#ifndef FIBER_CLUSTER_H
#define FIBER_CLUSTER_H

#include "fiber_flow.h"
#include "fiber_resistance.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace FiberNumerics {

struct ClusterBody {              // one segment, in the cluster's frame
  Eigen::Vector3d x, p;
  double l;
  SegmentMobility m;
  Eigen::Vector3d F, T;           // known forces and torques (normal contact forces included)
};

struct ClusterJoint {             // + end of body a meets - end of body b
  int a, b;
  // velocity to add to b's: b is stored at x_b, its joint partner is its
  // image at x_b + S (S a lattice vector), moving at Gamma S more
  Eigen::Vector3d image_velocity = Eigen::Vector3d::Zero();
  // hinge (MODEL.md 4.3, 7.2): torque Y^n (+Y on a, -Y on b); implicit: rows
  // omega_a - omega_b + C (Y^(n+1) - Y^n) = 0 with compliance C = (dt K)^-1
  bool implicit = false;
  Eigen::Vector3d Y = Eigen::Vector3d::Zero();
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
};

// hinge of joint J from the orientations of its bodies, the rest rotation
// and the stiffnesses (infinite: rigid, implicit only), as ChainSolver does
void set_hinge(ClusterJoint &J, const Eigen::Quaterniond &qa, const Eigen::Quaterniond &qb,
               const Eigen::Quaterniond &rest, double kb, double kt, bool implicit, double dt);

struct ClusterContact {
  int a, b;                       // bodies; the friction force +f acts on b, -f on a
  Eigen::Vector3d ra, rb;         // contact point relative to each body's centre
  Eigen::Vector3d n;              // unit normal (from a to b)
  double fn;                      // normal force magnitude (bound of the Coulomb disc)
  double mu_s, mu_k;
  Eigen::Vector3d image_velocity; // velocity to add to b's (Lees-Edwards image of b), else 0
  // > 0: the normal force is linearly implicit (MODEL.md 7.2), a compliant
  // row n.(u_b - u_a) + c dF = 0 for the change dF of the normal force over
  // the step, c = 1/(a dt F_N), clamped at F_N + dF >= 0; 0: explicit (fn is
  // in the bodies' F, T and stays as it is)
  double compliance = 0.0;
};

struct ContactState {
  bool stick;
  Eigen::Vector3d f;              // friction force on b (tangential)
  Eigen::Vector3d slip;           // tangential relative velocity of b against a
  double hdot;                    // normal relative velocity n.(u_b - u_a): the rate of the gap
  double dfn;                     // implicit normal force change (on b along n), 0 if explicit
  bool separated;                 // implicit normal force clamped at zero
};

struct ClusterResult {
  std::vector<Eigen::Vector3d> Fc, Tc;    // constraint forces/torques on the bodies (hinges included)
  std::vector<ContactState> contacts;
  int iterations = 0;                     // active-set passes (factorisations)
  double residual = 0.0;                  // largest violation of the solved rows
  bool ok = true;                         // false: W was not positive definite
};

// The solver keeps its workspace between calls (little allocation once
// grown). The joint rows split into components (fibers: bodies linked by
// joints), each factorised once per call (dense Cholesky up to COMP_DENSE_MAX
// rows, else sparse LDL^T). The contact rows (implicit normals, friction) are
// solved on the Schur complement S = W_cc - W_cj W_jj^-1 W_jc, built once for
// all candidate rows; each active-set pass then factorises only the rows of S
// that are active (dense up to SCHUR_DENSE_MAX rows, else sparse) and back-
// substitutes the joints. Friction rows carry a relative regularisation of
// 1e-10 of their diagonal, removed again by two steps of iterative
// refinement: sticking contacts in excess of the degrees of freedom (several
// contacts between two stiff fibers) share the force instead of making S
// singular.
class ClusterSolver {
 public:
  void solve(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
             const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
             ClusterResult &out);
  static constexpr int COMP_DENSE_MAX = 96;
  static constexpr int SCHUR_DENSE_MAX = 400;    // default of schur_dense_max
  int schur_dense_max = SCHUR_DENSE_MAX;          // contact rows up to which S is dense
  static constexpr double REGULARISE = 1e-10;

 private:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  struct Rows {                    // k constraint rows on bodies a and b (b < 0: on a only)
    int a, b, k, off, src, kind;   // kind: 0 joint, 1 friction, 2 normal; off: in its system
    Mat6 Ga, Gb, C;                // first k rows (C: k x k compliance)
    Vec6 rhs;
  };
  struct Component;                // the joint rows of one fiber and their factorisation
  struct SchurWork;                // sparse Schur complement of large clusters
  SchurWork *schur;
  SchurWork &schur_work;
  struct Coupling {                // contact rows r on component K: B = J_K M J_r^T, Y = W_K^-1 B
    int comp, row;
    size_t pool;                   // B at pool, Y at pool + n_K k
  };
  std::vector<Rows> jrows, crows;
  std::vector<Component *> comps;
  std::vector<int> body_comp, comp_parent, crow_normal, crow_friction, active_index;
  std::vector<std::vector<std::pair<int, bool>>> jbody, cbody;    // rows touching a body (true: Gb)
  std::vector<std::vector<int>> comp_couplings, crow_couplings;
  std::vector<Coupling> couplings;
  std::vector<double> pool;
  std::vector<Eigen::Matrix3d> Mt, Mr;
  std::vector<Eigen::Matrix<double, 3, 2>> Tb;
  std::vector<char> stick, pressed, active;
  std::vector<Eigen::Vector3d> slip_force;
  std::vector<double> dfn;
  Eigen::MatrixXd S, SA;
  Eigen::VectorXd V0, V, Vk, g, gY, bc, lamc, lamA, bA, regA;
  std::vector<Eigen::VectorXd> zK;
  void mobility_times(const Eigen::VectorXd &gen, Eigen::VectorXd &out) const;
  void piece(const Rows &R, bool side_b, int s, Eigen::Matrix<double, 6, 6> &GM) const;
  int find(int c);

 public:
  ClusterSolver();
  ~ClusterSolver();
  ClusterSolver(const ClusterSolver &) = delete;
  ClusterSolver &operator=(const ClusterSolver &) = delete;
};

// one-call form (tests)
void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out);

}    // namespace FiberNumerics

#endif
