// SPDX-License-Identifier: GPL-2.0-only
// A heun run of jointed fibers with implicit hinges, static friction and
// implicit normal forces continues across write_restart + clear +
// read_restart as if uninterrupted.
#include "fiber_data.h"
#include "lammps_fixture.h"

#include "domain.h"

#include <gtest/gtest.h>

using namespace FiberTest;

namespace {
const double BOX = 10.0;
const char *FIXES = "comm_modify cutoff 7\ntimestep 0.005\nfix flow all deform 1 xz erate 1.0 remap v flip yes\n"
                    "fix move all fiber/inertialess eta0 1.0 scheme heun\nfix joint all fiber/joint seff 0.05\n";

// two straight fibers of 3 segments crossing at the gap 0.015 and a bent one
// across the periodic boundary
void scene(Lammps &L, const std::string &name, const std::string &newton, const std::string &pair)
{
  const auto q = [](double x, double y, double z) {
    return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(x, y, z).normalized());
  };
  write_fibers(tmp(name), BOX,
               {{3, 1.0, 0.1, 0.0, 0.0, q(1, 0, 0), {5.0, 5.0, 5.0}},
                {3, 1.0, 0.1, 0.0, 0.0, q(0.1, 1, 0), {5.0, 5.0, 5.215}},
                {3, 1.0, 0.1, 0.2, 0.2, q(0.8, 0.5, 0.1), {0.3, 9.7, 9.6}}});
  L.cmds("units lj\nnewton " + newton + "\natom_style fiberseg\nbond_style zero\nread_data " + tmp(name) +
         "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\n" + pair + "\n" + FIXES);
}

double worst_difference(Lammps &A, Lammps &B, int n)
{
  double worst = 0.0;
  for (int tag = 1; tag <= n; tag++) {
    double ua[3], ub[3];
    A.lmp->domain->unmap(A.lmp->atom->x[A.local(tag)], A.lmp->atom->image[A.local(tag)], ua);
    B.lmp->domain->unmap(B.lmp->atom->x[B.local(tag)], B.lmp->atom->image[B.local(tag)], ub);
    for (int k = 0; k < 3; k++) worst = std::max(worst, std::fabs(ua[k] - ub[k]));
  }
  return worst;
}
}    // namespace

TEST(Continuity, HeunRestartWithImplicitHingesAndFriction)
{
  const std::string pair = "pair_style fiber/friction normal implicit\npair_coeff * * scaled 900 20 20";
  Lammps A, B;
  scene(A, "cont_a.data", "on", pair);
  scene(B, "cont_b.data", "on", pair);
  A.cmd("run 60");
  B.cmd("run 30");
  EXPECT_GT(B.lmp->force->pair->pvector[0], 0.0);    // contacts at the restart
  B.cmd("write_restart " + tmp("cont.restart"));
  B.cmd("clear");
  B.cmd("read_restart " + tmp("cont.restart"));
  B.cmds(FIXES);
  B.cmd("run 30");
  EXPECT_EQ(output(A.fix("move"), FixFiberInertialess::STICKING), output(B.fix("move"), FixFiberInertialess::STICKING));    // sticking contacts
  const double worst = worst_difference(A, B, 9);
  std::printf("[ heun restart ] largest position difference %.3e\n", worst);
  EXPECT_LT(worst, 1e-10);
}
