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
#include "pair_fiber_friction.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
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

/* after a whole heun step or a sub-step: the e-folds of its last solve
   (global_efolds) and, into drift_global, the largest joint gap it left
   (local_drift), in one reduction */

double FixFiberInertialess::late_estimates()
{
  const double mine[2] = {local_efolds(), local_drift()};
  double all[2];
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MAX, world);
  drift_global = all[1];
  return all[0];
}

/* the step in sub-steps; efolds: a |dh/dt| dt of the velocities at its
   start; min_parts: at least that many; for_drift: the whole step is taken
   again for the gap it left at its joints (keyword drift) */

void FixFiberInertialess::substep(double efolds, double min_parts, bool for_drift)
{
  const double dt = update->dt;
  box_state(box_start);
  advance_box();
  box_state(box_end);
  set_box(0.0);
  double rate = efolds / dt;    // e-folds per unit time of the latest solve
  double t = 0.0;               // fraction of the step done
  int m = 0;
  // sub-steps still to take: the plan of the step's start, shortened (never
  // lengthened) by a later solve that finds the contacts moving faster. A
  // sub-step's solve can find them slower than the whole step's solve did
  // (the implicit normal rows of a long step overshoot): the plan still
  // holds, so that an event that starts within the step is resolved
  double planned = min_parts;
  bool stale = false;    // this step's sub-steps went past the lists' half-skin bound
  bool redone = for_drift;    // the step, or a sub-step, was taken again for its joints' drift
  bool retaking = false;      // the sub-step now taken is such a second try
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
    const double parts = std::max({1.0, planned, std::ceil(rate * left / substep_efolds)});
    planned = parts - 1.0;
    const double h = left / parts;
    dtv = h;
    pair->set_step(h);
    substep_forces();
    solve_velocities(FiberNumerics::VelocitySolve::Stage::Full, true, false);
    rate = global_efolds() / h;
    const double t_end = parts > 1.0 ? t + h / dt : 1.0;
    if (scheme == HEUN) heun_step(t_end);
    else euler_step(t_end);
    if (drift_bound > 0.0 && scheme == HEUN) {
      // a sub-step that left a joint open by more than the bound is taken
      // again (once) from its start, which heun_step kept, in
      // ceil(sqrt(gap/d)) parts
      late_estimates();
      if (drift_global > drift_bound && !retaking) {
        restore_start(t);
        planned = std::ceil(std::sqrt(drift_global / drift_bound)) * parts;
        redone = retaking = true;
        continue;
      }
    }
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
  pair->set_step(0.0);
  dtv = dt;
  last_substeps = m;
  substepped++;
  if (redone) substep_drift++;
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
   force style (init checks), evaluated again */

void FixFiberInertialess::substep_forces()
{
  double **f = atom->f, **torque = atom->torque;
  comm->forward_comm();
  const int nclear = force->newton ? atom->nlocal + atom->nghost : atom->nlocal;
  for (int i = 0; i < nclear; i++)
    for (int k = 0; k < 3; k++) f[i][k] = torque[i][k] = 0.0;
  pair->compute(0, 0);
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

/* an explicit Euler (sub-)step that ends at the fraction t_end of the step */

void FixFiberInertialess::euler_step(double t_end)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **quat = AtomVecFiberSeg::quat_of(atom);
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) x[i][k] += dtv * v[i][k];
    FiberNumerics::quat_advance(quat[i], omega[i], dtv);
  }
  set_box(t_end);
}
