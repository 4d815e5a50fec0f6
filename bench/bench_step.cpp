// SPDX-License-Identifier: GPL-2.0-only
// Cost of one time step of the paper's base scene (N_seg 5, r_p 75, nL^3 20,
// theta_eq 0.1, S_eff 0.05; pair fiber/friction scaled 900 20 [20], normal
// implicit; heun with implicit hinges; dt gdot = 0.004; the defaults of
// every style: no neighbor or comm settings) against stock LAMMPS on the
// same number of bodies: gran/hooke/history + nve/sphere, diameter 1,
// volume fraction 0.39 (about as many neighbours per atom as a segment has),
// under the same shear, in the same run.
//   1. zeta 2 (160 fibers): with friction (mu_s 20) and without (mu_s 0),
//      best of 3 interleaved repeats, the parts of the step, neighbor-list
//      builds per step, ghosts and neighbours per atom, wall time per strain;
//   2. zeta 2, 3, 4 with friction: cost per segment-step (linear in N?).
// Run under mpirun for the cost on several ranks (the ranks are printed).
// Needs the Python builder (python3 -m lammps_fiber.build).
// Usage: bench_step [quick] [implicit_rate R]
#include "bench_common.h"
#include "comm.h"
#include "fix_fiber_inertialess.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "timer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using FiberBench::Instance;
using FiberBench::now;

namespace {
const double DT = 0.004;

std::string fiber_data(int zeta)
{
  const std::string path = "/tmp/bench_step_zeta" + std::to_string(zeta) + ".data";
  const std::string cmd = std::string("PYTHONPATH=") + FIBER_PYTHON_DIR +
      " /usr/bin/python3 -m lammps_fiber.build fibers --nseg 5 --rp 75 --nl3 20 --zeta " + std::to_string(zeta) +
      " --theta 0.1 --phi 0 --seed 1 -o " + path + " > /dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "bench_step: the Python builder failed\n");
    std::exit(1);
  }
  return path;
}

std::string pair_options;    // extra pair_style keywords (argument "implicit_rate R")

std::string fiber_scene(const std::string &data, const std::string &coeff)
{
  return "units lj\natom_style fiberseg\nbond_style zero\nread_data " + data +
      "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction normal implicit" + pair_options +
      "\n" + coeff +
      "\ntimestep " + std::to_string(DT) +
      "\nfix flow all deform 1 xz erate 1.0 remap v flip yes\n"
      "fix move all fiber/inertialess eta0 1.0\nfix joint all fiber/joint seff 0.05\n"
      "thermo 0\n";
}

// n spheres of diameter 1 at volume fraction 0.39, random, in a cube
std::string granular_data(int n)
{
  const std::string path = "/tmp/bench_step_gran" + std::to_string(n) + ".data";
  const double L = std::cbrt(n * M_PI / 6.0 / 0.39);
  std::ofstream out(path);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, L);
  out << "granular reference\n\n" << n << " atoms\n1 atom types\n\n0 " << L << " xlo xhi\n0 " << L << " ylo yhi\n0 "
      << L << " zlo zhi\n0 0 0 xy xz yz\n\nAtoms # sphere\n\n";
  for (int k = 1; k <= n; k++) out << k << " 1 1.0 1.0 " << u(rng) << ' ' << u(rng) << ' ' << u(rng) << '\n';
  return path;
}

std::string granular_scene(const std::string &data)
{
  return "units lj\natom_style sphere\nread_data " + data +
      "\ncomm_modify vel yes\npair_style gran/hooke/history 2000.0 NULL 50.0 NULL 0.5 1\npair_coeff * *\n"
      "neighbor 0.3 bin\nneigh_modify every 1 delay 0 check yes\ntimestep 0.001\n"
      "fix flow all deform 1 xz erate 1.0 remap v\nfix move all nve/sphere\nthermo 0\n";
}

struct Cost {
  double total = 1e300, solves = 0, clusters = 0, rest = 0, pair = 0, neigh = 0, comm = 0;
  double builds = 0, ghosts = 0;
  int natoms = 0;
};

// time 'steps' steps after the warm-up; keep the fastest repeat. The fiber
// scenes start from random, overlapping fibers: for the first ~10 strain
// units contacts are many and strong and the step costs up to 1.5x the
// steady state of the rest of a run (which is what a study pays), so the
// warm-up is 2500 steps (strain 10)
int warmup = 2500;
void measure(const std::string &setup, int steps, bool fibers, Cost &best)
{
  Instance L;
  L.cmds(setup + "run " + std::to_string(warmup) + "\n");
  const double t0 = now();
  L.cmd("run " + std::to_string(steps));
  const double t = now() - t0;
  if (t >= best.total) return;
  Cost c;
  c.total = t;
  c.natoms = static_cast<int>(L.lmp->atom->natoms);
  c.pair = L.lmp->timer->get_wall(Timer::PAIR);
  c.neigh = L.lmp->timer->get_wall(Timer::NEIGH);
  c.comm = L.lmp->timer->get_wall(Timer::COMM);
  if (fibers) {
    auto *move = static_cast<FixFiberInertialess *>(L.lmp->modify->fix[L.lmp->modify->find_fix("move")]);
    const double *w = move->solve_times();
    c.solves = w[0];
    c.clusters = w[1];
    c.rest = L.lmp->timer->get_wall(Timer::MODIFY) - w[0] - w[1];
  } else {
    c.rest = L.lmp->timer->get_wall(Timer::MODIFY);
  }
  // Neighbor::init at the run's start zeroes the count; the setup's build is
  // not one of the steps'
  c.builds = static_cast<double>(L.lmp->neighbor->ncalls - 1) / steps;
  c.ghosts = static_cast<double>(L.lmp->atom->nghost) / std::max(1, L.lmp->atom->nlocal);    // rank 0
  best = c;
}

