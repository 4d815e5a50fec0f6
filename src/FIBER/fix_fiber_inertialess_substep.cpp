// SPDX-License-Identifier: GPL-2.0-only
// fix fiber/inertialess: sub-steps of a step (keyword substep). The accuracy
// control of MODEL.md 7.1 asks that a contact's gap change little against
// the decay length 1/a of its normal force within a step. In a frictional
// floc a contact that starts to slide can release the floc's stored forces:
// its segments then move a radius in one step, far past where the
// linearised (implicit) normal force holds, and the next force evaluation
// finds the segments overlapping. A step whose velocities would change a
// contact's normal force by more than substep_efolds e-folds (a |dh/dt| dt)
// is therefore taken in sub-steps h, planned from the whole step's solve so
// that a |dh/dt| h stays at substep_efolds and shortened when a sub-step's
// solve finds the contacts moving faster; each sub-step has its own force
// evaluation, solve and joint projection. The box moves linearly between its
// states at the start and the end of the step.

#include "fix_fiber_inertialess.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fiber_quaternion.h"
#include "fmt/format.h"
#include "force.h"
#include "fix.h"
#include "fix_fiber_joint.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_fiber_friction.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
// more would be a step 1000 times too long for the contacts: stop and say so
constexpr int MAX_SUBSTEPS = 1000;
}    // namespace

/* a sub-step evaluates the forces again: they must all come from pair
   fiber/friction (the scheme must take unequal steps) */

void FixFiberInertialess::check_substep_forces()
{
  const std::string what = "Fix fiber/inertialess substep evaluates the forces again in each sub-step and supports "
                           "pair fiber/friction as their only source: ";
  if (scheme == AB2)
    error->all(FLERR, "Fix fiber/inertialess substep needs scheme heun or euler: the AB2 history assumes equal "
                      "steps (give scheme heun)");
  if (!pair || force->pair != pair)
    error->all(FLERR, what + "use pair_style fiber/friction alone (not hybrid, not another pair style)");
  const auto is_zero = [](const char *style) { return style && strcmp(style, "zero") == 0; };
  if ((force->bond && !is_zero(force->bond_style)) || (force->angle && !is_zero(force->angle_style)) ||
      (force->dihedral && !is_zero(force->dihedral_style)) || (force->improper && !is_zero(force->improper_style)) ||
      force->kspace)
    error->all(FLERR, what + "bond, angle, dihedral and improper styles must be zero, and no kspace style");
  for (int j = 0; j < modify->nfix; j++)
    if (modify->fmask[j] & (POST_FORCE | PRE_FORCE))
      error->all(FLERR, what + fmt::format("fix {} ({}) adds forces; unfix it or give substep no",
                                           modify->fix[j]->id, modify->fix[j]->style));
}

/* e-folds per step dtv of the contacts' normal forces over all ranks: a
   |dh/dt| dtv of the contacts in the last solve, and for the contacts
   outside it the bound a F_N m dtv (their gap relaxation rate times dtv)
   of the last force evaluation */

double FixFiberInertialess::local_efolds() const
{
  return std::max(solve.stats().gap_efolds, pair ? pair->explicit_rate() * dtv : 0.0);
}

double FixFiberInertialess::global_efolds() const
{
  const double mine = local_efolds();
  double all;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return all;
}

/* with the keyword drift: the largest joint gap a (sub-)step left, ghosts
   brought to its end first; 0 without */

double FixFiberInertialess::local_drift()
{
  if (!(drift_bound > 0.0)) return 0.0;
  comm->forward_comm();
  return joint->local_max_gap();
}

/* at a step's start: the e-folds of the last solve (global_efolds), the
   largest move relative to the flow that its velocities would make in the
   whole step (step_move) and the deepest contact of the last force
   evaluation (smallest a h), in one reduction */

void FixFiberInertialess::start_estimates(double &efolds, double &move, double &deepest) const
{
  const double mine[3] = {local_efolds(), step_move,
                          pair ? -pair->deepest_decay_gap() : -std::numeric_limits<double>::infinity()};
  double all[3];
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_MAX, world);
  efolds = all[0];
  move = all[1];
  deepest = -all[2];
}

/* a (sub-)step that ends in an overlap more than e e-folds deeper than its
   start's deepest contact: a contact's force grew by more than e e-folds in
   it, which the rates of its start missed (a contact without rows there,
   a h >= 5, closing within the step; bench/README.md, the two rods) */

bool FixFiberInertialess::overshoot(double start_deepest, double end_deepest) const
{
  return end_deepest < 0.0 && start_deepest - end_deepest > substep_efolds;
}

