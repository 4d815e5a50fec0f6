# SPDX-License-Identifier: GPL-2.0-only
"""Pictures of fiber suspensions: the segments of a 'dump custom' snapshot
drawn as spherocylinders in the (sheared, triclinic) periodic cell, with
matplotlib.

    python3 -m lammps_fiber.render DUMP [-o PNG] [--color fiber|cluster|stress]
                                   [--view 3d|xz|xy|yz] [--frame K] [--size W H]

The dump needs the columns of this recipe (doc/fiber_render.rst; OVITO reads
the same file as spherocylinders):

    compute  orient all property/atom qx qy qz qw
    compute  seg all property/atom halflen radius
    variable shapex atom c_seg[2]
    variable shapez atom 2*c_seg[1]
    compute  contact all fiber/contact/atom          # for --color stress
    dump     snap all custom 1000 snap.*.dump id mol x y z radius &
             c_orient[1] c_orient[2] c_orient[3] c_orient[4] v_shapex v_shapez &
             c_contact[2] c_contact[3] c_contact[4]

Colors: 'fiber' one color per fiber ID; 'cluster' one color per cluster of
fibers whose surfaces come closer than --gap (default b/4, the friction range
a h < 5 of the paper's law, in which pair fiber/friction links fibers into
friction clusters), single fibers grey; 'stress' the magnitude of the contact
force on each segment (compute fiber/contact/atom columns 2-4).
"""

import argparse
import os
import sys

import numpy as np

from .build import quat_axis
from .geometry import segment_distance

COLUMNS = {"quat": ["c_orient[1]", "c_orient[2]", "c_orient[3]", "c_orient[4]"],    # x y z w
           "length": "v_shapez", "radius": "radius", "fiber": "mol",
           "force": ["c_contact[2]", "c_contact[3]", "c_contact[4]"]}


class RenderError(ValueError):
    """A snapshot that cannot be drawn (a column missing, no frame)."""


class Snapshot:
    """One frame: box (lo (3,), the cell vectors a, b, c as rows of h (3,3)),
    segment centres x (n,3), axes p (n,3), half-lengths l (n,), radii b (n,),
    fiber IDs (n,) and the other columns by name."""

    def __init__(self, step, lo, h, cols):
        self.step, self.lo, self.h, self.cols = step, np.asarray(lo, float), np.asarray(h, float), cols
        need = COLUMNS["quat"] + [COLUMNS["length"], COLUMNS["radius"]] + \
            [c for c in ("x", "y", "z") if not all(u in cols for u in ("xu", "yu", "zu"))]
        missing = [c for c in need if c not in cols]
        if missing:
            raise RenderError(f"the dump has no column {', '.join(missing)}; write it with the recipe of "
                              f"doc/fiber_render.rst (python3 -m lammps_fiber.render --help)")
        xs = ("x", "y", "z") if "x" in cols else ("xu", "yu", "zu")
        self.x = np.column_stack([cols[c] for c in xs])
        q = np.column_stack([cols[c] for c in COLUMNS["quat"]])
        q = q[:, [3, 0, 1, 2]]                       # OVITO's (x y z w) -> (w x y z)
        self.p = quat_axis(q / np.linalg.norm(q, axis=1)[:, None])
        self.l = 0.5 * cols[COLUMNS["length"]]
        self.b = cols[COLUMNS["radius"]]
        self.fiber = cols.get(COLUMNS["fiber"], np.arange(len(self.x)) + 1).astype(int)

    def contact_force(self):
        missing = [c for c in COLUMNS["force"] if c not in self.cols]
        if missing:
            raise RenderError(f"--color stress needs the columns {' '.join(COLUMNS['force'])} of compute "
                              f"fiber/contact/atom (ID contact); missing: {', '.join(missing)}")
        return np.linalg.norm(np.column_stack([self.cols[c] for c in COLUMNS["force"]]), axis=1)


