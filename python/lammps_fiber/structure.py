# SPDX-License-Identifier: GPL-2.0-only
"""Suspension structure: the pair distribution function g(r) of fiber centres
of mass in a sheared periodic (triclinic) box, and the floc criterion of
Schmid, Switzer & Klingenberg (2000) used by Switzer & Klingenberg (2003,
Figs. 10-11): a suspension is flocculated when g(r = 0.01 L) >= 3.

Normalisation (the paper's Fig. 10: "equal probability ... at any
separation" is g = 1): for N centres in a cell of volume V,

    g(r) = <number of other centres in the shell [r, r + dr) around a centre>
           / ((N - 1)/V * shell volume),

so g = 1 exactly on average for independent uniform centres (an ideal gas),
including the finite-N correction (N - 1, not N). Every periodic image
within reach counts (a sheared cell has no orthogonal minimum image); shells
must stay inside the smallest perpendicular width of the cell so that a
centre never meets its own image.

The paper does not give the bin behind g(0.01 L) (MODEL.md 8, point 7);
here it is the sphere r < 0.02 L, i.e. the first bin of width 0.02 L, whose
centre is 0.01 L.

Box convention (LAMMPS): lattice vectors a = (lx, 0, 0), b = (xy, ly, 0),
c = (xz, yz, lz), the columns of H. Under fix deform ... xz erate gdot the
tilt is xz = gdot t lz; 'flip yes' changes xz by multiples of lx, which is
the same lattice, so sheared_box() may take the unflipped strain.
"""

import itertools
import math

import numpy as np

__all__ = ["box_matrix", "sheared_box", "perpendicular_widths", "pair_distances",
           "PairDistribution", "pair_distribution", "FLOC_RADIUS", "FLOC_BIN", "FLOC_THRESHOLD",
           "floc_g", "is_flocculated", "load_ave_time_vector"]

FLOC_RADIUS = 0.01      # r / L of the criterion (Schmid et al. 2000)
FLOC_BIN = 0.02         # the bin [0, 0.02 L) stands for g(0.01 L) (MODEL.md 6)
FLOC_THRESHOLD = 3.0    # flocculated when g(0.01 L) >= 3


def box_matrix(lengths, tilt=(0.0, 0.0, 0.0)):
    """H = [a b c] (columns) of a LAMMPS box with side lengths (lx, ly, lz) and
    tilt factors (xy, xz, yz)."""
    lx, ly, lz = (float(v) for v in lengths)
    xy, xz, yz = (float(v) for v in tilt)
    return np.array([[lx, xy, xz], [0.0, ly, yz], [0.0, 0.0, lz]])


def sheared_box(lengths, strain):
    """H of a box of side lengths (lx, ly, lz) sheared by fix deform xz erate
    to the given strain gdot t: tilt xz = strain lz, reduced into
    [-lx/2, lx/2] as flip yes does (the lattice is the same either way)."""
    lx, ly, lz = (float(v) for v in lengths)
    xz = strain * lz
    xz -= lx * math.floor(xz / lx + 0.5)
    return box_matrix((lx, ly, lz), (0.0, xz, 0.0))


def perpendicular_widths(H):
    """Distances between opposite faces of the cell: V / |a_j x a_k|."""
    H = np.asarray(H, dtype=float)
    vol = abs(np.linalg.det(H))
    a, b, c = H[:, 0], H[:, 1], H[:, 2]
    return np.array([vol / np.linalg.norm(np.cross(b, c)), vol / np.linalg.norm(np.cross(c, a)),
                     vol / np.linalg.norm(np.cross(a, b))])


def pair_distances(x, H, r_max):
    """Distances below r_max of all pairs i < j of the points x (N, 3) in the
    periodic cell H, every image included (a pair may appear more than once
    if r_max exceeds half a cell width). r_max must be below the smallest
    perpendicular width, so that no point meets its own image."""
    x = np.asarray(x, dtype=float).reshape(-1, 3)
    H = np.asarray(H, dtype=float)
    widths = perpendicular_widths(H)
    if not r_max < widths.min():
        raise ValueError(f"r_max = {r_max:g} must be below the smallest cell width "
                         f"{widths.min():g} (a point would meet its own image)")
    n = len(x)
    if n < 2:
        return np.empty(0)
    frac = np.linalg.solve(H, x.T).T
    i, j = np.triu_indices(n, 1)
    d = frac[i] - frac[j]
    d -= np.round(d)
    # the k-th fractional coordinate f_k of a vector v satisfies
    # |f_k| w_k = |n_k . v| <= |v| (n_k the unit normal of the faces spanned by
    # the other two lattice vectors), so an image within r_max needs
    # |d_k + s_k| < r_max / w_k; with |d_k| <= 1/2 after rounding, that is
    # |s_k| <= r_max / w_k + 1/2 (only s = 0 below half the smallest width)
    reach = [int(math.floor(r_max / w + 0.5)) for w in widths]
    out = []
    r2 = r_max * r_max
    for s in itertools.product(*(range(-k, k + 1) for k in reach)):
        v = (d + np.asarray(s, dtype=float)) @ H.T
        dd = np.einsum("ij,ij->i", v, v)
        keep = dd < r2
        if np.any(keep):
            out.append(np.sqrt(dd[keep]))
    return np.concatenate(out) if out else np.empty(0)


