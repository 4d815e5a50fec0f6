// SPDX-License-Identifier: GPL-2.0-only
// Data files of jointed fibers for the in-process tests (MODEL.md 4.4).
#ifndef FIBER_TEST_FIBER_DATA_H
#define FIBER_TEST_FIBER_DATA_H

#include "fiber_hinge.h"

#include <Eigen/Geometry>
#include <fstream>
#include <string>
#include <vector>

namespace FiberTest {

struct FiberSpec {
  int nseg;
  double halflen, radius, theta, phi;
  Eigen::Quaterniond q1;     // orientation of the first segment
  Eigen::Vector3d centroid;
};

// R_j = R_(j-1) Q_eq, r_j = r_(j-1) + l (p_(j-1) + p_j), centred (MODEL.md 4.4)
inline void fiber_segments(const FiberSpec &f, std::vector<Eigen::Vector3d> &x, std::vector<Eigen::Quaterniond> &q)
{
  const Eigen::Quaterniond Qeq = FiberNumerics::rest_rotation(f.theta, f.phi);
  x.assign(f.nseg, Eigen::Vector3d::Zero());
  q.assign(f.nseg, f.q1);
  for (int j = 1; j < f.nseg; j++) {
    q[j] = (q[j - 1] * Qeq).normalized();
    x[j] = x[j - 1] + f.halflen * (q[j - 1] * Eigen::Vector3d::UnitZ() + q[j] * Eigen::Vector3d::UnitZ());
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto &r : x) c += r;
  c /= f.nseg;
  for (auto &r : x) r += f.centroid - c;
}

inline void write_fibers(const std::string &path, double box, const std::vector<FiberSpec> &fibers)
{
  int natoms = 0, nbonds = 0;
  for (const auto &f : fibers) {
    natoms += f.nseg;
    nbonds += f.nseg - 1;
  }
  std::ofstream out(path);
  out.precision(17);
  out << "FIBER test fibers\n\n" << natoms << " atoms\n" << nbonds << " bonds\n1 atom types\n1 bond types\n\n";
  out << "0 " << box << " xlo xhi\n0 " << box << " ylo yhi\n0 " << box << " zlo zhi\n0 0 0 xy xz yz\n\nAtoms # fiberseg\n\n";
  int id = 0;
  std::vector<std::pair<int, int>> bonds;
  for (size_t k = 0; k < fibers.size(); k++) {
    std::vector<Eigen::Vector3d> x;
    std::vector<Eigen::Quaterniond> q;
    fiber_segments(fibers[k], x, q);
    for (int j = 0; j < fibers[k].nseg; j++) {
      ++id;
      // wrapped position and image flags, so fibers may cross the boundary
      int img[3];
      double xw[3];
      for (int d = 0; d < 3; d++) {
        img[d] = static_cast<int>(std::floor(x[j][d] / box));
        xw[d] = x[j][d] - img[d] * box;
      }
      out << id << ' ' << k + 1 << " 1 " << fibers[k].radius << ' ' << fibers[k].halflen << ' ' << q[j].w() << ' '
          << q[j].x() << ' ' << q[j].y() << ' ' << q[j].z() << ' ' << xw[0] << ' ' << xw[1] << ' ' << xw[2] << ' '
          << img[0] << ' ' << img[1] << ' ' << img[2] << '\n';
      if (j > 0) bonds.push_back({id - 1, id});
    }
  }
  if (!bonds.empty()) {
    out << "\nBonds\n\n";
    for (size_t b = 0; b < bonds.size(); b++) out << b + 1 << " 1 " << bonds[b].first << ' ' << bonds[b].second << '\n';
  }
}

}    // namespace FiberTest

#endif
