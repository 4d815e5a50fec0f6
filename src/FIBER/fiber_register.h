/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   Registration of the FIBER styles with a LAMMPS instance (DESIGN.md 2).
------------------------------------------------------------------------- */

#ifndef LMP_FIBER_REGISTER_H
#define LMP_FIBER_REGISTER_H

namespace LAMMPS_NS {
class LAMMPS;

// Insert the FIBER styles into the style maps of lmp, and the commands
// fiber_register, read_restart, read_data, create_box that re-insert them
// after a 'clear' (which recreates the maps). Idempotent.
void fiber_register_styles(LAMMPS *lmp);
}    // namespace LAMMPS_NS

extern "C" {
// for ctypes (python/lammps_fiber): lmp is the LAMMPS handle; returns 0
int fiber_register_lammps(void *lmp);
// LAMMPS plugin entry point ('plugin load libfiber.so')
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif
