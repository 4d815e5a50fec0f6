/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fiber_fix_checks.h"

#include "atom.h"
#include "error.h"
#include "fix.h"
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
