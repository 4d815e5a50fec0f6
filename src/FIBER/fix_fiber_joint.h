/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   fix fiber/joint: ball-and-socket joints (the bonds of atom_style fiberseg)
   with bending/twisting hinges toward an equilibrium shape, rows of the
   velocity solve of fix fiber/inertialess. MODEL.md 2.5, 4, 7.2, 7.3.

   The fix supplies the fibers to the solve: after every neighbor-list build
   it lists the fibers whose middle segment this rank owns (each fiber is
   solved once, there) with local copies of their segments and the lattice
   images that unwrap them. It does not call the integrator.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(fiber/joint,FixFiberJoint);
// clang-format on
#else

#ifndef LMP_FIX_FIBER_JOINT_H
#define LMP_FIX_FIBER_JOINT_H

#include "fix.h"
#include "fiber_chain_list.h"

#include <vector>

namespace LAMMPS_NS {

class FixFiberJoint : public Fix {
 public:
  FixFiberJoint(class LAMMPS *, int, char **);
  ~FixFiberJoint() override;
  int setmask() override;
  void init() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // outputs (compute_vector index + 1, f_ID[n])
  enum Output { MEAN_BEND = 1, MEAN_TWIST, GAP, RESIDUAL, JOINTS, HINGE_PSI, NOUTPUT = HINGE_PSI };

  // start-of-run work of fix fiber/inertialess's setup, before its first
  // solve: stiffness from eta0 and the shear rate (seff), topology checks,
  // rest rotations; jointed segments must be in the integrator's group
  void setup_run(double eta0, double shear_rate, int integrator_groupbit, const char *integrator_id);
  const FiberNumerics::FiberChainList &chains() const { return list; }
  bool hinges_implicit() const { return implicit; }
  // the solve reports its joint diagnostics of this rank's fibers
  void record_solve(double gap_before, double residual, double psi, bool projected);
  double local_max_gap() const;
  // per local atom: x - centroid of its fiber in the fiber's unwrapped frame
  // (MODEL.md 5.4 term b), for jointed segments; computed now
  double **centroid_offsets();

 private:
  double joint_gap(int e) const;
  enum { SEFF, KAPPA, EI, RIGID };
  int stiff_mode;
  double stiff_value, twist_ratio;
  bool shape_explicit, implicit;
  double theta_eq, phi_eq;

  std::vector<double> fiber_length;    // per fiber ID (replicated): sum of 2 l
  std::vector<int> fiber_count;        // segments per fiber ID
  std::vector<int> fiber_joints;       // jointed segments per fiber ID
  std::vector<double> fiber_kappa;     // kappa_b of a joint of mean half-length 1, per fiber ID
  int max_segments;
  double shear_rate, integrator_eta0;
  // forward comm: rest rotations (setup); reverse comm: centroid offsets

  FiberNumerics::FiberChainList list;
  std::vector<int> walk;               // workspace of the chain walk
  double **offsets;
  int nmax_offsets;
  bigint offsets_stamp;

  // diagnostics of the last solve (this rank's fibers) and the output
  double last_gap, last_residual, last_psi;
  double global_diag[NOUTPUT];
  bigint diag_stamp;

  void build_topology();
  void fiber_tables();
  void set_rest_rotations();
  void build_chains();
  int anchor_position(int n) const { return (n - 1) / 2; }
  double kappa_bend(int fiber, double l) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
