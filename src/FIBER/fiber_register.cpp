/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fiber_register.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "command.h"
#include "comm.h"
#include "compute_fiber_contact_atom.h"
#include "compute_stress_slenderbody.h"
#include "create_box.h"
#include "error.h"
#include "fiber_data_check.h"
#include "fiber_replicate.h"
#include "fix_fiber_inertialess.h"
#include "fix_fiber_joint.h"
#include "pair_fiber_friction.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "library.h"
#include "modify.h"
#include "read_data.h"
#include "read_restart.h"
#include "version.h"

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace {

template <class T> AtomVec *avec_creator(LAMMPS *lmp)
{
  return new T(lmp);
}
template <class T> Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}
template <class T> Fix *fix_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
template <class T> Compute *compute_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
template <class T> Command *command_creator(LAMMPS *lmp)
{
  return new T(lmp);
}

// The fix, compute and pair styles, once: inserted into LAMMPS's maps by
// register_maps() and handed to LAMMPS's plugin registry by lammpsplugin_init()
struct StyleEntry {
  const char *style, *name, *info;
  Fix *(*fix)(LAMMPS *, int, char **);
  Compute *(*compute)(LAMMPS *, int, char **);
  Pair *(*pair)(LAMMPS *);
};
const StyleEntry styles[] = {
    {"fix", "fiber/inertialess", "FIBER fix fiber/inertialess (overdamped fiber segments)",
     &fix_creator<FixFiberInertialess>, nullptr, nullptr},
    {"fix", "fiber/joint", "FIBER fix fiber/joint (joints and hinges of flexible fibers)",
     &fix_creator<FixFiberJoint>, nullptr, nullptr},
    {"pair", "fiber/friction", "FIBER pair style fiber/friction (segment contacts, normal repulsion)",
     nullptr, nullptr, &pair_creator<PairFiberFriction>},
    {"compute", "stress/slenderbody", "FIBER compute stress/slenderbody (slender-body particle stress)",
     nullptr, &compute_creator<ComputeStressSlenderbody>, nullptr},
    {"compute", "fiber/contact/atom", "FIBER compute fiber/contact/atom (contacts and contact force per segment)",
     nullptr, &compute_creator<ComputeFiberContactAtom>, nullptr},
};

// styles that live in the maps 'clear' recreates
void register_maps(LAMMPS *lmp)
{
  (*lmp->atom->avec_map)["fiberseg"] = &avec_creator<AtomVecFiberSeg>;
  for (const StyleEntry &e : styles) {
    if (e.fix) (*lmp->modify->fix_map)[e.name] = e.fix;
    if (e.compute) (*lmp->modify->compute_map)[e.name] = e.compute;
    if (e.pair) (*lmp->force->pair_map)[e.name] = e.pair;
  }
}

bool registered(LAMMPS *lmp)
{
  return lmp->atom->avec_map->count("fiberseg") > 0;
}

