// SPDX-License-Identifier: GPL-2.0-only
// atom_style fiberseg: data-file round trip, ghost communication, per-atom
// properties for dumps.
#include "lammps_fixture.h"

#include "atom_vec_fiberseg.h"
#include "fiber_quaternion.h"
#include "comm.h"

#include <Eigen/Core>
#include <cstdlib>
#include <gtest/gtest.h>

using namespace FiberTest;

namespace {
void setup_three(Lammps &L, const std::string &data)
{
  std::vector<std::vector<double>> atoms;
  const double p[3][3] = {{0.3, 0.2, 0.9}, {-0.7, 0.1, 0.2}, {0.1, -0.9, -0.3}};
  for (int k = 0; k < 3; k++) {
    auto q = quat_from_axis(p[k][0], p[k][1], p[k][2]);
    for (double &c : q) c *= 2.5;    // not normalised on purpose: read_data normalises
    atoms.push_back({double(k + 2), 1, 0.05 + 0.01 * k, 1.0 + 0.5 * k, q[0], q[1], q[2], q[3], 1.0 + 3 * k, 9.5, 0.3 + 3 * k});
  }
  write_data(data, 10.0, atoms);
  L.cmds("units lj\natom_style fiberseg\nread_data " + data);
}
}    // namespace

TEST(AtomStyle, DataFileRoundTrip)
{
  Lammps A;
  setup_three(A, tmp("rt.data"));
  A.cmds("fix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0\ntimestep 0.01\nrun 20");
  A.cmd("write_data " + tmp("rt_out.data"));
  Lammps B;
  B.cmds("units lj\natom_style fiberseg\nread_data " + tmp("rt_out.data"));
  double **qa = LAMMPS_NS::AtomVecFiberSeg::quat_of(A.lmp->atom), **qb = LAMMPS_NS::AtomVecFiberSeg::quat_of(B.lmp->atom);
  double *la = LAMMPS_NS::AtomVecFiberSeg::halflen_of(A.lmp->atom), *lb = LAMMPS_NS::AtomVecFiberSeg::halflen_of(B.lmp->atom);
  ASSERT_EQ(B.lmp->atom->natoms, 3);
  for (int tag = 1; tag <= 3; tag++) {
    const int i = A.local(tag), j = B.local(tag);
    EXPECT_EQ(A.lmp->atom->molecule[i], B.lmp->atom->molecule[j]);
    EXPECT_EQ(A.lmp->atom->radius[i], B.lmp->atom->radius[j]);
    EXPECT_EQ(la[i], lb[j]);
    EXPECT_EQ(A.lmp->atom->image[i], B.lmp->atom->image[j]);
    for (int k = 0; k < 3; k++) {
      EXPECT_NEAR(A.lmp->atom->x[i][k], B.lmp->atom->x[j][k], 1e-15 * 10);
      EXPECT_EQ(A.lmp->atom->v[i][k], B.lmp->atom->v[j][k]);
      EXPECT_EQ(A.lmp->atom->omega[i][k], B.lmp->atom->omega[j][k]);
    }
    // written at full precision, re-normalised on reading: equal to round-off
    for (int k = 0; k < 4; k++) EXPECT_NEAR(qa[i][k], qb[j][k], 3e-16);
  }
}

TEST(AtomStyle, QuaternionNormalisedOnRead)
{
  Lammps L;
  setup_three(L, tmp("norm.data"));
  double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(L.lmp->atom);
  for (int i = 0; i < L.lmp->atom->nlocal; i++)
    EXPECT_NEAR(q[i][0] * q[i][0] + q[i][1] * q[i][1] + q[i][2] * q[i][2] + q[i][3] * q[i][3], 1.0, 1e-15);
}

TEST(AtomStyle, GhostsCarryTheChangingFields)
{
  // periodic images (ghosts) must see the quaternion and omega of their owner
  // after the owners moved, also across the sheared z boundary
  Lammps L;
  setup_three(L, tmp("ghost.data"));
  L.cmds("comm_modify vel yes cutoff 4.0\nfix flow all deform 1 xz erate 1.0 remap v\n"
         "fix move all fiber/inertialess eta0 1.0\ntimestep 0.01\nrun 37");
  auto *atom = L.lmp->atom;
  // Within a step, the forward communication follows initial_integrate: the
  // force phase sees ghosts equal to their owners, while final_integrate then
  // updates the owners' velocities only (as with fix nve). Communicate once
  // more, as the next step will, and compare.
  L.lmp->comm->forward_comm();
  double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(atom);
  double *hl = LAMMPS_NS::AtomVecFiberSeg::halflen_of(atom);
  ASSERT_GT(atom->nghost, 0);
  for (int g = atom->nlocal; g < atom->nlocal + atom->nghost; g++) {
    const int o = L.local(atom->tag[g]);
    ASSERT_GE(o, 0);
    for (int k = 0; k < 4; k++) EXPECT_EQ(q[g][k], q[o][k]);
    for (int k = 0; k < 3; k++) EXPECT_EQ(atom->omega[g][k], atom->omega[o][k]);
    EXPECT_EQ(hl[g], hl[o]);
    EXPECT_EQ(atom->radius[g], atom->radius[o]);
    EXPECT_EQ(atom->molecule[g], atom->molecule[o]);
  }
}

TEST(AtomStyle, PropertyAtomGivesAxisAndHalflength)
{
  Lammps L;
  setup_three(L, tmp("prop.data"));
  L.cmds("compute p all property/atom halflen qw qx qy qz px py pz\nrun 0");
  auto *c = L.compute("p");
  c->compute_peratom();
  double **q = LAMMPS_NS::AtomVecFiberSeg::quat_of(L.lmp->atom);
  for (int i = 0; i < L.lmp->atom->nlocal; i++) {
    const Eigen::Vector3d p = FiberNumerics::quat_axis(q[i]);
    EXPECT_EQ(c->array_atom[i][0], LAMMPS_NS::AtomVecFiberSeg::halflen_of(L.lmp->atom)[i]);
    for (int k = 0; k < 4; k++) EXPECT_EQ(c->array_atom[i][1 + k], q[i][k]);
    for (int k = 0; k < 3; k++) EXPECT_EQ(c->array_atom[i][5 + k], p[k]);
  }
}
