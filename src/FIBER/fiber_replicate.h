/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   replicate for atom_style fiberseg. The stock command builds a new Atom
   class, whose style map holds only LAMMPS's own styles ("Unrecognized atom
   style 'fiberseg'"); this one replicates into the existing Atom class and
   hands every other atom style to the stock command. Same syntax:
   replicate nx ny nz [bbox] (bbox is accepted; each rank replicates its own
   atoms, so it changes nothing here). Per-atom data of fixes is copied with
   the atoms.
------------------------------------------------------------------------- */

#ifndef LMP_FIBER_REPLICATE_H
#define LMP_FIBER_REPLICATE_H

#include "command.h"

namespace LAMMPS_NS {

class FiberReplicate : public Command {
 public:
  FiberReplicate(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

 private:
  void replicate_in_place(int nx, int ny, int nz);
};

}    // namespace LAMMPS_NS

#endif
