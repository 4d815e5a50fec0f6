/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fix_fiber_inertialess.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fiber_fix_checks.h"
#include "fiber_quaternion.h"
#include "fiber_segment_velocity.h"
#include "fiber_solve_exchange.h"
#include "fix_fiber_joint.h"
#include "fmt/format.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_fiber_friction.h"
#include "update.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using FiberNumerics::AmbientFlow;
using FiberNumerics::VelocitySolve;

namespace {
constexpr int NHIST = 9;
}    // namespace

/* ---------------------------------------------------------------------- */

FixFiberInertialess::FixFiberInertialess(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), scheme(AB2), scheme_given(false), dtv(0.0), exchange(nullptr), joint(nullptr),
    pair(nullptr), deform(nullptr), history(nullptr), history_valid(0), history_dt(0.0),
    resolve_first(0), max_stamp(-1), comm_cutoff(1e300), start(nullptr), nmax_start(0), grows_history(false),
    start_migrates(false), grow_callback(false), neigh_flow(true),
    neigh_flow_set(false), saved_build_once(0), predictor_refine(true),
    lamda0(nullptr), nmax_lamda(0), substep_efolds(0.0), last_substeps(1), substepped(0), substep_stale(0),
    substep_late(0), drift_global(0.0), drift_bound(0.0), substep_drift(0), in_substep(false), defer_speed(false),
    step_move(0.0), whole_step(-1), whole_efolds(0.0), whole_deepest(0.0), in_final(false)
{
  set_up_steps[0] = set_up_steps[1] = -1;
  double eta0 = -1.0, reuse_tolerance = DEFAULT_REUSE_TOLERANCE;
  const std::string usage = "; usage: fix ID group fiber/inertialess eta0 <value> "
                            "[scheme euler|ab2|heun] [re_factor <f> | re <r_e>] [reneighbor flow|lammps] "
                            "[predictor refine|solve] [substep no|<e-folds>] [drift no|<bound>] "
                            "[reuse_factor no|<tolerance>]";
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg)
      error->all(FLERR, "Fix fiber/inertialess keyword " + key + " needs a value" + usage);
    const char *val = arg[iarg + 1];
    if (key == "eta0") {
      eta0 = utils::numeric(FLERR, val, false, lmp);
      if (!(eta0 > 0.0))
        error->all(FLERR, fmt::format("Fix fiber/inertialess eta0 = {} is not allowed; the "
                                      "fluid viscosity must be > 0", val));
    } else if (key == "scheme") {
      scheme_given = true;
      if (strcmp(val, "euler") == 0) scheme = EULER;
      else if (strcmp(val, "ab2") == 0) scheme = AB2;
      else if (strcmp(val, "heun") == 0) scheme = HEUN;
      else
        error->all(FLERR, fmt::format("Fix fiber/inertialess scheme {} is unknown; allowed: "
                                      "euler (1st order), ab2 (2nd order), heun (2nd order, two "
                                      "solves per step)", val));
    } else if (key == "predictor") {
      if (strcmp(val, "refine") == 0) predictor_refine = true;
      else if (strcmp(val, "solve") == 0) predictor_refine = false;
      else
        error->all(FLERR, fmt::format("Fix fiber/inertialess predictor {} is unknown; allowed: refine (heun's "
                                      "predictor refines the factorisation and the active set of the step's first "
                                      "solve, the default), solve (it solves again from scratch)", val));
    } else if (key == "substep") {
      if (strcmp(val, "no") == 0) substep_efolds = 0.0;
      else {
        substep_efolds = utils::numeric(FLERR, val, false, lmp);
        if (!(substep_efolds > 0.0))
          error->all(FLERR, fmt::format("Fix fiber/inertialess substep {} is not allowed; give no (whole steps "
                                        "only, the default) or the largest change of a contact's normal force "
                                        "per sub-step in e-folds (a dh), > 0, e.g. 2", val));
      }
    } else if (key == "drift") {
      if (strcmp(val, "no") == 0) drift_bound = 0.0;
      else {
        drift_bound = utils::numeric(FLERR, val, false, lmp);
        if (!(drift_bound > 0.0))
          error->all(FLERR, fmt::format("Fix fiber/inertialess drift {} is not allowed; give no (the default) or "
                                        "the largest joint gap a step may leave, relative to the "
                                        "segment half-length, > 0, e.g. 5e-4", val));
      }
    } else if (key == "reuse_factor") {
      if (strcmp(val, "no") == 0) reuse_tolerance = 0.0;
      else {
        reuse_tolerance = utils::numeric(FLERR, val, false, lmp);
        if (!(reuse_tolerance > 0.0 && reuse_tolerance < 1.0))
          error->all(FLERR, fmt::format("Fix fiber/inertialess reuse_factor {} is not allowed; give no (factorise "
                                        "every solve of a large friction cluster) or the relative residual to which "
                                        "a solve on the kept factor is iterated, 0 < tol < 1 (default {})",
                                        val, DEFAULT_REUSE_TOLERANCE));
      }
    } else if (key == "reneighbor") {
      if (strcmp(val, "flow") == 0) neigh_flow = true;
      else if (strcmp(val, "lammps") == 0) neigh_flow = false;
      else
        error->all(FLERR, fmt::format("Fix fiber/inertialess reneighbor {} is unknown; allowed: flow (rebuild "
                                      "when segments have moved relative to the flow of the box, the default), "
                                      "lammps (neigh_modify decides)", val));
    } else if (key == "re_factor" || key == "re") {
      solve.mobility.fixed_re = key == "re";
      solve.mobility.re = utils::numeric(FLERR, val, false, lmp);
      if (!solve.mobility.fixed_re && !(solve.mobility.re > 0.0))
        error->all(FLERR, fmt::format("Fix fiber/inertialess re_factor = {} is not allowed; "
                                      "it must be > 0 (default 0.7)", val));
      if (solve.mobility.fixed_re && !(solve.mobility.re >= 1.0))
        error->all(FLERR, fmt::format("Fix fiber/inertialess re = {} is not allowed; the "
                                      "spheroid aspect ratio must be >= 1", val));
    } else {
      error->all(FLERR, "Fix fiber/inertialess keyword " + key + " is unknown" + usage);
    }
    iarg += 2;
  }
  if (eta0 < 0.0) error->all(FLERR, "Fix fiber/inertialess needs the keyword eta0" + usage);
  if (drift_bound > 0.0 && !(substep_efolds > 0.0))
    error->all(FLERR, "Fix fiber/inertialess drift takes a step again in sub-steps and needs the keyword substep "
                      "(e.g. substep 2 drift 5e-4)");
  solve.mobility.eta0 = eta0;
  solve.set_reuse_tolerance(reuse_tolerance);
  exchange = new FiberSolveExchange(lmp, this);
  force_reneighbor = 1;    // the flow-frame check (reneighbor flow)
  next_reneighbor = -1;

  time_integrate = 1;
  comm_forward = FiberSolveExchange::COMM_FORWARD;
  comm_reverse = FiberSolveExchange::COMM_REVERSE;
  vector_flag = 1;
  size_vector = NOUTPUT;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  local_max[0] = local_max[1] = global_max[0] = global_max[1] = 0.0;
  times[0] = times[1] = times[2] = t_fix = 0.0;

  // Atom::add_callback registers the fix under construction (the last one):
  // it must be called here, not in init. Per-atom arrays are needed for
  // ab2's history and for heun's start with substep (init decides whether
  // the default scheme becomes heun, so both are provided for then)
  if (scheme == AB2) {
    restart_peratom = 1;
    grows_history = true;
    grow_arrays(atom->nmax);
    atom->add_callback(Atom::RESTART);
    for (int i = 0; i < atom->nmax; i++)
      for (int k = 0; k < NHIST; k++) history[i][k] = 0.0;
  }
  if (scheme == AB2 || (scheme == HEUN && substep_efolds > 0.0)) {
    atom->add_callback(Atom::GROW);
    grow_callback = true;
  }
}

