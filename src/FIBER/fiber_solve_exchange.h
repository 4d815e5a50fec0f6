/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   Moves the velocity solve's data between the LAMMPS arrays and the
   LAMMPS-free solve (fiber_velocity_solve.h), for fix fiber/inertialess.
   One solve (MODEL.md 7.9 steps 3-5):
     1. ghosts get the total force and torque of their owners (more than one
        rank: a fiber is solved from copies of its segments);
     2. the contact records of pair fiber/friction (static friction, implicit
        normals) link fibers into clusters: the fiber pairs of all records
        are gathered on every rank (union-find over fiber IDs), and each
        cluster is named by its smallest fiber ID;
     3. every fiber of fix fiber/joint's list (those whose middle segment
        this rank owns) is unwrapped and, at the end of a step, projected
        (7.3b); fibers outside clusters go to this rank's solve as chains;
        the fibers of a cluster and its contact records go to one rank, the
        one that sends the fiber the cluster is named after (or, while the
        cluster keeps its name, the one that solved it before), which adds them
        sorted by their first tags and by (tag, tag, image), so that the
        result does not depend on the number of ranks;
     4. the solve: every rank its chains and its clusters;
     5. constraint forces and torques go back to the ranks that sent the
        fibers, contact forces to the ranks of the records; with the
        projection displacements they reach the owners of the segments by
        the reverse communication of the copies' values.
------------------------------------------------------------------------- */

#ifndef LMP_FIBER_SOLVE_EXCHANGE_H
#define LMP_FIBER_SOLVE_EXCHANGE_H

#include "pointers.h"
#include "fiber_contact_record.h"
#include "fiber_ghost_message.h"
#include "fiber_ghost_picks.h"
#include "fiber_velocity_solve.h"

#include <vector>

namespace LAMMPS_NS {

class FiberSolveExchange : protected Pointers {
 public:
  FiberSolveExchange(class LAMMPS *, class Fix *owner);
  ~FiberSolveExchange() override;
  FiberSolveExchange(const FiberSolveExchange &) = delete;
  FiberSolveExchange &operator=(const FiberSolveExchange &) = delete;

  // the styles that supply rows (nullptr: none)
  void connect(class FixFiberJoint *joint, class PairFiberFriction *pair);
  // one velocity solve of the current configuration; project: close the
  // joints first (end of a step)
  void run(FiberNumerics::VelocitySolve &solve, const FiberNumerics::AmbientFlow &flow,
           FiberNumerics::VelocitySolve::Stage stage, bool project);

  // after run(), per owned atom: constraint force 0-2, torque 3-5 and
  // projection displacement 6-8
  double **result;
  // contact force of the solve on each owned atom (friction and the change
  // of implicit normal forces) 0-2, sticking contacts 3; nullptr before the
  // first solve with contact rows
  double **friction;
  double virial[6];    // friction part of the contact virial, of this rank's records (sum over ranks)
  double wall[2];      // wall time of the chains (local fibers) and of the clusters (gather, solve)

  // communication through the owner fix: forward = force and torque before
  // a solve (to the ghosts the solve reads: fiber_ghost_picks.h), or the
  // projection of the owners to their ghosts after it (to all);
  // reverse = result and friction, of the ghosts that hold any
  // (fiber_ghost_message.h)
  static constexpr int RESULT_WIDTH = 9, FRICTION_WIDTH = 4;    // values per atom of result and friction
  static constexpr int COMM_FORWARD = 6, COMM_REVERSE = FiberNumerics::message_width(RESULT_WIDTH, FRICTION_WIDTH);
  // after the owners applied result 6-8: ghosts move with their owners, so
  // that everything after the solve sees one configuration
  void project_ghosts();
  int pack_forward(int n, int *list, double *buf);
  void unpack_forward(int n, int first, double *buf);
  int pack_reverse(int n, int first, double *buf);
  void unpack_reverse(int n, int *list, double *buf);

