// SPDX-License-Identifier: GPL-2.0-only
// The velocity solve of one time step (MODEL.md 2.4-2.7, 7.2, 7.5, 7.9 steps
// 3-5): segments grouped into chains (fibers: consecutive segments joined by
// ball joints with hinges; a free segment is a chain of one), contacts
// between segments (static friction and implicit normal rows). The solve
// owns the segment mobility and splits the rows into independent
// components: a chain touched by no contact row is solved alone by its
// block-tridiagonal factorisation (with implicit hinges, four chains of the
// same length at a time: fiber_chain_batch.h); chains linked by contacts form a cluster
// solved together (fiber_cluster.h). The results are the constraint forces
// and torques on every segment (joints, hinges, friction, changes of
// implicit normal forces); the caller turns them into velocities.
//
// Data flows one way: the caller fills the chains and contacts, solves,
// reads the results. LAMMPS-free.
#ifndef FIBER_VELOCITY_SOLVE_H
#define FIBER_VELOCITY_SOLVE_H

#include "fiber_chain.h"
#include "fiber_chain_batch.h"
#include "fiber_cluster.h"
#include "fiber_mobility.h"

#include <vector>

namespace FiberNumerics {

struct SolveStats {
  // joints (MODEL.md 2.5, 7.3): largest gap before the solve, largest
  // residual of the solved rows (joints of clusters included), largest hinge
  // deviation |psi|, number of joints
  double joint_gap = 0.0, joint_residual = 0.0, hinge_psi = 0.0;
  int joints = 0;
  // contacts in the solve (7.5): sticking and sliding friction contacts,
  // active-set passes (largest over the clusters), largest residual,
  // clusters, bodies in the largest cluster, implicit normal rows, largest
  // |dh/dt| dt over the contacts (the accuracy control of 7.1) and largest
  // a |dh/dt| dt, the e-folds of a contact's normal force per step
  int sticking = 0, sliding = 0, passes = 0, clusters = 0, largest_cluster = 0, implicit_normals = 0;
  // sparse factorisations of large clusters and conjugate-gradient
  // iterations on kept factors (reuse_tolerance), summed over the clusters
  int factorisations = 0, cg_iterations = 0;
  // the largest contact problem: contact rows, and the entries and
  // multiply-adds of one factorisation of its factor (ClusterResult)
  int contact_rows = 0;
  double factor_entries = 0.0, factor_multiply_adds = 0.0;
  // Full solves, against the last Full solve of this object (contacts found
  // again by identity): friction contacts of clusters that slid there (of
  // them, restuck: stick now) and that stuck there and slide now. How much
  // the active set of algorithm A (MODEL.md 7.5) moves from one step's first
  // solve to the next; counted by the rank that solves the cluster, so a
  // cluster solved by another rank before counts nothing; only with
  // count_changes
  int slid_before = 0, restuck = 0, released = 0;
  double cluster_residual = 0.0, gap_change = 0.0, gap_efolds = 0.0;
  double chain_seconds = 0.0, cluster_seconds = 0.0;    // wall time of the two kinds of solves
  bool ok = true;          // false: a system was not positive definite
  int failed_chain = -1;   // then: the chain (or the first chain of the cluster)
};

class VelocitySolve {
 public:
  enum class Stage {
    Full,         // assemble and factorise every system
    Predictor     // the heun predictor: chains solved alone reuse the factor
                  // of the last Full solve of the same layout (ChainSolver::refine)
  };
  MobilityModel mobility;
  HingeMode hinges = HingeMode::Implicit;
  double dt = 0.0;
  bool count_changes = false;    // SolveStats slid_before, restuck, released (a search per contact)

  // ---- filling, once per solve (workspace kept: no allocation once grown)
  // layout: identifies the chains that may keep factors (their keep slots);
  // keep_size: the number of keep slots (one per body of those chains)
  void begin(int layout, int keep_size);
  // n bodies in chain order, joint k between bodies k and k+1; keep_slot:
  // first of n slots where its factor is kept, or -1. Returns its first body.
  int add_chain(int n, int keep_slot = -1);
  ChainLink &body(int i) { return bodies[i]; }
  ChainJoint &joint(int i) { return joints[i]; }    // the joint after body i
  // a contact between bodies (indices of add_chain), with its image velocity
  void add_contact(const ClusterContact &c) { contacts.push_back(c); }
  int body_count() const { return static_cast<int>(bodies.size()); }
  int chain_count() const { return static_cast<int>(chain_first.size()); }
  int chain_first_body(int c) const { return chain_first[c]; }
  int contact_count() const { return static_cast<int>(contacts.size()); }

