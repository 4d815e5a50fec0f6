/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "atom_vec_fiberseg.h"

#include "atom.h"
#include "error.h"
#include "fiber_quaternion.h"
#include "fmt/format.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

namespace {
constexpr double MY_PI = 3.14159265358979323846;
}

/* ---------------------------------------------------------------------- */

AtomVecFiberSeg::AtomVecFiberSeg(LAMMPS *lmp) :
    AtomVec(lmp), halflen(nullptr), quat(nullptr), rest(nullptr), prev(nullptr), next(nullptr)
{
  molecular = Atom::MOLECULAR;
  bonds_allow = 1;           // joints are bonds (DESIGN.md 4)
  mass_type = PER_ATOM;      // mass = segment volume, only for LAMMPS's thermo
  atom->molecule_flag = 1;   // fiber ID
  atom->radius_flag = atom->rmass_flag = atom->omega_flag = atom->torque_flag = 1;

  // the atom style may be created again (read_restart, a second atom_style,
  // clear + restart): re-point an existing entry instead of adding a second
  add_or_repoint(HALFLEN, &halflen, Atom::DOUBLE, 0);
  add_or_repoint(QUAT, &quat, Atom::DOUBLE, 4);
  add_or_repoint(REST, &rest, Atom::DOUBLE, 4);
  const int tagint_type = sizeof(tagint) == 8 ? Atom::BIGINT : Atom::INT;
  add_or_repoint(PREV, &prev, tagint_type, 0);
  add_or_repoint(NEXT, &next, tagint_type, 0);

  // quat and omega change every step: forward comm; static ones: border
  // the rest rotation of each joint travels in the Velocities section, the
  // one per-atom section LAMMPS lets an atom style extend (velocities of
  // inertialess segments are recomputed anyway), so write_data keeps it
  fields_grow = (char *) "molecule num_bond bond_type bond_atom nspecial special "
                         "radius rmass omega torque halflen fiber_quat fiber_rest "
                         "fiber_prev fiber_next";
  fields_copy = (char *) "molecule num_bond bond_type bond_atom nspecial special "
                         "radius rmass omega halflen fiber_quat fiber_rest fiber_prev fiber_next";
  fields_comm = (char *) "fiber_quat";
  fields_comm_vel = (char *) "fiber_quat omega";
  fields_reverse = (char *) "torque";
  fields_border = (char *) "molecule radius rmass halflen fiber_quat fiber_rest fiber_prev "
                           "fiber_next";
  fields_border_vel = (char *) "molecule radius rmass halflen fiber_quat fiber_rest fiber_prev "
                               "fiber_next omega";
  fields_exchange = (char *) "molecule num_bond bond_type bond_atom nspecial special "
                             "radius rmass omega halflen fiber_quat fiber_rest fiber_prev "
                             "fiber_next";
  fields_restart = (char *) "molecule num_bond bond_type bond_atom "
                            "radius rmass omega halflen fiber_quat fiber_rest fiber_prev fiber_next";
  fields_create = (char *) "molecule num_bond nspecial radius rmass omega halflen fiber_quat "
                           "fiber_rest fiber_prev fiber_next";
  fields_data_atom = (char *) "id molecule type radius halflen fiber_quat x";
  fields_data_vel = (char *) "id v omega fiber_rest";

  setup_fields();
}

/* ---------------------------------------------------------------------- */

void AtomVecFiberSeg::add_or_repoint(const char *name, void *address, int datatype, int cols)
{
  for (int i = 0; i < atom->nperatom; i++)
    if (strcmp(atom->peratom[i].name, name) == 0) {
      atom->peratom[i].address = address;
      return;
    }
  atom->add_peratom(name, address, datatype, cols);
}

/* ---------------------------------------------------------------------- */

// the styles look the fields up every step: the index of the last match is
// tried first (one string comparison instead of one per registered field)
static void *peratom_address(Atom *atom, const char *name, int &hint)
{
  if (!atom->avec || !atom->atom_style || strcmp(atom->atom_style, "fiberseg") != 0) return nullptr;
  if (hint >= 0 && hint < atom->nperatom && strcmp(atom->peratom[hint].name, name) == 0)
    return atom->peratom[hint].address;
  for (int i = 0; i < atom->nperatom; i++)
    if (strcmp(atom->peratom[i].name, name) == 0) {
      hint = i;
      return atom->peratom[i].address;
    }
  return nullptr;
}

static int hint_halflen = -1, hint_quat = -1, hint_rest = -1, hint_prev = -1, hint_next = -1;

double *AtomVecFiberSeg::halflen_of(Atom *atom)
{
  void *a = peratom_address(atom, HALFLEN, hint_halflen);
  return a ? *static_cast<double **>(a) : nullptr;
}