def read_snapshot(path, frame=-1):
    """Frame 'frame' (default the last) of a LAMMPS dump custom text file."""
    frames = []
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            frames.append(k)
        k += 1
    if not frames:
        raise RenderError(f"{path} holds no dump frame (no 'ITEM: TIMESTEP')")
    try:
        k = frames[frame]
    except IndexError:
        raise RenderError(f"{path} has {len(frames)} frames; frame {frame} does not exist") from None
    step = int(lines[k + 1])
    n = int(lines[k + 3])
    head = lines[k + 4].split()
    bounds = np.array([[float(w) for w in lines[k + 5 + d].split()] for d in range(3)])
    tilt = bounds[:, 2] if "xy" in head else np.zeros(3)    # xy xz yz
    xy, xz, yz = tilt
    # bounding box -> box (LAMMPS dump convention)
    lo = np.array([bounds[0, 0] - min(0.0, xy, xz, xy + xz), bounds[1, 0] - min(0.0, yz), bounds[2, 0]])
    hi = np.array([bounds[0, 1] - max(0.0, xy, xz, xy + xz), bounds[1, 1] - max(0.0, yz), bounds[2, 1]])
    L = hi - lo
    h = np.array([[L[0], 0, 0], [xy, L[1], 0], [xz, yz, L[2]]])
    names = lines[k + 8].split()[2:]
    rows = np.array([ln.split() for ln in lines[k + 9:k + 9 + n]], dtype=float).reshape(n, len(names))
    return Snapshot(step, lo, h, {c: rows[:, i] for i, c in enumerate(names)})


# ---------------------------------------------------------------------------
# clusters of touching fibers
# ---------------------------------------------------------------------------

def _nearest_images(snap, dr):
    """dr (m,3) -> the lattice images of dr that may be nearest (m, 9, 3):
    minimum image in fractional coordinates, and its neighbours along a and b
    (a sheared cell can make those nearer)."""
    inv = np.linalg.inv(snap.h)
    f = dr @ inv
    f -= np.round(f)
    base = f @ snap.h
    shifts = np.array([(i, j, 0) for i in (-1, 0, 1) for j in (-1, 0, 1)], float) @ snap.h
    return base[:, None, :] + shifts[None, :, :]


