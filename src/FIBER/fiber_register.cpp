/* ----------------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fiber_register.h"

#include "atom.h"
#include "atom_vec_fiberseg.h"
#include "command.h"
#include "compute_fiber_contact_atom.h"
#include "compute_stress_slenderbody.h"
#include "create_box.h"
#include "fix_fiber_inertialess.h"
#include "fix_fiber_joint.h"
#include "pair_fiber_friction.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "read_data.h"
#include "read_restart.h"
#include "version.h"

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

void register_commands(LAMMPS *lmp)
{
  auto &cmap = *lmp->input->command_map;
  cmap["fiber_register"] = &command_creator<FiberRegisterCommand>;
  cmap["read_restart"] = &command_creator<Reregistering<ReadRestart>>;
  cmap["read_data"] = &command_creator<Reregistering<ReadData>>;
  cmap["create_box"] = &command_creator<Reregistering<CreateBox>>;
}

}    // namespace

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