 private:
  // one segment of a clustered fiber, as its fiber's rank sends it
  struct Segment {
    std::int64_t tag, fiber, head;    // head: tag of the fiber's first segment
    int position, length;             // along the fiber
    double x[3], q[4], l, radius, F[3], T[3];
    double rest[4];                   // rest rotation of the joint before it
    double kb, kt;                    // hinges of the joint after it
  };
  class Fix *owner;
  class FixFiberJoint *joint;
  class PairFiberFriction *pair;
  int nmax;
  bool forward_projection;    // what the forward communication carries
  // the ghosts whose force and torque the solve reads, found again when fix
  // fiber/joint rebuilds its chains (after each rebuild of the ghosts); only
  // with comm_style brick (the order of its swaps), else all ghosts
  FiberNumerics::GhostPicks ghost_picks;
  int picks_version;          // of the chain list the picks were made for
  bool picking;               // the reverse communication carries the marks
  bool sparse_forward;        // the forward message of force and torque is picked
  void pick_ghosts();
  bool have_clusters;         // the last solve had contact rows (on some rank)
  // FIBER_BARRIER set (a timing aid of the benchmarks): the ranks meet
  // before each solve, so that its wall time leaves out the wait for the
  // slowest rank's force evaluation
  bool barrier_before_solve;
  double **ghost_dx;          // projection received by ghosts (sent on to further images)
  std::vector<std::int64_t> chain_fiber;    // fiber ID of each chain of the solve

  struct Edge {
    std::int64_t fa, fb;
  };
  struct Solver {                  // the rank that solves a cluster, by its name
    std::int64_t key;
    int rank;
  };
  struct Back {                    // a result going back: force, torque / contact force, sticking
    double v[6];
  };
  std::vector<Edge> local_edges, edges;
  std::vector<FiberNumerics::ContactRecord> records, rec_send;    // records: those this rank solves
  std::vector<int> order;                                          // records in the order of the solve
  std::vector<int> fiber_slot, parent;
  std::vector<std::int64_t> slot_fiber, slot_key;
  std::vector<char> clustered;    // per fiber ID
  std::vector<Solver> named, solver, last_solver;    // last_solver: of the last round with clusters
  std::vector<Segment> mine, seg_send, gathered;    // gathered: the segments this rank solves
  std::vector<int> mine_atom;                       // atom (copy) of each segment of mine
  std::vector<int> seg_dest, seg_send_index, seg_send_counts, seg_recv_counts;
  std::vector<int> rec_dest, rec_send_index, rec_send_counts, rec_recv_counts;
  std::vector<int> gathered_body;                   // body of the solve of each gathered segment
  std::vector<Back> body_back, body_ret, contact_back, contact_ret;
  std::vector<int> block_order;
  std::vector<std::pair<std::int64_t, int>> cluster_body;    // (tag, body of the solve), sorted
  std::vector<FiberNumerics::ChainLink> links;
  std::vector<Eigen::Vector3d> dx;
  std::vector<int> counts, displs, scount, sdispl, rcount, rdispl;

  void grow();
  bool find_clusters();
  int find(int s);
  bool fiber_clustered(std::int64_t m) const
  {
    return m > 0 && static_cast<size_t>(m) < clustered.size() && clustered[m];
  }
  // the per-atom arrays of this solve (the fiberseg accessors look them up
  // by name: once per solve, not per segment)
  struct Arrays {
    double **x, **f, **torque, **quat, **rest;
    double *radius, *halflen;
    tagint *prev, *next;
  } a;
  void fill_link(FiberNumerics::VelocitySolve &solve, FiberNumerics::ChainLink &L, int i,
                 const Eigen::Vector3d &x) const;
  Segment segment_of(const FiberNumerics::ChainLink &K, int i, std::int64_t fiber, std::int64_t head, int position,
                     int length, const double *rest, double kb, double kt) const;
  double add_local_chains(FiberNumerics::VelocitySolve &solve, bool project);
  int solver_of(std::int64_t fiber);
  void send_clusters(FiberNumerics::VelocitySolve &solve);
  void add_solved_clusters(FiberNumerics::VelocitySolve &solve);
  void return_cluster_results(const FiberNumerics::VelocitySolve &solve, int nzero);
  void by_destination(const std::vector<int> &dest, std::vector<int> &index, std::vector<int> &count);
  void add_contacts(FiberNumerics::VelocitySolve &solve, const FiberNumerics::AmbientFlow &flow);
  void scatter(const FiberNumerics::VelocitySolve &solve);
  template <class T> void allgather(const std::vector<T> &in, std::vector<T> &out);
  template <class T>
  void alltoallv(const std::vector<T> &in, const std::vector<int> &count, std::vector<T> &out, std::vector<int> &got);
  template <class T>
  void send_to(const std::vector<T> &items, const std::vector<int> &dest, std::vector<T> &send, std::vector<int> &index,
               std::vector<int> &count, std::vector<T> &out, std::vector<int> &got);
};

}    // namespace LAMMPS_NS

#endif