/* after a whole heun step or a sub-step: the e-folds of its last solve, its
   predictor's (global_efolds), into move the largest move relative to the
   flow that the predictor's velocities would make in the (sub-)step
   (step_move), and, into drift_global, the largest joint gap it left
   (local_drift), in one reduction */

double FixFiberInertialess::late_estimates(double &move)
{
  const double mine[3] = {local_efolds(), local_drift(), step_move};
  double all[3];
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_MAX, world);
  drift_global = all[1];
  move = all[2];
  return all[0];
}

/* the sub-steps a step needs so that its velocities, which would move a
   segment by move relative to the flow in the whole step, move it by at
   most a quarter of the ghost cutoff in each (half of it is where a step
   leaves joint partners and contacts behind); a step that would need more
   than MAX_SUBSTEPS for that is unstable, not stiff */

double FixFiberInertialess::move_bound() const
{
  return 0.25 * comm_cutoff;
}

double FixFiberInertialess::speed_parts(double move) const
{
  const double bound = move_bound();
  if (!(move > bound)) return 1.0;
  const double parts = std::ceil(move / bound);
  if (!(parts <= MAX_SUBSTEPS))
    error->all(FLERR, fmt::format("Fix fiber/inertialess: step {} would move a segment by {:.4g} relative to the "
                                  "flow, more than {} sub-steps of a quarter of the ghost cutoff {:.4g} each: the "
                                  "solve is unstable at timestep {:.4g}; reduce the timestep (the gap change per "
                                  "step, f_{}[12], should stay below ~0.05 radius)",
                                  update->ntimestep, move, MAX_SUBSTEPS, comm_cutoff, update->dt, id));
  return parts;
}

/* the parts a (sub-)step taken in 'parts' parts that left a joint open by
   drift_global is taken again in for the keyword drift: ceil(sqrt(gap/d))
   times as many, the gap falling as the square of the (sub-)step; a bound
   that would need more than MAX_SUBSTEPS is out of reach */

double FixFiberInertialess::drift_parts(double parts) const
{
  const double more = parts * std::ceil(std::sqrt(drift_global / drift_bound));
  if (!(more <= MAX_SUBSTEPS))
    error->all(FLERR, fmt::format("Fix fiber/inertialess: step {} left a joint open by {:.3g} half-lengths; the drift "
                                  "bound {:g} would take more than {} sub-steps to reach (the gap falls as the square "
                                  "of the sub-step): raise drift (5e-4 keeps the helix flocs' gaps below 1e-3) or "
                                  "reduce the timestep", update->ntimestep, drift_global, drift_bound, MAX_SUBSTEPS));
  return more;
}

/* the step in sub-steps; efolds: a |dh/dt| dt of the velocities at its
   start; min_parts: at least that many; for_drift: the whole step is taken
   again for the gap it left at its joints (keyword drift). t0 > 0: the rest
   of the step from its fraction t0 (the start of its last sub-step, which
   final_integrate found too long), the step's box kept */

