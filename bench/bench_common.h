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
  explicit Instance(MPI_Comm comm = MPI_COMM_WORLD)
  {
    const char *args[] = {"bench", "-log", "none", "-screen", "none", "-nocite"};
    lmp = new LAMMPS_NS::LAMMPS(6, const_cast<char **>(args), comm);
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

}    // namespace FiberBench

#endif