/* ---------------------------------------------------------------------- */

FixFiberInertialess::~FixFiberInertialess()
{
  if (grow_callback) atom->delete_callback(id, Atom::GROW);
  if (history) {    // allocated for ab2 (the default until init may choose heun)
    atom->delete_callback(id, Atom::RESTART);
    memory->destroy(history);
  }
  memory->destroy(start);
  memory->destroy(lamda0);
  delete exchange;
  if (neigh_flow && neighbor) neighbor->build_once = saved_build_once;
}

/* ---------------------------------------------------------------------- */

int FixFiberInertialess::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE | POST_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixFiberInertialess::init()
{
  if (!AtomVecFiberSeg::halflen_of(atom))
    error->all(FLERR, "Fix fiber/inertialess requires atom_style fiberseg");
  dtv = update->dt;
  // fix deform with remap x would move the segments affinely a second time;
  // remap v keeps the velocities of remapped images consistent (MODEL.md 7.6)
  if (domain->deform_flag && !domain->deform_vremap)
    error->all(FLERR, "Fix fiber/inertialess moves segments with the flow itself: use fix "
                      "deform with 'remap v' (not remap x or none)");
  check_segments();
  fiber_check_sole_fix(lmp, this);

  const int idef = modify->find_fix_by_style("^deform");
  deform = idef >= 0 ? modify->fix[idef] : nullptr;
  if (deform) fiber_check_deform_rates(lmp, this, deform);
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix fiber/inertialess moves the segments in the stages of run_style verlet; run_style respa "
                      "does not call them: use run_style verlet");
  if (!(update->dt > 0.0))
    error->all(FLERR, fmt::format("Fix fiber/inertialess needs a timestep > 0 (it is {})", update->dt));
  joint = nullptr;
  for (int j = 0; j < modify->nfix; j++)
    if (strcmp(modify->fix[j]->style, "fiber/joint") == 0) {
      if (joint) error->all(FLERR, "Only one fix fiber/joint is allowed");
      joint = static_cast<FixFiberJoint *>(modify->fix[j]);
    }
  // contact rows of the solve, when pair fiber/friction records them (mu_s >
  // 0 or implicit normal forces; its init_style, which decides, runs before
  // the fixes' init)
  pair = dynamic_cast<PairFiberFriction *>(force->pair_match("fiber/friction", 1, 0));
  exchange->connect(joint, pair);
  choose_scheme();
  if (substep_efolds > 0.0) check_substep_forces();
  if (scheme == HEUN && substep_efolds > 0.0 && !start_migrates) {
    // final_integrate may take a heun step again from its start after the
    // lists were rebuilt (judge_step_end): its start moves with the atoms
    if (!grow_callback)    // substep was given with the default scheme or heun: the constructor registered it
      error->all(FLERR, "Fix fiber/inertialess: heun with substep needs per-atom storage that was not set up");
    start_migrates = true;
    grow_arrays(atom->nmax);
  }
  maxexchange = (grows_history ? NHIST : 0) + (start_migrates ? START_WIDTH : 0);
  if (drift_bound > 0.0 && (scheme == AB2 || !joint))
    error->all(FLERR, fmt::format("Fix fiber/inertialess drift bounds the joint gaps a heun or euler step leaves: it "
                                  "needs scheme heun or euler (this fix has {}) and a fix fiber/joint{}",
                                  scheme == EULER ? "euler" : scheme == AB2 ? "ab2" : "heun",
                                  joint ? "" : " (there is none)"));
  solve.hinges = joint && joint->hinges_implicit() ? FiberNumerics::HingeMode::Implicit
                                                   : FiberNumerics::HingeMode::Explicit;
  solve.mobility.forget();
  if (neigh_flow) {
    // LAMMPS's own check would rebuild every few steps under shear (the
    // corners of the tilting box move by gdot L_z dt per step): our check in
    // initial_integrate decides, through next_reneighbor
    if (!neigh_flow_set) saved_build_once = neighbor->build_once;
    neigh_flow_set = true;
    neighbor->build_once = 1;
    if (comm->me == 0)
      utils::logmesg(lmp, "fix {} (fiber/inertialess): neighbor lists are rebuilt when segments have moved by "
                          "half the skin relative to the flow of the box (reneighbor flow); neigh_modify every, "
                          "delay and check are not used\n", id);
  }

  // Fixes run their setup in the order they were defined: a force fix defined
  // after this one adds its setup force only after our setup solve. The first
  // step then solves again before it moves anything.
  const int me = modify->find_fix(id);
  resolve_first = 0;
  for (int j = me + 1; j < modify->nfix; j++)
    if (modify->fmask[j] & POST_FORCE) {
      resolve_first = 1;
      if (comm->me == 0)
        error->warning(FLERR, fmt::format("Fix {} (fix fiber/inertialess) is defined before force "
                                          "fix {}: velocities reported at setup miss its force "
                                          "(the dynamics do not)", id, modify->fix[j]->id));
      break;
    }
}