void FixFiberInertialess::substep(double efolds, double min_parts, bool for_drift, double t0)
{
  const double dt = update->dt;
  if (t0 > 0.0) {
    restore_start(t0);
  } else {
    box_state(box_start);
    advance_box();
    box_state(box_end);
    set_box(0.0);
  }
  double rate = efolds / dt;    // e-folds per unit time of the latest solve
  double t = t0;                // fraction of the step done
  int m = 0;
  // sub-steps still to take: the plan of the step's start, shortened by a
  // later solve that finds the contacts moving faster. A sub-step's solve can
  // find them slower than the plan (the implicit normal rows of a long step
  // overshoot; heun's predictor that sent the step here found an overlap its
  // own overshoot made; a release is over). With heun a sub-step may then be
  // up to twice the last one (never the step's last), and it stands only if
  // its solves (at its start, its predictor, and the next sub-step's start,
  // at its end) find no contact above e e-folds and no segment moving more
  // than a quarter of the ghost cutoff; else it is taken again in the plan's
  // parts. So an event that starts within the step is still resolved, and
  // the plan of an overshooting solve costs ~log2 of its parts. Any heun
  // sub-step whose predictor, or whose end (the next sub-step's solve),
  // moves a segment that fast (it ended in an overlap) is taken again in
  // half its length
  double planned = min_parts;
  struct {                   // the last sub-step taken
    bool judge = false;      // not yet judged by the solve at its end
    bool relaxed = false;    // it was longer than its plan
    double t = 0.0, h = 0.0, rate = 0.0;    // its start, length, start's rate
    double plan = 1.0, parts = 1.0;         // its planned and taken parts
    double deepest = 0.0;                   // its start's deepest a h
  } last;
  bool stale = false;    // this step's sub-steps went past the lists' half-skin bound
  bool redone = for_drift;    // the step, or a sub-step, was taken again for its joints' drift
  bool retaking = false;      // the sub-step now taken is such a second try
  const double bound = move_bound();
  in_substep = true;
  while (t < 1.0) {
    if (++m > MAX_SUBSTEPS)
      error->all(FLERR, fmt::format("Fix fiber/inertialess: step {} would need more than {} sub-steps to keep the "
                                    "change of a contact's normal force below {} e-folds per sub-step (a contact "
                                    "gap closes at {:.4g} decay lengths per unit time); {}",
                                    update->ntimestep, MAX_SUBSTEPS, substep_efolds, rate,
                                    stale ? "its sub-steps had moved segments past the neighbor lists' half-skin "
                                            "bound, so contacts may have been missing from the lists: raise the "
                                            "skin (neighbor command) or reduce the timestep"
                                          : "reduce the timestep"));
    const double left = (1.0 - t) * dt;
    const double need = std::max(1.0, std::ceil(rate * left / substep_efolds));
    const double plan = std::max(planned, need);
    double parts = plan;
    if (scheme == HEUN && last.h > 0.0 && !retaking && plan > need)
      parts = std::min(plan, std::max({need, 2.0, std::ceil(left / (2.0 * last.h))}));
    const bool relaxed = parts < plan;
    planned = parts - 1.0;
    const double h = left / parts;
    dtv = h;
    pair->set_step(h);
    defer_speed = relaxed || last.judge;
    substep_forces();
    solve_velocities(FiberNumerics::VelocitySolve::Stage::Full, true, false);
    double start_efolds, move, deepest;    // move: 0 unless defer_speed
    start_estimates(start_efolds, move, deepest);
    const bool fast = move > bound, too_fast = fast || start_efolds > substep_efolds;
    if (last.judge && (fast || (last.relaxed && too_fast) || overshoot(last.deepest, deepest))) {
      // the last sub-step ended too fast or in an overshoot: again from its
      // start (which heun_step kept), in its planned parts if it was longer
      // than them, else in twice its parts
      restore_start(last.t);
      t = last.t;
      planned = last.relaxed ? last.plan : 2.0 * last.parts;
      rate = last.rate;
      retaking = true;
      last.judge = false;
      continue;
    }
    last.judge = false;
    if (relaxed && too_fast) {
      planned = plan;    // too long already at its start: the plan, from here
      rate = start_efolds / h;
      retaking = true;
      continue;
    }
    rate = start_efolds / h;
    const double t_end = parts > 1.0 ? t + h / dt : 1.0;
    defer_speed = scheme == HEUN;    // the predictor's speed: checked below
    if (scheme == HEUN) heun_step(t_end);
    else euler_step(t_end);
    defer_speed = false;
    if (scheme == HEUN) {
      const double late = late_estimates(move);
      if ((relaxed && late > substep_efolds) || move > bound) {
        // its predictor found it too long (again from its start, in the
        // plan's parts) or ended in an overlap (in twice its parts)
        restore_start(t);
        planned = relaxed ? plan : 2.0 * parts;
        retaking = true;
        continue;
      }
    }
    // a sub-step that left a joint open by more than the bound (heun:
    // late_estimates measured it, euler: euler_step) is taken again (once)
    // from its start, which the step kept, in ceil(sqrt(gap/d)) parts
    if (drift_bound > 0.0 && drift_global > drift_bound && !retaking) {
      restore_start(t);
      planned = drift_parts(parts);
      redone = retaking = true;
      continue;
    }
    // the step's last heun sub-step is judged by the solve at the step's
    // end: if that moves a segment more than a quarter of the ghost cutoff
    // in the sub-step's length, the sub-step ended in an overlap and is
    // taken again in twice its parts. final_integrate's solve judges it
    // (no cost; start moves with the atoms through a list rebuild before
    // it), except in a loop run from final_integrate: a solve here does
    if (scheme == HEUN && t_end >= 1.0) {
      if (in_final) {
        if (end_too_fast(h, deepest)) {
          restore_start(t);
          planned = 2.0 * parts;
          retaking = true;
          continue;
        }
      } else {
        last_step = {update->ntimestep, t, h, rate * dt, parts, deepest};
      }
    }
    last.judge = scheme == HEUN && t_end < 1.0;
    last.relaxed = relaxed;
    last.deepest = deepest;
    last.t = t;
    last.h = h;
    last.plan = plan;
    last.parts = parts;
    last.rate = rate;
    retaking = false;
    t = t_end;
    // the lists are rebuilt between steps only: past LAMMPS's half-skin
    // bound, a pair that came from beyond the skin could be missing from
    // the rest of the step's force evaluations
    if (t < 1.0 && !stale && neigh_flow && lamda0 && lists_outdated()) {
      stale = true;
      substep_stale++;
      if (substep_stale == 1 && comm->me == 0)
        error->warning(FLERR, fmt::format("Fix {} (fiber/inertialess): the sub-steps of step {} moved segments past "
                                          "the neighbor lists' half-skin bound within the step (lists are rebuilt "
                                          "between steps); f_{}[16] counts such steps (raise the skin if it grows)",
                                          id, update->ntimestep, id));
    }
  }
  in_substep = false;
  pair->set_step(0.0);
  dtv = dt;
  if (t0 > 0.0) {
    last_substeps += m - 1;    // the sub-step from t0 taken again in m
  } else {
    last_substeps = m;
    substepped++;
  }
  if (redone) substep_drift++;
}

