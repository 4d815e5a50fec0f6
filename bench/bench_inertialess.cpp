// SPDX-License-Identifier: GPL-2.0-only
// Accuracy and cost of fix fiber/inertialess.
// 1. Jeffery orbit of an isolated segment (r_e = 10.5): period error against
//    T gdot = 2 pi (r_e + 1/r_e) for each scheme and time step, and the wall
//    time per strain unit of 1000 such segments.
// 2. Cost per segment-step on 10^4 segments next to stock fix nve/sphere on
//    10^4 atoms, measured in the same run (ratio printed).
// Usage: bench_inertialess [quick]
#include "bench_common.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "fiber_quaternion.h"
#include "fiber_register.h"
#include "input.h"
#include "lammps.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <fstream>
#include <mpi.h>
#include <random>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using FiberBench::Instance;
using FiberBench::time_steps;

namespace {
const double PI = 3.14159265358979323846;

// n segments (or spheres) at random positions and orientations in a cube
void write_data(const std::string &path, int n, double box, double radius, bool fiber)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, box);
  std::normal_distribution<double> g(0.0, 1.0);
  std::ofstream out(path);
  out.precision(17);
  out << "bench\n\n" << n << " atoms\n1 atom types\n\n0 " << box << " xlo xhi\n0 " << box
      << " ylo yhi\n0 " << box << " zlo zhi\n0 0 0 xy xz yz\n\nAtoms # " << (fiber ? "fiberseg" : "sphere")
      << "\n\n";
  for (int k = 1; k <= n; k++) {
    double p[3] = {g(rng), g(rng), g(rng)};
    const double nn = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double &c : p) c /= nn;
    const double c = std::sqrt(0.5 * (1 + p[2]));
    if (fiber)
      out << k << ' ' << k << " 1 " << radius << " 1.0 " << c << ' ' << -p[1] / (2 * c) << ' ' << p[0] / (2 * c)
          << " 0 " << u(rng) << ' ' << u(rng) << ' ' << u(rng) << '\n';
    else
      out << k << " 1 " << 2 * radius << " 1.0 " << u(rng) << ' ' << u(rng) << ' ' << u(rng) << '\n';
  }
}

