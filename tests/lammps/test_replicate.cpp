// SPDX-License-Identifier: GPL-2.0-only
// replicate on fiberseg systems (the stock command cannot create the atom
// style): the copies carry the fibers, bonds and rest rotations of the
// original, and a replicated periodic suspension is the same suspension, so
// the sheared run of the copies is the run of the original, shifted by the
// old box length.
#include "fiber_data.h"
#include "lammps_fixture.h"

#include "atom_vec_fiberseg.h"
#include "domain.h"

#include <gtest/gtest.h>

using namespace FiberTest;

namespace {
const double BOX = 7.0;

// three U-shaped fibers of 3 segments, two crossing close (a contact), one
// across the periodic boundary
void suspension(Lammps &L, const std::string &name)
{
  const Eigen::Quaterniond along_x = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  const Eigen::Quaterniond along_y = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  const Eigen::Quaterniond tilted =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.3, 0.5, 0.8).normalized());
  write_fibers(tmp(name), BOX,
               {{3, 1.0, 0.1, 0.3, 0.0, along_x, {3.5, 3.5, 3.0}},
                {3, 1.0, 0.1, 0.3, 0.5, along_y, {3.5, 3.3, 3.45}},
                {3, 1.0, 0.1, 0.2, 0.2, tilted, {0.2, 6.5, 6.6}}});
  L.cmds("units lj\natom_style fiberseg\natom_modify map array\nbond_style zero\nread_data " + tmp(name) +
         "\nbond_coeff *\nspecial_bonds lj 0.0 1.0 1.0\ncomm_modify cutoff 7\ntimestep 0.002\n"
         "pair_style fiber/friction\npair_coeff * * 20.0 100.0\n"
         "fix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0\n"
         "fix joint all fiber/joint seff 0.05\ncompute nc all pair fiber/friction");
}

Eigen::Vector3d unwrapped(Lammps &L, int tag)
{
  const int i = L.local(tag);
  double u[3];
  L.lmp->domain->unmap(L.lmp->atom->x[i], L.lmp->atom->image[i], u);
  return Eigen::Vector3d(u);
}

Eigen::Vector4d row4(double **a, int i)
{
  return {a[i][0], a[i][1], a[i][2], a[i][3]};
}
}    // namespace

TEST(Replicate, CopiesFibersBondsAndRestRotations)
{
  Lammps L;
  suspension(L, "rep0.data");
  L.cmd("run 1");    // fix fiber/joint sets the rest rotations
  const int n = static_cast<int>(L.lmp->atom->natoms);
  ASSERT_EQ(n, 9);
  std::vector<Eigen::Vector3d> u0;
  std::vector<Eigen::Vector4d> q0, r0;
  std::vector<int> mol0;
  for (int t = 1; t <= n; t++) {
    const int i = L.local(t);
    u0.push_back(unwrapped(L, t));
    q0.push_back(row4(LAMMPS_NS::AtomVecFiberSeg::quat_of(L.lmp->atom), i));
    r0.push_back(row4(LAMMPS_NS::AtomVecFiberSeg::rest_of(L.lmp->atom), i));
    mol0.push_back(L.lmp->atom->molecule[i]);
  }
  ASSERT_GT(r0[1].norm(), 0.5);    // rest rotations are set

  const double xz = L.lmp->domain->xz;    // sheared by the run: c = (xz, 0, L)
  L.cmd("replicate 2 1 2");
  auto *atom = L.lmp->atom;
  ASSERT_EQ(atom->natoms, 4 * n);
  EXPECT_EQ(atom->nbonds, 4 * 6);
  EXPECT_DOUBLE_EQ(L.lmp->domain->xprd, 2 * BOX);
  EXPECT_DOUBLE_EQ(L.lmp->domain->zprd, 2 * BOX);
  const Eigen::Vector3d shift[4] = {{0, 0, 0}, {BOX, 0, 0}, {xz, 0, BOX}, {BOX + xz, 0, BOX}};
  for (int cell = 0; cell < 4; cell++)
    for (int t = 1; t <= n; t++) {
      const int tag = t + cell * n, i = L.local(tag);
      ASSERT_GE(i, 0) << "atom " << tag;
      EXPECT_LT((unwrapped(L, tag) - u0[t - 1] - shift[cell]).norm(), 1e-12) << "atom " << tag;
      EXPECT_EQ(row4(LAMMPS_NS::AtomVecFiberSeg::quat_of(atom), i), q0[t - 1]);
      EXPECT_EQ(row4(LAMMPS_NS::AtomVecFiberSeg::rest_of(atom), i), r0[t - 1]);
      EXPECT_EQ(atom->molecule[i], mol0[t - 1] + 3 * cell);
      // the joints of the copy join the copies: t -> t + 1 within a fiber
      if (t % 3 != 0) {
        ASSERT_EQ(atom->num_bond[i], 1);
        EXPECT_EQ(atom->bond_atom[i][0], tag + 1);
      }
      EXPECT_EQ(atom->nspecial[i][0], t % 3 == 2 ? 2 : 1);    // rebuilt special lists
    }
}

TEST(Replicate, ReplicatedSuspensionRunsAsTheOriginal)
{
  Lammps ref, rep;
  suspension(ref, "rep1.data");
  suspension(rep, "rep2.data");
  rep.cmd("replicate 2 1 1");
  ref.cmd("run 300");
  rep.cmd("run 300");
  auto *nc = ref.compute("nc");
  nc->compute_vector();
  ASSERT_GT(nc->vector[0], 0.0);    // the run has contacts
  const int n = static_cast<int>(ref.lmp->atom->natoms);
  double worst = 0.0;
  for (int t = 1; t <= n; t++) {
    const Eigen::Vector3d u = unwrapped(ref, t);
    worst = std::max(worst, (unwrapped(rep, t) - u).norm());
    worst = std::max(worst, (unwrapped(rep, t + n) - u - Eigen::Vector3d(BOX, 0, 0)).norm());
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(Replicate, OtherAtomStylesUseTheStockCommand)
{
  Lammps L;
  L.cmds("units lj\natom_style atomic\nregion b block 0 2 0 2 0 2\ncreate_box 1 b\n"
         "create_atoms 1 single 1 1 1\nmass 1 1.0\nreplicate 3 1 1");
  EXPECT_EQ(L.lmp->atom->natoms, 3);
  EXPECT_DOUBLE_EQ(L.lmp->domain->xprd, 6.0);
}
