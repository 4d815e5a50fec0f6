/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   compute stress/slenderbody: particle stress of the fibers from
   slender-body theory, MODEL.md 5 (Eq. 11 with the rotation rate relative to
   the fluid, periodic-safe form 5.4). Solvent stress not included.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(stress/slenderbody,ComputeStressSlenderbody);
// clang-format on
#else

#ifndef LMP_COMPUTE_STRESS_SLENDERBODY_H
#define LMP_COMPUTE_STRESS_SLENDERBODY_H

#include "compute.h"

#include <Eigen/Core>
#include <vector>

namespace LAMMPS_NS {

class ComputeStressSlenderbody : public Compute {
 public:
  ComputeStressSlenderbody(class LAMMPS *, int, char **);
  void init() override;
  void compute_vector() override;

 private:
  double rp_fixed;        // > 0: fiber aspect ratio given by the user
  int flow_dir, grad_dir; // shear plane for eta_sp and N1 (default x flow, z gradient)
  class FixFiberInertialess *integrator;
  class FixFiberJoint *joint;
  class Pair *contacts;    // pair_style fiber/friction, if defined: term (c)

  // per fiber (index = molecule ID), identical on all ranks; geometry is static
  tagint maxmol;
  std::vector<double> inv_log2rp;    // 1/ln(2 r_p) of each fiber
  bool multi_segment;                // some fiber has > 1 segment: term (b) is needed
  bool min_image_centroids;          // some of them without joints: fiber_centroids() needed
  std::vector<double> offsets;       // dr_i = x_i - r_c of each local segment (3 per atom)
  std::vector<double> centroid_local, centroid, ref_local, ref;
  std::vector<int> count;
  std::vector<tagint> ref_tag;       // lowest atom ID of each fiber: its reference segment

  void fiber_geometry();
  void fiber_centroids();
  void relative_position(int i, double *d) const;
  void offset_from_centroid(int i, double **joint_offsets, Eigen::Vector3d &dr);
};

}    // namespace LAMMPS_NS

#endif
#endif
