// SPDX-License-Identifier: GPL-2.0-only
// A LAMMPS instance with the FIBER styles, driven in-process by the tests.
#ifndef FIBER_TEST_LAMMPS_FIXTURE_H
#define FIBER_TEST_LAMMPS_FIXTURE_H

#include "atom.h"
#include "compute.h"
#include "fiber_register.h"
#include "fix.h"
#include "fix_fiber_inertialess.h"
#include "fix_fiber_joint.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "force.h"
#include "pair.h"

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace FiberTest {

using LAMMPS_NS::FixFiberInertialess;
using LAMMPS_NS::FixFiberJoint;

const double PI = 3.14159265358979323846;

// scratch file path: FIBER_TEST_TMP (ctest sets it to the build's tests/tmp)
// output n (the f_ID[n] of an input script: an Output enum of the fix)
inline double output(LAMMPS_NS::Fix *fix, int n)
{
  return fix->compute_vector(n - 1);
}

inline std::string tmp(const std::string &name)
{
  const char *dir = std::getenv("FIBER_TEST_TMP");
  return std::string(dir ? dir : ".") + "/" + name;
}

class Lammps {
 public:
  Lammps()
  {
    // FIBER_TEST_SCREEN=1 shows LAMMPS's output (and its ERROR lines)
    const char *show = std::getenv("FIBER_TEST_SCREEN");
    const bool screen = show && *show && std::strcmp(show, "0") != 0;
    const char *args[] = {"fibertest", "-log", "none", "-nocite", "-screen", "none"};
    lmp = new LAMMPS_NS::LAMMPS(screen ? 4 : 6, const_cast<char **>(args), MPI_COMM_WORLD);
    LAMMPS_NS::fiber_register_styles(lmp);
  }
  ~Lammps() { delete lmp; }
  Lammps(const Lammps &) = delete;
  Lammps &operator=(const Lammps &) = delete;

  void cmd(const std::string &line) { lmp->input->one(line); }
  void cmds(const std::string &block)
  {
    std::istringstream in(block);
    std::string line;
    while (std::getline(in, line))
      if (line.find_first_not_of(" \t") != std::string::npos) cmd(line);
  }
  LAMMPS_NS::Fix *fix(const std::string &id)
  {
    const int i = lmp->modify->find_fix(id);
    return i < 0 ? nullptr : lmp->modify->fix[i];
  }
  LAMMPS_NS::Compute *compute(const std::string &id)
  {
    const int i = lmp->modify->find_compute(id);
    return i < 0 ? nullptr : lmp->modify->compute[i];
  }
  // index of the local atom with this ID (-1 if not owned here)
  int local(int tag) const
  {
    for (int i = 0; i < lmp->atom->nlocal; i++)
      if (lmp->atom->tag[i] == tag) return i;
    return -1;
  }

  LAMMPS_NS::LAMMPS *lmp;
};

// one segment per line: fiber type radius halflen qw qx qy qz x y z (IDs
// 1, 2, ...); a cubic box of side 'box' with tilt xz
inline void write_data(const std::string &path, double box, const std::vector<std::vector<double>> &atoms,
                       int ntypes = 1, double xz = 0.0)
{
  std::ofstream out(path);
  out.precision(17);
  out << "FIBER test data\n\n" << atoms.size() << " atoms\n" << ntypes << " atom types\n\n";
  out << "0 " << box << " xlo xhi\n0 " << box << " ylo yhi\n0 " << box << " zlo zhi\n0 " << xz << " 0 xy xz yz\n\n";
  out << "Atoms # fiberseg\n\n";
  for (size_t k = 0; k < atoms.size(); k++) {
    out << k + 1;
    for (double v : atoms[k]) out << ' ' << v;
    out << '\n';
  }
}

// quaternion rotating e3 onto the unit vector p
inline std::vector<double> quat_from_axis(double px, double py, double pz)
{
  const double n = std::sqrt(px * px + py * py + pz * pz);
  px /= n, py /= n, pz /= n;
  // rotation axis e3 x p, angle acos(pz): q = (cos(a/2), sin(a/2) axis)
  const double c = std::sqrt(0.5 * (1.0 + pz));
  if (c < 1e-12) return {0.0, 1.0, 0.0, 0.0};
  return {c, -py / (2.0 * c), px / (2.0 * c), 0.0};
}

}    // namespace FiberTest

#endif
