// SPDX-License-Identifier: GPL-2.0-only
// Cost of frictional flocs, and of friction clusters on several ranks.
//   1. helices (N_seg 5, r_p 75, theta_eq 0.8, phi_eq 0.7, nL^3 20, zeta 2 =
//      160 fibers, S_eff 0.05, mu_s 20; pair fiber/friction scaled 900 20 20,
//      normal implicit; heun, implicit hinges, dt gdot = 0.004) flocculate
//      within ~10 strain units: per block of 250 steps from the start, the
//      mean size of the largest cluster, sticking contacts, active-set
//      passes per solve, and the wall time per step of the clusters (gather,
//      solve, scatter) and of the whole step: the cost against the cluster
//      size; then the floc after strain 10 (1000 steps); then (not quick)
//      the floc grown to most of the segments, strain 10-30 with substep 2;
//   1c. a dense floc of the studies: Fig. 5 theta_eq 0.6 (U-shaped fibers,
//      nL^3 20, mu_s 20) at strain 1500, one cluster of ~780 of its 800
//      segments with ~500 sticking contacts (bench/data, written from the
//      study's restart), substep 2: the cost per step there;
//   1d. (alone: bench_floc reuse) the same dense floc solved with kept factors (fix fiber/inertialess
//      reuse_factor): per tolerance, the cost per step, the factorisations
//      and conjugate-gradient iterations, and eta_sp and the sticking
//      contacts against the direct solve over the same steps, beside the
//      direct solve from positions moved by 1e-14 (what round-off does to
//      this chaotic floc over those steps) and from each atom moved at
//      random by 1e-8 (what a small perturbation does); and the same for a
//      Fig. 6 helix floc at mu_s 20 (bench/data) with its study's options;
//   1e. (alone: bench_floc timestep) the time step of a floc, accuracy
//      against cost: the dense floc of 1c and the helix floc of part 1 at
//      strain 10, each from one state with the studies' options (substep 2
//      drift 5e-4), per dt gdot: eta_sp at the same 64 instants of strain
//      0..2.048 against dt gdot 0.00025, the sticking contacts, the
//      sub-stepped steps and the cost per strain unit, and eta_sp of the
//      first solve (the same state at every dt); and with scheme euler
//      (substep 2; drift is heun's), one velocity solve per step instead of
//      heun's two, first order; the helix floc also with mu_k = mu_s;
//   1f. (alone: bench_floc active_set) how the active set of algorithm A
//      (MODEL.md 7.5) moves from one step's first solve to the next: the
//      helix floc of part 1 at strain 10, the dense floc of 1c and the Fig. 7
//      r_p 150 network at 3e-9 (bench/data), each with its study's options:
//      per step, the contacts sliding in the solve before and how many of
//      them stick again, the sticking ones that slide, the passes per solve
//      (what a warm start from the last step's set would have to reproduce);
//   2. with more than one rank (mpirun -np N): the floc after strain 10 and
//      the paper's base scene at zeta 4 (1280 fibers, theta_eq 0.1, mu_s 20)
//      on rank 0 alone and on all N ranks, in this run: the speed-up of the
//      step and of its parts.
// Needs the Python builder (python3 -m lammps_fiber.build).
// Usage: [mpirun -np N] bench_floc [quick | reuse (part 1d alone) | timestep (part 1e alone) |
//        active_set (part 1f alone)]
#include "bench_common.h"
#include "fix.h"
#include "fix_fiber_inertialess.h"
#include "fmt/format.h"
#include "modify.h"
#include "timer.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>
#include <string>

using namespace LAMMPS_NS;
using FiberBench::Instance;
using FiberBench::now;

namespace {
const double DT = 0.004;

std::string build(const std::string &name, int zeta, double theta, double phi)
{
  const std::string path = "/tmp/bench_floc_" + name + ".data";
  const std::string cmd = std::string("PYTHONPATH=") + FIBER_PYTHON_DIR +
      " /usr/bin/python3 -m lammps_fiber.build fibers --nseg 5 --rp 75 --nl3 20 --zeta " + std::to_string(zeta) +
      " --theta " + std::to_string(theta) + " --phi " + std::to_string(phi) + " --seed 1 -o " + path + " > /dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "bench_floc: the Python builder failed\n");
    std::exit(1);
  }
  return path;
}

