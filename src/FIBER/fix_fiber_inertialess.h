/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   fix fiber/inertialess: overdamped (inertialess) motion of fiber segments
   in the ambient linear flow of the (deforming) box. MODEL.md 2-3, 7.4, 7.6.

   The fix owns the velocity solve (fiber_velocity_solve.h) and its segment
   mobility. Each solve takes the forces of the last force evaluation, the
   fibers of fix fiber/joint and the contact records of pair fiber/friction,
   and gives the velocities: data flows one way, positions -> forces and
   contact records -> solve -> velocities -> advance.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(fiber/inertialess,FixFiberInertialess);
// clang-format on
#else

#ifndef LMP_FIX_FIBER_INERTIALESS_H
#define LMP_FIX_FIBER_INERTIALESS_H

#include "fix.h"
#include "fiber_flow.h"
#include "fiber_velocity_solve.h"

namespace LAMMPS_NS {

class FixFiberInertialess : public Fix {
 public:
  enum Scheme { EULER = 0, AB2 = 1, HEUN = 2 };
  // outputs (compute_vector index + 1, f_ID[n])
  enum Output {
    REL_SPEED = 1,       // max |v - U(x)|
    REL_STEP,            // the same times dt: displacement relative to the flow per step
    SPIN,                // max |omega|
    ROTATION_STEP,       // max |omega| dt (rad)
    STICKING,            // friction contacts of the last solve: sticking,
    SLIDING,             //   sliding
    PASSES,              // active-set passes (largest over the clusters)
    CLUSTER_RESIDUAL,    // largest residual of the cluster solves
    CLUSTERS,            // friction clusters
    LARGEST_CLUSTER,     // segments in the largest cluster
    IMPLICIT_NORMALS,    // contacts with an implicit normal row
    GAP_CHANGE,          // largest |n.(u_b - u_a)| dt over the contacts of the solve
    GAP_EFOLDS,          // the same times a: e-folds of the contact's normal force per step
    SUBSTEPS,            // sub-steps the last step took (1: a whole step)
    SUBSTEPPED,          // steps of this run taken in sub-steps
    SUBSTEP_STALE,       // ...of them, steps whose sub-steps passed the lists' half-skin bound
    SUBSTEP_LATE,        // ...of them, steps taken again in sub-steps after heun's predictor
    SUBSTEP_DRIFT,       // steps with a (sub-)step taken again for its joints' drift (keyword drift)
    FACTORISATIONS,      // sparse factorisations of large clusters in the last solve
    CG_ITERATIONS,       // conjugate-gradient iterations on kept factors in it (keyword reuse_factor)
    CONTACT_ROWS,        // contact rows of the largest cluster's constraint problem
    FACTOR_ENTRIES,      // entries of the largest factor of one (sparse or dense)
    FACTOR_WORK,         // multiply-adds of one factorisation of the costliest
    STEP_SOLVES,         // velocity solves of the last step (heun's two, sub-steps', steps taken again)
    STEP_FACTORISATIONS, // sparse factorisations of large clusters over them
    STEP_CG_ITERATIONS,  // conjugate-gradient iterations on kept factors over them
    NOUTPUT = STEP_CG_ITERATIONS
  };

  static constexpr double DEFAULT_REUSE_TOLERANCE = 1e-12;    // keyword reuse_factor

