// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_segment_contact.h"

#include <algorithm>
#include <cmath>

namespace FiberNumerics {

namespace {
double clamp(double v, double l)
{
  return std::max(-l, std::min(l, v));
}
}    // namespace

SegmentContact segment_contact(const Eigen::Vector3d &ri, const Eigen::Vector3d &pi, double li,
                               const Eigen::Vector3d &rj, const Eigen::Vector3d &pj, double lj)
{
  const Eigen::Vector3d w0 = ri - rj;
  const double beta = pi.dot(pj), d1 = pi.dot(w0), e1 = pj.dot(w0);
  const double D = 1.0 - beta * beta;

  // exact minimiser: clamp s, then t for that s, then s again for that t
  double s_ex = 0.0, t_ex = 0.0;
  if (D > 0.0) {
    s_ex = clamp((beta * e1 - d1) / D, li);
    t_ex = clamp(e1 + beta * s_ex, lj);
    s_ex = clamp(beta * t_ex - d1, li);
  }
  // parallel: middle of the overlap of j's projection onto i's axis with i
  // (s = beta t - d1 for t in [-lj, lj]); without overlap, i's end nearest j
  const double lo = std::max(-li, -d1 - lj * std::fabs(beta)), hi = std::min(li, -d1 + lj * std::fabs(beta));
  const double s_par = lo <= hi ? 0.5 * (lo + hi) : (-d1 > 0.0 ? li : -li);
  double s;
  if (D >= 2.0 * PARALLEL) s = s_ex;
  else if (D <= PARALLEL) s = s_par;
  else {
    const double x = (D - PARALLEL) / PARALLEL, w = x * x * (3.0 - 2.0 * x);    // smoothstep
    s = w * s_ex + (1.0 - w) * s_par;
  }
  const double t = clamp(e1 + beta * s, lj);

  SegmentContact c;
  c.s = s;
  c.t = t;
  c.ci = ri + s * pi;
  c.cj = rj + t * pj;
  const Eigen::Vector3d dv = c.cj - c.ci;
  c.d = dv.norm();
  if (c.d > 0.0) c.n = dv / c.d;
  else {
    // axes intersect: any normal to both; take pi x pj, or one normal to pi
    Eigen::Vector3d m = pi.cross(pj);
    if (m.squaredNorm() < 1e-24) m = pi.unitOrthogonal();
    c.n = m.normalized();
  }
  return c;
}

}    // namespace FiberNumerics
