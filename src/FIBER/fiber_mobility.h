// SPDX-License-Identifier: GPL-2.0-only
// The equivalent prolate spheroid of a segment and its mobility (MODEL.md
// 2.4, 3.1): aspect ratio r_e = factor l/b (default factor 0.7, the paper's
// r_e/r_ps) or a fixed r_e, viscosity eta0. LAMMPS-free.
#ifndef FIBER_MOBILITY_H
#define FIBER_MOBILITY_H

#include "fiber_resistance.h"

namespace FiberNumerics {

class MobilityModel {
 public:
  double eta0 = 1.0;
  bool fixed_re = false;    // true: r_e = re; false: r_e = re l/b
  double re = 0.7;

  double aspect_ratio(double radius, double halflen) const { return fixed_re ? re : re * halflen / radius; }
  // one-entry cache: the segments of a suspension usually share one geometry
  const SegmentMobility &of(double radius, double halflen)
  {
    if (radius != cache_radius || halflen != cache_halflen) {
      cache = segment_mobility(halflen, aspect_ratio(radius, halflen), eta0);
      cache_radius = radius;
      cache_halflen = halflen;
    }
    return cache;
  }
  void forget() { cache_radius = cache_halflen = -1.0; }    // after a change of eta0 or r_e

 private:
  double cache_radius = -1.0, cache_halflen = -1.0;
  SegmentMobility cache{};
};

}    // namespace FiberNumerics

#endif
