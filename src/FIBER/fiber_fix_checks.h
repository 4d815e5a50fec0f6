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
}    // namespace LAMMPS_NS

#endif
