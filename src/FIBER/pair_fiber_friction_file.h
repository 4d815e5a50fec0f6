/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   pair_coeff I J file FILE SET [mu_s M] [mu_k K] of pair_style
   fiber/friction: a named
   parameter set of a potential file (potentials/*.fiber, format in
   potentials/README.md), read on rank 0 with LAMMPS's PotentialFileReader.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_FIBER_FRICTION_FILE_H
#define LMP_PAIR_FIBER_FRICTION_FILE_H

#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;

// the arguments of the inline form that set 'SET' of 'FILE' stands for:
// {I, J, [scaled,] F, a, mu_s, mu_k} (mu_s, mu_k replaced by the keywords);
// ERROR for a missing file, an unknown set, and an entry that is not 7
// valid values
std::vector<std::string> fiber_friction_file_args(LAMMPS *lmp, int narg, char **arg);

// FILE as given if it exists, else in the FIBER potentials directories
// (the source tree's potentials/, <prefix>/share/fiber/potentials of an
// installed libfiber); LAMMPS_POTENTIALS is searched by the reader itself
std::string fiber_potential_path(const std::string &file);
}    // namespace LAMMPS_NS

#endif
