/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   lmp_fiber: the LAMMPS executable with the FIBER styles registered at
   start-up and the 'plugin' command (PLUGIN/plugin.cpp of the matching
   LAMMPS source). Same command-line flags as lmp.
   Set FIBER_NO_AUTOREGISTER=1 to start without the styles (then
   'plugin load libfiber.so' or 'fiber_register' provides them).
------------------------------------------------------------------------- */

#include "fiber_register.h"

#include "input.h"
#include "lammps.h"
#include "plugin.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

namespace {
Command *plugin_creator(LAMMPS *lmp)
{
  return new Plugin(lmp);
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  try {
    auto *lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
    (*lammps->input->command_map)["plugin"] = &plugin_creator;
    const char *noauto = getenv("FIBER_NO_AUTOREGISTER");
    if (!noauto || strcmp(noauto, "1") != 0) fiber_register_styles(lammps);
    lammps->input->file();
    delete lammps;
  } catch (std::exception &e) {
    fprintf(stderr, "lmp_fiber: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