  // ---- the solve
  bool solve(const AmbientFlow &flow, Stage stage);
  // large clusters solve on the factor of their last factorisation to this
  // relative residual (ClusterSolver::reuse_tolerance; 0: never). A cluster
  // keeps its factor on the rank that solves it, under its smallest tag, and
  // loses it in a solve without it: the caller keeps a cluster on one rank
  // while it keeps that name
  void set_reuse_tolerance(double tol) { cluster_solver.reuse_tolerance = tol; }

  // ---- results
  const Eigen::Vector3d &force(int i) const { return Fc[i]; }
  const Eigen::Vector3d &torque(int i) const { return Tc[i]; }
  const ClusterContact &contact_input(int c) const { return contacts[c]; }
  const ContactState &contact(int c) const { return states[c]; }
  bool clustered(int body) const { return cluster_of_chain[chain_of_body[body]] >= 0; }
  const SolveStats &stats() const { return st; }

 private:
  std::vector<ChainLink> bodies;
  std::vector<ChainJoint> joints;
  std::vector<ClusterContact> contacts;
  std::vector<int> chain_first, chain_keep, chain_of_body, chain_parent, cluster_of_chain;
  std::vector<Eigen::Vector3d> Fc, Tc;
  std::vector<ContactState> states, kept_states;    // kept: of the last Full solve
  // the contacts of kept_states by identity (tags, image), sorted
  struct KeptContact {
    std::int64_t tag_a, tag_b;
    int image[3];
    int index;
  };
  std::vector<KeptContact> kept_contacts;
  static bool kept_before(const KeptContact &u, const KeptContact &v);    // order by identity
  const ContactState *kept_state_of(const ClusterContact &c) const;
  SolveStats st;

  // kept factors and multipliers of chains solved alone (by keep slot)
  std::vector<TridiagonalFactor<3>> keep_f3;
  std::vector<BlockVec<3>> keep_l3;
  std::vector<TridiagonalFactor<6>> keep_f6;
  std::vector<BlockVec<6>> keep_l6;
  std::vector<Eigen::Quaterniond> keep_q;
  std::vector<char> keep_ok;
  int layout = -1, kept_layout = -2;
  HingeMode kept_hinges = HingeMode::Implicit;
  double kept_dt = 0.0;

  ChainSolver chain_solver;
  // chains solved alone four at a time (implicit hinges): the batches of the
  // last Full solve (chain indices) and their kept factors, refined together
  // in the predictor when the four are still alone
  ChainBatchSolver batch_solver;
  std::vector<std::vector<int>> waiting;     // by length: chains not yet in a batch
  std::vector<int> batch_chains;             // LANES per batch
  std::vector<int> batch_slots, chain_of_slot;    // keep slots of the batches' chains; chain of a keep slot
  std::vector<ChainBatchSolver::Keep> batch_keep;
  std::vector<char> chain_done;
  ClusterSolver cluster_solver;
  // one cluster's input and result (workspace)
  std::vector<ClusterBody> cbodies;
  std::vector<ClusterJoint> cjoints;
  std::vector<ClusterContact> ccontacts;
  std::vector<int> cbody_of, ccontact_of, cluster_chains, cluster_contacts;
  std::vector<int> cbody_index;    // body -> its index in the cluster being gathered; -1 between clusters
  std::vector<ContactState> cstart;
  ClusterResult cresult;

  int find(int c);
  void find_clusters();
  int chain_length(int c) const { return (c + 1 < chain_count() ? chain_first[c + 1] : body_count()) - chain_first[c]; }
  bool solve_chain(const AmbientFlow &flow, int c, Stage stage);
  // the four chains of batch_chains[LANES b ..]: a full solve kept in
  // batch_keep[b], or the refinement of it; false: solve them one by one
  bool solve_batch(const AmbientFlow &flow, int b, bool refine);
  void add_diagnostics(const ChainDiagnostics &d);
  bool solve_chains(const AmbientFlow &flow, Stage stage);
  bool solve_cluster(const AmbientFlow &flow, int k0, int k1, int q0, int q1, Stage stage);    // cluster_chains[k0..k1), cluster_contacts[q0..q1)
};

}    // namespace FiberNumerics

#endif