  FixFiberInertialess(class LAMMPS *, int, char **);
  ~FixFiberInertialess() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void setup_post_neighbor() override { post_neighbor(); }
  void post_neighbor() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  void post_run() override;
  double compute_vector(int) override;
  void *extract(const char *, int &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

  // for compute stress/slenderbody
  double viscosity() const { return solve.mobility.eta0; }
  FiberNumerics::AmbientFlow current_flow() const;
  // wall time (this rank) since the last setup: 0 fibers solved alone
  // (chains), 1 the rest of the solve (filling it, the friction clusters: gather, solve,
  // scatter), 2 the rest of this fix
  // (segment velocities, advance, box)
  const double *solve_times() const { return times; }

 private:
  int scheme;         // EULER, AB2 or HEUN
  bool scheme_given;  // set by the user (else ab2, or heun with implicit rows)
  double dtv;
  FiberNumerics::VelocitySolve solve;
  class FiberSolveExchange *exchange;
  class FixFiberJoint *joint;    // fibers (joint and hinge rows), if defined
  class PairFiberFriction *pair; // contact records (friction, implicit normals), if recorded
  class Fix *deform;             // fix deform, whose box must follow our positions
  bigint set_up_steps[2];        // first and last step of the run setup() last ran for (else a run 'pre no')

  // AB2 history per atom (allocated only for scheme ab2, MODEL.md 7.4):
  // 0-2 relative velocity u = v - U(x) of the previous solve, 3-5 omega of the
  // previous solve, 6-8 displacement of the previous step
  double **history;
  int history_valid;    // 1 once a full step has been taken
  double history_dt;    // the time step the history was taken with
  int resolve_first;    // a force fix after this one: its setup force came late

  double local_max[2], global_max[2];    // max |v - U|, max |omega|
  // the contact figures of the last solve over the ranks (each solves its
  // clusters): sums (sticking, sliding, clusters, implicit normals,
  // factorisations, CG iterations, and the last two over the step's
  // solves) and maxima (passes, residual, largest cluster, gap change, gap
  // e-folds, contact rows, factor entries, factor multiply-adds)
  double contact_sum[8], contact_max[8];
  // this rank's count over the velocity solves of the current step (from its
  // start in initial_integrate, or the run's set-up): solves, factorisations,
  // CG iterations (outputs 24-26; the last two summed over the ranks)
  double step_solves[3] = {0.0, 0.0, 0.0};
  // this rank's clusters, summed over the Full solves since the fix was
  // defined (SolveStats): slid_before, restuck, released, and the Full
  // solves; extract("active_set_changes"), for benchmarks, which starts
  // the counting (not an output: counted by the rank that solves a
  // cluster, so it depends on the ranks)
  double churn[4] = {0.0, 0.0, 0.0, 0.0};
  double comm_cutoff;    // ghost cutoff of this run: a step must move segments by less than half of it
  double times[3], t_fix;
  bigint max_stamp;

  // reneighbor flow: box coordinates of the owned atoms and the box at the
  // last neighbor-list build
  bool neigh_flow, neigh_flow_set;
  bool predictor_refine;    // heun: the predictor reuses the step's first solve
  int saved_build_once;
  double **lamda0;
  int nmax_lamda;
  double h_build[6];
  void check_reneighbor();

  // Heun: the state at the start of the step (owned atoms, grown to nmax):
  // 0-2 x, 3-5 v, 6-8 omega, 9-12 quat, 13-15 x where initial_integrate left
  // it (START_LEFT, for a step judged in final_integrate). With substep it
  // moves with its atoms (exchange, sort: start_migrates), so that a step
  // whose lists were rebuilt before final_integrate can still be taken again
  static constexpr int START_LEFT = 13, START_WIDTH = 16;
  double **start;
  int nmax_start;
  bool grows_history;     // history is a per-atom array (ab2 at construction)
  bool start_migrates;    // start is one too
  bool grow_callback;     // registered with Atom::GROW

  // sub-steps (keyword substep, fix_fiber_inertialess_substep.cpp): a step
  // whose contacts would change their normal force by more than
  // substep_efolds e-folds is taken in sub-steps, each with its own force
  // evaluation and solve
  double substep_efolds;    // 0: whole steps only
  int last_substeps;        // sub-steps of the last step (1: a whole step)
  bigint substepped;        // steps of this run taken in sub-steps
  bigint substep_stale;     // ...whose sub-steps went past the lists' half-skin bound
  bigint substep_late;      // ...that heun's predictor sent back to be sub-stepped
  // keyword drift: the largest joint gap relative to the half-length that a
  // heun or euler step or sub-step may leave for the next projection to close
  // (MODEL.md 7.3b), 0 for no bound; drift_global: that gap after the last
  // one measured
  double drift_global, drift_bound;
  bigint substep_drift;
  // with substep, the velocities of a solve outside the sub-steps (a whole
  // step's predictor, the end of a step) may be replaced by sub-steps before
  // they move anything: their speed is not checked at once but by the next
  // decision to sub-step (over all ranks), which takes sub-steps short enough
  bool in_substep;     // solving within substep()
  bool defer_speed;    // ...in a sub-step that can still be taken again (fix_fiber_inertialess_substep.cpp)
  double step_move;    // this rank's largest move relative to the flow in dtv, from the last such solve
  double box_start[9], box_end[9];    // the step's box: boxlo, boxhi, xy, xz, yz
  double box_left[9];                  // ... as initial_integrate left it (a flip since shifts the step's box)
  // the end of a heun step is judged by the solve at its end, which
  // final_integrate makes: a whole step (whole_step: that step, its start
  // kept) or a sub-stepped step's last sub-step (last_step) whose end moves
  // a segment too fast ended in an overlap and is taken again from its
  // start (start_follows_remap if the lists were rebuilt in between: atoms
  // may have moved by a period or a box flip); a sub-step loop run from
  // final_integrate judges its last sub-step itself (in_final,
  // end_too_fast). That solve's
  // start_estimates are the next step's (no solve in between: kept.step)
  // A (sub-)step also ended wrong if it ended in an overlap deeper by more
  // than e e-folds than the deepest contact at its start (overshoot: a
  // contact that approached from beyond the rows' range within it, which
  // the e-folds of its start do not see; 'deepest' is the smallest a h of
  // the force evaluation)
  bigint whole_step;
  double whole_efolds, whole_deepest;    // e-folds and deepest a h of its start
  struct {
    bigint step = -1;
    double t = 0.0, h = 0.0, efolds = 0.0, parts = 1.0;    // its start, length, start's e-folds, parts
    double deepest = 0.0;                                   // start's deepest a h
  } last_step;
  struct {
    bigint step = -1;
    double efolds = 0.0, move = 0.0, deepest = 0.0;
  } kept;
  bool in_final;
  bool end_too_fast(double h, double start_deepest);
  bool overshoot(double start_deepest, double end_deepest) const;
  void judge_step_end();
  void mark_step_left();
  void start_follows_remap();
  double local_efolds() const;
  double global_efolds() const;
  double local_drift();
  double late_estimates(double &move);
  void start_estimates(double &efolds, double &move, double &deepest) const;
  double move_bound() const;    // a quarter of the ghost cutoff: the most a (sub-)step may move a segment
  double speed_parts(double move) const;
  void substep(double efolds, double min_parts = 1.0, bool for_drift = false, double t0 = 0.0);
  void restore_start(double frac);
  void substep_forces(bool tally = false);    // tally: also the energy and virial of this step
  void check_substep_forces();
  void box_state(double *b) const;
  void set_box(double frac);
  void put_box(const double *b);
  void euler_step(double t_end);
  double drift_parts(double parts) const;    // keyword drift: the parts to take a (sub-)step again in
  template <bool keep> void advance_euler();    // x += dt v, q advanced by dt w; keep: the start into start first

  void choose_scheme();
  void advance_box();
  void heun_step(double t_end = 1.0);
  bool lists_outdated();
  void continue_deform();
  void solve_velocities(FiberNumerics::VelocitySolve::Stage stage, bool project, bool shift_history);
  void check_segments();
};

}    // namespace LAMMPS_NS

#endif
#endif
