// SPDX-License-Identifier: GPL-2.0-only
// The message of one swap of a reverse communication whose ghosts mostly hold
// nothing to add: the velocity solve writes into a ghost only where a fiber
// is cut by a rank's boundary or a contact ends on it (~4 % of the ghosts of
// the frictional base scene on two ranks), so the message lists the ghosts
// with values, each with its index in the swap, and the owner adds exactly
// what a message of every ghost would have added (zeros left out). When
// listing would not be shorter, all ghosts are sent. The message is at most
// message_width(NA, NB) values per ghost: the buffer size to declare
// (comm_reverse and the size passed to reverse_comm_fix).
#ifndef FIBER_GHOST_MESSAGE_H
#define FIBER_GHOST_MESSAGE_H

namespace FiberNumerics {

constexpr int message_width(int na, int nb) { return na + nb + 1; }

// rows first .. first + n - 1 of a (NA values each) and b (NB each) into
// buf: buf[0] = the number of rows listed, then per row its index (from 0)
// and its values; or buf[0] = -1 and the values of all n rows. Returns the
// length, at most 1 + (NA + NB) n; 0 for n = 0, the message the receiver
// expects then (comm_style tiled sends it and receives at most 0 values)
template <int NA, int NB>
int pack_rows_with_values(int n, int first, double *const *a, double *const *b, double *buf)
{
  if (n == 0) return 0;
  constexpr int W = NA + NB;
  const int limit = (W * n) / (W + 1);    // the most rows of a list no longer than all rows
  int m = 1, listed = 0;
  for (int i = 0; i < n; i++) {
    const double *u = a[first + i], *v = b[first + i];
    bool any = false;
    for (int k = 0; k < NA; k++) any |= u[k] != 0.0;
    for (int k = 0; k < NB; k++) any |= v[k] != 0.0;
    if (!any) continue;
    if (listed == limit) {    // all rows are the shorter message
      m = 0;
      buf[m++] = -1.0;
      for (int j = first; j < first + n; j++) {
        for (int k = 0; k < NA; k++) buf[m++] = a[j][k];
        for (int k = 0; k < NB; k++) buf[m++] = b[j][k];
      }
      return m;
    }
    listed++;
    buf[m++] = i;
    for (int k = 0; k < NA; k++) buf[m++] = u[k];
    for (int k = 0; k < NB; k++) buf[m++] = v[k];
  }
  buf[0] = listed;
  return m;
}

// adds the message of pack_rows_with_values to rows list[0 .. n - 1] of a
// and b; n = 0: nothing was sent, and buf holds no message
template <int NA, int NB>
void add_rows_with_values(int n, const int *list, double *const *a, double *const *b, const double *buf)
{
  if (n == 0) return;
  const bool all = buf[0] < 0.0;
  const int count = all ? n : static_cast<int>(buf[0]);
  int m = 1;
  for (int q = 0; q < count; q++) {
    const int j = list[all ? q : static_cast<int>(buf[m++])];
    for (int k = 0; k < NA; k++) a[j][k] += buf[m++];
    for (int k = 0; k < NB; k++) b[j][k] += buf[m++];
  }
}

}    // namespace FiberNumerics

#endif
