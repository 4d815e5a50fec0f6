/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fiber_fix_checks.h"

#include "atom.h"
#include "error.h"
#include "fix.h"
#include "fix_deform.h"
#include "fmt/format.h"
#include "group.h"
#include "lammps.h"
#include "modify.h"

#include <cstring>

using namespace LAMMPS_NS;

void LAMMPS_NS::fiber_check_sole_fix(LAMMPS *lmp, Fix *self)
{
  Modify *modify = lmp->modify;
  Atom *atom = lmp->atom;
  for (int k = 0; k < modify->nfix; k++) {
    Fix *other = modify->fix[k];
    if (other == self || strcmp(other->style, self->style) != 0) continue;
    bigint both = 0;
    for (int i = 0; i < atom->nlocal; i++)
      if ((atom->mask[i] & self->groupbit) && (atom->mask[i] & other->groupbit)) both++;
    MPI_Allreduce(MPI_IN_PLACE, &both, 1, MPI_LMP_BIGINT, MPI_SUM, lmp->world);
    if (both > 0)
      lmp->error->all(FLERR, fmt::format("Fix {} {} and fix {} {} both act on {} segments (groups {} and {} "
                                         "overlap); a segment may have one fix {} only: use disjoint groups "
                                         "or one fix", self->id, self->style, other->id, other->style, both,
                                         lmp->group->names[self->igroup], lmp->group->names[other->igroup],
                                         self->style));
  }
}

namespace {
// fix deform keeps its settings protected; a pointer to that member, formed
// in a derived class, reads them from any fix deform
struct DeformSettings : FixDeform {
  static int style(Fix *deform, int dim) { return (static_cast<FixDeform *>(deform)->*(&DeformSettings::set))[dim].style; }
};
// the style codes of fix_deform.cpp (LAMMPS 29 Sep 2021 Update 2, the version the build checks):
// NONE, FINAL, DELTA, SCALE, VEL, ERATE, TRATE, VOLUME, WIGGLE, VARIABLE
const char *const DEFORM_STYLES[] = {"none", "final", "delta", "scale", "vel", "erate", "trate", "volume", "wiggle", "variable"};
const char *const DEFORM_DIMS[] = {"x", "y", "z", "yz", "xz", "xy"};
}    // namespace

void LAMMPS_NS::fiber_check_deform_rates(LAMMPS *lmp, Fix *self, Fix *deform)
{
  for (int dim = 0; dim < 6; dim++) {
    const int s = DeformSettings::style(deform, dim);
    if (s >= 6 && s <= 9)
      lmp->error->all(FLERR, fmt::format("Fix {} {} moves the segments with the rate of the box that fix deform gives at "
                                         "the start of each step, and fix {} deform has {} {}, whose rate it sets at "
                                         "the end of each step only ({}); use erate, vel, final, delta or scale",
                                         self->id, self->style, deform->id, DEFORM_DIMS[dim], DEFORM_STYLES[s],
                                         s == 7 ? "volume: never" : "the flow would lag a step behind the box"));
  }
}
