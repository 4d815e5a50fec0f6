// SPDX-License-Identifier: GPL-2.0-only
// Constraint solve of a cluster of segments coupled by ball joints (with
// their hinges) and by static-friction contacts (MODEL.md 2.5, 2.7, 7.2,
// 7.5 algorithm A): unknowns are the joint forces (and, with implicit hinges,
// the hinge torques) and the tangential forces of the sticking contacts; rows
// are joint closure, the linearly implicit hinge law, and zero tangential
// relative velocity at the contact points. Contacts whose force leaves the
// Coulomb disc |f| <= mu_s F_N slide with the kinetic force mu_k F_N against
// the sliding. LAMMPS-free: the caller gives bodies in any periodic frame and
// the image velocities (Gamma times the lattice shift) that make rows across
// a sheared boundary consistent.
#ifndef FIBER_CLUSTER_H
#define FIBER_CLUSTER_H

#include "fiber_block_tridiagonal.h"
#include "fiber_flow.h"
#include "fiber_resistance.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/StdVector>
#include <cstdint>
#include <vector>

namespace FiberNumerics {

struct ClusterBody {              // one segment, in the cluster's frame
  Eigen::Vector3d x, p;
  double l;
  SegmentMobility m;
  Eigen::Vector3d F, T;           // known forces and torques (normal contact forces included)
};

struct ClusterJoint {             // + end of body a meets - end of body b = a + 1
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
// and the stiffnesses (infinite: rigid, implicit only), as ChainSolver does;
// returns |psi|, the hinge's deviation from its rest shape (MODEL.md 4.3)
double set_hinge(ClusterJoint &J, const Eigen::Quaterniond &qa, const Eigen::Quaterniond &qb,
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
  // a of the normal force law F e^(-a h): a dh is the number of e-folds the
  // force changes by when the gap changes by dh (the step control of 7.1)
  double decay = 0.0;
  // who the contact is, to find it again in the next solve (the heun
  // predictor starts from the active set of the step's first solve): its
  // segments' atom IDs and the lattice image of b
  std::int64_t tag_a = 0, tag_b = 0;
  int image[3] = {0, 0, 0};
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
  int iterations = 0;                     // active-set passes
  int factorisations = 0;                 // sparse factorisations of S (large clusters)
  int cg_iterations = 0;                  // conjugate-gradient iterations on a kept factor (reuse_tolerance)
  int schur_builds = 0;                   // 0: every pass iterated on a kept factor without building S
  // the size of the contact problem (what its cost grows with): contact rows,
  // and the entries and multiply-adds of one factorisation of the factor that
  // the last pass solved on (dense: of its active rows; 0 without rows)
  int contact_rows = 0;
  double factor_entries = 0.0, factor_multiply_adds = 0.0;
  double residual = 0.0;                  // largest violation of the solved rows
  bool ok = true;                         // false: W was not positive definite (or joints not chains)
};

// The solver keeps its workspace between calls (no allocation once grown,
// up to the sparse path). The joints form chains over consecutive bodies
// (fibers, joint k between bodies k and k+1 of the chain); each chain's
// joint rows are factorised once per call with the block-tridiagonal kernel
// of the chain solve (W_K = L L^T). The contact rows (implicit normals,
// friction) are solved on the Schur complement
//   S = W_cc + C_c - sum_K (L^-1 B_K)^T (L^-1 B_K),   B_K = J_K M J_c^T,
// built once for all candidate rows (one forward sweep per contact row and
// fiber, from the first joint the row touches); each active-set pass
// factorises the active rows of S (dense up to schur_dense_max rows, else
// the supernodal sparse Cholesky of fiber_sparse_cholesky.h over all the
// candidate rows, inactive ones as identity rows, so that its analysis is
// kept across passes and solves while the contacts stay; in one
// fill-reducing order of the contacts: AMD, kept while the contacts share
// the same fibers), and the joints follow from two solves per fiber.
// A contact row is a direction d with the levers r of its two bodies: it
// asks d.[(v_b + w_b x r_b) - (v_a + w_a x r_a)]; its couplings go through
// the body velocities u = M (d, r x d) it causes. Sticking contacts in
// excess of the degrees of freedom (several contacts between two stiff
// fibers) would make S singular: there the friction rows carry a relative
// regularisation of 1e-10 of their diagonal, removed again by two steps of
// iterative refinement, so that they share the force. The dense path always
// does so; the sparse path factorises S_AA itself first and regularises only
// where a pivot shows a row that (nearly) depends on others (PIVOT_MIN).
// A later pass of the same solve releases rows only (never back within a
// solve): it makes them identity rows on the factor of the pass before
// (SparseCholesky::make_identity_row) where that costs less than factorising.
// With reuse_tolerance > 0, a pass of a large cluster whose S has the
// pattern of the last factorisation of the same cluster (key: the same
// contacts in the same order) is solved by conjugate gradients on the
// active rows, preconditioned by that factor (fiber_conjugate_gradients.h),
// to a relative residual of reuse_tolerance, while the iterations cost less
// than a new factorisation; else it factorises again. Such a solve does not
// build S: while the pattern of S is that of its last assembly and a kept
// factor may be iterated on, the products with S are taken through the
// bodies (J_c^T, M, the chains' joint solves, J_c), and S is built only if
// a pass has to factorise after all.
class ClusterSolver {
 public:
  // start: the active set to begin with (default: every friction contact
  // sticking, every implicit normal pressed); contacts sliding there slide
  // with the kinetic force along their f (ContactState of a solve of the
  // same contacts, e.g. the heun predictor after the step's first solve)
  // key: names the cluster (> 0; the same cluster, the same key, on any
  // number of ranks): a large cluster keeps its workspace (order, assembly,
  // factor analysis) and its last factorisation, for reuse_tolerance, under
  // it; 0: the shared workspace, no kept factorisation
  void solve(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
             const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
             ClusterResult &out, const ContactState *start = nullptr, long long key = 0);
  void forget_factors();    // no kept factorisation is reused after this (and idle workspaces go, as in drop_idle)
  void drop_idle();         // the workspaces of clusters not solved since the last call go
  static constexpr int SCHUR_DENSE_MAX = 100;    // default of schur_dense_max
  int schur_dense_max = SCHUR_DENSE_MAX;          // contact rows up to which S is dense
  static constexpr double REGULARISE = 1e-10;
  // sparse path: a pivot below this fraction of its row's diagonal marks a
  // row that (nearly) depends on others; the factor is then regularised.
  // Below ~1e-7 the regularised solve with its two refinement steps is the
  // more accurate one ((REGULARISE / r)^3 against the round-off 1e-16 / r)
  static constexpr double PIVOT_MIN = 1e-7;
  double reuse_tolerance = 0.0;    // relative residual of the solves on a kept factor; 0: factorise every pass
  // a factorisation's multiply-adds over those of one iteration at which
  // the two cost the same (the panels' dense kernels run this much faster
  // than the scattered solves and products of an iteration; measured on the
  // dense floc of bench_floc, bench/README.md)
  static constexpr double REUSE_BREAK_EVEN = 4.5;
  double reuse_break_even = REUSE_BREAK_EVEN;
  // the iterations of a call start from the last three calls' solutions
  // extrapolated (SchurWork::extrapolates), else from the last one
  bool extrapolate_start = true;
  // ... with an implicit normal row's end-of-step force carried over from
  // solve to solve (its multiplier is relative to the force of the records,
  // which a new force evaluation changes), else its multiplier
  bool carry_normal_force = true;
  static constexpr int MIN_ITERATIONS = 4;   // iterate on a kept factor only if a factorisation costs this many

