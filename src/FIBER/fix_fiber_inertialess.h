/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   fix fiber/inertialess: overdamped (inertialess) motion of fiber segments
   in the ambient linear flow of the (deforming) box. MODEL.md 2-3, 7.4, 7.6.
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
#include "fiber_resistance.h"

namespace LAMMPS_NS {

class FixFiberInertialess : public Fix {
 public:
  enum Scheme { EULER = 0, AB2 = 1, HEUN = 2 };

  FixFiberInertialess(class LAMMPS *, int, char **);
  ~FixFiberInertialess() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  void post_run() override;
  double compute_vector(int) override;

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

  // for compute stress/slenderbody and the other FIBER styles
  double viscosity() const { return eta0; }
  FiberNumerics::AmbientFlow current_flow() const;
  double aspect_ratio_of(double radius, double halflen) const;
  bool scheme_is_ab2() const { return scheme == AB2 && scheme_given; }
  // wall time (this rank) since the last setup: 0 joint chain solves, 1
  // friction clusters (gather and solve), 2 the rest of this fix (segment
  // velocities, advance, box)
  const double *solve_times() const { return times; }
  // one-entry cache: segments of one geometry share their mobility
  const FiberNumerics::SegmentMobility &mobility(double radius, double halflen);

 private:
  double eta0;        // fluid viscosity
  int scheme;         // EULER or AB2
  bool scheme_given;  // set by the user (else ab2, or euler with implicit hinges)
  int re_mode;        // RE_FACTOR: r_e = re_value l/b; RE_FIXED: r_e = re_value
  double re_value;
  double dtv;

  // AB2 history per atom (allocated only for scheme ab2, MODEL.md 7.4):
  // 0-2 relative velocity u = v - U(x) of the previous solve, 3-5 omega of the
  // previous solve, 6-8 displacement of the previous step
  double **history;
  int history_valid;    // 1 once a full step has been taken
  double history_dt;    // the time step the history was taken with
  int resolve_first;    // a force fix after this one: its setup force came late

  double local_max[2], global_max[2];    // max |v - U|, max |omega|
  double times[3], t_fix;
  bigint max_stamp;

  double cache_radius, cache_halflen;
  FiberNumerics::SegmentMobility cache_mob;
  class FixFiberJoint *joint;    // constraint rows of the joints, if defined
  class FrictionClusters *friction;    // friction rows of pair fiber/friction, if mu_s > 0
  class Fix *deform;             // fix deform, whose box must follow our positions
  void advance_box();
  // Heun: the state at the start of the step (owned atoms, grown to nmax)
  double **start;
  int nmax_start;
  void heun_step();
  void solve_velocities(bool shift_history);
  void check_segments();
};

}    // namespace LAMMPS_NS

#endif
#endif