// fiber_register: put the FIBER styles (back) into the style maps
class FiberRegisterCommand : public Command {
 public:
  FiberRegisterCommand(LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override { register_maps(lmp); }
};

// The commands that start a system, wrapped to re-register first: after a
// 'clear' the maps are new and only hold LAMMPS's own styles.
template <class Base> class Reregistering : public Command {
 public:
  Reregistering(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override
  {
    if (!registered(lmp)) register_maps(lmp);
    Base base(lmp);
    base.command(narg, arg);
  }
};

// read_data of a fiberseg system: the file is checked first (rank 0 reads
// it, every rank stops with the same ERROR), since the stock reader crashes
// or hangs on some malformed files (fiber_data_check.h)
class CheckedReadData : public Command {
 public:
  CheckedReadData(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override
  {
    if (!registered(lmp)) register_maps(lmp);
    if (narg > 0 && atom->atom_style && strcmp(atom->atom_style, "fiberseg") == 0) check(arg[0]);
    ReadData base(lmp);
    base.command(narg, arg);
  }

 private:
  void check(const std::string &file)
  {
    std::string message;
    if (comm->me == 0 && !utils::strmatch(file, "\\.gz$")) {
      std::ifstream in(file);
      if (in) message = FiberData::check_fiberseg_data(in, file);    // unreadable: the stock error
    }
    int n = static_cast<int>(message.size());
    MPI_Bcast(&n, 1, MPI_INT, 0, world);
    if (n == 0) return;
    message.resize(n);
    MPI_Bcast(&message[0], n, MPI_CHAR, 0, world);
    error->all(FLERR, message);
  }
};

void register_commands(LAMMPS *lmp)
{
  auto &cmap = *lmp->input->command_map;
  cmap["fiber_register"] = &command_creator<FiberRegisterCommand>;
  cmap["read_restart"] = &command_creator<Reregistering<ReadRestart>>;
  cmap["read_data"] = &command_creator<CheckedReadData>;
  cmap["create_box"] = &command_creator<Reregistering<CreateBox>>;
  cmap["replicate"] = &command_creator<FiberReplicate>;
}

// one line of names in the layout of the stock help (-h)
void print_names(FILE *fp, const char *section, const std::vector<std::string> &names)
{
  fprintf(fp, "* %s:\n", section);
  int pos = 0;
  for (const auto &n : names) {
    const int width = n.size() < 16 ? 16 : n.size() < 32 ? 32 : 48;
    if (pos + width > 80) {
      fprintf(fp, "\n");
      pos = 0;
    }
    fprintf(fp, "%-*s", width, n.c_str());
    pos += width;
  }
  fprintf(fp, "\n\n");
}

}    // namespace

void LAMMPS_NS::fiber_print_styles(FILE *fp)
{
  std::vector<std::string> fix, compute, pair;
  for (const StyleEntry &e : styles) {
    if (e.fix) fix.emplace_back(e.name);
    if (e.compute) compute.emplace_back(e.name);
    if (e.pair) pair.emplace_back(e.name);
  }
  fprintf(fp, "List of the FIBER package styles registered by this executable\n\n");
  print_names(fp, "Atom styles", {"fiberseg"});
  print_names(fp, "Pair styles", pair);
  print_names(fp, "Fix styles", fix);
  print_names(fp, "Compute styles", compute);
  print_names(fp, "Command styles", {"fiber_register"});
  fprintf(fp, "FIBER also wraps the stock commands read_data (checks fiberseg data files),\n"
              "read_restart and create_box (re-register the styles after clear) and\n"
              "replicate (replicates fiberseg systems)\n\n");
}

void LAMMPS_NS::fiber_register_styles(LAMMPS *lmp)
{
  register_maps(lmp);
  register_commands(lmp);
}

extern "C" int fiber_register_lammps(void *lmp)
{
  if (!lmp) return 1;
  fiber_register_styles(static_cast<LAMMPS *>(lmp));
  return 0;
}

extern "C" void *fiber_extract_atom(void *lmp, const char *name, int *datatype, int *cols)
{
  if (!lmp || !name) return nullptr;
  Atom *atom = static_cast<LAMMPS *>(lmp)->atom;
  *cols = 0;
  *datatype = LAMMPS_DOUBLE;
  if (strcmp(name, "halflen") == 0) return AtomVecFiberSeg::halflen_of(atom);
  // 2D arrays of LAMMPS's memory class are contiguous: the first row's address
  double **q2 = nullptr;
  if (strcmp(name, "quat") == 0) q2 = AtomVecFiberSeg::quat_of(atom);
  if (strcmp(name, "rest") == 0) q2 = AtomVecFiberSeg::rest_of(atom);
  if (q2) {
    *datatype = LAMMPS_DOUBLE_2D;
    *cols = 4;
    return q2[0];
  }
  *datatype = sizeof(tagint) == 8 ? LAMMPS_INT64 : LAMMPS_INT;
  if (strcmp(name, "prev") == 0) return AtomVecFiberSeg::prev_of(atom);
  if (strcmp(name, "next") == 0) return AtomVecFiberSeg::next_of(atom);
  return nullptr;
}

/* ----------------------------------------------------------------------
   plugin entry: fix and compute go through LAMMPS's plugin registry (so
   'plugin list' shows them); atom styles cannot be plugins in any LAMMPS
   version, so fiberseg and the commands are inserted directly
------------------------------------------------------------------------- */

extern "C" void lammpsplugin_init(void *lmpptr, void *handle, void *regfunc)
{
  auto *lmp = static_cast<LAMMPS *>(lmpptr);
  auto reg = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "FIBER developers";
  plugin.handle = handle;

  for (const StyleEntry &e : styles) {
    plugin.style = e.style;
    plugin.name = e.name;
    plugin.info = e.info;
    if (e.pair) plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1 *>(e.pair);
    else
      plugin.creator.v2 = e.fix ? reinterpret_cast<lammpsplugin_factory2 *>(e.fix)
                                : reinterpret_cast<lammpsplugin_factory2 *>(e.compute);
    (*reg)(&plugin, lmp);
  }

  plugin.style = "command";
  plugin.name = "fiber_register";
  plugin.info = "FIBER command fiber_register (re-register the styles after clear)";
  plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1 *>(&command_creator<FiberRegisterCommand>);
  (*reg)(&plugin, lmp);

  (*lmp->atom->avec_map)["fiberseg"] = &avec_creator<AtomVecFiberSeg>;
  register_commands(lmp);
}
