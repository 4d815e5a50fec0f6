// SPDX-License-Identifier: GPL-2.0-only
// Cost of frictional flocs: helices (N_seg 5, r_p 75, theta_eq 0.8, phi_eq
// 0.7, nL^3 20, zeta 2 = 160 fibers, S_eff 0.05, mu_s 20; pair
// fiber/friction scaled 900 20 20, normal implicit; heun, implicit hinges,
// dt gdot = 0.004) flocculate within ~10 strain units.
//   1. the floc's growth: per block of 250 steps from the start, the mean
//      size of the largest cluster, sticking contacts, active-set passes per
//      solve, and the wall time per step of the clusters (gather, solve,
//      scatter) and of the whole step: the cost against the cluster size;
//   2. the floc after strain 10: 1000 steps, the same figures.
// Run under mpirun for the cost on several ranks (the ranks are printed).
// Needs the Python builder (python3 -m lammps_fiber.build).
// Usage: bench_floc [quick]
#include "bench_common.h"
#include "fix.h"
#include "fix_fiber_inertialess.h"
#include "modify.h"
#include "update.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using FiberBench::Instance;
using FiberBench::now;

namespace {
const double DT = 0.004;

std::string helix_data()
{
  const std::string path = "/tmp/bench_floc_helix.data";
  const std::string cmd = std::string("PYTHONPATH=") + FIBER_PYTHON_DIR +
      " /usr/bin/python3 -m lammps_fiber.build fibers --nseg 5 --rp 75 --nl3 20 --zeta 2 --theta 0.8 --phi 0.7 "
      "--seed 1 -o " + path + " > /dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "bench_floc: the Python builder failed\n");
    std::exit(1);
  }
  return path;
}

std::string scene(const std::string &data)
{
  return "units lj\natom_style fiberseg\nbond_style zero\nread_data " + data +
      "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction normal implicit\n"
      "pair_coeff * * scaled 900 20 20\ntimestep " + std::to_string(DT) +
      "\nfix flow all deform 1 xz erate 1.0 remap v flip yes\n"
      "fix move all fiber/inertialess eta0 1.0\nfix joint all fiber/joint seff 0.05\n"
      "thermo 0\n";
}

struct Block {
  double strain, largest, sticking, passes, clusters, cluster_ms, step_ms;
};

// 'steps' steps; the solve's figures averaged over every step (fix ave/time)
Block run_block(Instance &L, int steps)
{
  L.cmd("fix stats all ave/time 1 " + std::to_string(steps) + " " + std::to_string(steps) +
        " f_move[10] f_move[5] f_move[7] f_move[9]");
  auto *move = static_cast<FixFiberInertialess *>(L.lmp->modify->fix[L.lmp->modify->find_fix("move")]);
  const double t0 = now();
  L.cmd("run " + std::to_string(steps) + " post no");
  const double t = now() - t0;
  Fix *stats = L.lmp->modify->fix[L.lmp->modify->find_fix("stats")];
  Block b;
  b.strain = L.lmp->update->ntimestep * DT;
  b.largest = stats->compute_vector(0);
  b.sticking = stats->compute_vector(1);
  b.passes = stats->compute_vector(2);
  b.clusters = stats->compute_vector(3);
  double w = move->solve_times()[1], wmax = 0.0;
  MPI_Allreduce(&w, &wmax, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  b.cluster_ms = 1e3 * wmax / steps;
  b.step_ms = 1e3 * t / steps;
  L.cmd("unfix stats");
  return b;
}

void print(const Block &b)
{
  std::printf("| %.1f | %.0f | %.0f | %.2f | %.1f | %.2f | %.2f |\n", b.strain, b.largest, b.sticking, b.passes,
              b.clusters, b.cluster_ms, b.step_ms);
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int me, nprocs;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  const bool quick = argc > 1 && std::strcmp(argv[1], "quick") == 0;
  const int block = quick ? 50 : 250, growth = quick ? 100 : 2500, floc = quick ? 100 : 1000;
  if (me == 0) helix_data();
  MPI_Barrier(MPI_COMM_WORLD);
  {
    Instance L;
    L.cmds(scene("/tmp/bench_floc_helix.data"));
    const char *head = "| strain (block end) | largest cluster (segments) | sticking contacts | passes per solve | "
                       "clusters | clusters ms/step | step ms/step |\n|---|---|---|---|---|---|---|\n";
    if (me == 0)
      std::printf("# 1. helix floc forming (160 fibers x 5 segments, dt gdot %g, %d rank(s)): means over blocks of "
                  "%d steps\n%s", DT, nprocs, block, head);
    for (int s = 0; s < growth; s += block) {
      const Block b = run_block(L, block);
      if (me == 0) print(b);
    }
    Block b = {0, 0, 0, 0, 0, 0, 0};
    for (int s = 0; s < floc; s += block) {    // the mean of blocks (fix ave/time outputs on multiples of its Nfreq)
      const Block k = run_block(L, block);
      const double w = static_cast<double>(block) / floc;
      b = {k.strain, b.largest + w * k.largest, b.sticking + w * k.sticking, b.passes + w * k.passes,
           b.clusters + w * k.clusters, b.cluster_ms + w * k.cluster_ms, b.step_ms + w * k.step_ms};
    }
    if (me == 0) {
      std::printf("\n# 2. the floc after strain %.0f: %d steps\n%s", growth * DT, floc, head);
      print(b);
      std::printf("strain 1500 at this cost: %.1f min\n", 1500.0 / DT * b.step_ms * 1e-3 / 60.0);
    }
  }
  MPI_Finalize();
  return 0;
}
