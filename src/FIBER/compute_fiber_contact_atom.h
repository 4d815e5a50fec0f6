/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   compute fiber/contact/atom: per segment, the number of contacts of pair
   fiber/friction (pairs within its gap cutoff) and the contact force.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(fiber/contact/atom,ComputeFiberContactAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_FIBER_CONTACT_ATOM_H
#define LMP_COMPUTE_FIBER_CONTACT_ATOM_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeFiberContactAtom : public Compute {
 public:
  ComputeFiberContactAtom(class LAMMPS *, int, char **);
  ~ComputeFiberContactAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  class Pair *pair;
  class Fix *integrator;    // fix fiber/inertialess: the contact forces of its solve
  int nmax;
  double **values;
};

}    // namespace LAMMPS_NS

#endif
#endif
