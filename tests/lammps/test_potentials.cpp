// SPDX-License-Identifier: GPL-2.0-only
// pair_coeff I J file FILE SET: the sets of potentials/switzer2003.fiber are
// the paper's inline coefficients (the same run, bit for bit), the
// frictional set has sticking contacts where the frictionless one has none,
// and mu_s/mu_k after the set replace the set's friction coefficients.
#include "fiber_data.h"
#include "lammps_fixture.h"

#include <gtest/gtest.h>

using namespace FiberTest;

namespace {
// two straight fibers crossing at the gap 0.015 (a h = 3) in shear
void crossing(Lammps &L, const std::string &name, const std::string &coeff)
{
  const auto qx = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  const auto qy = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.1, 1, 0).normalized());
  write_fibers(tmp(name), 10.0, {{3, 1.0, 0.1, 0.0, 0.0, qx, {5.0, 5.0, 5.0}}, {3, 1.0, 0.1, 0.0, 0.0, qy, {5.0, 5.0, 5.215}}});
  L.cmds("units lj\natom_style fiberseg\nbond_style zero\nread_data " + tmp(name) +
         "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\ncomm_modify cutoff 7\ntimestep 0.002\n"
         "pair_style fiber/friction normal implicit\n" + coeff +
         "\nfix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0 scheme heun\n"
         "fix joint all fiber/joint seff 0.05\nrun 1");
}

void expect_same_run(Lammps &a, Lammps &b)
{
  a.cmd("run 200");
  b.cmd("run 200");
  for (int tag = 1; tag <= 6; tag++)
    for (int k = 0; k < 3; k++) EXPECT_EQ(a.lmp->atom->x[a.local(tag)][k], b.lmp->atom->x[b.local(tag)][k]);
}
}    // namespace

TEST(Potentials, PaperSetIsTheInlineLaw)
{
  Lammps file, inline_;
  crossing(file, "pot0.data", "pair_coeff * * file switzer2003.fiber switzer2003");
  crossing(inline_, "pot1.data", "pair_coeff * * scaled 900 20 20 0");
  EXPECT_GT(output(file.fix("move"), FixFiberInertialess::STICKING), 0.0);    // a sticking contact (mu_s = 20)
  expect_same_run(file, inline_);
}

TEST(Potentials, FrictionlessSetIsTheInlineLaw)
{
  Lammps file, inline_;
  crossing(file, "pot2.data", "pair_coeff * * file switzer2003.fiber switzer2003_frictionless");
  crossing(inline_, "pot3.data", "pair_coeff * * scaled 900 20");
  EXPECT_EQ(output(file.fix("move"), FixFiberInertialess::STICKING), 0.0);
  EXPECT_GT(file.lmp->force->pair->pvector[0], 0.0);    // the fibers touch
  expect_same_run(file, inline_);
}

TEST(Potentials, FrictionKeywordsReplaceTheSetsCoefficients)
{
  Lammps file, inline_;
  crossing(file, "pot4.data", "pair_coeff * * file switzer2003.fiber switzer2003_frictionless mu_s 5");
  crossing(inline_, "pot5.data", "pair_coeff * * scaled 900 20 5");
  EXPECT_GT(output(file.fix("move"), FixFiberInertialess::STICKING), 0.0);
  expect_same_run(file, inline_);
}
