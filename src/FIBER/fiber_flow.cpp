// SPDX-License-Identifier: GPL-2.0-only
#include "fiber_flow.h"

namespace FiberNumerics {

static Eigen::Matrix3d box_matrix(const double h[6])
{
  Eigen::Matrix3d H;
  H << h[0], h[5], h[4],    //
      0.0, h[1], h[3],      //
      0.0, 0.0, h[2];
  return H;
}

AmbientFlow ambient_flow(const double h[6], const double h_rate[6], const double h_ratelo[3],
                         const double boxlo[3])
{
  AmbientFlow f;
  const Eigen::Matrix3d H = box_matrix(h), Hdot = box_matrix(h_rate);
  // H is upper triangular with a positive diagonal: solve, never invert
  f.Gamma = H.transpose().triangularView<Eigen::Lower>().solve(Hdot.transpose()).transpose();
  f.E = 0.5 * (f.Gamma + f.Gamma.transpose());
  const Eigen::Matrix3d W = 0.5 * (f.Gamma - f.Gamma.transpose());
  f.Omega = Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0));
  f.lo = Eigen::Vector3d(boxlo[0], boxlo[1], boxlo[2]);
  f.u_lo = Eigen::Vector3d(h_ratelo[0], h_ratelo[1], h_ratelo[2]);
  return f;
}

}    // namespace FiberNumerics