/* ----------------------------------------------------------------------
   default scheme: ab2, but heun when linearly implicit rows (hinges of fix
   fiber/joint, contact normal forces of pair fiber/friction) are in the
   solve; AB2 does not damp their stiff modes (MODEL.md 7.2, 7.4), so an
   explicit ab2 is refused there. The one place of this rule.
------------------------------------------------------------------------- */

void FixFiberInertialess::choose_scheme()
{
  const bool implicit_hinges = joint && joint->hinges_implicit();
  const bool implicit_normals = pair && pair->normal_is_implicit();
  if ((implicit_hinges || implicit_normals) && !scheme_given && scheme == AB2) {
    scheme = HEUN;
    history_valid = 0;
    if (comm->me == 0)
      utils::logmesg(lmp, "fix {} (fiber/inertialess): scheme heun, the default with {}\n", id,
                     implicit_normals ? "pair fiber/friction normal implicit" : "the implicit hinges of fix fiber/joint");
  }
  if (scheme != AB2) return;
  if (implicit_hinges)
    error->all(FLERR, "Fix fiber/joint hinges implicit needs fix fiber/inertialess scheme heun or euler: AB2 "
                      "does not damp the stiff implicit hinge modes (use scheme heun or euler, or hinges "
                      "explicit with a time step below the hinge limit)");
  if (implicit_normals)
    error->all(FLERR, "Fix fiber/inertialess scheme ab2 cannot be used with pair fiber/friction normal implicit: "
                      "AB2 does not damp the stiff implicit contact modes (use scheme heun or euler, or normal "
                      "explicit with a time step below the contact limit)");
}

/* every segment must map to a prolate spheroid (r_e >= 1) */

void FixFiberInertialess::check_segments()
{
  const double *radius = atom->radius, *halflen = AtomVecFiberSeg::halflen_of(atom);
  const int *mask = atom->mask;
  int bad = -1;
  for (int i = 0; i < atom->nlocal && bad < 0; i++)
    if ((mask[i] & groupbit) && !(solve.mobility.aspect_ratio(radius[i], halflen[i]) >= 1.0)) bad = i;
  int anybad = bad >= 0, any;
  MPI_Allreduce(&anybad, &any, 1, MPI_INT, MPI_MAX, world);
  if (bad >= 0)
    error->one(FLERR, fmt::format("Fix fiber/inertialess: atom {} (radius {}, half-length {}) "
                                  "gives spheroid aspect ratio r_e = {} < 1; segments must be "
                                  "prolate (raise half-length/radius or set re)",
                                  atom->tag[bad], radius[bad], halflen[bad],
                                  solve.mobility.aspect_ratio(radius[bad], halflen[bad])));
  if (any) MPI_Barrier(world);    // the rank with the bad atom aborts
}

/* ---------------------------------------------------------------------- */

AmbientFlow FixFiberInertialess::current_flow() const
{
  const double h[6] = {domain->xprd, domain->yprd, domain->zprd,
                       domain->yz,   domain->xz,   domain->xy};
  return FiberNumerics::ambient_flow(h, domain->h_rate, domain->h_ratelo, domain->boxlo);
}

/* ----------------------------------------------------------------------
   velocities from the force/torque balance of every segment (MODEL.md 2.4)
   with the forces and torques other styles have put in f and torque and the
   constraint forces of the velocity solve (joints, hinges, friction;
   fiber_solve_exchange.h); project: close the joints first (7.3b)
------------------------------------------------------------------------- */

