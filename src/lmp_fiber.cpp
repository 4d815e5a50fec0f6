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

// -h: LAMMPS prints its help inside the constructor and exits there, before
// the styles can be registered, so the FIBER section follows at exit
int help_rank = -1;
void print_fiber_help()
{
  if (help_rank == 0) fiber_print_styles(stdout);
  fflush(stdout);
}

bool wants_help(int argc, char **argv)
{
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "-help") == 0) return true;
  return false;
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  const char *noauto = getenv("FIBER_NO_AUTOREGISTER");
  const bool autoregister = !noauto || strcmp(noauto, "1") != 0;
  if (autoregister && wants_help(argc, argv)) {
    MPI_Comm_rank(MPI_COMM_WORLD, &help_rank);
    atexit(print_fiber_help);
  }
  try {
    auto *lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
    (*lammps->input->command_map)["plugin"] = &plugin_creator;
    if (autoregister) fiber_register_styles(lammps);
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