  ClusterSolver();
  ~ClusterSolver();
  ClusterSolver(const ClusterSolver &) = delete;
  ClusterSolver &operator=(const ClusterSolver &) = delete;

 private:
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  struct Chain;                    // the joint rows of one fiber and their factor
  struct SchurWork;                // sparse Schur complement of large clusters
  struct Row {                     // one contact row
    int contact;
    bool normal;                   // the implicit normal row, else a friction row
    Eigen::Vector3d d;             // direction (n, or a tangent)
    double compliance, rhs;        // c of the row; rhs = -d.u_img
    bool active;
    int a, b;                      // the contact's bodies
    Eigen::Vector3d ta, tb;        // r_a x d, r_b x d: the row's torque arms, once per solve
  };
  struct Coupling {                // row r on chain K: Yt = L_K^-1 B_K(:, r) at pool
    int chain, row;
    size_t pool;
    int from;                      // Yt is zero before this joint block
  };

  // per call, in the order of solve()
  bool set_bodies(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies, const std::vector<ClusterJoint> &joints);
  bool factor_chains(const std::vector<ClusterBody> &bodies, const std::vector<ClusterJoint> &joints);
  void set_rows(const std::vector<ClusterContact> &contacts);
  void set_couplings(const std::vector<ClusterContact> &contacts);
  bool order_schur(const std::vector<ClusterContact> &contacts);    // true: the pattern of the last assembly
  void build_schur(const std::vector<ClusterContact> &contacts);
  int kept_factor_limit() const;    // iterations a kept factor may take (-1: do not try)
  void schur_times_through_bodies(const double *x, double *out) const;    // S x by positions (sparse path)
  bool active_set_pass(const std::vector<ClusterContact> &contacts, ClusterResult &out, bool &changed);
  void constraint_forces();
  double residual();
  void finish(const std::vector<ClusterContact> &contacts, ClusterResult &out);