def clusters(snap, gap=None):
    """Cluster index of every segment: fibers linked (transitively) by a pair
    of segments with surface gap below 'gap' (default b/4 with the mean
    radius) share it; indices 0, 1, ... by decreasing size, single fibers last."""
    n = len(snap.x)
    gap = 0.25 * float(np.mean(snap.b)) if gap is None else gap
    fibers, inverse = np.unique(snap.fiber, return_inverse=True)
    parent = list(range(len(fibers)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    reach = 2 * (np.max(snap.l) + np.max(snap.b)) + gap
    for i in range(n - 1):
        j = np.arange(i + 1, n)
        j = j[inverse[j] != inverse[i]]
        if len(j) == 0:
            continue
        dr = _nearest_images(snap, snap.x[j] - snap.x[i])              # (m, 9, 3)
        near = np.linalg.norm(dr, axis=2) < reach
        jj, kk = np.nonzero(near)
        if len(jj) == 0:
            continue
        d = segment_distance(np.zeros(3), snap.p[i], snap.l[i], dr[jj, kk], snap.p[j[jj]], snap.l[j[jj]])
        for jm in np.unique(jj[d - snap.b[i] - snap.b[j[jj]] < gap]):
            parent[find(inverse[i])] = find(inverse[j[jm]])
    roots = np.array([find(a) for a in range(len(fibers))])
    _, root_index, sizes = np.unique(roots, return_inverse=True, return_counts=True)
    order = np.argsort(-sizes, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rank[root_index][inverse], sizes[order]


# ---------------------------------------------------------------------------
# drawing
# ---------------------------------------------------------------------------

def segment_colors(snap, color="fiber", gap=None):
    """RGBA (n,4) of the segments, and (label, ScalarMappable or None) for a legend/colorbar."""
    import matplotlib
    import matplotlib.cm as cm
    if color == "fiber":
        cmap = matplotlib.colormaps["tab20"]
        return cmap((snap.fiber - 1) % 20), ("colored by fiber", None)
    if color == "cluster":
        idx, sizes = clusters(snap, gap)
        cmap = matplotlib.colormaps["tab10"]
        rgba = cmap(idx % 10)
        rgba[sizes[idx] < 2] = (0.78, 0.78, 0.78, 1.0)
        nclu = int(np.sum(sizes >= 2))
        return rgba, (f"{nclu} clusters of touching fibers (largest {sizes[0]} fibers), single fibers grey",
                      None)
    if color == "stress":
        # contact forces span decades (F e^-a h): a log scale over 4 of them,
        # segments without contact force grey
        f = snap.contact_force()
        top = max(float(np.max(f)), 1e-300)
        norm = matplotlib.colors.LogNorm(1e-4 * top, top, clip=True)
        sm = cm.ScalarMappable(norm=norm, cmap=matplotlib.colormaps["plasma"])
        rgba = sm.to_rgba(np.maximum(f, 1e-300))
        rgba[f <= 0.0] = (0.85, 0.85, 0.85, 1.0)
        return rgba, ("contact force on the segment (none: grey)", sm)
    raise RenderError(f"--color {color} is unknown; allowed: fiber, cluster, stress")


def _cell_edges(snap):
    a, b, c = snap.h
    corners = {(i, j, k): snap.lo + i * a + j * b + k * c for i in (0, 1) for j in (0, 1) for k in (0, 1)}
    edges = []
    for (i, j, k), p in corners.items():
        for d in range(3):
            e = [i, j, k]
            if e[d] == 0:
                e[d] = 1
                edges.append((p, corners[tuple(e)]))
    return edges


def _spherocylinder_quads(x, p, l, b, nt=14, nc=4):
    """Quads (m,4,3) and outward normals (m,3) of a spherocylinder surface."""
    u = np.cross(p, [1.0, 0, 0] if abs(p[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(p, u)
    t = np.linspace(0, 2 * np.pi, nt + 1)
    # profile: (axial position, radius) from the - pole to the + pole
    ang = np.linspace(-np.pi / 2, 0, nc + 1)
    prof = [(-l + b * np.sin(a), b * np.cos(a)) for a in ang] + [(l - b * np.sin(a), b * np.cos(a)) for a in ang[::-1]]
    ring = lambda s, r: x + s * p + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)    # noqa: E731
    rings = [ring(s, r) for s, r in prof]
    quads = []
    for r0, r1 in zip(rings[:-1], rings[1:]):
        quads.append(np.stack([r0[:-1], r0[1:], r1[1:], r1[:-1]], axis=1))
    quads = np.concatenate(quads)
    centre = quads.mean(axis=1)
    axial = np.clip((centre - x) @ p, -l, l)
    normal = centre - (x + axial[:, None] * p)
    return quads, normal / np.maximum(np.linalg.norm(normal, axis=1)[:, None], 1e-300)


def _stadium(a, bpt, r, n=16):
    """Outline (k,2) of the projection of a spherocylinder with end centres a, bpt (2D)."""
    d = bpt - a
    length = np.hypot(*d)
    ang = np.arctan2(d[1], d[0]) if length > 1e-12 * r else 0.0
    t1 = np.linspace(ang - np.pi / 2, ang + np.pi / 2, n)
    t0 = t1 + np.pi
    return np.concatenate([bpt + r * np.column_stack([np.cos(t1), np.sin(t1)]),
                           a + r * np.column_stack([np.cos(t0), np.sin(t0)])])


VIEWS = {"xz": (0, 2, 1), "xy": (0, 1, 2), "yz": (1, 2, 0)}    # horizontal, vertical, depth


def render(snap, color="fiber", view="3d", size=(1000, 800), dpi=100, gap=None, title=None):
    """A matplotlib Figure of the snapshot (Agg canvas, nothing shown)."""
    from matplotlib.figure import Figure
    from matplotlib.collections import PolyCollection
    rgba, (label, mappable) = segment_colors(snap, color, gap)
    fig = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    if view == "3d":
        from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
        ax = fig.add_subplot(projection="3d")
        light = np.array([0.4, -0.6, 0.7]) / np.linalg.norm([0.4, -0.6, 0.7])
        polys, colors = [], []
        for i in range(len(snap.x)):
            q, nrm = _spherocylinder_quads(snap.x[i], snap.p[i], snap.l[i], snap.b[i])
            shade = 0.35 + 0.65 * np.clip(nrm @ light, 0, 1)
            c = np.tile(rgba[i], (len(q), 1))
            c[:, :3] *= shade[:, None]
            polys.append(q)
            colors.append(c)
        ax.add_collection3d(Poly3DCollection(np.concatenate(polys), facecolors=np.concatenate(colors),
                                             edgecolors="none"))
        ax.add_collection3d(Line3DCollection(_cell_edges(snap), colors="k", linewidths=0.8))
        corners = np.array([e for edge in _cell_edges(snap) for e in edge])
        lo, hi = corners.min(axis=0), corners.max(axis=0)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(hi - lo)
        ax.set_proj_type("ortho")
        ax.view_init(elev=18, azim=-62)
        ax.set_xlabel("x (flow)")
        ax.set_ylabel("y (vorticity)")
        ax.set_zlabel("z (gradient)")
    elif view in VIEWS:
        hz, vt, dp = VIEWS[view]
        ax = fig.add_axes([0.08, 0.08, 0.84, 0.84])
        ends0 = snap.x - snap.l[:, None] * snap.p
        ends1 = snap.x + snap.l[:, None] * snap.p
        order = np.argsort(snap.x[:, dp] if view != "xz" else -snap.x[:, dp])    # far ones first
        outlines = [_stadium(ends0[i, [hz, vt]], ends1[i, [hz, vt]], snap.b[i]) for i in order]
        ax.add_collection(PolyCollection(outlines, facecolors=rgba[order], edgecolors="k", linewidths=0.3))
        for e0, e1 in _cell_edges(snap):
            ax.plot([e0[hz], e1[hz]], [e0[vt], e1[vt]], "k-", lw=0.8)
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.set_xlabel("xyz"[hz])
        ax.set_ylabel("xyz"[vt])
    else:
        raise RenderError(f"--view {view} is unknown; allowed: 3d, xz, xy, yz")
    if mappable is not None:
        fig.colorbar(mappable, ax=ax, shrink=0.6, label=label)
    ax.set_title(title or f"step {snap.step}: {len(snap.x)} segments, {len(np.unique(snap.fiber))} fibers; "
                 f"{label}", fontsize=9)
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m lammps_fiber.render",
                                 description="Draw the fibers of a dump custom snapshot as spherocylinders "
                                             "in the periodic cell (PNG).",
                                 epilog=__doc__.split("\n\n")[2])
    ap.add_argument("dump")
    ap.add_argument("-o", "--output", help="PNG file (default: the dump's name with .png)")
    ap.add_argument("--color", default="fiber", choices=["fiber", "cluster", "stress"])
    ap.add_argument("--view", default="3d", choices=["3d", "xz", "xy", "yz"])
    ap.add_argument("--frame", type=int, default=-1, help="frame index (default -1: the last)")
    ap.add_argument("--size", type=int, nargs=2, default=(1000, 800), metavar=("W", "H"), help="pixels")
    ap.add_argument("--gap", type=float, default=None,
                    help="surface gap that links fibers into a cluster (default b/4)")
    a = ap.parse_args(argv)
    if min(a.size) < 50:
        ap.error(f"--size {a.size[0]} {a.size[1]}: at least 50 x 50 pixels")
    out = a.output or os.path.splitext(a.dump)[0] + ".png"
    try:
        fig = render(read_snapshot(a.dump, a.frame), a.color, a.view, tuple(a.size), gap=a.gap)
    except (RenderError, OSError) as exc:
        ap.error(str(exc))
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
