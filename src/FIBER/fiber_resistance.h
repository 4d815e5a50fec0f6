// SPDX-License-Identifier: GPL-2.0-only
// Resistance functions of a prolate spheroid (MODEL.md 3.1, Kim & Karrila ch. 3)
// and the per-segment mobility coefficients of MODEL.md 2.4. LAMMPS-free.
#ifndef FIBER_RESISTANCE_H
#define FIBER_RESISTANCE_H

namespace FiberNumerics {

// Dimensionless scalar resistance functions of a prolate spheroid of aspect
// ratio r >= 1 (all tend to 1 for the sphere).
struct SpheroidResistance {
  double XA, YA, XC, YC, YH;
  double lambda() const { return YH / YC; }    // Jeffery's (r^2-1)/(r^2+1)
};

SpheroidResistance spheroid_resistance(double aspect_ratio);

// Mobilities of one segment: semi-major axis a (= half-length), aspect ratio
// r_e, viscosity eta0. Velocity from force F and torque T (MODEL.md 2.4):
//   v = U + [mu_t_par pp + mu_t_perp (1-pp)] F
//   w = Omega + lambda p x (E p) + [mu_r_par pp + mu_r_perp (1-pp)] T
struct SegmentMobility {
  double mu_t_par, mu_t_perp, mu_r_par, mu_r_perp, lambda;
};

SegmentMobility segment_mobility(double a, double r_e, double eta0);

}    // namespace FiberNumerics

#endif