void FixFiberInertialess::solve_velocities(VelocitySolve::Stage stage, bool project, bool shift_history)
{
  kept.step = -1;    // new velocities: their estimates not reduced yet
  const AmbientFlow flow = current_flow();
  solve.dt = dtv;
  exchange->run(solve, flow, stage, project);
  step_solves[0] += 1.0;
  step_solves[1] += solve.stats().factorisations;
  step_solves[2] += solve.stats().cg_iterations;
  if (stage == VelocitySolve::Stage::Full) {
    churn[0] += solve.stats().slid_before;
    churn[1] += solve.stats().restuck;
    churn[2] += solve.stats().released;
    churn[3] += 1.0;
  }
  double **res = exchange->result;
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const double *radius = atom->radius, *halflen = AtomVecFiberSeg::halflen_of(atom);
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double vmax2 = 0.0, wmax2 = 0.0;
  int fastest = -1;
  Eigen::Vector3d vi, wi;
  const bool ab2 = scheme == AB2 && history;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *r = res[i];
    if (project) {
      x[i][0] += r[6];
      x[i][1] += r[7];
      x[i][2] += r[8];
    }
    const Eigen::Map<const Eigen::Vector3d> xi(x[i]);
    const Eigen::Vector3d Fi(f[i][0] + r[0], f[i][1] + r[1], f[i][2] + r[2]);
    const Eigen::Vector3d Ti(torque[i][0] + r[3], torque[i][1] + r[4], torque[i][2] + r[5]);
    const Eigen::Vector3d p = FiberNumerics::quat_axis(quat[i]);
    FiberNumerics::segment_velocity(flow, solve.mobility.of(radius[i], halflen[i]), xi, p, Fi, Ti, vi, wi);
    const Eigen::Vector3d Ux = flow.velocity(xi), u = vi - Ux;
    if (shift_history && ab2) {
      double *h = history[i];
      // keep the previous relative velocity u = v - U(x) (at the previous
      // position x - dx_prev) and rotation rate for AB2
      const Eigen::Map<const Eigen::Vector3d> dxprev(h + 6);
      const Eigen::Vector3d uold =
          Eigen::Map<const Eigen::Vector3d>(v[i]) - Ux + flow.Gamma * dxprev;
      h[0] = uold[0];
      h[1] = uold[1];
      h[2] = uold[2];
      h[3] = omega[i][0];
      h[4] = omega[i][1];
      h[5] = omega[i][2];
    }
    v[i][0] = vi[0];
    v[i][1] = vi[1];
    v[i][2] = vi[2];
    omega[i][0] = wi[0];
    omega[i][1] = wi[1];
    omega[i][2] = wi[2];
    if (!(u.squaredNorm() <= vmax2)) {
      vmax2 = u.squaredNorm();
      fastest = i;
    }
    wmax2 = std::max(wmax2, wi.squaredNorm());
  }
  // a segment that would move (relative to the flow) by half the ghost
  // cutoff in one step leaves its joint partners and contacts behind: the
  // step is unstable, stop with the reason rather than lose atoms. With
  // substep, velocities that a decision to sub-step can still discard (a
  // whole step's solves; a sub-step's that can be taken again) are checked
  // by that decision instead, which shortens the steps they move
  const bool deferred = substep_efolds > 0.0 && (!in_substep || defer_speed);
  step_move = deferred ? std::sqrt(vmax2) * dtv : 0.0;
  if (!(step_move < HUGE_VAL)) step_move = HUGE_VAL;    // NaN: no sub-step is short enough
  if (!deferred && fastest >= 0 && !(std::sqrt(vmax2) * dtv < 0.5 * comm_cutoff)) {
    error->one(FLERR, fmt::format("Fix fiber/inertialess: segment {} would move {:.4g} relative to the flow in one "
                                  "{} (velocity {:.4g}), more than half the ghost cutoff {:.4g}: the solve is "
                                  "unstable at timestep {:.4g} (stiff contacts, e.g. in a frictional floc?); reduce "
                                  "the timestep (the gap change per step, f_{}[12], should stay below ~0.05 radius){}",
                                  atom->tag[fastest], std::sqrt(vmax2) * dtv, in_substep ? "sub-step" : "step",
                                  std::sqrt(vmax2), comm_cutoff, dtv, id,
                                  in_substep ? "" : " or take such steps in sub-steps (keyword substep)"));
  }
  if (project) exchange->project_ghosts();
  local_max[0] = std::sqrt(vmax2);
  local_max[1] = std::sqrt(wmax2);
  max_stamp = -1;    // new maxima: reduce again when output asks
}

/* ---------------------------------------------------------------------- */

void FixFiberInertialess::setup(int /*vflag*/)
{
  dtv = update->dt;
  set_up_steps[0] = update->firststep;
  set_up_steps[1] = update->laststep;
  comm_cutoff = std::max(comm->cutghostuser, neighbor->cutneighmax);
  if (!(comm_cutoff > 0.0)) comm_cutoff = 1e300;    // no ghosts to leave behind: no check
  if (joint) {
    const AmbientFlow flow = current_flow();
    joint->setup_run(solve.mobility.eta0, std::sqrt(2.0 * (flow.E.array() * flow.E.array()).sum()), groupbit, id);
  }
  // The velocities of the configuration at the start of the run. The AB2
  // history stays what the last step of the previous run (or the restart
  // file) left, so "run N; run N" equals "run 2N".
  step_solves[0] = step_solves[1] = step_solves[2] = 0.0;
  solve_velocities(VelocitySolve::Stage::Full, false, false);
  times[0] = times[1] = times[2] = t_fix = 0.0;    // the run's own solves from here
  last_substeps = 1;
  substepped = substep_stale = substep_late = substep_drift = 0;
  drift_global = 0.0;
  exchange->wall[0] = exchange->wall[1] = 0.0;
  // AB2 weights assume equal steps: after a change of timestep start again
  if (history_valid && history_dt != dtv) history_valid = 0;
}

