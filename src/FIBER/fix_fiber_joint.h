/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   fix fiber/joint: ball-and-socket joints (the bonds of atom_style fiberseg)
   with bending/twisting hinges toward an equilibrium shape, enforced inside
   the velocity solve of fix fiber/inertialess. MODEL.md 2.5, 4, 7.2, 7.3.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(fiber/joint,FixFiberJoint);
// clang-format on
#else

#ifndef LMP_FIX_FIBER_JOINT_H
#define LMP_FIX_FIBER_JOINT_H

#include "fix.h"
#include "fiber_chain.h"

#include <vector>

namespace LAMMPS_NS {

class FixFiberJoint : public Fix {
 public:
  FixFiberJoint(class LAMMPS *, int, char **);
  ~FixFiberJoint() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  // called by fix fiber/inertialess in its velocity solve: the joint and
  // hinge forces/torques on every local segment (zero for one-segment
  // fibers) into fcon/tcon; project = close the joints first (7.3b);
  // skip (indexed by fiber ID): fibers whose joints the friction clusters
  // solve (projected here all the same)
  void constrain(const FiberNumerics::AmbientFlow &flow, class FixFiberInertialess *integ, bool project,
                 const std::vector<char> *skip = nullptr);
  // start-of-run work (topology checks, stiffness, rest rotations); called by
  // fix fiber/inertialess's setup before its first solve, whatever the fix order
  void setup_run(class FixFiberInertialess *integ);
  double **fcon, **tcon;
  bool hinges_implicit() const { return implicit; }
  // hinge constants of fiber (ID) at a joint of mean half-length l (MODEL.md 1.3)
  double kappa_bend(int fiber, double l) const;
  double twist() const { return twist_ratio; }

 private:
  enum { SEFF, KAPPA, EI, RIGID };
  int stiff_mode;
  double stiff_value, twist_ratio;
  bool shape_explicit, implicit;
  double theta_eq, phi_eq;
  int nmax_con;

  std::vector<double> fiber_length;    // per fiber ID (replicated): sum of 2 l
  std::vector<int> fiber_count;        // segments per fiber ID
  int max_segments;
  double shear_rate, integrator_eta0;
  int comm_mode;    // forward comm: 0 = force and torque, 1 = rest rotation

  // workspace (reused, no allocation per step once grown)
  std::vector<int> chain, done;
  std::vector<FiberNumerics::ChainLink> links;
  std::vector<FiberNumerics::ChainJoint> joints;
  std::vector<Eigen::Vector3d> Fc, Tc, dx;
  std::vector<double> gaps;
  FiberNumerics::ChainSolver solver;

  // diagnostics of the last solve (joints counted by the owner of their second segment)
  double local_diag[6], global_diag[6];
  bigint diag_stamp;

  void build_topology();
  void check_topology();
  void fiber_tables();
  void set_rest_rotations();
  void walk_chain(int i, const tagint *prev, const tagint *next);
};

}    // namespace LAMMPS_NS

#endif
#endif