  // helpers
  const Vec6 &row_velocity(int r, bool side_b) const { return row_u[2 * r + (side_b ? 1 : 0)]; }    // u = M G^T of a side
  double row_times(int r, const std::vector<Vec6> &V) const;
  void chain_rows(int K, const std::vector<Vec6> &V, double *out) const;    // J_K V
  void joint_rhs(int K, const std::vector<Vec6> &V, double *out) const;    // rhs_K - J_K V
  void add_chain_forces(int K, const double *lambda, std::vector<Vec6> &gen) const;    // += J_K^T lambda
  void add_row_force(int r, double l, std::vector<Vec6> &gen) const;
  void mobility_times(const std::vector<Vec6> &gen, std::vector<Vec6> &out) const;
  // the chains with select(K) in order, four of one length and block size
  // at a time (four(K[4])), the others one by one (one(K)); false at the
  // first call that returns false
  template <class Select, class One, class Four>
  bool by_fours(const Select &select, const One &one, const Four &four) const;
  template <class Select, class Prepare, class Finish>
  void solve_chains(double *x, const Select &select, const Prepare &prepare, const Finish &finish) const;
  void known_forces(const std::vector<ClusterContact> &contacts);
  bool solve_active(int na);
  bool solve_on_kept_factor(int n);
  bool released_on_factor() const;    // a later pass may make its released rows identity rows on the factor
  void select_schur(long long key);

  SchurWork *schur;                   // that of this call: one of schurs
  const std::vector<ClusterContact> *contacts_now = nullptr;    // of this call
  bool schur_built = false;           // S (the couplings, its values) built in this call
  std::vector<char> chain_has_rows;   // chains that a contact row couples to
  mutable std::vector<Vec6> free_g, free_u, free_w;    // schur_times_through_bodies
  mutable std::vector<double> free_y;
  std::vector<SchurWork *> schurs;    // [0]: no key; then one per large cluster
  unsigned long long calls = 0, idle_since = 0;    // solves so far; at the last drop_idle()
  int factorisations = 0, cg_iterations = 0;    // of this call
  int dense_active = 0;                          // rows of the last dense factorisation of this call
  bool sparse_solved = false;                    // a pass of this call solved on the sparse factor
  std::vector<Chain *> chains;
  int nchains = 0;
  std::vector<int> body_chain, joint_after, contact_normal, contact_friction, active_index;
  std::vector<int> body_row_start, body_rows, body_row_fill, row_seen;    // contact rows of each body
  std::vector<int> contact_group;    // the two fibers (or unjointed bodies) of each contact
  std::vector<Row> rows;
  std::vector<Vec6> row_u;           // M G^T of each row's sides a, b: [2 r], [2 r + 1]
  std::vector<std::vector<int>> chain_couplings;
  std::vector<int> sweep_order;    // set_couplings: one chain's couplings by their first joint
  std::vector<Coupling> couplings;
  std::vector<double> pool;
  std::vector<const double *> dot_v;                 // build_schur: the couplings of one chain, dotted at once
  std::vector<double> dot_out, dot_w;
  std::vector<const ClusterBody *> body;
  std::vector<Vec6> V0, V, Vk, g, g_hinge, g_known, gen, field;
  std::vector<char> stick, pressed;
  // a pass whose known forces are those of the pass before (mu_k = 0 and no
  // implicit normal released) keeps that pass's Vk, zJ and b_contact
  bool known_changed = true;
  std::vector<Eigen::Vector3d> slip_force;
  std::vector<Eigen::Matrix<double, 3, 2>> tangents;
  // buffers that Eigen's dynamic-size kernels work on are aligned
  // allocations: with std::vector their alignment follows the heap (which
  // other threads of the MPI library change), and so would the order of
  // Eigen's vectorised sums, and the result in the last bit
  using AlignedVector = std::vector<double, Eigen::aligned_allocator<double>>;
  std::vector<double> dfn, zJ, lamJ, rhsJ, b_contact, lambda_contact;
  AlignedVector lambda_active, b_active, reg_active, work;
  std::vector<double> S;                        // dense, row-major n x n
  AlignedVector S_active, S_factor;             // dense, row-major na x na
};

// one-call form (tests)
void solve_cluster(const AmbientFlow &flow, const std::vector<ClusterBody> &bodies,
                   const std::vector<ClusterJoint> &joints, const std::vector<ClusterContact> &contacts,
                   ClusterResult &out);

}    // namespace FiberNumerics

#endif
