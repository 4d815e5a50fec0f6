// SPDX-License-Identifier: GPL-2.0-only
// A forward message to the ghosts that are read rather than to all of them:
// the velocity solve reads the force and torque of a ghost only where this
// rank solves a fiber that a rank boundary cuts (~4 % of the ghosts of the
// frictional base scene on two ranks, bench/README.md). After each rebuild
// of the ghosts every rank marks the slots it reads (used); a reverse
// communication of the marks tells each sender which entries of each swap's
// send list the receiver reads (picks) and passes the marks on to the ghosts
// that forward to further images. A forward message then packs the picked
// entries of each swap and the receiver unpacks its used slots, in order.
// LAMMPS's CommBrick runs the swaps of a reverse communication in the
// opposite order to those of a forward one, so the k-th swap of a forward
// message packs the picks of the (N-1-k)-th reverse swap. LAMMPS-free.
#ifndef FIBER_GHOST_PICKS_H
#define FIBER_GHOST_PICKS_H

#include <cstddef>
#include <vector>

namespace FiberNumerics {

struct GhostPicks {
  std::vector<char> used;                 // per atom slot: read here, or by a rank it is forwarded to
  std::vector<std::vector<int>> picks;    // per swap of the reverse message: positions in its send list
  std::size_t next = 0;                   // swaps of the current forward message so far

  // the marks of the receiver's slots first .. first + n - 1
  int pack_marks(int n, int first, double *buf) const
  {
    for (int i = 0; i < n; i++) buf[i] = used[first + i];
    return n;
  }
  // the sender's side: the positions of its send list that are read; a
  // read ghost that this rank forwards is then read here too
  void unpack_marks(int n, const int *list, const double *buf, int nlocal)
  {
    picks.emplace_back();
    for (int i = 0; i < n; i++) {
      if (buf[i] == 0.0) continue;
      picks.back().push_back(i);
      if (list[i] >= nlocal) used[list[i]] = 1;
    }
  }
  // the picks of the next swap of a forward message
  const std::vector<int> &forward_swap() { return picks[picks.size() - 1 - next++]; }
};

}    // namespace FiberNumerics

#endif
