// SPDX-License-Identifier: GPL-2.0-only
// compute stress/slenderbody against slender-body theory (MODEL.md 3.3, 5).
#include "lammps_fixture.h"

#include "atom_vec_fiberseg.h"
#include "fiber_quaternion.h"
#include "fiber_resistance.h"

#include <Eigen/Core>
#include <cstdlib>
#include <gtest/gtest.h>
#include <random>

using namespace FiberTest;

namespace {
// time average over whole orbits of p_x^2 p_z^2 for an orbit in the shear
// plane, by quadrature of Jeffery's angular speed: with chi the angle from
// the flow axis, dt = dchi (r^2+1)/(r^2 sin^2 + cos^2) (MODEL.md 3.3)
double inplane_average_px2pz2(double r)
{
  const int n = 200000;
  double num = 0.0, den = 0.0;
  for (int k = 0; k < n; k++) {
    const double chi = PI * (k + 0.5) / n;
    const double w = 1.0 / (r * r * std::sin(chi) * std::sin(chi) + std::cos(chi) * std::cos(chi));
    const double c = std::cos(chi), s = std::sin(chi);
    num += w * c * c * s * s;
    den += w;
  }
  return num / den;
}
}    // namespace

TEST(Stress, IsolatedRodOrbitAverageMatchesModel)
{
  // MODEL.md 3.3: <p_x^2 p_z^2> = 0.0397 (r 10.5), 0.00917 (r 52.5), in the shear plane
  const double quoted[2] = {0.0397, 0.00917}, re[2] = {10.5, 52.5};
  for (int k = 0; k < 2; k++) {
    const double q = inplane_average_px2pz2(re[k]);
    EXPECT_NEAR(q, quoted[k], quoted[k] == 0.0397 ? 5e-5 : 5e-6) << "quadrature vs MODEL at r " << re[k];

    // the simulated rod, averaged over exactly two periods
    Lammps L;
    const double T = 2.0 * PI * (re[k] + 1.0 / re[k]), dt = 0.005;
    const int steps = static_cast<int>(std::lround(2.0 * T / dt));
    const auto qt = quat_from_axis(1.0, 0.0, 0.0);
    write_data(tmp("orbit.data"), 10.0, {{1, 1, 0.7 / re[k], 1.0, qt[0], qt[1], qt[2], qt[3], 5, 5, 5}});
    L.cmds("units lj\natom_style fiberseg\nread_data " + tmp("orbit.data") + "\ntimestep 0.005\n"
           "fix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0\n"
           "compute p all property/atom px pz\nvariable f atom c_p[1]^2*c_p[2]^2\n"
           "compute f all reduce sum v_f\nfix avg all ave/time 1 " + std::to_string(steps) + " " +
           std::to_string(steps) + " c_f");
    L.cmd("run " + std::to_string(steps));
    const double sim = L.fix("avg")->compute_scalar();
    std::printf("[ orbit ] r_e %.1f  <px^2 pz^2> sim %.6f  quadrature %.6f  MODEL %.5g\n", re[k], sim, q, quoted[k]);
    // sampling a peaked function at dt: relative error O(dt^2 / T_flip^2)
    EXPECT_NEAR(sim / q, 1.0, 2e-3) << "r " << re[k];
  }
}

TEST(Stress, DiluteRodsMatchSlenderBodyTheory)
{
  // non-interacting rigid rods, r_p = 75 (l = 1, b = 1/75), random 3D orientations
  const int n = 200;
  const double box = 20.0, b = 1.0 / 75.0, L3 = 8.0;    // L = 2l = 2
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::vector<double>> atoms;
  for (int k = 0; k < n; k++) {
    const auto q = quat_from_axis(g(rng), g(rng), g(rng));
    atoms.push_back({double(k + 1), 1, b, 1.0, q[0], q[1], q[2], q[3], box * u(rng), box * u(rng), box * u(rng)});
  }
  write_data(tmp("rods.data"), box, atoms);
  Lammps L;
  L.cmds("units lj\natom_style fiberseg\nread_data " + tmp("rods.data") + "\ntimestep 0.02\n"
         "fix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0\n"
         "compute sig all stress/slenderbody");
  const double re = 0.7 * 75.0, lam = (re * re - 1) / (re * re + 1);
  const double pref = PI * (n / (box * box * box)) * L3 / (6.0 * std::log(2.0 * 75.0));
  // (no 'run 0' first: fix deform sets its rate from the length of the run
  // being set up, and 'run 0' would leave it 0 for runs without setup)
  double sum_eta = 0.0, sum_sb = 0.0, sum_exact = 0.0, sum_bound = 0.0, max_id = 0.0;
  const int samples = 400;
  for (int s = 0; s < samples; s++) {
    L.cmd(s == 0 ? "run 50" : "run 50 pre no post no");    // one sample per unit of strain
    auto *c = L.compute("sig");
    c->compute_vector();
    double a = 0.0, e = 0.0, bound = 0.0;
    double **quat = LAMMPS_NS::AtomVecFiberSeg::quat_of(L.lmp->atom);
    for (int i = 0; i < L.lmp->atom->nlocal; i++) {
      const Eigen::Vector3d p = FiberNumerics::quat_axis(quat[i]);
      const double x2 = p[0] * p[0], z2 = p[2] * p[2];
      a += x2 * z2;
      // exact zx bracket of Eq. 11 for a torque-free rod (MODEL.md 5.2):
      // (1-lambda)(p_x^2+p_z^2)/2 + (2 lambda - 1) p_x^2 p_z^2
      e += 0.5 * (1 - lam) * (x2 + z2) + (2 * lam - 1) * x2 * z2;
      bound += 0.5 * (1 - lam) * (x2 + z2) + 2 * (1 - lam) * x2 * z2;
    }
    const double eta = c->vector[6];
    sum_eta += eta;
    sum_sb += pref * a / n;
    sum_exact += pref * e / n;
    sum_bound += pref * bound / n;
    max_id = std::max(max_id, std::fabs(eta - pref * e / n) / (pref * e / n));
    EXPECT_DOUBLE_EQ(c->vector[4], eta);    // eta0 = gdot = 1: eta_sp = sigma_xz
  }
  const double eta = sum_eta / samples, sb = sum_sb / samples;
  std::printf("[ rods ] nL^3 %.3f  <eta_sp> %.6e  slender-body %.6e  rel.diff %.3e  finite-lambda bound %.3e\n",
              n * L3 / (box * box * box), eta, sb, eta / sb - 1, sum_bound / samples / sb);
  // sample by sample the compute is Eq. 11 for Jeffery rods, to round-off
  EXPECT_LT(max_id, 1e-10);
  // and the time average differs from Batchelor's pppp:E only by the
  // (1 - lambda) terms, which are bounded as above (1-2 % at r_e = 52.5)
  EXPECT_LE(std::fabs(eta - sb), sum_bound / samples);
  EXPECT_NEAR(sum_exact / samples, eta, 1e-10 * eta);
}