/* ----------------------------------------------------------------------
   The first step of a run without set-up ('run N pre no': LAMMPS calls no
   init() and no setup()). fix deform keeps the start of the run it was last
   set up for (FixDeform::init takes the box at the first step of a run as
   the start of its ramp, the run's length for its rates) and would set the
   box from there at this step, moving the tilt back by the strain of that
   run: the sheared images jump. Its set-up for this run is what 'pre yes'
   does (with run's start/stop it gives the box of start and stop as
   before), so the box goes on continuously. Where that changes the box
   rates beyond round-off (the run before was 'run 0', set up for no flow),
   the velocities are solved again, as setup() does.
------------------------------------------------------------------------- */

void FixFiberInertialess::continue_deform()
{
  set_up_steps[0] = update->firststep;
  set_up_steps[1] = update->laststep;
  if (!deform) return;
  double before[6], scale = 0.0, change = 0.0;
  for (int k = 0; k < 6; k++) before[k] = domain->h_rate[k];
  deform->init();
  for (int k = 0; k < 6; k++) {
    scale = std::max(scale, std::fabs(domain->h_rate[k]));
    change = std::max(change, std::fabs(domain->h_rate[k] - before[k]));
  }
  if (change > 1e-12 * scale) resolve_first = 1;
}

/* ----------------------------------------------------------------------
   advance positions and orientations with the velocities of the last solve
   euler: x += dt v, q <- exp(dt w/2) q
   ab2:   Adams-Bashforth 2 on the Lie group (MODEL.md 7.4). The translational
          AB2 velocity is written image-invariantly as
          v + 1/2 Gamma dx_prev + 1/2 (u - u_prev), u = v - U(x), which equals
          3/2 v_n - 1/2 v_(n-1) for linear U and stays right when a segment
          was remapped across a sheared boundary between the two solves.
------------------------------------------------------------------------- */

void FixFiberInertialess::initial_integrate(int /*vflag*/)
{
  const double tstart = MPI_Wtime();
  struct Clock {    // the fix's time in this call, whichever return it takes
    double &total;
    double t0;
    ~Clock() { total += MPI_Wtime() - t0; }
  } clock{t_fix, tstart};
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  step_solves[0] = step_solves[1] = step_solves[2] = 0.0;
  if (update->firststep != set_up_steps[0] || update->laststep != set_up_steps[1]) continue_deform();
  if (resolve_first) {
    solve_velocities(VelocitySolve::Stage::Full, false, false);
    resolve_first = 0;
  }
  last_substeps = 1;
  whole_step = -1;
  double efolds = kept.efolds, move = kept.move, deepest = kept.deepest;    // of the step's start (substep)
  if (substep_efolds > 0.0) {
    if (kept.step != update->ntimestep - 1) start_estimates(efolds, move, deepest);
    const double parts = speed_parts(move);
    if (efolds > substep_efolds || parts > 1.0) {
      substep(efolds, parts);
      mark_step_left();
      check_reneighbor();
      return;
    }
  }
  if (scheme == HEUN) {
    if (substep_efolds > 0.0) box_state(box_start);
    heun_step();
    // the predictor's velocities can find a contact moving faster than the
    // step's start did (it starts to slide within the step): the step is
    // then taken again, in sub-steps planned from the faster rate
    // and the joints can have drifted apart by more than the bound of the
    // keyword drift (heun keeps them closed to second order only: a segment
    // whose rotation rate changes by dw within the step misses its joint by
    // ~ l dt^2 |w| |dw|): the step is then taken in sub-steps of h, the
    // drift falling as h^2 (or faster); and the predictor's segments can
    // move too fast for a whole step (a release within the step, or the
    // predictor ended in an overlap): it is then taken in sub-steps short
    // enough (speed_parts)
    if (substep_efolds > 0.0) {
      const double late = late_estimates(move);
      const double gap_parts = drift_bound > 0.0 && drift_global > drift_bound ? drift_parts(1.0) : 1.0;
      const double fast_parts = speed_parts(move);
      if (late > substep_efolds || fast_parts > 1.0 || gap_parts > 1.0) {
        restore_start(0.0);
        const bool faster = late > substep_efolds || fast_parts > 1.0;
        if (faster) substep_late++;
        substep(late, std::max(gap_parts, fast_parts), !faster);
      } else {
        whole_step = update->ntimestep;
        whole_efolds = efolds;
        whole_deepest = deepest;
      }
      mark_step_left();
    }
    check_reneighbor();
    return;
  }

  const bool ab2 = scheme == AB2 && history;
  if (!ab2 || !history_valid) {
    if (ab2)    // the displacement of this first (Euler) step
      for (int i = 0; i < nlocal; i++)
        if (mask[i] & groupbit)
          for (int k = 0; k < 3; k++) history[i][6 + k] = dtv * v[i][k];
    if (drift_bound > 0.0) box_state(box_start);    // (drift needs substep: euler, never ab2)
    euler_step(1.0);
    if (drift_bound > 0.0 && drift_global > drift_bound) {
      // the whole step left a joint open by more than the bound: again from
      // its start in ceil(sqrt(gap/d)) sub-steps, the gap falling as h^2
      restore_start(0.0);
      substep(efolds, drift_parts(1.0), true);
    }
    history_valid = ab2;
    history_dt = dtv;
    check_reneighbor();
    return;
  }

  const AmbientFlow flow = current_flow();
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double *h = history[i];
    Eigen::Map<Eigen::Vector3d> xi(x[i]);
    const Eigen::Map<const Eigen::Vector3d> vi(v[i]), uprev(h), dxprev(h + 6);
    const Eigen::Vector3d u = vi - flow.velocity(xi);
    const Eigen::Vector3d vbar = vi + 0.5 * (flow.Gamma * dxprev) + 0.5 * (u - uprev);
    const double wbar[3] = {1.5 * omega[i][0] - 0.5 * h[3], 1.5 * omega[i][1] - 0.5 * h[4],
                            1.5 * omega[i][2] - 0.5 * h[5]};
    xi += dtv * vbar;
    FiberNumerics::quat_advance(quat[i], wbar, dtv);
    for (int k = 0; k < 3; k++) h[6 + k] = dtv * vbar[k];
  }
  advance_box();
  check_reneighbor();
}