std::string scene(const std::string &data, const std::string &move_keywords = "")
{
  return "units lj\natom_style fiberseg\nbond_style zero\nread_data " + data +
      "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\npair_style fiber/friction normal implicit\n"
      "pair_coeff * * scaled 900 20 20\ntimestep " + std::to_string(DT) +
      "\nfix flow all deform 1 xz erate 1.0 remap v flip yes\n"
      "fix move all fiber/inertialess eta0 1.0" + move_keywords + "\nfix joint all fiber/joint seff 0.05\n"
      "thermo 0\n";
}

struct Block {
  double strain = 0, largest = 0, sticking = 0, passes = 0, clusters = 0;
  double step = 0, chains = 0, cluster = 0, pair = 0, neigh = 0, comm = 0;    // seconds per step
  void add(const Block &b, double w)
  {
    strain = b.strain;
    largest += w * b.largest, sticking += w * b.sticking, passes += w * b.passes, clusters += w * b.clusters;
    step += w * b.step, chains += w * b.chains, cluster += w * b.cluster, pair += w * b.pair, neigh += w * b.neigh;
    comm += w * b.comm;
  }
};

double max_over_ranks(double v, MPI_Comm comm)
{
  double m;
  MPI_Allreduce(&v, &m, 1, MPI_DOUBLE, MPI_MAX, comm);
  return m;
}

// 'steps' steps; the solve's figures averaged over every step (fix ave/time)
Block run_block(Instance &L, int steps, MPI_Comm comm)
{
  L.cmd("fix stats all ave/time 1 " + std::to_string(steps) + " " + std::to_string(steps) +
        " f_move[10] f_move[5] f_move[7] f_move[9]");
  auto *move = static_cast<FixFiberInertialess *>(L.lmp->modify->fix[L.lmp->modify->find_fix("move")]);
  MPI_Barrier(comm);
  const double t0 = now();
  L.cmd("run " + std::to_string(steps) + " post no");
  const double t = max_over_ranks(now() - t0, comm);
  Fix *stats = L.lmp->modify->fix[L.lmp->modify->find_fix("stats")];
  Block b;
  b.strain = L.lmp->update->ntimestep * DT;
  b.largest = stats->compute_vector(0);
  b.sticking = stats->compute_vector(1);
  b.passes = stats->compute_vector(2);
  b.clusters = stats->compute_vector(3);
  b.step = t / steps;
  b.chains = max_over_ranks(move->solve_times()[0], comm) / steps;
  b.cluster = max_over_ranks(move->solve_times()[1], comm) / steps;
  b.pair = max_over_ranks(L.lmp->timer->get_wall(Timer::PAIR), comm) / steps;
  b.neigh = max_over_ranks(L.lmp->timer->get_wall(Timer::NEIGH), comm) / steps;
  b.comm = max_over_ranks(L.lmp->timer->get_wall(Timer::COMM), comm) / steps;
  L.cmd("unfix stats");
  return b;
}

// the mean of blocks (fix ave/time outputs on multiples of its Nfreq)
Block run_blocks(Instance &L, int steps, int block, MPI_Comm comm)
{
  Block b;
  for (int s = 0; s < steps; s += block) b.add(run_block(L, block, comm), static_cast<double>(block) / steps);
  return b;
}

const char *HEAD = "| strain (block end) | largest cluster (segments) | sticking contacts | passes per solve | clusters | "
                   "clusters ms/step | step ms/step |\n|---|---|---|---|---|---|---|\n";
void print(const Block &b)
{
  std::printf("| %.1f | %.0f | %.0f | %.2f | %.1f | %.2f | %.2f |\n", b.strain, b.largest, b.sticking, b.passes,
              b.clusters, 1e3 * b.cluster, 1e3 * b.step);
}

// the variables eta (eta_sp of compute stress/slenderbody) and stick (the
// sticking contacts of fix move) that parts 1d and 1e sample
void probe_eta_and_sticking(Instance &L)
{
  L.cmd("compute s all stress/slenderbody");
  L.cmd("variable eta equal c_s[7]");
  L.cmd("variable stick equal f_move[5]");
}

