// SPDX-License-Identifier: GPL-2.0-only
// Accuracy and cost of fix fiber/joint.
// 1. Orbit period of one 5-segment straight fiber, r_p = 75, S_eff = 0.05,
//    from a 3D start, for each scheme and hinge treatment across time steps,
//    against the closed form of MODEL.md 3.4 (the rigid-chain value; at
//    S_eff = 0.05 the fiber bends by < 1e-4 rad, V21), with the wall time per
//    strain unit of that fiber.
// 2. Cost per segment-step of 200 such fibers (no contacts) against stock
//    fix nve/sphere on as many atoms, in the same run.
// Usage: bench_joint [quick]
#include "bench_common.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "domain.h"
#include "fiber_data.h"
#include "fiber_quaternion.h"
#include "fiber_register.h"
#include "fiber_resistance.h"
#include "input.h"
#include "lammps.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mpi.h>
#include <random>
#include <string>

using namespace LAMMPS_NS;
using FiberBench::Instance;
using FiberBench::now;
using FiberBench::time_steps;

namespace {
const double PI = 3.14159265358979323846;

void fiber_setup(Instance &L, const std::string &data, const char *scheme, const char *hinges, double dt)
{
  L.cmd("units lj");
  L.cmd("atom_style fiberseg");
  L.cmd("bond_style zero");
  L.cmd("read_data " + data);
  L.cmd("bond_coeff *");
  L.cmd("comm_modify cutoff 11");    // ghost images for the end-to-end axis of the measurement
  L.cmd("timestep " + std::to_string(dt));
  L.cmd("fix flow all deform 1 xz erate 1.0 remap v");
  L.cmd(std::string("fix move all fiber/inertialess eta0 1.0 scheme ") + scheme);
  L.cmd(std::string("fix joint all fiber/joint seff 0.05 hinges ") + hinges);
}

// end-to-end axis (closest image of segment 5 to segment 1)
Eigen::Vector3d axis(Instance &L)
{
  double **x = L.lmp->atom->x;
  const int i = L.local(1), j = L.lmp->domain->closest_image(i, L.local(5));
  return (Eigen::Vector3d(x[j]) - Eigen::Vector3d(x[i])).normalized();
}

// period from three zero crossings of the axis' x component (start near the
// gradient axis so that the first crossing comes early); also wall s/strain
double period(const std::string &data, const char *scheme, const char *hinges, double dt, double T, double &wall,
              double reff, double &drift)
{
  auto C = [reff](const Eigen::Vector3d &p) { return std::sqrt(p[0] * p[0] + reff * reff * p[2] * p[2]) / std::fabs(p[1]); };
  drift = 0.0;
  Instance L;
  fiber_setup(L, data, scheme, hinges, dt);
  const int chunk = std::max(1, static_cast<int>(0.05 / dt));
  std::vector<double> cross;
  L.cmd("run " + std::to_string(chunk));
  double t = chunk * dt;
  Eigen::Vector3d prev = axis(L);
  const double c0 = C(prev);
  const double t0 = now();
  while (cross.size() < 3 && t < 1.3 * T) {
    L.cmd("run " + std::to_string(chunk) + " pre no post no");
    t += chunk * dt;
    const Eigen::Vector3d p = axis(L);
    drift = std::max(drift, std::fabs(C(p) / c0 - 1));
    if ((prev[0] < 0) != (p[0] < 0)) cross.push_back(t - chunk * dt * p[0] / (p[0] - prev[0]));
    prev = p;
  }
  wall = (now() - t0) / (t - chunk * dt);
  return cross.size() == 3 ? cross[2] - cross[0] : -1.0;
}

}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  const bool quick = argc > 1 && std::strcmp(argv[1], "quick") == 0;
  const double rp = 75, re = 0.7 * rp / 5;
  const auto s = FiberNumerics::spheroid_resistance(re);
  const double reff = std::sqrt(re * re + 6.0 * (re * re + 1) * s.YA / s.YC), T = 2 * PI * (reff + 1 / reff);

  const std::string one = "/tmp/bench_fiber1.data";
  FiberTest::write_fibers(one, 60.0,
                          {{5, 1.0, 5.0 / rp, 0.0, 0.0,
                            Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(-0.15, 0.4, 0.9).normalized()),
                            {30, 30, 30}}});
  std::printf("# one fiber, N_seg 5, r_p 75, S_eff 0.05: period vs closed form T gdot = %.4f\n", T);
  std::printf("%-20s %-9s %9s %12s %12s %12s %16s\n", "scheme", "hinges", "dt*gdot", "T_sim", "rel.error", "C change",
              "wall s/strain");
  struct Row {
    const char *scheme, *hinges;
    double dt;
  };
  // heun: the predictor refines the step's first factorisation (default) or
  // solves again ("predictor solve")
  std::vector<Row> rows = {{"euler", "implicit", 0.04}, {"euler", "implicit", 0.02}, {"euler", "implicit", 0.01},
                           {"euler", "implicit", 0.005}, {"heun", "implicit", 0.04},  {"heun", "implicit", 0.02},
                           {"heun", "implicit", 0.01},   {"heun predictor solve", "implicit", 0.04},
                           {"heun predictor solve", "implicit", 0.02}, {"heun predictor solve", "implicit", 0.01},
                           {"euler", "explicit", 4e-4}, {"ab2", "explicit", 2e-4}};
  if (quick) rows = {{"euler", "implicit", 0.02}, {"heun", "implicit", 0.02}};
  for (const Row &r : rows) {
    double wall, drift;
    const double Tm = period(one, r.scheme, r.hinges, r.dt, T, wall, reff, drift);
    std::printf("%-20s %-9s %9.4g %12.4f %12.3e %12.3e %16.4e\n", r.scheme, r.hinges, r.dt, Tm, Tm / T - 1, drift, wall);
  }

  // 200 fibers on a lattice (no contacts), random orientations
  std::vector<FiberTest::FiberSpec> many;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  const double box = 6 * 12.0;
  for (int k = 0; k < 200; k++) {
    const Eigen::Vector3d c(6 + 12 * (k % 6), 6 + 12 * ((k / 6) % 6), 6 + 12 * (k / 36));
    const Eigen::Vector3d p = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    many.push_back({5, 1.0, 5.0 / rp, 0.1, 0.0, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p), c});
  }
  FiberTest::write_fibers("/tmp/bench_fiber200.data", box, many);
  {
    std::ofstream out("/tmp/bench_sph1000.data");
    out << "spheres\n\n1000 atoms\n1 atom types\n\n0 " << box << " xlo xhi\n0 " << box << " ylo yhi\n0 " << box
        << " zlo zhi\n0 0 0 xy xz yz\n\nAtoms # sphere\n\n";
    std::uniform_real_distribution<double> u(0, box);
    for (int k = 1; k <= 1000; k++) out << k << " 1 0.1 1.0 " << u(rng) << ' ' << u(rng) << ' ' << u(rng) << '\n';
  }
  const std::string base = "units lj\natom_style fiberseg\nbond_style zero\nread_data /tmp/bench_fiber200.data\n"
                           "bond_coeff *\ncomm_modify cutoff 11\nneighbor 0.3 bin\nneigh_modify every 20 delay 0 check yes\n"
                           "timestep 0.01\nfix flow all deform 1 xz erate 1.0 remap v\n";
  const int steps = quick ? 500 : 3000;
  double best[4] = {1e30, 1e30, 1e30, 1e30};
  double heun = 1e30;
  for (int rep = 0; rep < 3; rep++) {
    heun = std::min(heun, time_steps(base + "fix move all fiber/inertialess eta0 1.0 scheme heun\n"
                                            "fix joint all fiber/joint seff 0.05 hinges implicit\n", steps));
    best[0] = std::min(best[0], time_steps(base + "fix move all fiber/inertialess eta0 1.0 scheme euler\n"
                                                  "fix joint all fiber/joint seff 0.05 hinges implicit\n", steps));
    best[1] = std::min(best[1], time_steps(base + "fix move all fiber/inertialess eta0 1.0 scheme euler\n"
                                                  "fix joint all fiber/joint seff 0.05 hinges explicit\n", steps));
    best[2] = std::min(best[2], time_steps(base + "fix move all fiber/inertialess eta0 1.0 scheme euler\n", steps));
    best[3] = std::min(best[3], time_steps("units lj\natom_style sphere\nread_data /tmp/bench_sph1000.data\n"
                                           "comm_modify cutoff 11\nneighbor 0.3 bin\nneigh_modify every 20 delay 0 check yes\n"
                                           "timestep 0.01\nfix flow all deform 1 xz erate 1.0 remap v\n"
                                           "fix move all nve/sphere\n", steps));
  }
  const double per = 1e9 / (1000.0 * steps);
  std::printf("\n# 200 fibers x 5 segments (1000 atoms), %d steps, whole loop, best of 3\n", steps);
  std::printf("joints, implicit, heun  : %8.1f ns/segment-step (%.1f x nve/sphere)\n", heun * per, heun / best[3]);
  std::printf("joints, implicit hinges : %8.1f ns/segment-step (%.1f x nve/sphere)\n", best[0] * per, best[0] / best[3]);
  std::printf("joints, explicit hinges : %8.1f ns/segment-step (%.1f x nve/sphere)\n", best[1] * per, best[1] / best[3]);
  std::printf("no joints (free segs)   : %8.1f ns/segment-step (%.1f x nve/sphere)\n", best[2] * per, best[2] / best[3]);
  std::printf("nve/sphere, 1000 atoms  : %8.1f ns/atom-step\n", best[3] * per);
  std::printf("joint share of the implicit step: %.0f %%\n", 100.0 * (best[0] - best[2]) / best[0]);
  MPI_Finalize();
  return 0;
}
