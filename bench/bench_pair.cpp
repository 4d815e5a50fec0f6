// SPDX-License-Identifier: GPL-2.0-only
// Cost of contacts: the paper's base scene without friction (N_seg 5, r_p 75,
// nL^3 20, zeta 2, theta_eq 0.1, S_eff 0.05, 160 fibers = 800 segments,
// pair fiber/friction scaled 900 20) with the LAMMPS timer breakdown, and
// stock pair gran/hooke/history on 800 spheres of the same number density of
// neighbours, in the same run. Needs the Python builder (python3 -m
// lammps_fiber.build) to write the suspension.
// Usage: bench_pair [quick]
#include "bench_common.h"
#include "fiber_register.h"
#include "input.h"
#include "lammps.h"
#include "timer.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mpi.h>
#include <string>

using namespace LAMMPS_NS;
using FiberBench::Instance;
using FiberBench::now;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  const bool quick = argc > 1 && std::strcmp(argv[1], "quick") == 0;
  const int steps = quick ? 200 : 2000;
  const std::string data = "/tmp/bench_base.data";
  const std::string cmd = std::string("PYTHONPATH=") + FIBER_PYTHON_DIR +
      " /usr/bin/python3 -m lammps_fiber.build fibers --nseg 5 --rp 75 --nl3 20 --zeta 2 --theta 0.1 "
      "--phi 0 --seed 1 -o " + data + " > /dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "bench_pair: the Python builder failed\n");
    return 1;
  }
  const std::string fibers = "units lj\natom_style fiberseg\nbond_style zero\nread_data " + data +
      "\nbond_coeff *\ncomm_modify cutoff 11\nspecial_bonds lj 0.0 1.0 1.0\n"
      "pair_style fiber/friction\npair_coeff * * scaled 900 20\nneighbor 0.3 bin\n"
      "neigh_modify every 1 delay 0 check yes\ntimestep 0.001\n"
      "fix flow all deform 1 xz erate 1.0 remap v\n"
      "fix move all fiber/inertialess eta0 1.0 scheme heun\nfix joint all fiber/joint seff 0.05\n"
      "compute P all pair fiber/friction\nthermo_style custom step c_P[1]\nrun 10\n";
  Instance F;
  F.cmds(fibers);
  const double t0 = now();
  F.cmds("run " + std::to_string(steps) + "\n");
  const double tf = now() - t0;
  const double pair = F.lmp->timer->get_wall(Timer::PAIR), modify = F.lmp->timer->get_wall(Timer::MODIFY);
  const double neigh = F.lmp->timer->get_wall(Timer::NEIGH), comm = F.lmp->timer->get_wall(Timer::COMM);

  const double tg = FiberBench::time_granular_spheres(steps);

  const double per = 1e9 / (800.0 * steps);
  std::printf("# base scene without friction: 160 fibers x 5 segments, %d steps (dt gdot = 1e-3)\n", steps);
  std::printf("fibers, total           : %8.1f ns/segment-step (%.1f x gran/hooke/history on 800 spheres)\n",
              tf * per, tf / tg);
  std::printf("  pair fiber/friction   : %8.1f ns\n", pair * per);
  std::printf("  fixes (integrator, joints): %8.1f ns\n", modify * per);
  std::printf("  neighbor lists        : %8.1f ns\n", neigh * per);
  std::printf("  communication         : %8.1f ns\n", comm * per);
  std::printf("gran/hooke/history + nve/sphere: %8.1f ns/atom-step\n", tg * per);
  std::printf("wall time per strain unit (fibers): %.2f s\n", tf / (steps * 1e-3));
  MPI_Finalize();
  return 0;
}