/* final_integrate's judge of a heun step's end, with the velocities just
   solved there: a whole step (whole_step) or a sub-stepped step's last
   sub-step (last_step) whose end would move a segment by more than a
   quarter of the ghost cutoff in its length ended in an overlap (a whole
   step's start and predictor were slow) and is taken again from its start,
   a whole step in two sub-steps (planned from its start's rate), a sub-step
   in twice its parts, each judged in turn. If the lists were rebuilt since,
   start came with the atoms to their ranks and indices and is first moved
   to the periodic images they are in now (start_follows_remap). The
   reduction is the next step's start_estimates, kept for it */

void FixFiberInertialess::judge_step_end()
{
  const bigint n = update->ntimestep;
  const bool whole = whole_step == n;
  if (!whole && last_step.step != n) return;
  start_estimates(kept.efolds, kept.move, kept.deepest);
  kept.step = n;
  const double length = whole ? 1.0 : last_step.h / update->dt;    // of the judged (sub-)step
  if (!(kept.move * length > move_bound()) && !overshoot(whole ? whole_deepest : last_step.deepest, kept.deepest))
    return;
  if (neighbor->ago == 0) start_follows_remap();
  in_final = true;
  if (whole) {
    restore_start(0.0);
    substep_late++;
    substep(whole_efolds, 2.0);
  } else {
    substep(last_step.efolds, 2.0 * last_step.parts, false, last_step.t);
  }
  in_final = false;
  solve_velocities(FiberNumerics::VelocitySolve::Stage::Full, true, true);    // its forces from the judge
  // the lists were checked against the step's first end
  if (neigh_flow && lamda0 && lists_outdated()) next_reneighbor = n + 1;
}

/* where initial_integrate leaves the segments and the box of a step that
   final_integrate judges (start[i] + START_LEFT, box_left): what a list
   rebuild in between does to them is then known */

void FixFiberInertialess::mark_step_left()
{
  const bigint n = update->ntimestep;
  if (!start_migrates || (whole_step != n && last_step.step != n)) return;
  double **x = atom->x;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit)
      for (int k = 0; k < 3; k++) start[i][START_LEFT + k] = x[i][k];
  box_state(box_left);
}

/* after a list rebuild within the step: the rebuild moved atoms by lattice
   vectors only (periodic remaps, a box flip's remap), so each start moves by
   its atom's shift, and its velocity by the flow's difference there
   (LAMMPS's remap v does the same to v); a box flip changed the tilt, which
   the step's box follows (0 shifts leave every number as it was) */

void FixFiberInertialess::start_follows_remap()
{
  double **x = atom->x;
  const int *mask = atom->mask;
  const FiberNumerics::AmbientFlow flow = current_flow();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double *s0 = start[i];
    const Eigen::Vector3d shift(x[i][0] - s0[START_LEFT], x[i][1] - s0[START_LEFT + 1],
                                x[i][2] - s0[START_LEFT + 2]);
    if (shift.isZero(0.0)) continue;
    const Eigen::Vector3d dv = flow.Gamma * shift;
    for (int k = 0; k < 3; k++) {
      s0[k] += shift[k];
      s0[3 + k] += dv[k];
    }
  }
  double now[9];
  box_state(now);
  for (int k = 0; k < 9; k++) {
    const double shift = now[k] - box_left[k];
    box_start[k] += shift;
    box_end[k] += shift;
  }
}

