// SPDX-License-Identifier: GPL-2.0-only
// A LAMMPS instance (library interface) with the styles of an installed
// libfiber: fiber_register_lammps, then a fiberseg system of one segment.
#include "fiber_register.h"
#include "library.h"

#include <cstdio>

int main()
{
  const char *args[] = {"consumer", "-log", "none", "-screen", "none", "-nocite"};
  void *lmp = lammps_open_no_mpi(6, const_cast<char **>(args), nullptr);
  if (fiber_register_lammps(lmp) != 0) return 1;
  const int has = lammps_has_style(lmp, "atom", "fiberseg");
  lammps_commands_string(lmp, "units lj\natom_style fiberseg\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n"
                              "create_atoms 1 single 2 2 2\nfix m all fiber/inertialess eta0 1\nrun 1\n");
  std::printf("consumer: atom style fiberseg registered %d, %g segment(s); potentials %s; executable %s\n", has,
              lammps_get_natoms(lmp), FIBER_POTENTIALS, LMP_FIBER);
  lammps_close(lmp);
  lammps_mpi_finalize();
  return has ? 0 : 1;
}