void print_parts(const char *name, const Cost &c, int steps)
{
  const double per = 1e9 / (static_cast<double>(c.natoms) * steps);
  std::printf("| %s | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.3f | %.2f |\n", name, c.total * per,
              c.solves * per, c.clusters * per, c.rest * per, c.pair * per, c.neigh * per, c.comm * per, c.builds,
              c.ghosts);
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int me, nprocs;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  bool quick = false;
  for (int a = 1; a < argc; a++) {
    if (std::strcmp(argv[a], "quick") == 0) quick = true;
    if (std::strcmp(argv[a], "implicit_rate") == 0 && a + 1 < argc) pair_options = std::string(" implicit_rate ") + argv[++a];
  }
  const int steps = quick ? 200 : 1000, repeats = quick ? 1 : 3;
  if (quick) warmup = 10;
  std::string d2;
  if (me == 0) d2 = fiber_data(2);
  MPI_Barrier(MPI_COMM_WORLD);
  d2 = "/tmp/bench_step_zeta2.data";
  const std::string g800 = me == 0 ? granular_data(800) : "/tmp/bench_step_gran800.data";
  MPI_Barrier(MPI_COMM_WORLD);

  // 1. zeta 2, interleaved repeats
  Cost fr, nf, gr;
  for (int r = 0; r < repeats; r++) {
    measure(fiber_scene(d2, "pair_coeff * * scaled 900 20 20"), steps, true, fr);
    measure(fiber_scene(d2, "pair_coeff * * scaled 900 20"), steps, true, nf);
    measure(granular_scene(g800), steps, false, gr);
  }
  if (me == 0) {
    std::printf("# 1. base scene, 160 fibers x 5 segments, %d steps at dt gdot = %g after %d steps of warm-up, %d "
                "rank(s), best of %d%s\n", steps, DT, warmup, nprocs, repeats, pair_options.c_str());
    std::printf("| scene | total ns/body-step | fiber solves | gather, clusters, scatter | rest of the fix | pair | "
                "neighbor lists | comm | builds/step | ghosts/atom |\n|---|---|---|---|---|---|---|---|---|---|\n");
    print_parts("fibers, mu_s 20", fr, steps);
    print_parts("fibers, mu_s 0", nf, steps);
    print_parts("gran/hooke/history, 800 spheres", gr, steps);
    std::printf("ratios in this run: with friction / granular %.2f, without friction / granular %.2f\n",
                fr.total / gr.total, nf.total / gr.total);
    std::printf("wall time per strain unit (dt gdot = %g): %.3f s with friction, %.3f s without; strain 1500: "
                "%.1f min\n\n", DT, fr.total / (steps * DT), nf.total / (steps * DT), 1500 * fr.total / (steps * DT) / 60);
  }

  // 2. the cost against the number of bodies
  if (me == 0)
    std::printf("# 2. with friction against the cell size (nL^3 20): ns per segment-step\n"
                "| zeta | fibers | segments | ns/segment-step | builds/step | ghosts/atom | granular ns/atom-step | ratio |\n"
                "|---|---|---|---|---|---|---|---|\n");
  for (const int zeta : {2, 3, 4}) {
    if (quick && zeta > 2) break;
    std::string d;
    if (me == 0) d = fiber_data(zeta);
    MPI_Barrier(MPI_COMM_WORLD);
    d = "/tmp/bench_step_zeta" + std::to_string(zeta) + ".data";
    const int nseg = 20 * zeta * zeta * zeta * 5;
    std::string g;
    if (me == 0) g = granular_data(nseg);
    MPI_Barrier(MPI_COMM_WORLD);
    g = "/tmp/bench_step_gran" + std::to_string(nseg) + ".data";
    Cost c, cg;
    const int n = std::max(quick ? 100 : 400, steps * 800 / nseg);
    for (int r = 0; r < repeats; r++) {
      measure(fiber_scene(d, "pair_coeff * * scaled 900 20 20"), n, true, c);
      measure(granular_scene(g), n, false, cg);
    }
    if (me == 0)
      std::printf("| %d | %d | %d | %.0f | %.3f | %.2f | %.0f | %.2f |\n", zeta, nseg / 5, nseg,
                  1e9 * c.total / (static_cast<double>(nseg) * n), c.builds, c.ghosts,
                  1e9 * cg.total / (static_cast<double>(nseg) * n), c.total / cg.total);
  }
  MPI_Finalize();
  return 0;
}
