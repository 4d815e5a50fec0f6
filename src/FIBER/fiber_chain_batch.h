// SPDX-License-Identifier: GPL-2.0-only
// The joint system of four fibers of the same length at once (implicit
// hinges, MODEL.md 2.5, 7.2): the arithmetic of ChainSolver (fiber_chain.h)
// on vectors of four doubles, one fiber per lane. The solve of one fiber is
// a chain of small dependent steps (each pivot of the block LDL^T waits for
// the previous one); four independent fibers fill the vector units and the
// pipeline instead. Same results as ChainSolver to round-off. LAMMPS-free.
#ifndef FIBER_CHAIN_BATCH_H
#define FIBER_CHAIN_BATCH_H

#include "fiber_chain.h"

#include <vector>

namespace FiberNumerics {

typedef double lane4 __attribute__((vector_size(32)));
typedef long long mask4 __attribute__((vector_size(32)));    // lane comparisons
constexpr int LANES = 4;

class ChainBatchSolver {
 public:
  ChainBatchSolver();
  ~ChainBatchSolver();    // Link and Joint are complete in the .cpp only
  // kept between the full solve of a batch and its refinement (one entry per
  // batch, owned by the caller)
  struct Keep {
    std::vector<lane4> factor;    // per joint: L (21 below the diagonal), 1/D (6), Z (36)
    std::vector<lane4> lambda;    // per joint: 6
    Eigen::Quaterniond middle[LANES];
  };
  // links[c], joints[c]: the n links and n - 1 joints of fiber c = 0..3;
  // Fc[c], Tc[c]: its constraint forces and torques (hinges included);
  // diag[c]: max_gap, max_residual, max_psi, njoints. False if a system is
  // not positive definite (then nothing is written: solve the fibers one by
  // one to find which).
  bool solve(const AmbientFlow &flow, const ChainLink *const links[LANES], const ChainJoint *const joints[LANES],
             int n, double dt, Eigen::Vector3d *const Fc[LANES], Eigen::Vector3d *const Tc[LANES],
             ChainDiagnostics diag[LANES], Keep *keep);
  // heun's predictor: ChainSolver::refine for the four fibers of a kept batch
  void refine(const AmbientFlow &flow, const ChainLink *const links[LANES], const ChainJoint *const joints[LANES],
              int n, double dt, Eigen::Vector3d *const Fc[LANES], Eigen::Vector3d *const Tc[LANES],
              ChainDiagnostics diag[LANES], const Keep &keep);

 private:
  struct Link;     // one link of the four fibers
  struct Joint;    // one joint: hinge torque Y^n, compliance C
  std::vector<Link> L;
  std::vector<Joint> J;
  std::vector<lane4> V0, gen, b, r, lam, diag6, lower6, fac;

  void load(const AmbientFlow &flow, const ChainLink *const links[LANES], const ChainJoint *const joints[LANES], int n,
            double dt, ChainDiagnostics diag[LANES]);
  void assemble(int n);
  bool factor(int n, lane4 *f) const;
  void solve_factored(int n, const lane4 *f, lane4 *x) const;
  void rhs(int n, lane4 *out) const;
  void generalised_forces(int n, const lane4 *lambda);
  void rows_of(int n, const lane4 *lambda, lane4 *out) const;
  void store(int n, Eigen::Vector3d *const Fc[LANES], Eigen::Vector3d *const Tc[LANES]) const;
};

}    // namespace FiberNumerics

#endif
