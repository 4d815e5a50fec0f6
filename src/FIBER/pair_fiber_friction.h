/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   pair_style fiber/friction: contacts between spherocylinder segments,
   normal repulsion F exp(-a h) on the surface gap h (MODEL.md 1.4, 2.6),
   and static friction as constraint rows of the velocity solve of fix
   fiber/inertialess (MODEL.md 2.7, 7.5): the force evaluation records the
   contacts that take part in the solve (fiber_contact_record.h), and fix
   fiber/inertialess reads them (fiber_solve_exchange.h).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(fiber/friction,PairFiberFriction);
// clang-format on
#else

#ifndef LMP_PAIR_FIBER_FRICTION_H
#define LMP_PAIR_FIBER_FRICTION_H

#include "pair.h"
#include <Eigen/Core>
#include "fiber_contact_record.h"
#include "fiber_segment_contact.h"
#include "fiber_mobility.h"

#include <vector>

namespace LAMMPS_NS {

class PairFiberFriction : public Pair {
 public:
  PairFiberFriction(class LAMMPS *);
  ~PairFiberFriction() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void setup() override;
  double init_one(int, int) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract(const char *, int &) override;
  // contacts of the last force evaluation with rows in the velocity solve:
  // static friction (some type pair has mu_s > 0) or implicit normal forces
  bool records_contacts() const { return recording; }
  const std::vector<FiberNumerics::ContactRecord> &contact_records() const { return records; }
  bool normal_is_implicit() const { return normal_implicit != 0; }
  // the time step the contacts' stiffness and implicit rows are set up for:
  // a sub-step of fix fiber/inertialess while it takes them, else (0) the
  // run's timestep
  void set_step(double dt) { step_dt = dt; }
  // largest gap relaxation rate a F_N m (1/time) of the last force
  // evaluation over this rank's contacts outside the velocity solve: a
  // bound of a |dh/dt| for each of them (fix fiber/inertialess substep)
  double explicit_rate() const { return explicit_rate_max; }
  // the smallest a h of this rank's contacts in the last force evaluation
  // (+inf without any): fix fiber/inertialess substep finds steps that
  // end in an overlap they did not start in
  double deepest_decay_gap() const { return deepest_ah; }
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;

 private:
  // per type pair: law (0 = constants F, a; 1 = scaled: F = Fs pi eta0 l b gdot,
  // a = as / b with l, b of the two segments), coefficients, gap cutoff
  int **law;
  double **Fcoef, **acoef, **hcut, **mu_s, **mu_k;
  double hcut_global;    // < 0: default 20/a (force below 2e-9 F)
  int exclude_fiber;     // 1: no contacts between segments of one fiber
  int normal_implicit;   // 1: linearly implicit normal force of stiff contacts (MODEL.md 7.2)
  double implicit_rate_dt;    // ...of the contacts with gap relaxation rate * dt above this
  double friction_gap;        // friction rows for gaps below this (< 0: a h < 5)
  bool scaled;           // some type pair uses the scaled law
  double gdot;           // for the scaled law: shear rate of the box (eta0: the mobility model)
  double maxl, maxb;     // largest half-length and radius, for the neighbor cutoff
  // the segment mobility of fix fiber/inertialess (a copy: its own cache),
  // for the stiffness estimate of contacts; valid if have_mobility
  FiberNumerics::MobilityModel mobility;
  bool have_mobility;
  double step_dt = 0.0, explicit_rate_max = 0.0, deepest_ah = 0.0;

  // contact stress (MODEL.md 5.4 term c) of the last force evaluation: the
  // contact virial sum over pairs of (x_i - x_j) F_ij (this rank's share) and
  // the contact force on every atom (after reverse communication)
  double contact_virial[6], normal_virial[6];
  double **fcontact;
  // the ghosts' fcontact is added into their owners only when it is read
  // (extract), not at every force evaluation: only the output computes
  // read it, and the message (5 values per ghost) was ~1 % of a step on two
  // ranks (bench/README.md)
  bool fcontact_summed;
  int nmax_contact;

  bool recording;
  std::vector<FiberNumerics::ContactRecord> records;
  double **axis;    // axis p of every local and ghost atom, this force evaluation (grown with fcontact)

  void allocate();
  void prepare_atoms();
  double normal_force(int itype, int jtype, double l, double b, double h, double &a) const;
  void record_contact(int i, int j, const FiberNumerics::SegmentContact &c, double fn, double a,
                      bool friction_row, double compliance);
  double gap_cutoff(int i, int j) const;
  double relative_normal_mobility(int i, int j, const Eigen::Vector3d &pi, const Eigen::Vector3d &pj,
                                  double si, double tj, const Eigen::Vector3d &n);
};

}    // namespace LAMMPS_NS

#endif
#endif
