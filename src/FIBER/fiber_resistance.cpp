// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_resistance.h"

#include <cmath>
#include <stdexcept>

namespace FiberNumerics {

namespace {

// The closed forms of MODEL.md 3.1 divide O(e^3) by differences that cancel to
// O(e^3). Near the sphere the three denominators are evaluated from the series
// L = 2 atanh(e) = 2 sum_k e^(2k+1)/(2k+1) with the cancelling terms removed by
// hand; each returns D / (2 e^3):
//   -2e + (1+e^2) L  = 2 sum_{k>=1} e^(2k+1) [1/(2k+1) + 1/(2k-1)]
//    2e + (3e^2-1) L = 2 sum_{k>=1} e^(2k+1) [3/(2k-1) - 1/(2k+1)]
//    2e - (1-e^2) L  = 2 sum_{k>=1} e^(2k+1) [1/(2k-1) - 1/(2k+1)]
struct ReducedDenominators {
  double d1, d2, d3;
};

ReducedDenominators series_denominators(double e2)
{
  ReducedDenominators d{0.0, 0.0, 0.0};
  double pw = 1.0;    // e^(2(k-1))
  for (int k = 1; k <= 40; ++k) {
    const double a = 1.0 / (2 * k + 1), b = 1.0 / (2 * k - 1);
    d.d1 += pw * (a + b);
    d.d2 += pw * (3.0 * b - a);
    d.d3 += pw * (b - a);
    pw *= e2;
  }
  return d;
}

// q = 1 - e^2 = 1/r^2 is passed exactly: recomputing it from e^2 would lose
// all digits of (1 - e^2) for slender bodies (r = 1e6: 1 - e^2 = 1e-12)
ReducedDenominators closed_denominators(double e, double q, double r)
{
  const double e2 = 1.0 - q, e3 = e2 * e;
  const double L = 2.0 * (std::log1p(e) + std::log(r));    // ln((1+e)/(1-e)) = ln((1+e)^2 r^2)
  return {(-2.0 * e + (1.0 + e2) * L) / (2.0 * e3), (2.0 * e + (3.0 * e2 - 1.0) * L) / (2.0 * e3),
          (2.0 * e - q * L) / (2.0 * e3)};
}

}    // namespace

SpheroidResistance spheroid_resistance(double r)
{
  if (!(r >= 1.0) || !std::isfinite(r))
    throw std::domain_error("spheroid aspect ratio must be finite and >= 1");
  const double q = 1.0 / (r * r), e2 = 1.0 - q;
  // below e = 0.1 the series converges to round-off in < 20 terms and the
  // closed forms would lose ~2 digits to cancellation
  const ReducedDenominators d =
      e2 < 0.01 ? series_denominators(e2) : closed_denominators(std::sqrt(e2), q, r);
  SpheroidResistance s;
  s.XA = (4.0 / 3.0) / d.d1;
  s.YA = (8.0 / 3.0) / d.d2;
  s.XC = (2.0 / 3.0) * q / d.d3;
  s.YC = (2.0 / 3.0) * (2.0 - e2) / d.d1;
  s.YH = (2.0 / 3.0) * e2 / d.d1;    // -> 0 for a sphere: no strain torque
  return s;
}

SegmentMobility segment_mobility(double a, double r_e, double eta0)
{
  const SpheroidResistance s = spheroid_resistance(r_e);
  const double pi = 3.14159265358979323846;
  const double t = 6.0 * pi * eta0 * a, rot = 8.0 * pi * eta0 * a * a * a;
  return {1.0 / (t * s.XA), 1.0 / (t * s.YA), 1.0 / (rot * s.XC), 1.0 / (rot * s.YC), s.lambda()};
}

}    // namespace FiberNumerics