double **AtomVecFiberSeg::quat_of(Atom *atom)
{
  void *a = peratom_address(atom, QUAT, hint_quat);
  return a ? *static_cast<double ***>(a) : nullptr;
}

double **AtomVecFiberSeg::rest_of(Atom *atom)
{
  void *a = peratom_address(atom, REST, hint_rest);
  return a ? *static_cast<double ***>(a) : nullptr;
}

tagint *AtomVecFiberSeg::prev_of(Atom *atom)
{
  void *a = peratom_address(atom, PREV, hint_prev);
  return a ? *static_cast<tagint **>(a) : nullptr;
}

tagint *AtomVecFiberSeg::next_of(Atom *atom)
{
  void *a = peratom_address(atom, NEXT, hint_next);
  return a ? *static_cast<tagint **>(a) : nullptr;
}

/* ---------------------------------------------------------------------- */

void AtomVecFiberSeg::grow_pointers()
{
  radius = atom->radius;
  rmass = atom->rmass;
  omega = atom->omega;
  num_bond = atom->num_bond;
  nspecial = atom->nspecial;
}

/* mass of a spherocylinder of unit density: only LAMMPS's thermo uses it */

void AtomVecFiberSeg::set_mass(int i)
{
  const double b = radius[i], l = halflen[i];
  rmass[i] = MY_PI * b * b * (2.0 * l + 4.0 * b / 3.0);
}

/* create_atoms: a segment of half-length 1 and radius 0.1 along z */

void AtomVecFiberSeg::create_atom_post(int i)
{
  radius[i] = 0.1;
  halflen[i] = 1.0;
  quat[i][0] = 1.0;
  quat[i][1] = quat[i][2] = quat[i][3] = 0.0;
  rest[i][0] = rest[i][1] = rest[i][2] = rest[i][3] = 0.0;
  prev[i] = next[i] = 0;
  set_mass(i);
}

/* ---------------------------------------------------------------------- */

void AtomVecFiberSeg::data_atom_post(int i)
{
  const tagint id = atom->tag[i];
  if (!(radius[i] > 0.0) || !std::isfinite(radius[i]))
    error->one(FLERR, fmt::format("Atom {} in the Atoms section has radius {}; atom_style "
                                  "fiberseg needs a radius > 0", id, radius[i]));
  if (!(halflen[i] > 0.0) || !std::isfinite(halflen[i]))
    error->one(FLERR, fmt::format("Atom {} in the Atoms section has half-length {}; atom_style "
                                  "fiberseg needs a half-length > 0", id, halflen[i]));
  double *q = quat[i];
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 1.0e-8) || !std::isfinite(norm))
    error->one(FLERR, fmt::format("Atom {} in the Atoms section has quaternion ({} {} {} {}) "
                                  "of norm {}; atom_style fiberseg needs a non-zero quaternion",
                                  id, q[0], q[1], q[2], q[3], norm));
  for (int k = 0; k < 4; k++) q[k] /= norm;
  set_mass(i);
  omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
  rest[i][0] = rest[i][1] = rest[i][2] = rest[i][3] = 0.0;
  prev[i] = next[i] = 0;
  num_bond[i] = 0;
  nspecial[i][0] = nspecial[i][1] = nspecial[i][2] = 0;
}

/* ---------------------------------------------------------------------- */

void AtomVecFiberSeg::unpack_restart_init(int i)
{
  nspecial[i][0] = nspecial[i][1] = nspecial[i][2] = 0;
}

/* ----------------------------------------------------------------------
   per-atom values for compute property/atom (and so dump custom):
   halflen, qw qx qy qz (quaternion), px py pz (the segment axis p = R(q) e3)
------------------------------------------------------------------------- */

static const char *const property_names[] = {"halflen", "qw", "qx", "qy",
                                             "qz",      "px", "py", "pz"};

int AtomVecFiberSeg::property_atom(char *name)
{
  for (int k = 0; k < 8; k++)
    if (strcmp(name, property_names[k]) == 0) return k;
  return -1;
}

void AtomVecFiberSeg::pack_property_atom(int index, double *buf, int nvalues, int groupbit)
{
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  for (int i = 0, n = 0; i < nlocal; i++, n += nvalues) {
    if (!(mask[i] & groupbit)) {
      buf[n] = 0.0;
    } else if (index == 0) {
      buf[n] = halflen[i];
    } else if (index <= 4) {
      buf[n] = quat[i][index - 1];
    } else {
      buf[n] = FiberNumerics::quat_axis(quat[i])[index - 5];
    }
  }
}