/* x += dt v, q <- exp(dt w/2) q for the owned atoms of the group: an euler
   (sub-)step, heun's predictor; keep: their start (x, v, omega, quat) into
   start first, which restore_start takes them again from */

template <bool keep> void FixFiberInertialess::advance_euler()
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const int *mask = atom->mask;
  if (keep && atom->nmax > nmax_start) {
    nmax_start = atom->nmax;
    memory->grow(start, nmax_start, START_WIDTH, "fiber/inertialess:start");
  }
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if constexpr (keep) {
      double *s0 = start[i];
      for (int k = 0; k < 3; k++) {
        s0[k] = x[i][k];
        s0[3 + k] = v[i][k];
        s0[6 + k] = omega[i][k];
      }
      for (int k = 0; k < 4; k++) s0[9 + k] = quat[i][k];
    }
    for (int k = 0; k < 3; k++) x[i][k] += dtv * v[i][k];
    FiberNumerics::quat_advance(quat[i], omega[i], dtv);
  }
}
template void FixFiberInertialess::advance_euler<false>();
template void FixFiberInertialess::advance_euler<true>();

/* ----------------------------------------------------------------------
   The segments now stand at the new time, but fix deform moves the box only
   at the end of the step, so remaps, ghost images, joints and contacts would
   see a box one step old: periodic images across a sheared boundary would be
   off by gdot L_z dt (0.4 at L_z = 40, dt gdot = 0.01, far more than a fiber
   radius). fix deform sets the box from the step number (idempotent), so
   setting it here already makes box and positions agree for the whole step;
   its own end_of_step then finds the box where it is. (fix nh likewise
   changes the box inside initial_integrate.)
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Heun (explicit trapezoidal) step on the Lie group (a whole step, or a
   sub-step that ends at the fraction t_end of the step): predictor
   y* = y_n + dt V_n, then y_(n+1) = y_n + dt/2 (V_n + V*), V* solved at y*
   with the forces and torques of the last force evaluation (other styles'
   forces are frozen over the step: 2nd order for flow, joints and hinges,
   1st order in the external forces). With the linearly implicit hinges each
   velocity is a damped (Rosenbrock-Euler) one, and the stiff modes decay by
   1 - a + a^2/2 per step, a = lambda dt/(1 + lambda dt): stable for any dt.
------------------------------------------------------------------------- */

void FixFiberInertialess::heun_step(double t_end)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  advance_euler<true>();    // predictor
  set_box(t_end);
  comm->forward_comm();    // ghosts at the predicted state for the joint solve
  // the predictor's solve: fibers solved alone refine the factorisation of
  // the last full solve (ChainSolver::refine, second order)
  solve_velocities(predictor_refine ? VelocitySolve::Stage::Predictor : VelocitySolve::Stage::Full, false, false);
  // corrector from the start of the step
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *s0 = start[i];
    double wbar[3];
    for (int k = 0; k < 3; k++) {
      x[i][k] = s0[k] + 0.5 * dtv * (s0[3 + k] + v[i][k]);
      wbar[k] = 0.5 * (s0[6 + k] + omega[i][k]);
    }
    for (int k = 0; k < 4; k++) quat[i][k] = s0[9 + k];
    FiberNumerics::quat_advance(quat[i], wbar, dtv);
  }
}

/* ----------------------------------------------------------------------
   reneighbor flow. At a build, every segment's box (lamda) coordinates are
   kept. An atom moving with the affine flow of the deforming box keeps its
   lamda coordinates (remap v, MODEL.md 7.6), so its displacement relative
   to the flow since the build is d_i = H (lamda_i - lamda0_i), H the box
   matrix now. Two atoms within the pair cutoff r_c now, r = F r0 + n with
   F = H H0^-1 and |n| <= 2 max |d_i|, were at |r0| <= |F^-1| (r_c + 2 max
   |d_i|) at the build: they are in the list while that is below r_c + skin
   (and so are the ghosts: the ghost cutoff is at least r_c + skin). The
   check rebuilds at the first step past that bound, a strict bound for any
   deformation, and the same as LAMMPS's skin/2 rule in a box at rest.
------------------------------------------------------------------------- */

void FixFiberInertialess::post_neighbor()
{
  if (!neigh_flow) return;
  if (atom->nmax > nmax_lamda) {
    nmax_lamda = atom->nmax;
    memory->grow(lamda0, nmax_lamda, 3, "fiber/inertialess:lamda0");
  }
  double **x = atom->x;
  const double *hi = domain->h_inv, *lo = domain->boxlo;
  for (int i = 0; i < atom->nlocal; i++) {
    const double d0 = x[i][0] - lo[0], d1 = x[i][1] - lo[1], d2 = x[i][2] - lo[2];
    lamda0[i][0] = hi[0] * d0 + hi[5] * d1 + hi[4] * d2;
    lamda0[i][1] = hi[1] * d1 + hi[3] * d2;
    lamda0[i][2] = hi[2] * d2;
  }
  for (int k = 0; k < 6; k++) h_build[k] = domain->h[k];
}