class PairDistribution:
    """g(r) accumulated over frames (configurations) with fixed bin edges.

    add(x, H) counts one frame; result() returns (r_mid, g, g_err). g is the
    ratio of the summed pair counts to the summed ideal-gas expectations; its
    error comes from the scatter of block means over frames (consecutive
    frames are correlated in a run, so blocks of frames, not single frames,
    are treated as independent), or, with fewer than 4 frames, from the
    Poisson error of the counts (g / sqrt(count)), the exact error for
    independent uniform points in small shells."""

    def __init__(self, r_edges):
        e = np.asarray(r_edges, dtype=float)
        if e.ndim != 1 or len(e) < 2 or np.any(np.diff(e) <= 0.0) or e[0] < 0.0:
            raise ValueError("r_edges must be increasing, >= 0, at least two values")
        self.edges = e
        self.shell = 4.0 / 3.0 * math.pi * (e[1:] ** 3 - e[:-1] ** 3)
        self.counts = []      # per frame: pairs per bin, counted for both members (2 per pair)
        self.ideal = []       # per frame: (N - 1)/V shell per centre, times N

    @property
    def frames(self):
        return len(self.counts)

    def add(self, x, H):
        x = np.asarray(x, dtype=float).reshape(-1, 3)
        n = len(x)
        if n < 2:
            raise ValueError("g(r) needs at least two centres")
        vol = abs(np.linalg.det(np.asarray(H, dtype=float)))
        d = pair_distances(x, H, self.edges[-1])
        c, _ = np.histogram(d, bins=self.edges)
        self.counts.append(2.0 * c)
        self.ideal.append(n * (n - 1) / vol * self.shell)

    def expected_pairs(self):
        """Ideal-gas pairs per bin summed over the frames: how many pairs a
        homogeneous suspension puts in each bin (the statistics behind g)."""
        return np.array(self.ideal).sum(axis=0) / 2.0 if self.ideal else np.zeros(len(self.shell))

    def result(self, nblocks=10):
        """(r_mid, g, g_err) over all frames added."""
        if not self.counts:
            raise ValueError("no frames added")
        c = np.array(self.counts)
        e = np.array(self.ideal)
        g = c.sum(axis=0) / e.sum(axis=0)
        r_mid = 0.5 * (self.edges[1:] + self.edges[:-1])
        nf = len(c)
        if nf >= 4:
            nb = min(int(nblocks), nf)
            gb = np.array([cb.sum(axis=0) / eb.sum(axis=0)
                           for cb, eb in zip(np.array_split(c, nb), np.array_split(e, nb))])
            err = gb.std(axis=0, ddof=1) / math.sqrt(nb)
            # a block without any pair in a bin says little about the error of
            # a rare bin: never report less than the Poisson error
            pois = np.where(c.sum(axis=0) > 0, g / np.sqrt(np.maximum(c.sum(axis=0) / 2.0, 1.0)),
                            1.0 / (e.sum(axis=0) / 2.0))
            err = np.maximum(err, pois)
        else:
            pairs = c.sum(axis=0) / 2.0
            err = np.where(pairs > 0, g / np.sqrt(np.maximum(pairs, 1.0)), 1.0 / (e.sum(axis=0) / 2.0))
        return r_mid, g, err


def pair_distribution(frames, boxes, r_edges, nblocks=10):
    """g(r) of a sequence of frames (each (N, 3)) in the cells boxes: one H per
    frame (array (frames, 3, 3)) or one H (3, 3) for all. Returns
    (r_mid, g, g_err); see PairDistribution."""
    boxes = np.asarray(boxes, dtype=float)
    pd = PairDistribution(r_edges)
    for k, x in enumerate(frames):
        pd.add(x, boxes[k] if boxes.ndim == 3 else boxes)
    return pd.result(nblocks)


def floc_g(frames, boxes, fiber_length, nblocks=10):
    """g(0.01 L) and its error: g over the sphere r < 0.02 L (the bin the
    criterion uses here, see the module doc)."""
    _, g, err = pair_distribution(frames, boxes, [0.0, FLOC_BIN * fiber_length], nblocks)
    return float(g[0]), float(err[0])


def is_flocculated(g_001L, threshold=FLOC_THRESHOLD):
    """The criterion of Schmid et al. (2000): g(0.01 L) >= 3."""
    return bool(g_001L >= threshold)


def load_ave_time_vector(path):
    """Read a 'fix ave/time ... mode vector file' output: returns (steps,
    data) with data of shape (frames, rows, columns), the row index dropped.
    A frame cut short at the end of the file (an interrupted run) is dropped."""
    steps, frames = [], []
    with open(path) as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.startswith("#")]
    k = 0
    while k < len(lines):
        head = lines[k].split()
        step, nrows = int(head[0]), int(head[1])
        rows = lines[k + 1:k + 1 + nrows]
        if len(rows) < nrows:
            break
        frames.append([[float(v) for v in r.split()[1:]] for r in rows])
        steps.append(step)
        k += 1 + nrows
    if not frames:
        return np.empty(0, dtype=int), np.empty((0, 0, 0))
    return np.array(steps), np.array(frames)