// period from p_x zero crossings; drift = max relative change of the orbit
// constant C = sqrt(p_x^2 + r^2 p_z^2)/|p_y| (first-order errors show there)
double jeffery_period(const char *scheme, double dt, double re, const std::string &data, double &drift)
{
  Instance L;
  L.cmd("units lj");
  L.cmd("atom_style fiberseg");
  L.cmd("read_data " + data);
  L.cmd("timestep " + std::to_string(dt));
  L.cmd("fix flow all deform 1 xz erate 1.0 remap v");
  L.cmd(std::string("fix move all fiber/inertialess eta0 1.0 scheme ") + scheme);
  const double T = 2 * PI * (re + 1 / re);
  const int steps = static_cast<int>(2.3 * T / dt);
  double **quat = AtomVecFiberSeg::quat_of(L.lmp->atom);
  auto C = [re](const Eigen::Vector3d &p) { return std::sqrt(p[0] * p[0] + re * re * p[2] * p[2]) / std::fabs(p[1]); };
  const double c0 = C(FiberNumerics::quat_axis(quat[0]));
  drift = 0.0;
  double prev = FiberNumerics::quat_axis(quat[0])[0], t = 0, first = -1, last = -1;
  int nc = 0;
  L.cmd("run 1");
  t += dt;
  for (int s = 1; s < steps; s++) {
    L.cmd("run 1 pre no post no");
    t += dt;
    const Eigen::Vector3d p = FiberNumerics::quat_axis(AtomVecFiberSeg::quat_of(L.lmp->atom)[0]);
    drift = std::max(drift, std::fabs(C(p) / c0 - 1.0));
    const double px = p[0];
    if ((prev < 0) != (px < 0)) {
      const double tc = t - dt * px / (px - prev);
      if (first < 0) first = tc;
      last = tc;
      nc++;
    }
    prev = px;
  }
  return nc >= 3 ? 2 * (last - first) / (nc - 1) : -1;
}

}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  const bool quick = argc > 1 && std::strcmp(argv[1], "quick") == 0;
  const std::string dir = "/tmp";
  const double re = 10.5, T = 2 * PI * (re + 1 / re);

  // one tilted segment; 1000 for the timing (b = 0.7 l / r_e)
  {
    std::ofstream out(dir + "/bench_one.data");
    out << "one\n\n1 atoms\n1 atom types\n\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n0 0 0 xy xz yz\n\n"
           "Atoms # fiberseg\n\n1 1 1 "
        << 0.7 / re << " 1.0 0.8660254037844387 0.35355339059327373 0.35355339059327373 0 5 5 5\n";
  }
  write_data(dir + "/bench_1000.data", 1000, 40.0, 0.7 / re, true);

  std::printf("# Jeffery orbit, r_e = %.1f (T gdot = %.6f): accuracy vs cost\n", re, T);
  std::printf("%-6s %8s %14s %12s %12s %22s\n", "scheme", "dt*gdot", "T_sim", "period err", "C drift",
              "wall s/strain/1e3 seg");
  const std::vector<double> dts = quick ? std::vector<double>{0.04, 0.02} : std::vector<double>{0.04, 0.02, 0.01, 0.005};
  for (const char *scheme : {"euler", "ab2"}) {
    for (double dt : dts) {
      double drift;
      const double Tm = jeffery_period(scheme, dt, re, dir + "/bench_one.data", drift);
      const int steps = static_cast<int>(std::lround(10.0 / dt));    // 10 strain units
      const double wall = time_steps("units lj\natom_style fiberseg\nread_data " + dir +
                                       "/bench_1000.data\ntimestep " + std::to_string(dt) +
                                       "\nfix flow all deform 1 xz erate 1.0 remap v\n"
                                       "fix move all fiber/inertialess eta0 1.0 scheme " + scheme + "\n",
                                   steps);
      std::printf("%-6s %8.4f %14.6f %12.3e %12.3e %22.4e\n", scheme, dt, Tm, Tm / T - 1, drift, wall / 10.0);
    }
  }

  // cost per segment-step, 10^4 segments vs fix nve/sphere on 10^4 atoms
  const int n = 10000, steps = quick ? 200 : 1000;
  write_data(dir + "/bench_seg.data", n, 60.0, 0.05, true);
  write_data(dir + "/bench_sph.data", n, 60.0, 0.05, false);
  const std::string common = "units lj\nneighbor 0.3 bin\nneigh_modify every 20 delay 0 check yes\ntimestep 0.001\n";
  double best[3] = {1e30, 1e30, 1e30};
  for (int rep = 0; rep < 3; rep++) {    // interleaved repeats, best of 3 (shared machine)
    best[0] = std::min(best[0], time_steps(common + "atom_style fiberseg\nread_data " + dir +
                                             "/bench_seg.data\nfix flow all deform 1 xz erate 1.0 remap v\n"
                                             "fix move all fiber/inertialess eta0 1.0 scheme ab2\n", steps));
    best[1] = std::min(best[1], time_steps(common + "atom_style fiberseg\nread_data " + dir +
                                             "/bench_seg.data\nfix flow all deform 1 xz erate 1.0 remap v\n"
                                             "fix move all fiber/inertialess eta0 1.0 scheme euler\n", steps));
    best[2] = std::min(best[2], time_steps(common + "atom_style sphere\nread_data " + dir +
                                             "/bench_sph.data\nfix flow all deform 1 xz erate 1.0 remap v\n"
                                             "fix move all nve/sphere\n", steps));
  }
  const double per = 1e9 / (double(n) * steps);
  std::printf("\n# cost per segment-step, %d segments, %d steps, whole time-step loop (best of 3)\n", n, steps);
  std::printf("fiber/inertialess ab2   : %8.1f ns  (%.2f x nve/sphere)\n", best[0] * per, best[0] / best[2]);
  std::printf("fiber/inertialess euler : %8.1f ns  (%.2f x nve/sphere)\n", best[1] * per, best[1] / best[2]);
  std::printf("nve/sphere (stock)      : %8.1f ns\n", best[2] * per);
  MPI_Finalize();
  return 0;
}