void FixFiberInertialess::check_reneighbor()
{
  if (!neigh_flow || !lamda0) return;
  // a box flip of fix deform happens at a rebuild (its pre_exchange). It asks
  // for one at the next step from its end_of_step, which advance_box has just
  // called for this step, and would call again next step, pushing the request
  // on: rebuild now, when the flipped box is due
  if (deform && deform->next_reneighbor == update->ntimestep + 1) {
    next_reneighbor = update->ntimestep;
    return;
  }
  if (lists_outdated()) next_reneighbor = update->ntimestep;
}

bool FixFiberInertialess::lists_outdated()
{
  double **x = atom->x;
  const double *h = domain->h, *lo = domain->boxlo;
  double dmax2 = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    const double *l = lamda0[i];
    const double dx = x[i][0] - (lo[0] + h[0] * l[0] + h[5] * l[1] + h[4] * l[2]);
    const double dy = x[i][1] - (lo[1] + h[1] * l[1] + h[3] * l[2]);
    const double dz = x[i][2] - (lo[2] + h[2] * l[2]);
    dmax2 = std::max(dmax2, dx * dx + dy * dy + dz * dz);
  }
  double d, dloc = std::sqrt(dmax2);
  MPI_Allreduce(&dloc, &d, 1, MPI_DOUBLE, MPI_MAX, world);
  // |F^-1| = |H0 H^-1|, the largest singular value
  Eigen::Matrix3d H, H0;
  H << h[0], h[5], h[4], 0, h[1], h[3], 0, 0, h[2];
  H0 << h_build[0], h_build[5], h_build[4], 0, h_build[1], h_build[3], 0, 0, h_build[2];
  const Eigen::Matrix3d G = H0 * H.inverse();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(G.transpose() * G, Eigen::EigenvaluesOnly);
  const double norm = std::sqrt(eig.eigenvalues().maxCoeff());
  const double skin = neighbor->skin, rc = neighbor->cutneighmax - skin;
  return norm * (rc + 2.0 * d) >= rc + skin;
}

void FixFiberInertialess::advance_box()
{
  if (deform) deform->end_of_step();
}

/* ---------------------------------------------------------------------- */

void FixFiberInertialess::final_integrate()
{
  const double t0 = MPI_Wtime();
  solve_velocities(VelocitySolve::Stage::Full, true, true);
  if (substep_efolds > 0.0) judge_step_end();
  t_fix += MPI_Wtime() - t0;
}

/* time of the velocity solves of the run, largest over the ranks */

void FixFiberInertialess::post_run()
{
  times[0] = exchange->wall[0];
  times[1] = exchange->wall[1];
  times[2] = t_fix - times[0] - times[1];
  double all[3];
  MPI_Allreduce(times, all, 3, MPI_DOUBLE, MPI_MAX, world);
  if (comm->me == 0)
    utils::logmesg(lmp, "fix {} (fiber/inertialess) wall time: {:.4g} s fiber solves, {:.4g} s filling the "
                        "solve and friction clusters (gather, solve, scatter), {:.4g} s segment velocities and "
                        "advance (largest over ranks)\n",
                   id, all[0], all[1], all[2]);
}

/* ---------------------------------------------------------------------- */

void FixFiberInertialess::reset_dt()
{
  dtv = update->dt;
  if (history_dt != dtv) history_valid = 0;    // AB2 needs equal steps
}

/* ----------------------------------------------------------------------
   outputs: see enum Output. The friction values are those of the last
   solve (0 without contact rows), over the clusters of all ranks. 12 is the accuracy control of MODEL.md 7.1: keep
   the change of a gap per step small against the radius.
------------------------------------------------------------------------- */

double FixFiberInertialess::compute_vector(int n)
{
  // thermo and dump check the index; the library interface (extract_fix) does not
  if (n < 0 || n >= NOUTPUT)
    error->all(FLERR, fmt::format("Fix {} {} has outputs 1-{}; {} is out of range", id, style, NOUTPUT, n + 1));
  if (max_stamp != update->ntimestep) {
    MPI_Allreduce(local_max, global_max, 2, MPI_DOUBLE, MPI_MAX, world);
    const FiberNumerics::SolveStats &st = solve.stats();
    const double sums[8] = {static_cast<double>(st.sticking), static_cast<double>(st.sliding),
                            static_cast<double>(st.clusters), static_cast<double>(st.implicit_normals),
                            static_cast<double>(st.factorisations), static_cast<double>(st.cg_iterations),
                            step_solves[1], step_solves[2]};
    const double maxs[8] = {static_cast<double>(st.passes), st.cluster_residual, static_cast<double>(st.largest_cluster),
                            st.gap_change, st.gap_efolds, static_cast<double>(st.contact_rows), st.factor_entries,
                            st.factor_multiply_adds};
    MPI_Allreduce(sums, contact_sum, 8, MPI_DOUBLE, MPI_SUM, world);
    MPI_Allreduce(maxs, contact_max, 8, MPI_DOUBLE, MPI_MAX, world);
    max_stamp = update->ntimestep;
  }
  switch (n + 1) {
    case REL_SPEED: return global_max[0];
    case REL_STEP: return global_max[0] * dtv;
    case SPIN: return global_max[1];
    case ROTATION_STEP: return global_max[1] * dtv;
    case STICKING: return contact_sum[0];
    case SLIDING: return contact_sum[1];
    case PASSES: return contact_max[0];
    case CLUSTER_RESIDUAL: return contact_max[1];
    case CLUSTERS: return contact_sum[2];
    case LARGEST_CLUSTER: return contact_max[2];
    case IMPLICIT_NORMALS: return contact_sum[3];
    case GAP_CHANGE: return contact_max[3];
    case GAP_EFOLDS: return contact_max[4];
    case SUBSTEPS: return last_substeps;
    case SUBSTEPPED: return static_cast<double>(substepped);
    case SUBSTEP_STALE: return static_cast<double>(substep_stale);
    case SUBSTEP_LATE: return static_cast<double>(substep_late);
    case SUBSTEP_DRIFT: return static_cast<double>(substep_drift);
    case FACTORISATIONS: return contact_sum[4];
    case CG_ITERATIONS: return contact_sum[5];
    case CONTACT_ROWS: return contact_max[5];
    case FACTOR_ENTRIES: return contact_max[6];
    case FACTOR_WORK: return contact_max[7];
    case STEP_SOLVES: return step_solves[0];    // every rank takes part in every solve
    case STEP_FACTORISATIONS: return contact_sum[6];
    default: return contact_sum[7];
  }
}

