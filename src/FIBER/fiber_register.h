/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   Registration of the FIBER styles with a LAMMPS instance (DESIGN.md 2).
------------------------------------------------------------------------- */

#ifndef LMP_FIBER_REGISTER_H
#define LMP_FIBER_REGISTER_H

#include <cstdio>

namespace LAMMPS_NS {
class LAMMPS;

// Insert the FIBER styles into the style maps of lmp, and the commands
// fiber_register, read_restart, read_data, create_box that re-insert them
// after a 'clear' (which recreates the maps). Idempotent.
void fiber_register_styles(LAMMPS *lmp);

// the FIBER section of 'lmp_fiber -h': the styles fiber_register_styles adds
void fiber_print_styles(FILE *fp);
}    // namespace LAMMPS_NS

extern "C" {
// for ctypes (python/lammps_fiber): lmp is the LAMMPS handle; returns 0
int fiber_register_lammps(void *lmp);
// for ctypes: the fiberseg per-atom array 'name' (halflen, quat, rest, prev,
// next) of the owned atoms first; datatype a LAMMPS_DOUBLE, LAMMPS_DOUBLE_2D,
// LAMMPS_INT or LAMMPS_INT64 of library.h, cols 0 for a vector; nullptr if
// the atom style is not fiberseg or the name unknown
void *fiber_extract_atom(void *lmp, const char *name, int *datatype, int *cols);
// LAMMPS plugin entry point ('plugin load libfiber.so')
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif
