// SPDX-License-Identifier: GPL-2.0-only
// Shared pieces of the whole-run benchmarks: an in-process LAMMPS with the
// FIBER styles, a wall clock, and the timing of a block of steps.
#ifndef FIBER_BENCH_COMMON_H
#define FIBER_BENCH_COMMON_H

#include "atom.h"
#include "fiber_register.h"
#include "input.h"
#include "lammps.h"

#include <chrono>
#include <fstream>
#include <random>
#include <mpi.h>
#include <string>

namespace FiberBench {

struct Instance {
  LAMMPS_NS::LAMMPS *lmp;
  Instance()
  {
    const char *args[] = {"bench", "-log", "none", "-screen", "none", "-nocite"};
    lmp = new LAMMPS_NS::LAMMPS(6, const_cast<char **>(args), MPI_COMM_WORLD);
    LAMMPS_NS::fiber_register_styles(lmp);
  }
  ~Instance() { delete lmp; }
  Instance(const Instance &) = delete;
  Instance &operator=(const Instance &) = delete;
  void cmd(const std::string &s) { lmp->input->one(s); }
  // one command per line
  void cmds(const std::string &block)
  {
    size_t a = 0, b;
    while ((b = block.find('\n', a)) != std::string::npos) {
      cmd(block.substr(a, b - a));
      a = b + 1;
    }
  }
  int local(int tag) const { return lmp->atom->map(tag); }
};

inline double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// wall time of 'steps' steps after the set-up block and a 10-step warm-up
inline double time_steps(const std::string &setup, int steps)
{
  Instance L;
  L.cmds(setup);
  L.cmd("run 10");
  const double t0 = now();
  L.cmd("run " + std::to_string(steps) + " pre no post no");
  return now() - t0;
}

// stock reference of the contact benchmarks: 800 spheres (diameter 0.2) in
// the box of the base scene (20^3), pair gran/hooke/history + fix nve/sphere
// under the same shear; wall time of 'steps' steps after 10
inline double time_granular_spheres(int steps)
{
  {
    std::ofstream out("/tmp/bench_gran.data");
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-10, 10);
    out << "gran\n\n800 atoms\n1 atom types\n\n-10 10 xlo xhi\n-10 10 ylo yhi\n-10 10 zlo zhi\n0 0 0 xy xz yz\n\n"
           "Atoms # sphere\n\n";
    for (int k = 1; k <= 800; k++) out << k << " 1 0.2 1.0 " << u(rng) << ' ' << u(rng) << ' ' << u(rng) << '\n';
  }
  Instance G;
  G.cmds("units lj\natom_style sphere\nread_data /tmp/bench_gran.data\ncomm_modify vel yes\n"
         "pair_style gran/hooke/history 2000.0 NULL 50.0 NULL 0.5 1\npair_coeff * *\nneighbor 0.3 bin\n"
         "neigh_modify every 1 delay 0 check yes\ntimestep 0.001\nfix flow all deform 1 xz erate 1.0 remap v\n"
         "fix move all nve/sphere\nrun 10\n");
  const double g0 = now();
  G.cmds("run " + std::to_string(steps) + "\n");
  return now() - g0;
}

}    // namespace FiberBench

#endif