/* the judge of the last sub-step h of a loop run from final_integrate
   (judge_step_end), which no later solve judges: the forces and a solve at
   the step's end as final_integrate makes them (the whole step's dt for the implicit
   normal rows), but without closing the joints, so that the step goes on
   as without the judge when it stands; true if its velocities would move a
   segment by more than a quarter of the ghost cutoff in h. (Keeping this
   solve for final_integrate, projected, would leave the next step the
   forces of the projected positions, which its predictor then finds
   changed: 20 % more steps sub-stepped in the Fig. 9 floc, bench/README) */

bool FixFiberInertialess::end_too_fast(double h, double start_deepest)
{
  dtv = update->dt;
  pair->set_step(0.0);
  defer_speed = true;
  substep_forces(true);
  solve_velocities(FiberNumerics::VelocitySolve::Stage::Full, false, false);
  defer_speed = false;
  double efolds, move, deepest;
  start_estimates(efolds, move, deepest);
  return move * (h / update->dt) > move_bound() || overshoot(start_deepest, deepest);
}

/* back to the start of the last heun (sub-)step, the state heun_step kept,
   at the fraction frac of the step (the box of box_start for 0), to take it
   again in sub-steps */

void FixFiberInertialess::restore_start(double frac)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *s0 = start[i];
    for (int k = 0; k < 3; k++) {
      x[i][k] = s0[k];
      v[i][k] = s0[3 + k];
      omega[i][k] = s0[6 + k];
    }
    for (int k = 0; k < 4; k++) quat[i][k] = s0[9 + k];
  }
  if (frac > 0.0) set_box(frac);
  else put_box(box_start);
}

/* forces and torques at a sub-step's start: pair fiber/friction, the only
   force style (init checks), evaluated again. With tally (an end of the
   step that final_integrate took again) the energy and virial this step's
   computes asked LAMMPS for are tallied again: those of the force
   evaluation after initial_integrate belong to the end that was dropped */

void FixFiberInertialess::substep_forces(bool tally)
{
  double **f = atom->f, **torque = atom->torque;
  comm->forward_comm();
  const int nclear = force->newton ? atom->nlocal + atom->nghost : atom->nlocal;
  for (int i = 0; i < nclear; i++)
    for (int k = 0; k < 3; k++) f[i][k] = torque[i][k] = 0.0;
  int eflag = 0, vflag = 0;
  if (tally) {    // the flags of Integrate::ev_set, from the steps update keeps
    const bigint n = update->ntimestep;
    if (update->eflag_global == n) eflag |= ENERGY_GLOBAL;
    if (update->eflag_atom == n) eflag |= ENERGY_ATOM;
    if (update->vflag_global == n) vflag |= force->newton_pair ? VIRIAL_FDOTR : VIRIAL_PAIR;
    if (update->vflag_atom == n) vflag |= VIRIAL_ATOM;
  }
  pair->compute(eflag, vflag);
  if (force->newton) comm->reverse_comm();
}

/* ---------------------------------------------------------------------- */

void FixFiberInertialess::box_state(double *b) const
{
  for (int k = 0; k < 3; k++) {
    b[k] = domain->boxlo[k];
    b[3 + k] = domain->boxhi[k];
  }
  b[6] = domain->xy;
  b[7] = domain->xz;
  b[8] = domain->yz;
}

/* the box at the fraction frac of the step: fix deform's own at its end
   (frac >= 1), else between box_start and box_end (a sub-step's end) */

void FixFiberInertialess::set_box(double frac)
{
  if (frac >= 1.0) {
    advance_box();
    return;
  }
  double b[9];
  for (int k = 0; k < 9; k++) b[k] = box_start[k] + frac * (box_end[k] - box_start[k]);
  put_box(b);
}

/* the box state b (box_state's layout) into the domain */

void FixFiberInertialess::put_box(const double *b)
{
  if (!deform) return;
  for (int k = 0; k < 3; k++) {
    domain->boxlo[k] = b[k];
    domain->boxhi[k] = b[3 + k];
  }
  domain->xy = b[6];
  domain->xz = b[7];
  domain->yz = b[8];
  domain->set_global_box();
  domain->set_local_box();
}

/* an explicit Euler (sub-)step that ends at the fraction t_end of the step.
   With the keyword drift it keeps its start (restore_start takes it again)
   and puts the largest joint gap it left into drift_global: Euler leaves a
   joint open by ~ l (|w| dt)^2 / 2 (the joint points move along tangents),
   first order, so the bound matters more than for heun */

void FixFiberInertialess::euler_step(double t_end)
{
  const bool keep = drift_bound > 0.0;
  if (keep) advance_euler<true>();
  else advance_euler<false>();
  set_box(t_end);
  if (keep) {
    const double mine = local_drift();
    MPI_Allreduce(&mine, &drift_global, 1, MPI_DOUBLE, MPI_MAX, world);
  }
}
