// SPDX-License-Identifier: GPL-2.0-only
// The reverse message of the ghosts with values (fiber_ghost_message.h): the
// owners receive exactly the sums a message of every ghost gives, the message
// lists the rows with values while that is shorter, and it never exceeds the
// width it declares, whatever rows hold values.
#include "fiber_ghost_message.h"

#include <algorithm>
#include <gtest/gtest.h>
#include <random>
#include <vector>

using namespace FiberNumerics;

namespace {
constexpr int NA = 9, NB = 4;

struct Rows {
  std::vector<double> a, b;
  std::vector<double *> pa, pb;
  explicit Rows(int n) : a(static_cast<size_t>(n) * NA, 0.0), b(static_cast<size_t>(n) * NB, 0.0), pa(n), pb(n)
  {
    for (int i = 0; i < n; i++) {
      pa[i] = &a[static_cast<size_t>(i) * NA];
      pb[i] = &b[static_cast<size_t>(i) * NB];
    }
  }
};

// ghost rows first .. first + n - 1 of g, row i holding values when has(i);
// one value of b alone in some rows, so that either array marks a row
template <class Has>
void fill(Rows &g, int first, int n, Has has)
{
  for (int i = 0; i < n; i++) {
    if (!has(i)) continue;
    if (i % 3 == 1) {
      g.pb[first + i][2] = -0.25 * (i + 1);
      continue;
    }
    for (int k = 0; k < NA; k++) g.pa[first + i][k] = 1.0 + i + 0.01 * k;
    for (int k = 0; k < NB; k++) g.pb[first + i][k] = -3.0 * i + k;
  }
}

// packs ghosts first .. first + n - 1 of g and adds them to the owners'
// rows list[] of o; the same with every row sent, added to r: o must equal
// r bit for bit. Returns the length of the message
int round_trip(Rows &g, int first, int n, const std::vector<int> &list, Rows &o, Rows &r)
{
  std::vector<double> buf(static_cast<size_t>(message_width(NA, NB)) * n + 1, 1e300);
  const int m = pack_rows_with_values<NA, NB>(n, first, g.pa.data(), g.pb.data(), buf.data());
  EXPECT_LE(m, message_width(NA, NB) * n);
  add_rows_with_values<NA, NB>(n, list.data(), o.pa.data(), o.pb.data(), buf.data());
  for (int i = 0; i < n; i++) {
    for (int k = 0; k < NA; k++) r.pa[list[i]][k] += g.pa[first + i][k];
    for (int k = 0; k < NB; k++) r.pb[list[i]][k] += g.pb[first + i][k];
  }
  EXPECT_EQ(o.a, r.a);
  EXPECT_EQ(o.b, r.b);
  return m;
}

// owners with values of their own, so that the message adds to them
Rows owners(int n)
{
  Rows o(n);
  for (size_t k = 0; k < o.a.size(); k++) o.a[k] = 0.5 * k;
  for (size_t k = 0; k < o.b.size(); k++) o.b[k] = -0.5 * k;
  return o;
}
}    // namespace

TEST(GhostMessage, ListsTheRowsWithValuesAndAddsThemToTheirOwners)
{
  const int n = 40, first = 7;
  Rows g(first + n);
  fill(g, first, n, [](int i) { return i == 3 || i == 4 || i == 39; });
  std::vector<int> list(n);
  for (int i = 0; i < n; i++) list[i] = (5 * i + 2) % n;    // owners in another order
  Rows o = owners(n), r = owners(n);
  const int m = round_trip(g, first, n, list, o, r);
  EXPECT_EQ(m, 1 + 3 * message_width(NA, NB));    // three rows listed
}

TEST(GhostMessage, SendsEveryRowWhenNearlyAllHoldValues)
{
  const int n = 30;
  Rows g(n);
  fill(g, 0, n, [](int) { return true; });
  std::vector<int> list(n);
  for (int i = 0; i < n; i++) list[i] = n - 1 - i;
  Rows o = owners(n), r = owners(n);
  EXPECT_EQ(round_trip(g, 0, n, list, o, r), 1 + (NA + NB) * n);
  // one row without values: a list of n - 1 rows would still be longer
  Rows g2(n);
  fill(g2, 0, n, [](int i) { return i != 17; });
  Rows o2 = owners(n), r2 = owners(n);
  EXPECT_EQ(round_trip(g2, 0, n, list, o2, r2), 1 + (NA + NB) * n);
}

TEST(GhostMessage, EmptyAndSingleRowSwaps)
{
  Rows g(1), o = owners(1), r = owners(1);
  const std::vector<int> list{0};
  EXPECT_EQ(round_trip(g, 0, 1, list, o, r), 1);    // no values: just the count
  fill(g, 0, 1, [](int) { return true; });
  EXPECT_EQ(round_trip(g, 0, 1, list, o, r), 1 + NA + NB);    // one row: sent whole, within the width
  // n = 0: an empty message (the receiver of the swap expects no values),
  // and the owners are left alone whatever buf holds
  double none[1] = {7.0};
  EXPECT_EQ((pack_rows_with_values<NA, NB>(0, 0, g.pa.data(), g.pb.data(), none)), 0);
  EXPECT_EQ(none[0], 7.0);
  const double junk[1] = {5.0};
  add_rows_with_values<NA, NB>(0, list.data(), o.pa.data(), o.pb.data(), junk);
  EXPECT_EQ(o.a, r.a);
}

TEST(GhostMessage, WithinItsWidthForAnyRowsWithValues)
{
  std::mt19937 gen(3);
  for (int trial = 0; trial < 300; trial++) {
    const int n = 1 + static_cast<int>(gen() % 60);
    const double p = (gen() % 101) / 100.0;
    std::vector<char> has(n);
    for (int i = 0; i < n; i++) has[i] = std::uniform_real_distribution<double>(0, 1)(gen) < p;
    Rows g(n);
    fill(g, 0, n, [&](int i) { return has[i] != 0; });
    std::vector<int> list(n);
    for (int i = 0; i < n; i++) list[i] = i;
    Rows o = owners(n), r = owners(n);
    int listed = 0;
    for (int i = 0; i < n; i++) listed += has[i];
    const int m = round_trip(g, 0, n, list, o, r);
    const int as_list = 1 + message_width(NA, NB) * listed, as_all = 1 + (NA + NB) * n;
    EXPECT_EQ(m, std::min(as_list, as_all)) << "n " << n << ", rows with values " << listed;
  }
}
