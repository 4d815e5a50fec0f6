// SPDX-License-Identifier: GPL-2.0-only
// The forward message to the ghosts that are read (fiber_ghost_picks.h), on
// two ranks that trade their swaps as LAMMPS's CommBrick does (forward in
// swap order, reverse in the opposite order; the third swap forwards ghosts
// of the first two on to a further image): every ghost a rank reads gets
// its owner's value, also through a ghost that forwards it, no other ghost
// is written, and the message is shorter than one of every ghost.
#include "fiber_ghost_picks.h"

#include <gtest/gtest.h>
#include <vector>

using namespace FiberNumerics;

namespace {

constexpr int NLOCAL = 10, NSWAP = 3, NONE = -1;

struct Rank {
  std::vector<int> tag;                       // per slot: the atom it is a copy of
  std::vector<double> value;                  // per slot: owned values; ghosts from the messages
  std::vector<std::vector<int>> sendlist;     // per swap
  std::vector<int> first, recvnum;            // per swap: the slots it fills
  GhostPicks picks;
};

Rank make_rank(int me)
{
  Rank r;
  for (int i = 0; i < NLOCAL; i++) {
    r.tag.push_back(100 * me + i);
    r.value.push_back(1.0 + 100 * me + i);
  }
  r.sendlist = {{0, 1, 2, 3, 4}, {5, 7, 9}, {10, 12, 15, 1}};    // the third: ghosts of swaps 0, 1, and one owned
  int slots = NLOCAL;
  for (int s = 0; s < NSWAP; s++) {
    r.first.push_back(slots);
    r.recvnum.push_back(static_cast<int>(r.sendlist[s].size()));    // both ranks send alike
    slots += r.recvnum[s];
  }
  r.tag.resize(slots, NONE);
  r.value.resize(slots, -7.0);    // never written unless read
  return r;
}

}    // namespace

TEST(GhostPicks, ReadGhostsGetTheirOwnersValuesAndNothingElseIsSent)
{
  Rank rk[2] = {make_rank(0), make_rank(1)};
  // the ghosts' tags, by a full forward of the tags (as LAMMPS's borders)
  for (int s = 0; s < NSWAP; s++)
    for (int me = 0; me < 2; me++) {
      Rank &from = rk[1 - me], &to = rk[me];
      for (int i = 0; i < to.recvnum[s]; i++) to.tag[to.first[s] + i] = from.tag[from.sendlist[s][i]];
    }
  // the ghosts each rank reads: on rank 0 one of swap 1 and two of swap 2
  // (one of them an image forwarded through a ghost of rank 1), on rank 1
  const std::vector<int> read[2] = {{16, 18, 21}, {11, 13, 19, 20}};
  for (int me = 0; me < 2; me++) {
    rk[me].picks.used.assign(rk[me].tag.size(), 0);
    for (int g : read[me]) rk[me].picks.used[g] = 1;
  }
  // the marks: a reverse message, swaps in the opposite order
  for (int s = NSWAP - 1; s >= 0; s--) {
    std::vector<double> buf[2];
    for (int me = 0; me < 2; me++) {
      buf[me].resize(rk[me].recvnum[s]);
      EXPECT_EQ(rk[me].picks.pack_marks(rk[me].recvnum[s], rk[me].first[s], buf[me].data()), rk[me].recvnum[s]);
    }
    for (int me = 0; me < 2; me++) {
      Rank &to = rk[1 - me];
      to.picks.unpack_marks(static_cast<int>(to.sendlist[s].size()), to.sendlist[s].data(), buf[me].data(), NLOCAL);
    }
  }
  // the forward message of the values, twice (the picks stay valid)
  for (int round = 0; round < 2; round++) {
    int sent = 0, all = 0;
    for (Rank &r : rk) r.picks.next = 0;
    for (int s = 0; s < NSWAP; s++) {
      std::vector<double> buf[2];
      for (int me = 0; me < 2; me++) {
        for (int i : rk[me].picks.forward_swap()) buf[me].push_back(rk[me].value[rk[me].sendlist[s][i]]);
        sent += static_cast<int>(buf[me].size());
        all += static_cast<int>(rk[me].sendlist[s].size());
      }
      for (int me = 0; me < 2; me++) {
        Rank &to = rk[1 - me];
        size_t m = 0;
        for (int i = to.first[s]; i < to.first[s] + to.recvnum[s]; i++)
          if (to.picks.used[i]) to.value[i] = buf[me].at(m++);
        EXPECT_EQ(m, buf[me].size());
      }
    }
    EXPECT_LT(sent, all);
    for (int me = 0; me < 2; me++) {
      for (int g : read[me]) {
        const int t = rk[me].tag[g];
        EXPECT_EQ(rk[me].value[g], 1.0 + t) << "rank " << me << " ghost " << g << " of atom " << t;
      }
      for (size_t g = NLOCAL; g < rk[me].tag.size(); g++)
        if (!rk[me].picks.used[g]) EXPECT_EQ(rk[me].value[g], -7.0) << "rank " << me << " ghost " << g;
    }
  }
  // ghosts read on rank 1 that rank 0 receives first and forwards (rank 1's
  // slots 19 and 20 are rank 0's ghosts 12 and 15, of its send list of swap
  // 2): rank 0 marks them too
  EXPECT_TRUE(rk[0].picks.used[12]);
  EXPECT_TRUE(rk[0].picks.used[15]);
}
