/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fiber_replicate.h"

#include "atom.h"
#include "atom_vec.h"
#include "atom_vec_fiberseg.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fmt/format.h"
#include "irregular.h"
#include "replicate.h"
#include "special.h"

#include <cstring>

using namespace LAMMPS_NS;

namespace {
// the atom styles a fresh Atom class cannot create (FIBER's)
bool is_fiber_style(Atom *atom)
{
  if (!atom->atom_style) return false;
  if (strcmp(atom->atom_style, "fiberseg") == 0) return true;
  if (strcmp(atom->atom_style, "hybrid") != 0 || !atom->avec) return false;
  for (int i = 0; i < atom->avec->nargcopy; i++)
    if (strcmp(atom->avec->argcopy[i], "fiberseg") == 0) return true;
  return false;
}

const char *USAGE = "; usage: replicate nx ny nz [bbox] with integers nx, ny, nz >= 1";
}    // namespace

void FiberReplicate::command(int narg, char **arg)
{
  if (!is_fiber_style(atom)) {
    Replicate stock(lmp);
    stock.command(narg, arg);
    return;
  }
  if (domain->box_exist == 0) error->all(FLERR, "Replicate command before simulation box is defined");
  if (narg < 3 || narg > 4) error->all(FLERR, std::string("Illegal replicate command") + USAGE);
  if (narg == 4 && strcmp(arg[3], "bbox") != 0)
    error->all(FLERR, fmt::format("Replicate keyword {} is unknown{}", arg[3], USAGE));
  int n[3];
  for (int d = 0; d < 3; d++) {
    n[d] = utils::inumeric(FLERR, arg[d], false, lmp);
    if (n[d] < 1) error->all(FLERR, fmt::format("Replicate count {} is not allowed{}", arg[d], USAGE));
  }
  if (domain->dimension == 2 && n[2] != 1) error->all(FLERR, "Cannot replicate 2d simulation in z dimension");
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  for (int d = 0; d < 3; d++)
    if (n[d] > 1 && !periodic[d] && comm->me == 0)
      error->warning(FLERR, "Replicating in a non-periodic dimension");
  if (comm->me == 0) utils::logmesg(lmp, "Replicating atoms (atom_style fiberseg) ...\n");
  const double t0 = MPI_Wtime();
  replicate_in_place(n[0], n[1], n[2]);
  if (comm->me == 0) utils::logmesg(lmp, "  replicate CPU = {:.3f} seconds\n", MPI_Wtime() - t0);
}

/* ----------------------------------------------------------------------
   every rank copies its own atoms into all nx ny nz cells of the enlarged
   box (unwrapped positions shifted by the lattice vectors of the old box,
   IDs, fiber IDs and bond partners offset as the stock command does; the
   per-atom data of fixes, e.g. the ab2 history of fix fiber/inertialess,
   copied with them), then the atoms migrate to the ranks owning their
   positions
------------------------------------------------------------------------- */

void FiberReplicate::replicate_in_place(int nx, int ny, int nz)
{
  const int nrep = nx * ny * nz, n0 = atom->nlocal;
  tagint maxtag = 0, maxmol = 0;
  for (int i = 0; i < n0; i++) {
    maxtag = std::max(maxtag, atom->tag[i]);
    if (atom->molecule) maxmol = std::max(maxmol, atom->molecule[i]);
  }
  MPI_Allreduce(MPI_IN_PLACE, &maxtag, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  MPI_Allreduce(MPI_IN_PLACE, &maxmol, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  if (static_cast<bigint>(maxtag) * nrep >= MAXTAGINT) error->all(FLERR, "Replicated system atom IDs are too big");
  if (static_cast<bigint>(n0) * nrep >= MAXSMALLINT)
    error->all(FLERR, "Replicated system has too many atoms on one rank");

  // lattice vectors a, b, c of the old box; the enlarged box
  const double a[3] = {domain->xprd, 0.0, 0.0};
  const double b[3] = {domain->xy, domain->yprd, 0.0};
  const double c[3] = {domain->xz, domain->yz, domain->zprd};
  for (int i = 0; i < n0; i++) domain->unmap(atom->x[i], atom->image[i]);
  domain->boxhi[0] = domain->boxlo[0] + nx * domain->xprd;
  domain->boxhi[1] = domain->boxlo[1] + ny * domain->yprd;
  domain->boxhi[2] = domain->boxlo[2] + nz * domain->zprd;
  if (domain->triclinic) {
    domain->xy *= ny;
    domain->xz *= nz;
    domain->yz *= nz;
  }
  domain->print_box("  ");
  domain->set_initial_box();
  domain->set_global_box();
  comm->set_proc_grid();
  domain->set_local_box();

  atom->natoms *= nrep;
  atom->nbonds *= nrep;
  atom->nangles *= nrep;
  atom->ndihedrals *= nrep;
  atom->nimpropers *= nrep;

  // the copies after the originals (ghosts are rebuilt at the next setup)
  atom->nghost = 0;
  if (n0 * nrep > atom->nmax) atom->avec->grow(n0 * nrep);
  tagint *prev = AtomVecFiberSeg::prev_of(atom);
  tagint *next = AtomVecFiberSeg::next_of(atom);
  const bool bonds = atom->molecular == Atom::MOLECULAR && atom->avec->bonds_allow;
  // the originals (cell 0) last: the copies take their unwrapped positions
  for (int cell = nrep - 1; cell >= 0; cell--) {
    const int ix = cell % nx, iy = (cell / nx) % ny, iz = cell / (nx * ny);
    const tagint dtag = static_cast<tagint>(cell) * maxtag;
    const tagint dmol = static_cast<tagint>(cell) * maxmol;
    for (int i0 = 0; i0 < n0; i0++) {
      int i = i0;
      if (cell > 0) {
        i = atom->nlocal++;
        atom->avec->copy(i0, i, 0);
      }
      for (int d = 0; d < 3; d++) atom->x[i][d] += ix * a[d] + iy * b[d] + iz * c[d];
      atom->image[i] = (static_cast<imageint>(IMGMAX) << IMG2BITS) |
                       (static_cast<imageint>(IMGMAX) << IMGBITS) | IMGMAX;
      domain->remap(atom->x[i], atom->image[i]);
      if (cell == 0) continue;
      atom->tag[i] += dtag;
      if (atom->molecule && atom->molecule[i] > 0) atom->molecule[i] += dmol;
      if (bonds)
        for (int j = 0; j < atom->num_bond[i]; j++) atom->bond_atom[i][j] += dtag;
      if (prev && prev[i] > 0) prev[i] += dtag;
      if (next && next[i] > 0) next[i] += dtag;
    }
  }

  // to the ranks that own the new positions (any distance: irregular)
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  if (domain->triclinic) domain->x2lamda(atom->nlocal);
  Irregular irregular(lmp);
  irregular.migrate_atoms(1);
  if (domain->triclinic) domain->lamda2x(atom->nlocal);

  bigint nall = atom->nlocal;
  MPI_Allreduce(MPI_IN_PLACE, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (comm->me == 0) {
    utils::logmesg(lmp, "  {} atoms\n", nall);
    if (atom->nbonds) utils::logmesg(lmp, "  {} bonds\n", atom->nbonds);
  }
  if (nall != atom->natoms)
    error->all(FLERR, fmt::format("Replicate assigned {} atoms, expected {}", nall, atom->natoms));
  atom->tag_check();
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  if (atom->molecular == Atom::MOLECULAR) {
    Special special(lmp);
    special.build();
  }
}