// part 1d: one variant of the dense floc, 'steps' steps in chunks of 10:
// eta_sp and the sticking contacts after each chunk, the means of the step's
// last solve's factorisations and iterations, the wall time
struct ReuseRun {
  std::vector<double> eta, sticking;
  double seconds = 0, factorisations = 0, iterations = 0;
};

ReuseRun reuse_run(const std::string &data, const std::string &options, const std::string &reuse, bool moved,
                   double jitter, int steps, MPI_Comm comm)
{
  Instance L(comm);
  L.cmds(scene(std::string(FIBER_BENCH_DATA) + "/" + data, " " + options + " reuse_factor " + reuse));
  if (moved) L.cmd("displace_atoms all move 1e-14 0 0 units box");
  // each atom by its own random vector (part 1e): how far the floc's own
  // sensitivity to a small perturbation takes eta_sp over the same steps
  if (jitter > 0.0) L.cmd(fmt::format("displace_atoms all random {0} {0} {0} 4867 units box", jitter));
  probe_eta_and_sticking(L);
  L.cmd("fix solves all ave/time 1 10 10 f_move[19] f_move[20]");
  L.cmd("fix snap all ave/time 10 1 10 v_eta v_stick");
  Fix *solves = L.lmp->modify->fix[L.lmp->modify->find_fix("solves")];
  Fix *snap = L.lmp->modify->fix[L.lmp->modify->find_fix("snap")];
  ReuseRun r;
  const double t0 = now();
  // one run in pieces, fix deform's ramp that of the whole run
  const std::string piece = "run 10 start 0 stop " + std::to_string(steps);
  for (int s = 0; s < steps; s += 10) {
    L.cmd(piece + (s == 0 ? " post no" : " pre no post no"));
    r.eta.push_back(snap->compute_vector(0));
    r.sticking.push_back(snap->compute_vector(1));
    r.factorisations += solves->compute_vector(0) / (steps / 10);
    r.iterations += solves->compute_vector(1) / (steps / 10);
  }
  r.seconds = now() - t0;
  return r;
}

void reuse_table(const char *name, const std::string &data, const std::string &options, int steps, int repeats,
                 MPI_Comm comm)
{
  struct Variant {
    const char *name, *reuse;
    bool moved;
    double jitter;
  };
  const Variant variants[] = {{"no (direct)", "no", false, 0.0},
                              {"no, positions moved by 1e-14", "no", true, 0.0},
                              {"no, each atom moved at random by up to 1e-8", "no", false, 1e-8},
                              {"1e-4", "1e-4", false, 0.0},
                              {"1e-6", "1e-6", false, 0.0},
                              {"1e-8", "1e-8", false, 0.0},
                              {"1e-10", "1e-10", false, 0.0},
                              {"1e-12 (default)", "1e-12", false, 0.0},
                              {"1e-14", "1e-14", false, 0.0}};
  const int nv = sizeof(variants) / sizeof(variants[0]);
  int deflt = 0;    // the row of the default tolerance, for the ratio at the end
  while (deflt < nv && std::strcmp(variants[deflt].reuse, "1e-12") != 0) deflt++;
  std::vector<ReuseRun> best(nv);
  for (int rep = 0; rep < repeats; rep++)    // interleaved, the fastest of each kept
    for (int v = 0; v < nv; v++) {
      ReuseRun r = reuse_run(data, options, variants[v].reuse, variants[v].moved, variants[v].jitter, steps, comm);
      if (rep == 0 || r.seconds < best[v].seconds) best[v] = r;
    }
  std::printf("# 1d. %s solved on kept factors: %d steps, %s, fastest of %d interleaved runs; "
              "errors against the direct solve over the same steps (eta_sp and sticking contacts every 10 steps)\n"
              "| reuse_factor | step ms | factorisations per solve | CG iterations per solve | eta_sp at the end | "
              "rel. error of eta_sp at the end | largest rel. error of eta_sp | largest error of the sticking count |\n"
              "|---|---|---|---|---|---|---|---|\n", name, steps, options.c_str(), repeats);
  const ReuseRun &ref = best[0];
  for (int v = 0; v < nv; v++) {
    const ReuseRun &r = best[v];
    double end = 0, worst = 0, stick = 0;
    for (size_t k = 0; k < r.eta.size(); k++) {
      const double e = std::fabs(r.eta[k] - ref.eta[k]) / std::fabs(ref.eta[k]);
      worst = std::max(worst, e);
      end = e;
      stick = std::max(stick, std::fabs(r.sticking[k] - ref.sticking[k]));
    }
    std::printf("| %s | %.2f | %.3f | %.2f | %.10g | %.1e | %.1e | %.0f |\n", variants[v].name, 1e3 * r.seconds / steps,
                r.factorisations, r.iterations, r.eta.back(), end, worst, stick);
  }
  std::printf("direct over reuse_factor 1e-12: %.2fx per step\n\n", best[0].seconds / best[deflt].seconds);
}

