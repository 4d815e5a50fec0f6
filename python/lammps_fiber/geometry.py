# SPDX-License-Identifier: GPL-2.0-only
"""Geometry helpers of the builders (numpy only).

* segment_closest(): closest points of two line segments (axis segments of
  spherocylinders), vectorised over any number of pairs, exact also for
  parallel and nearly parallel segments
* minimum_image(): minimum-image displacements in an orthogonal periodic box
* CellList: a bin grid of segment centres for the overlap search of the
  random-placement builders

A segment is given by its centre c, unit axis p and half-length l: the points
c + s p, -l <= s <= l. The surface gap of two spherocylinders of radii b1, b2
is h = d - b1 - b2, where d is the closest distance of their axis segments.
"""

import itertools

import numpy as np

__all__ = ["segment_closest", "segment_distance", "minimum_image", "image_shifts", "CellList"]

def segment_closest(c1, p1, l1, c2, p2, l2):
    """Closest points of the segments c1 + s p1 (|s| <= l1) and c2 + t p2 (|t| <= l2).

    c1, c2: (..., 3) centres; p1, p2: (..., 3) unit axes; l1, l2: half-lengths
    (scalars or arrays broadcasting against the leading dimensions). Returns
    (d, s, t): the closest distance and the parameters of the closest points
    c1 + s p1 and c2 + t p2.

    The squared distance is a convex quadratic on the rectangle |s| <= l1,
    |t| <= l2, so its minimum is the stationary point of the two lines if that
    lies inside, else the minimum on one of the four edges, where it is the
    clamped 1-D minimiser. All five candidates are evaluated and the best is
    kept, which is exact for every configuration, parallel and anti-parallel
    segments included (then the edges carry the minimum). The stationary
    point uses n = p1 x p2: s = -((p2 x n).r)/|n|^2, t = -((p1 x n).r)/|n|^2
    with r = c1 - c2, which stays accurate for nearly parallel axes (where the
    textbook (b f - c)/(1 - b^2) cancels)."""
    c1, p1, c2, p2 = (np.asarray(v, dtype=float) for v in (c1, p1, c2, p2))
    r = c1 - c2
    shape = np.broadcast_shapes(r.shape[:-1], p1.shape[:-1], p2.shape[:-1],
                                np.shape(l1), np.shape(l2))
    r, p1, p2 = (np.broadcast_to(v, shape + (3,)) for v in (r, p1, p2))
    l1 = np.broadcast_to(np.asarray(l1, dtype=float), shape)
    l2 = np.broadcast_to(np.asarray(l2, dtype=float), shape)
    b = np.sum(p1 * p2, axis=-1)
    c = np.sum(p1 * r, axis=-1)
    f = np.sum(p2 * r, axis=-1)

    def d2(s, t):
        v = r + s[..., None] * p1 - t[..., None] * p2
        return np.sum(v * v, axis=-1)

    # edges s = -l1, s = +l1 (t clamped), t = -l2, t = +l2 (s clamped)
    best_s = -l1
    best_t = np.clip(f - b * l1, -l2, l2)
    best = d2(best_s, best_t)
    for s_, t_ in ((l1, np.clip(f + b * l1, -l2, l2)),
                   (np.clip(-b * l2 - c, -l1, l1), -l2),
                   (np.clip(b * l2 - c, -l1, l1), l2)):
        s_ = np.broadcast_to(s_, shape)
        t_ = np.broadcast_to(t_, shape)
        v = d2(s_, t_)
        better = v < best
        best = np.where(better, v, best)
        best_s = np.where(better, s_, best_s)
        best_t = np.where(better, t_, best_t)
    # stationary point of the two lines
    n = np.cross(p1, p2)
    nn = np.sum(n * n, axis=-1)
    ok = nn > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        si = np.where(ok, -np.sum(np.cross(p2, n) * r, axis=-1) / np.where(ok, nn, 1.0), 0.0)
        ti = np.where(ok, -np.sum(np.cross(p1, n) * r, axis=-1) / np.where(ok, nn, 1.0), 0.0)
    inside = ok & (np.abs(si) <= l1) & (np.abs(ti) <= l2)
    if np.any(inside):
        v = np.where(inside, d2(np.where(inside, si, 0.0), np.where(inside, ti, 0.0)), np.inf)
        better = v < best
        best = np.where(better, v, best)
        best_s = np.where(better, si, best_s)
        best_t = np.where(better, ti, best_t)
    return np.sqrt(best), best_s, best_t


def segment_distance(c1, p1, l1, c2, p2, l2):
    """Closest distance of two axis segments (see segment_closest)."""
    return segment_closest(c1, p1, l1, c2, p2, l2)[0]


def minimum_image(dr, lengths):
    """Minimum-image displacement(s) dr (..., 3) in an orthogonal periodic box
    of side lengths (3,): each component in [-L/2, L/2]."""
    lengths = np.asarray(lengths, dtype=float)
    return dr - lengths * np.round(dr / lengths)


def image_shifts(lengths, reach):
    """Lattice shifts (k, 3) to add to minimum-image displacements so that every
    periodic image within distance `reach` is seen: only the zero shift if every
    side exceeds 2 reach (then the minimum image is the only candidate), else all
    shifts in {-1, 0, 1} along the short sides (enough for sides > reach)."""
    lengths = np.asarray(lengths, dtype=float)
    if np.any(lengths <= reach):
        raise ValueError(f"box sides {lengths.tolist()} must exceed the interaction reach {reach}")
    ranges = [(-1, 0, 1) if L < 2.0 * reach else (0,) for L in lengths]
    shifts = np.array(list(itertools.product(*ranges)), dtype=float) * lengths
    # zero shift first
    order = np.argsort(np.sum(shifts * shifts, axis=1), kind="stable")
    return shifts[order]


class CellList:
    """Bins of segment centres in an orthogonal periodic box [lo, lo + lengths).

    Cells are at least `reach` wide, so all centres within `reach` of a point are
    in its cell or the 26 neighbouring ones. Along a side shorter than three
    cells there is one cell (every centre is a candidate along that side)."""

    def __init__(self, lo, lengths, reach):
        self.lo = np.asarray(lo, dtype=float)
        self.lengths = np.asarray(lengths, dtype=float)
        n = np.floor(self.lengths / reach).astype(int)
        n[n < 3] = 1
        self.n = n
        self.cells = {}
        offs = [(-1, 0, 1) if k >= 3 else (0,) for k in n]
        self.offsets = np.array(list(itertools.product(*offs)), dtype=int)
        self.count = 0

    def cell_of(self, x):
        """Cell indices (..., 3) of positions x (..., 3) (any image)."""
        u = (np.asarray(x, dtype=float) - self.lo) / self.lengths
        u = u - np.floor(u)
        return np.minimum((u * self.n).astype(int), self.n - 1)

    def add(self, x, index):
        """File position(s) x (k, 3) under the integer index(es) (k,)."""
        for cell, i in zip(map(tuple, self.cell_of(np.atleast_2d(x))), np.atleast_1d(index)):
            self.cells.setdefault(cell, []).append(int(i))
            self.count += 1

    def near(self, x):
        """Sorted unique indices filed in the cells of the positions x (k, 3) and
        in their neighbouring cells."""
        keys = set()
        for cell in self.cell_of(np.atleast_2d(x)):
            for key in (cell + self.offsets) % self.n:
                keys.add(tuple(key))
        out = []
        for key in keys:
            out.extend(self.cells.get(key, ()))
        return np.unique(np.array(out, dtype=int))
