/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   atom_style fiberseg: one atom per rigid spherocylinder segment of a fiber.
------------------------------------------------------------------------- */

#ifdef ATOM_CLASS
// clang-format off
AtomStyle(fiberseg,AtomVecFiberSeg);
// clang-format on
#else

#ifndef LMP_ATOM_VEC_FIBERSEG_H
#define LMP_ATOM_VEC_FIBERSEG_H

#include "atom_vec.h"

namespace LAMMPS_NS {

class AtomVecFiberSeg : public AtomVec {
 public:
  AtomVecFiberSeg(class LAMMPS *);

  void grow_pointers() override;
  void create_atom_post(int) override;
  void data_atom_post(int) override;
  void unpack_restart_init(int) override;
  int property_atom(char *) override;
  void pack_property_atom(int, double *, int, int) override;

  // names of the per-atom arrays this style adds to atom->peratom
  static constexpr const char *HALFLEN = "halflen";
  static constexpr const char *QUAT = "fiber_quat";
  static constexpr const char *REST = "fiber_rest";
  static constexpr const char *PREV = "fiber_prev";
  static constexpr const char *NEXT = "fiber_next";

  // the style's arrays, for the other FIBER styles (nullptr if not in use)
  static double *halflen_of(class Atom *);
  static double **quat_of(class Atom *);
  static double **rest_of(class Atom *);
  static tagint *prev_of(class Atom *);
  static tagint *next_of(class Atom *);

 private:
  double *halflen;    // half-length l of the cylindrical part
  double **quat;      // unit quaternion (w,x,y,z), body -> lab, axis = body e3
  double **rest;      // rest relative rotation q_prev^* q of the joint to the
                      // previous segment; (0,0,0,0) = not set (fix fiber/joint)
  tagint *prev, *next;    // neighbours along the fiber (0 = end), set by fix fiber/joint
  double *radius, *rmass;
  double **omega;
  int *num_bond;
  int **nspecial;

  void add_or_repoint(const char *name, void *address, int datatype, int cols);
  void set_mass(int);
};

}    // namespace LAMMPS_NS

#endif
#endif