// part 1d on the two settled flocs of the studies that iterate on kept
// factors (a growing floc's factor is cheap: it never iterates)
void reuse_tables(int steps, int repeats, MPI_Comm comm)
{
  reuse_table("the dense floc of 1c", "floc_theta0.6.data", "substep 2", steps, repeats, comm);
  reuse_table("the Fig. 6 helix floc at mu_s 20, strain 1200 of a study run (765 segments in its cluster)",
              "floc_helix_chatter.data.gz", "substep 2 drift 5e-4", steps, repeats, comm);
}

// part 1e: a floc from the data file 'data' at the time step dt (its
// positions moved at random by up to 'moved' first), strain 0..SAMPLES *
// EVERY: eta_sp and the sticking contacts at every EVERY of strain
const int SAMPLES = 64;
const double EVERY = 0.032;    // a whole number of steps at each dt below

struct StepRun {
  std::vector<double> eta, sticking;
  double eta0 = 0, sliding0 = 0;    // of the solve at the start (the same state for every dt)
  double seconds = 0, substepped = 0, steps = 0;
};

StepRun timestep_run(const std::string &data, const std::string &coeff, double dt, double moved, bool euler,
                     MPI_Comm comm)
{
  Instance L(comm);
  L.cmds(scene(data, euler ? " scheme euler substep 2" : " substep 2 drift 5e-4"));
  if (!coeff.empty()) L.cmd("pair_coeff * * " + coeff);
  L.cmd("timestep " + std::to_string(dt));
  // each atom by its own random vector (a translation of all of them alike
  // is a symmetry of the sheared periodic box, not a perturbation)
  if (moved > 0.0) L.cmd(fmt::format("displace_atoms all random {0} {0} {0} 4867 units box", moved));
  probe_eta_and_sticking(L);
  L.cmd("variable slide equal f_move[6]");
  const int every = static_cast<int>(std::lround(EVERY / dt)), steps = SAMPLES * every;
  L.cmd("fix snap all vector " + std::to_string(every) + " v_eta v_stick v_slide");
  StepRun r;
  const double t0 = now();
  L.cmd("run " + std::to_string(steps) + " post no");
  r.seconds = now() - t0;
  Fix *snap = L.lmp->modify->fix[L.lmp->modify->find_fix("snap")];
  r.eta0 = snap->compute_array(0, 0);    // row 0: the start
  r.sliding0 = snap->compute_array(0, 2);
  for (int k = 1; k <= SAMPLES; k++) {
    r.eta.push_back(snap->compute_array(k, 0));
    r.sticking.push_back(snap->compute_array(k, 1));
  }
  auto *move = L.lmp->modify->fix[L.lmp->modify->find_fix("move")];
  r.substepped = move->compute_vector(FixFiberInertialess::SUBSTEPPED - 1);
  r.steps = steps;
  return r;
}

