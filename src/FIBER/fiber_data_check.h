/* -*- c++ -*- -------------------------------------------------------------
   FIBER package for LAMMPS.  SPDX-License-Identifier: GPL-2.0-only
   Checks of an atom_style fiberseg data file before the stock read_data
   sees it. The reader of the LAMMPS version FIBER builds against crashes on
   some malformed files (a missing Atoms column, a Bonds section cut short)
   and loops for ever remapping a coordinate such as 1e308 into the box;
   these checks stop such files with a message that names the line.
   LAMMPS-free: the caller turns a message into an ERROR.
------------------------------------------------------------------------- */

#ifndef FIBER_DATA_CHECK_H
#define FIBER_DATA_CHECK_H

#include <istream>
#include <string>

namespace FiberData {

// Checks the data file read from 'in' (named 'name' in messages): header
// counts and box; per section line counts; the column count and the
// finiteness of every Atoms line (id fiber-ID type radius half-length qw qx
// qy qz x y z [ix iy iz]), positions within MAX_BOX_LENGTHS box lengths of
// the box; Velocities lines (id vx vy vz wx wy wz r0 r1 r2 r3); every Bonds
// line complete, of a declared bond type, between two atoms of the Atoms
// section. Sections it does not know end the check (the stock reader
// handles them). Returns "" if nothing is wrong, else the message.
std::string check_fiberseg_data(std::istream &in, const std::string &name);

constexpr double MAX_BOX_LENGTHS = 100.0;

}    // namespace FiberData

#endif