/* for the other FIBER styles: "mobility" (FiberNumerics::MobilityModel),
   "eta0", and the contact forces of the last solve: "friction_force" (per
   atom: force 0-2, sticking contacts 3), "friction_virial" (6, each rank the
   part of its contact records: sum over ranks) */

void *FixFiberInertialess::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "mobility") == 0) return &solve.mobility;
  if (strcmp(name, "eta0") == 0) return &solve.mobility.eta0;
  if (strcmp(name, "friction_force") == 0) {
    dim = 2;
    return exchange->friction;
  }
  if (strcmp(name, "friction_virial") == 0) {
    dim = 1;
    return exchange->virial;
  }
  if (strcmp(name, "active_set_changes") == 0) {    // double[4], this rank's (not an output: see churn)
    solve.count_changes = true;    // from now on
    dim = 1;
    return churn;
  }
  return nullptr;
}

int FixFiberInertialess::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  return exchange->pack_forward(n, list, buf);
}

void FixFiberInertialess::unpack_forward_comm(int n, int first, double *buf)
{
  exchange->unpack_forward(n, first, buf);
}

int FixFiberInertialess::pack_reverse_comm(int n, int first, double *buf)
{
  return exchange->pack_reverse(n, first, buf);
}

void FixFiberInertialess::unpack_reverse_comm(int n, int *list, double *buf)
{
  exchange->unpack_reverse(n, list, buf);
}

/* ---------------------------------------------------------------------- */

void FixFiberInertialess::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    double list[3] = {static_cast<double>(scheme), static_cast<double>(history_valid), history_dt};
    int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 3, fp);
  }
}

void FixFiberInertialess::restart(char *buf)
{
  const double *list = reinterpret_cast<double *>(buf);
  // history is only meaningful if the restart was written with AB2 as well
  history_valid = (history && scheme == AB2 && static_cast<int>(list[0]) == AB2) ? static_cast<int>(list[1]) : 0;
  history_dt = list[2];
}

/* ---------------------------------------------------------------------- */

void FixFiberInertialess::grow_arrays(int nmax)
{
  if (grows_history) memory->grow(history, nmax, NHIST, "fiber/inertialess:history");
  if (start_migrates && nmax > nmax_start) {
    nmax_start = nmax;
    memory->grow(start, nmax_start, START_WIDTH, "fiber/inertialess:start");
  }
}

void FixFiberInertialess::copy_arrays(int i, int j, int /*delflag*/)
{
  if (grows_history)
    for (int k = 0; k < NHIST; k++) history[j][k] = history[i][k];
  if (start_migrates)
    for (int k = 0; k < START_WIDTH; k++) start[j][k] = start[i][k];
}

int FixFiberInertialess::pack_exchange(int i, double *buf)
{
  int m = 0;
  if (grows_history)
    for (int k = 0; k < NHIST; k++) buf[m++] = history[i][k];
  if (start_migrates)
    for (int k = 0; k < START_WIDTH; k++) buf[m++] = start[i][k];
  return m;
}

int FixFiberInertialess::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  if (grows_history)
    for (int k = 0; k < NHIST; k++) history[nlocal][k] = buf[m++];
  if (start_migrates)
    for (int k = 0; k < START_WIDTH; k++) start[nlocal][k] = buf[m++];
  return m;
}

int FixFiberInertialess::pack_restart(int i, double *buf)
{
  buf[0] = NHIST + 1;    // LAMMPS convention: first value is the count
  for (int k = 0; k < NHIST; k++) buf[k + 1] = history[i][k];
  return NHIST + 1;
}

void FixFiberInertialess::unpack_restart(int nlocal, int nth)
{
  // LAMMPS hands a fix the per-atom data its ID wrote whatever its scheme
  // now is: a restart of ab2 (or of the default, ab2 at construction) read
  // with scheme heun or euler has no history to fill, and none to use
  if (!history) return;
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < NHIST; k++) history[nlocal][k] = extra[nlocal][m++];
}

int FixFiberInertialess::size_restart(int /*nlocal*/)
{
  return NHIST + 1;
}

int FixFiberInertialess::maxsize_restart()
{
  return NHIST + 1;
}

double FixFiberInertialess::memory_usage()
{
  return (history ? static_cast<double>(atom->nmax) * NHIST * sizeof(double) : 0.0) +
      static_cast<double>(nmax_start) * START_WIDTH * sizeof(double);
}