void timestep_table(const char *name, const std::string &data, const std::string &coeff, MPI_Comm comm)
{
  struct Variant {
    double dt, moved;
    bool euler;
  };
  const Variant variants[] = {{0.00025, 0.0, false}, {0.0005, 0.0, false}, {0.001, 0.0, false}, {0.002, 0.0, false},
                              {0.004, 0.0, false},   {0.004, 1e-14, false}, {0.004, 1e-8, false}, {0.008, 0.0, false},
                              {0.016, 0.0, false},   {0.001, 0.0, true},    {0.002, 0.0, true},   {0.004, 0.0, true},
                              {0.008, 0.0, true}};
  std::vector<StepRun> runs;
  for (const Variant &v : variants) runs.push_back(timestep_run(data, coeff, v.dt, v.moved, v.euler, comm));
  const StepRun &ref = runs[0];
  double ref_mean = 0;
  for (double e : ref.eta) ref_mean += e / SAMPLES;
  std::printf("# 1e. %s, substep 2 drift 5e-4 (scheme euler: substep 2): eta_sp at %d instants of strain 0..%.3f from one state against dt "
              "gdot 0.00025 (mean %.6g)\n| dt gdot | eta_sp of the first solve (sliding contacts) | mean eta_sp | rel. "
              "error of the mean | largest rel. error of eta_sp | largest error of the sticking count | sub-stepped "
              "steps | s per strain unit | strain 1500 min |\n|---|---|---|---|---|---|---|---|---|\n",
              name, SAMPLES, SAMPLES * EVERY, ref_mean);
  for (size_t v = 0; v < runs.size(); v++) {
    const StepRun &r = runs[v];
    double mean = 0, worst = 0, stick = 0;
    for (int k = 0; k < SAMPLES; k++) {
      mean += r.eta[k] / SAMPLES;
      worst = std::max(worst, std::fabs(r.eta[k] - ref.eta[k]) / std::fabs(ref.eta[k]));
      stick = std::max(stick, std::fabs(r.sticking[k] - ref.sticking[k]));
    }
    const double per_strain = r.seconds / (SAMPLES * EVERY);
    const std::string moved =
        (variants[v].euler ? std::string(", scheme euler") : std::string()) +
        (variants[v].moved > 0.0 ? fmt::format(", positions moved at random by {:g}", variants[v].moved) : "");
    std::printf("| %g%s | %.6g (%.0f) | %.6g | %.1e | %.1e | %.0f | %.0f of %.0f | %.2f | %.0f |\n", variants[v].dt,
                moved.c_str(), r.eta0, r.sliding0, mean, std::fabs(mean - ref_mean) / ref_mean,
                worst, stick, r.substepped, r.steps, per_strain, 1500.0 * per_strain / 60.0);
  }
  std::printf("\n");
}

// part 2: a scene after 'warm' steps, 'steps' more, on the ranks of comm
// part 1f: one floc, 'steps' steps; the fix's sums of the active set's
// changes between consecutive Full solves (extract "active_set_changes")
void active_set_row(const char *name, const std::string &data, const std::string &keywords, double seff, int steps)
{
  Instance L(MPI_COMM_SELF);
  L.cmds(scene(data, keywords));
  if (seff != 0.05) L.cmd("fix joint all fiber/joint seff " + fmt::format("{:.9g}", seff));
  L.cmd("fix stats all ave/time 1 " + std::to_string(steps) + " " + std::to_string(steps) +
        " f_move[5] f_move[6] f_move[7] f_move[14]");
  auto *move = L.lmp->modify->fix[L.lmp->modify->find_fix("move")];
  int dim;
  const double *sums = static_cast<const double *>(move->extract("active_set_changes", dim));    // counts from now on
  L.cmd("run 1 post no");    // not run 0: the scaled coefficients need the box's shear rate
  const double before[4] = {sums[0], sums[1], sums[2], sums[3]};
  const double t0 = now();
  L.cmd("run " + std::to_string(steps) + " post no");
  const double t = now() - t0;
  Fix *stats = L.lmp->modify->fix[L.lmp->modify->find_fix("stats")];
  const double solves = sums[3] - before[3], slid = sums[0] - before[0], restuck = sums[1] - before[1],
               released = sums[2] - before[2];
  std::printf("| %s | %.0f | %.0f | %.2f | %.2f (%.0f %%) | %.2f | %.2f | %.2f | %.1f |\n", name, stats->compute_vector(0),
              stats->compute_vector(1), slid / solves, restuck / solves, slid > 0 ? 100.0 * restuck / slid : 0.0,
              released / solves, stats->compute_vector(2), solves / steps, 1e3 * t / steps);
}

