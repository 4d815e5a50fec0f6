/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "compute_fiber_contact_atom.h"

#include "atom.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeFiberContactAtom::ComputeFiberContactAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), integrator(nullptr), nmax(0), values(nullptr)
{
  if (narg != 3) error->all(FLERR, "Compute fiber/contact/atom takes no arguments; usage: compute ID group fiber/contact/atom");
  peratom_flag = 1;
  size_peratom_cols = 6;    // contacts, fx fy fz of the contact forces, stiffness rate * dt, sticking
}

ComputeFiberContactAtom::~ComputeFiberContactAtom()
{
  memory->destroy(values);
}

void ComputeFiberContactAtom::init()
{
  pair = force->pair_match("fiber/friction", 1, 0);
  if (!pair) error->all(FLERR, "Compute fiber/contact/atom needs pair_style fiber/friction");
  const int ifix = modify->find_fix_by_style("^fiber/inertialess$");
  integrator = ifix >= 0 ? modify->fix[ifix] : nullptr;
}

void ComputeFiberContactAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->grow(values, nmax, 6, "fiber/contact/atom:values");
    array_atom = values;
  }
  int dim;
  double **fc = static_cast<double **>(pair->extract("fcontact", dim));
  // contact forces of the velocity solve (friction, implicit normal changes)
  double **ff = integrator ? static_cast<double **>(integrator->extract("friction_force", dim)) : nullptr;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    const bool in = (mask[i] & groupbit) && fc;
    values[i][0] = in ? fc[i][3] : 0.0;
    for (int k = 0; k < 3; k++) values[i][1 + k] = in ? fc[i][k] + (ff ? ff[i][k] : 0.0) : 0.0;
    values[i][4] = in ? fc[i][4] : 0.0;
    values[i][5] = in && ff ? ff[i][3] : 0.0;
  }
}

double ComputeFiberContactAtom::memory_usage()
{
  return 6.0 * nmax * sizeof(double);
}
