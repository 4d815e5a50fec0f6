// SPDX-License-Identifier: GPL-2.0-only
// Accuracy against cost with static friction: the paper's base scene (N_seg
// 5, r_p 75, nL^3 20, zeta 2, theta_eq 0.1, S_eff 0.05, mu_s 20, 160 fibers =
// 800 segments, pair fiber/friction scaled 900 20 20 normal implicit, heun):
// eta_sp averaged over a strain window from one start, against the time step,
// the implicit-normal threshold (implicit_rate) and heun's predictor
// (refine/solve), relative to a converged reference (the smallest step),
// with the wall time of each. The cost of the step itself: bench_step.
// Needs the Python builder (python3 -m lammps_fiber.build).
// Usage: bench_friction [quick]
#include "bench_common.h"
#include "fix.h"
#include "modify.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using FiberBench::Instance;
using FiberBench::now;

namespace {
const std::string DATA = "/tmp/bench_friction.data";

std::string scene(double dt, const std::string &pair, const std::string &coeff, const std::string &move_options = "")
{
  return "units lj\natom_style fiberseg\nbond_style zero\nread_data " + DATA +
      "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\n" + pair + "\n" + coeff +
      "\ntimestep " + std::to_string(dt) +
      "\nfix flow all deform 1 xz erate 1.0 remap v flip yes\n"
      "fix move all fiber/inertialess eta0 1.0" + move_options + "\nfix joint all fiber/joint seff 0.05\n"
      "compute sig all stress/slenderbody\ncompute P all pair fiber/friction\n"
      "thermo_style custom step c_sig[7] c_P[1] f_move[5]\nthermo_modify norm no\n";
}

// eta_sp averaged over 'strain' strain units from the start, and the wall time
double eta_window(double dt, const std::string &pair, double strain, double &wall, const std::string &move = "")
{
  Instance F;
  // samples every 0.02 strain units (a multiple of every dt below): all runs
  // average eta_sp at the same instants
  const int steps = static_cast<int>(std::lround(strain / dt));
  const int every = static_cast<int>(std::lround(0.02 / dt));
  F.cmds(scene(dt, pair, "pair_coeff * * scaled 900 20 20", move) + "fix av all ave/time " + std::to_string(every) +
         " " + std::to_string(steps / every) + " " + std::to_string(steps) + " c_sig[7]\n");
  const double t0 = now();
  F.cmds("run " + std::to_string(steps) + "\n");
  wall = now() - t0;
  return F.lmp->modify->fix[F.lmp->modify->find_fix("av")]->compute_scalar();
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  const bool quick = argc > 1 && std::strcmp(argv[1], "quick") == 0;
  const std::string build = std::string("PYTHONPATH=") + FIBER_PYTHON_DIR +
      " /usr/bin/python3 -m lammps_fiber.build fibers --nseg 5 --rp 75 --nl3 20 --zeta 2 --theta 0.1 "
      "--phi 0 --seed 1 -o " + DATA + " > /dev/null";
  if (std::system(build.c_str()) != 0) {
    std::fprintf(stderr, "bench_friction: the Python builder failed\n");
    return 1;
  }
  const std::string implicit = "pair_style fiber/friction normal implicit";

  // accuracy against cost; the reference solves heun's predictor again
  const double strain = quick ? 0.1 : 1.0;
  const std::string solve = " predictor solve";
  double wref;
  const double ref = eta_window(quick ? 5e-4 : 2.5e-4, implicit, strain, wref, solve);
  // the reference against half its step (is it converged?)
  double whalf;
  const double half = quick ? ref : eta_window(1.25e-4, implicit, strain, whalf, solve);
  std::printf("# eta_sp averaged over strain 0..%g from one start; reference dt gdot = %g (predictor solve): eta_sp = "
              "%.6g (%.1f s); at half that step the average differs by %.2e relative\n", strain, quick ? 5e-4 : 2.5e-4,
              ref, wref, std::fabs(half - ref) / std::fabs(ref));
  std::printf("| normal | implicit_rate | predictor | dt gdot | eta_sp | rel. error | wall s |\n|---|---|---|---|---|---|---|\n");
  struct Case {
    const char *normal;
    double rate, dt;
    bool refine;
  };
  std::vector<Case> cases = {{"implicit", 0.05, 2e-2, true}, {"implicit", 0.05, 1e-2, true},
                             {"implicit", 0.05, 4e-3, true}, {"implicit", 0.05, 4e-3, false},
                             {"implicit", 0.05, 2e-3, true}, {"implicit", 0.05, 2e-3, false},
                             {"implicit", 0.05, 1e-3, true}, {"implicit", 0.05, 5e-4, true},
                             {"implicit", 0.5, 4e-3, true},  {"implicit", 1.0, 4e-3, true},
                             {"implicit", 2.0, 4e-3, true},  {"implicit", 1.0, 2e-3, true},
                             {"implicit", 1.0, 1e-2, true},  {"implicit", 0.0, 4e-3, true},
                             {"explicit", 0.0, 2e-3, true},  {"explicit", 0.0, 1e-3, true},
                             {"explicit", 0.0, 5e-4, true}};
  if (quick) cases = {{"implicit", 0.05, 2e-3, true}, {"implicit", 0.05, 1e-3, true}, {"explicit", 0.0, 1e-3, true}};
  for (const Case &c : cases) {
    const bool imp = std::strcmp(c.normal, "implicit") == 0;
    const std::string pair = std::string("pair_style fiber/friction normal ") + c.normal +
        (imp ? " implicit_rate " + std::to_string(c.rate) : "");
    double w;
    const double e = eta_window(c.dt, pair, strain, w, c.refine ? "" : solve);
    std::printf("| %s | %s | %s | %g | %.6g | %.2e | %.1f |\n", c.normal, imp ? std::to_string(c.rate).substr(0, 4).c_str() : "-",
                c.refine ? "refine" : "solve", c.dt, e, std::fabs(e - ref) / std::fabs(ref), w);
  }
  MPI_Finalize();
  return 0;
}