void active_set_table(int steps)
{
  std::printf("# 1f. the active set from one Full solve to the next (each step's first solve, and each sub-step's), %d "
              "steps, 1 rank\n| floc | sticking | sliding | sliding in the solve before | of them sticking now | "
              "sticking before, sliding now | passes per solve | Full solves per step | step ms |\n"
              "|---|---|---|---|---|---|---|---|---|\n", steps);
  {
    Instance G(MPI_COMM_SELF);    // the helix floc of part 1, grown to strain 10 with the studies' options
    G.cmds(scene(build("helix", 2, 0.8, 0.7), " substep 2 drift 5e-4"));
    G.cmd("run 2500 post no");
    G.cmd("write_data /tmp/bench_floc_helix10.data");
  }
  active_set_row("helix floc at strain 10", "/tmp/bench_floc_helix10.data", " substep 2 drift 5e-4", 0.05, steps);
  active_set_row("Fig. 5 theta_eq 0.6 at strain 1500 (1c)", std::string(FIBER_BENCH_DATA) + "/floc_theta0.6.data",
                 " substep 2", 0.05, steps);
  active_set_row("Fig. 7 r_p 150 at 3e-9, strain 600", std::string(FIBER_BENCH_DATA) + "/floc_fig7_rp150_rate3e-9.data.gz",
                 " substep 2 drift 5e-4", 0.0323209, steps / 4);
  std::printf("\n");
}

Block ranks_run(const std::string &data, int warm, int steps, int block, MPI_Comm comm)
{
  Instance L(comm);
  L.cmds(scene(data));
  L.cmd("run " + std::to_string(warm) + " post no");
  return run_blocks(L, steps, block, comm);
}

