// SPDX-License-Identifier: GPL-2.0-only
// The joint solve of one fiber, kernel alone (no LAMMPS): ChainSolver one
// fiber at a time against ChainBatchSolver four at a time, full solve and
// heun's refinement, implicit hinges, for fibers of 3, 5 and 10 segments.
// Prints ns per fiber (best of 5 rounds, every variant timed in each round).
#include "fiber_chain_batch.h"
#include "fiber_resistance.h"

#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

using namespace FiberNumerics;

namespace {
double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// nf bent chains of n links (joints closed), random loads and rest shapes
void make_fibers(int nf, int n, std::vector<ChainLink> &links, std::vector<ChainJoint> &joints)
{
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  auto rot = [&](double a) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized()));
  };
  links.clear();
  joints.clear();
  for (int f = 0; f < nf; f++) {
    Eigen::Quaterniond q = rot(2.0);
    Eigen::Vector3d end(g(rng), g(rng), g(rng));
    for (int s = 0; s < n; s++) {
      if (s > 0) q = (q * rot(0.2)).normalized();
      const Eigen::Vector3d p = q * Eigen::Vector3d::UnitZ();
      links.push_back({end + p, p, q, 1.0, segment_mobility(1.0, 10.0, 1.0), Eigen::Vector3d(g(rng), g(rng), g(rng)),
                       Eigen::Vector3d(g(rng), g(rng), g(rng))});
      end += 2.0 * p;
      if (s + 1 < n) joints.push_back({rot(0.1), 3.0, 2.0});
    }
  }
}
}    // namespace

int main()
{
  const double h[6] = {100, 100, 100, 0, 0, 0}, hr[6] = {0, 0, 0, 0, 100, 0}, z[3] = {0, 0, 0};
  const AmbientFlow flow = ambient_flow(h, hr, z, z);
  const double dt = 0.004;
  const int nf = 256, reps = 40;
  std::printf("%4s %14s %14s %14s %14s %9s\n", "nseg", "scalar solve", "batch solve", "scalar refine",
              "batch refine", "ratio");
  for (int n : {3, 5, 10}) {
    const int nj = n - 1;
    std::vector<ChainLink> links;
    std::vector<ChainJoint> joints;
    make_fibers(nf, n, links, joints);
    std::vector<Eigen::Vector3d> F(links.size()), T(links.size());
    // scalar keeps
    std::vector<TridiagonalFactor<6>> f6(nf * nj);
    std::vector<BlockVec<6>> l6(nf * nj);
    std::vector<Eigen::Quaterniond> mid(nf);
    std::vector<ChainKeep> keeps(nf);
    for (int f = 0; f < nf; f++) keeps[f] = {nullptr, nullptr, &f6[f * nj], &l6[f * nj], &mid[f]};
    std::vector<ChainBatchSolver::Keep> bkeep(nf / LANES);
    ChainSolver scalar;
    ChainBatchSolver batch;
    double best[4] = {1e30, 1e30, 1e30, 1e30};
    for (int round = 0; round < 5; round++) {
      for (int v = 0; v < 4; v++) {
        const double t0 = now();
        for (int r = 0; r < reps; r++) {
          if (v == 0 || v == 2) {
            for (int f = 0; f < nf; f++) {
              ChainDiagnostics d;
              if (v == 0)
                scalar.solve(flow, &links[f * n], n, &joints[f * nj], HingeMode::Implicit, dt, &F[f * n], &T[f * n], d,
                             &keeps[f]);
              else
                scalar.refine(flow, &links[f * n], n, &joints[f * nj], HingeMode::Implicit, dt, &F[f * n], &T[f * n], d,
                              keeps[f]);
            }
          } else {
            for (int f = 0; f < nf; f += LANES) {
              const ChainLink *lp[LANES];
              const ChainJoint *jp[LANES];
              Eigen::Vector3d *Fp[LANES], *Tp[LANES];
              for (int c = 0; c < LANES; c++)
                lp[c] = &links[(f + c) * n], jp[c] = &joints[(f + c) * nj], Fp[c] = &F[(f + c) * n],
                Tp[c] = &T[(f + c) * n];
              ChainDiagnostics d[LANES];
              if (v == 1) batch.solve(flow, lp, jp, n, dt, Fp, Tp, d, &bkeep[f / LANES]);
              else batch.refine(flow, lp, jp, n, dt, Fp, Tp, d, bkeep[f / LANES]);
            }
          }
        }
        best[v] = std::min(best[v], (now() - t0) / (reps * nf) * 1e9);
      }
    }
    std::printf("%4d %11.0f ns %11.0f ns %11.0f ns %11.0f ns %4.2f %4.2f\n", n, best[0], best[1], best[2], best[3],
                best[0] / best[1], best[2] / best[3]);
  }
  return 0;
}
