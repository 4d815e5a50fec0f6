// SPDX-License-Identifier: GPL-2.0-only
// The fibers whose joints one rank solves: each fiber is solved once, by the
// rank that owns its middle segment (its anchor), from local copies of its
// segments. Built by fix fiber/joint after each neighbor-list build; local
// indices stay valid until the next one. LAMMPS-free data.
#ifndef FIBER_CHAIN_LIST_H
#define FIBER_CHAIN_LIST_H

#include "fiber_lattice.h"

#include <cstdint>
#include <vector>

namespace FiberNumerics {

struct FiberChainList {
  std::vector<int> first{0};           // chain c: entries first[c] .. first[c+1]-1, head to tail
  std::vector<int> atom;               // local index of the copy of the entry's segment
  std::vector<LatticeImage> image;     // segment = copy + h image (one unwrapped frame per chain)
  std::vector<double> kb, kt;          // hinge constants of the joint after the entry
  std::vector<std::int64_t> fiber;     // per chain: fiber ID (molecule)
  std::vector<std::int64_t> head;      // per chain: tag of its first segment
  int version = 0;                     // changes with every rebuild

  int size() const { return static_cast<int>(first.size()) - 1; }
  int length(int c) const { return first[c + 1] - first[c]; }
  void clear()
  {
    first.assign(1, 0);
    atom.clear();
    image.clear();
    kb.clear();
    kt.clear();
    fiber.clear();
    head.clear();
    version++;
  }
};

}    // namespace FiberNumerics

#endif