void print_ranks(const char *name, const Block &one, const Block &all, int nprocs)
{
  auto row = [](const char *who, const Block &b) {
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.0f | %.2f |\n", who, 1e3 * b.step, 1e3 * b.chains,
                1e3 * b.cluster, 1e3 * b.pair, 1e3 * b.neigh, 1e3 * b.comm, b.largest, b.passes);
  };
  std::printf("%s\n| ranks | step ms | fiber solves ms | gather, clusters, scatter ms | pair ms | neighbor lists ms | comm ms "
              "| largest cluster | passes |\n|---|---|---|---|---|---|---|---|---|\n", name);
  row("1", one);
  char who[16];
  std::snprintf(who, sizeof(who), "%d", nprocs);
  row(who, all);
  std::printf("speed-up on %d ranks: step %.2fx, clusters %.2fx\n\n", nprocs, one.step / all.step,
              one.cluster / all.cluster);
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int me, nprocs;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  const bool quick = argc > 1 && std::strcmp(argv[1], "quick") == 0;
  if (argc > 1 && std::strcmp(argv[1], "reuse") == 0) {    // part 1d alone
    if (me == 0) reuse_tables(200, 3, MPI_COMM_SELF);
    MPI_Finalize();
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "active_set") == 0) {    // part 1f alone
    if (me == 0) active_set_table(400);
    MPI_Finalize();
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "timestep") == 0) {    // part 1e alone
    if (me == 0) {
      timestep_table("the Fig. 5 theta_eq 0.6 floc at strain 1500 (part 1c)",
                     std::string(FIBER_BENCH_DATA) + "/floc_theta0.6.data", "", MPI_COMM_SELF);
      // the helix floc of part 1, grown to strain 10 with the same options
      Instance G(MPI_COMM_SELF);
      G.cmds(scene(build("helix", 2, 0.8, 0.7), " substep 2 drift 5e-4"));
      G.cmd("run 2500 post no");
      G.cmd("write_data /tmp/bench_floc_helix10.data");
      timestep_table("the helix floc of part 1 at strain 10", "/tmp/bench_floc_helix10.data", "", MPI_COMM_SELF);
      // the same with mu_k = mu_s: no stick-slip hysteresis
      timestep_table("the same helix floc with mu_k = mu_s = 20", "/tmp/bench_floc_helix10.data", "scaled 900 20 20 20",
                     MPI_COMM_SELF);
    }
    MPI_Finalize();
    return 0;
  }
  const int block = quick ? 50 : 250, growth = quick ? 100 : 2500, floc = quick ? 100 : 1000;
  if (me == 0) {
    build("helix", 2, 0.8, 0.7);
    if (nprocs > 1) build("base4", 4, 0.1, 0.0);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const std::string helix = "/tmp/bench_floc_helix.data", base4 = "/tmp/bench_floc_base4.data";

  // 1. on rank 0 alone
  MPI_Comm self;
  MPI_Comm_split(MPI_COMM_WORLD, me == 0 ? 0 : MPI_UNDEFINED, 0, &self);
  if (me == 0) {
    Instance L(self);
    L.cmds(scene(helix));
    std::printf("# 1. helix floc forming (160 fibers x 5 segments, dt gdot %g, 1 rank): means over blocks of %d "
                "steps\n%s", DT, block, HEAD);
    for (int s = 0; s < growth; s += block) print(run_block(L, block, self));
    const Block b = run_blocks(L, floc, block, self);
    std::printf("\n# the floc after strain %.0f: %d steps\n%s", growth * DT, floc, HEAD);
    print(b);
    std::printf("strain 1500 at this cost: %.1f min\n\n", 1500.0 / DT * b.step / 60.0);
    if (!quick) {
      // the floc grown further, to most of the segments: whole steps end
      // between strain 25 and 75 here (bench/README.md), sub-steps keep it
      Instance G(self);
      G.cmds(scene(helix, " substep 2"));
      G.cmd("run " + std::to_string(growth) + " post no");
      const int grown_block = 1250, grown = 5000;
      std::printf("# 1b. the same helices with substep 2, the floc grown from strain %.0f on: means over blocks of %d "
                  "steps\n| strain (block end) | largest cluster (segments) | sticking contacts | passes per solve | "
                  "clusters | clusters ms/step | step ms/step | sub-stepped steps | of them after the predictor |\n"
                  "|---|---|---|---|---|---|---|---|---|\n", growth * DT, grown_block);
      auto *move = static_cast<FixFiberInertialess *>(G.lmp->modify->fix[G.lmp->modify->find_fix("move")]);
      for (int s = 0; s < grown; s += grown_block) {
        const Block b = run_block(G, grown_block, self);    // f_move[15], [17] count the steps of each run
        std::printf("| %.1f | %.0f | %.0f | %.2f | %.1f | %.2f | %.2f | %.0f | %.0f |\n", b.strain, b.largest, b.sticking,
                    b.passes, b.clusters, 1e3 * b.cluster, 1e3 * b.step,
                    move->compute_vector(FixFiberInertialess::SUBSTEPPED - 1),
                    move->compute_vector(FixFiberInertialess::SUBSTEP_LATE - 1));
      }
      std::printf("\n");
    }
    {
      Instance D(self);
      D.cmds(scene(std::string(FIBER_BENCH_DATA) + "/floc_theta0.6.data", " substep 2"));
      const int dense_block = quick ? 20 : 100, dense = quick ? 20 : 400;
      std::printf("# 1c. the Fig. 5 theta_eq 0.6 floc at strain 1500 (U-shaped fibers, 800 segments), substep 2: %d "
                  "steps\n%s", dense, HEAD);
      const Block b = run_blocks(D, dense, dense_block, self);
      print(b);
      std::printf("strain 1500 at this cost: %.1f min\n\n", 1500.0 / DT * b.step / 60.0);
    }
    reuse_tables(quick ? 20 : 200, quick ? 1 : 3, self);
  }

  // 2. rank 0 alone against all ranks
  if (nprocs > 1) {
    if (me == 0) std::printf("# 2. rank 0 alone against %d ranks, this run\n", nprocs);
    Block one, all;
    if (me == 0) one = ranks_run(helix, growth, floc, block, self);
    all = ranks_run(helix, growth, floc, block, MPI_COMM_WORLD);
    if (me == 0) print_ranks("helix floc after strain 10 (800 segments)", one, all, nprocs);
    const int warm4 = quick ? 50 : 500, steps4 = quick ? 50 : 500;
    if (me == 0) one = ranks_run(base4, warm4, steps4, quick ? 50 : 250, self);
    all = ranks_run(base4, warm4, steps4, quick ? 50 : 250, MPI_COMM_WORLD);
    if (me == 0) print_ranks("base scene zeta 4, mu_s 20 (6400 segments)", one, all, nprocs);
  }
  if (self != MPI_COMM_NULL) MPI_Comm_free(&self);
  MPI_Finalize();
  return 0;
}
