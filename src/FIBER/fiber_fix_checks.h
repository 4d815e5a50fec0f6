/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   Checks of the fixes a FIBER fix finds next to it (called from init()).
------------------------------------------------------------------------- */

#ifndef LMP_FIBER_FIX_CHECKS_H
#define LMP_FIBER_FIX_CHECKS_H

namespace LAMMPS_NS {
class Fix;

// ERROR if another fix of the same style as 'self' acts on a segment of
// self's group: two fix fiber/inertialess on one segment would both move it
void fiber_check_sole_fix(class LAMMPS *lmp, Fix *self);

// ERROR if a dimension of fix deform 'deform' has a style whose rate fix
// deform does not give at init and at the start of a step (trate, wiggle
// and variable set it at the end of each step, volume never): the ambient
// flow of 'self' would lag a step behind the box or miss it
void fiber_check_deform_rates(class LAMMPS *lmp, Fix *self, Fix *deform);
}    // namespace LAMMPS_NS

#endif
