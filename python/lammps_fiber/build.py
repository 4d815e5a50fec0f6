# SPDX-License-Identifier: GPL-2.0-only
"""Configuration builders: LAMMPS data files for atom_style fiberseg.

One segment is one atom. Atoms lines are

    atom-ID fiber-ID atom-type radius half-length qw qx qy qz x y z

with the unit quaternion q = (qw, qx, qy, qz) rotating the body frame to the
lab frame; the segment axis is p = R(q) e3. Boxes are written triclinic
("0 0 0 xy xz yz") so that fix deform can shear them.

Layout of this module (new builders plug in the same way):
  * geometry helpers: quat_from_axis, quat_axis, random_quaternion, Box
  * Segment records and write_data(), the one writer of the file format
    (it already takes bonds, for the jointed multi-segment fibers to come);
    read_data() reads the Atoms section back
  * builders that return a list of Segments: rods(), single()
  * write_* wrappers: write_rods(), write_single()
  * the command line: one sub-command per builder, registered in BUILDERS

    python3 -m lammps_fiber.build rods --n 50 --rp 10 --box 20 --seed 1 -o data.rods
    python3 -m lammps_fiber.build single --axis 0.6 0.5 0.1 --box 10 --halflen 1 \\
        --radius 0.07 -o data.single

Lengths are in the units of the input script; the examples use the internal
units of MODEL.md 1.6 (half-length 1, so a one-segment fiber has L = 2).
Random configurations are reproducible: the same seed gives the same file.
"""

import argparse
import math
import os
import sys
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "Box", "Segment", "BuildError",
    "quat_from_axis", "quat_axis", "random_quaternion", "quat_multiply",
    "write_data", "read_data", "rods", "single", "write_rods", "write_single",
    "number_density_nL3", "main",
]


class BuildError(ValueError):
    """A builder was given a value it cannot use; the message names it."""


# ---------------------------------------------------------------------------
# quaternions (w, x, y, z), body -> lab, body e3 = segment axis
# ---------------------------------------------------------------------------

def quat_axis(q):
    """Segment axis p = R(q) e3 of the unit quaternion q = (w, x, y, z).
    Accepts one quaternion (4,) or an array (..., 4); no normalisation."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([2.0 * (x * z + w * y), 2.0 * (y * z - w * x),
                     w * w - x * x - y * y + z * z], axis=-1)


def quat_multiply(a, b):
    """Hamilton product a (x) b of quaternions (w, x, y, z)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


def _unit(v, what="vector"):
    v = np.asarray(v, dtype=float).reshape(-1)
    n = float(np.linalg.norm(v))
    if not np.all(np.isfinite(v)) or n == 0.0:
        raise BuildError(f"{what} {v.tolist()} has no direction (zero or not finite)")
    return v / n


def quat_from_axis(p):
    """Unit quaternion of the shortest rotation taking e3 to the direction p
    (p need not be normalised). The rotation about p itself is fixed by this
    choice (no twist relative to the shortest rotation)."""
    p = _unit(p, "axis")
    if p.size != 3:
        raise BuildError(f"axis {p.tolist()} must have 3 components")
    # q ~ (1 + e3.p, e3 x p) = (1 + pz, -py, px, 0). For pz < 0, 1 + pz is
    # computed as (px^2 + py^2)/(1 - pz) (|p| = 1), without cancellation.
    s2 = p[0] * p[0] + p[1] * p[1]
    w = 1.0 + p[2] if p[2] >= 0.0 else s2 / (1.0 - p[2])
    if w == 0.0 and s2 == 0.0:
        return np.array([0.0, 1.0, 0.0, 0.0])    # p = -e3: half turn about x
    q = np.array([w, -p[1], p[0], 0.0])
    return q / np.linalg.norm(q)


def random_quaternion(rng):
    """Uniformly distributed random unit quaternion (Shoemake 1992), i.e. a
    uniformly random rotation, from three uniform numbers of rng
    (numpy.random.Generator). The axis p = R(q) e3 is then uniform on the sphere."""
    u1, u2, u3 = rng.random(3)
    a, b = math.sqrt(1.0 - u1), math.sqrt(u1)
    t2, t3 = 2.0 * math.pi * u2, 2.0 * math.pi * u3
    return np.array([b * math.cos(t3), a * math.sin(t2), a * math.cos(t2), b * math.sin(t3)])


def _orientation_quaternion(orientation, what="orientation"):
    """3 numbers = an axis, 4 numbers = a quaternion; returns a unit quaternion."""
    o = np.asarray(orientation, dtype=float).reshape(-1)
    if o.size == 3:
        return quat_from_axis(o)
    if o.size == 4:
        return _unit(o, f"{what} quaternion")
    raise BuildError(f"{what} {o.tolist()} must be an axis (3 numbers) or a quaternion "
                     f"(4 numbers: qw qx qy qz)")


# ---------------------------------------------------------------------------
# box and segment records
# ---------------------------------------------------------------------------

@dataclass
class Box:
    """Orthogonal-at-start triclinic box [lo, hi) with tilt factors xy, xz, yz."""
    lo: tuple
    hi: tuple
    tilt: tuple = (0.0, 0.0, 0.0)    # xy xz yz

    @classmethod
    def make(cls, box):
        """A Box from a Box, a side length L (cube centred at the origin), or three
        side lengths (Lx, Ly, Lz) (centred at the origin)."""
        if isinstance(box, Box):
            return box
        b = np.atleast_1d(np.asarray(box, dtype=float)).reshape(-1)
        if b.size == 1:
            b = np.repeat(b, 3)
        if b.size != 3:
            raise BuildError(f"box {b.tolist()} must be one side length or three (Lx Ly Lz)")
        if not np.all(np.isfinite(b)) or np.any(b <= 0.0):
            raise BuildError(f"box side lengths {b.tolist()} must be finite and > 0")
        return cls(tuple(-0.5 * b), tuple(0.5 * b))

    @property
    def lengths(self):
        return np.asarray(self.hi, dtype=float) - np.asarray(self.lo, dtype=float)

    @property
    def volume(self):
        return float(np.prod(self.lengths))

    def center(self):
        return 0.5 * (np.asarray(self.lo, dtype=float) + np.asarray(self.hi, dtype=float))


@dataclass
class Segment:
    fiber: int
    radius: float
    halflen: float
    quat: np.ndarray
    x: np.ndarray
    type: int = 1

    @property
    def axis(self):
        return quat_axis(self.quat)


def number_density_nL3(n_fibers, fiber_length, volume):
    """Concentration nL^3 = (N_fib / V) L^3 (MODEL.md 1.1)."""
    return n_fibers * fiber_length ** 3 / volume


def _fmt(v):
    return repr(float(v)) if v != 0.0 else "0"


def write_data(path, segments, box, bonds=(), n_bond_types=None, title=None,
               n_atom_types=None):
    """Write a LAMMPS data file for atom_style fiberseg.

    segments: list of Segment (atom IDs are 1..N in list order);
    bonds: list of (bond_type, atom_i, atom_j), the joints of jointed fibers
    (for the later multi-segment builders; empty for rigid rods).
    Returns the path."""
    box = Box.make(box)
    if not segments:
        raise BuildError("no segments to write")
    ntypes = n_atom_types or max(s.type for s in segments)
    bonds = list(bonds)
    nbt = n_bond_types if n_bond_types is not None else (max(b[0] for b in bonds) if bonds else 0)
    lines = [(title or "LAMMPS data file for atom_style fiberseg (lammps_fiber.build)").replace("\n", " "),
             "",
             f"{len(segments)} atoms",
             f"{ntypes} atom types"]
    if bonds or nbt:
        lines += [f"{len(bonds)} bonds", f"{nbt} bond types"]
    lo, hi = box.lo, box.hi
    lines += ["",
              f"{_fmt(lo[0])} {_fmt(hi[0])} xlo xhi",
              f"{_fmt(lo[1])} {_fmt(hi[1])} ylo yhi",
              f"{_fmt(lo[2])} {_fmt(hi[2])} zlo zhi",
              f"{_fmt(box.tilt[0])} {_fmt(box.tilt[1])} {_fmt(box.tilt[2])} xy xz yz",
              "",
              "Atoms # fiberseg",
              ""]
    for i, s in enumerate(segments, start=1):
        q = np.asarray(s.quat, dtype=float)
        x = np.asarray(s.x, dtype=float)
        if not (s.radius > 0.0 and s.halflen > 0.0):
            raise BuildError(f"segment {i}: radius {s.radius} and half-length {s.halflen} "
                             f"must be > 0")
        lines.append(" ".join([str(i), str(int(s.fiber)), str(int(s.type)), _fmt(s.radius),
                               _fmt(s.halflen)] + [_fmt(c) for c in q] + [_fmt(c) for c in x]))
    if bonds:
        lines += ["", "Bonds", ""]
        for k, (bt, i, j) in enumerate(bonds, start=1):
            lines.append(f"{k} {int(bt)} {int(i)} {int(j)}")
    lines.append("")
    dirname = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(dirname):
        raise BuildError(f"cannot write {path}: directory {dirname} does not exist")
    with open(path, "w") as fh:
        fh.write("\n".join(lines))
    return path


def read_data(path):
    """Read the box and the Atoms section of a fiberseg data file.
    Returns a dict with numpy arrays id, fiber, type, radius, halflen, quat (N,4),
    x (N,3), axis (N,3), and box (a Box)."""
    with open(path) as fh:
        text = fh.read().splitlines()
    lo, hi, tilt = [0.0] * 3, [0.0] * 3, (0.0, 0.0, 0.0)
    rows, section = [], None
    for line in text[1:]:
        s = line.split("#")[0].strip()
        if not s:
            continue
        words = s.split()
        if words[0][0].isalpha():
            section = words[0]
            continue
        if section is None:
            if words[-2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
                k = "xyz".index(words[-2][0])
                lo[k], hi[k] = float(words[0]), float(words[1])
            elif words[-3:] == ["xy", "xz", "yz"]:
                tilt = tuple(float(w) for w in words[:3])
        elif section == "Atoms":
            rows.append([float(w) for w in words[:12]])
    a = np.array(rows, dtype=float).reshape(-1, 12)
    a = a[np.argsort(a[:, 0])]
    quat = a[:, 5:9]
    return {"id": a[:, 0].astype(int), "fiber": a[:, 1].astype(int), "type": a[:, 2].astype(int),
            "radius": a[:, 3], "halflen": a[:, 4], "quat": quat, "x": a[:, 9:12],
            "axis": quat_axis(quat / np.linalg.norm(quat, axis=1)[:, None]),
            "box": Box(tuple(lo), tuple(hi), tilt)}


# ---------------------------------------------------------------------------
# builders
# ---------------------------------------------------------------------------

def _check_positive(name, value, integer=False):
    try:
        v = int(value) if integer else float(value)
    except (TypeError, ValueError):
        raise BuildError(f"{name} = {value!r} is not a{'n integer' if integer else ' number'}")
    if integer and v != value:
        raise BuildError(f"{name} = {value!r} must be an integer")
    if not (math.isfinite(v) and v > 0):
        raise BuildError(f"{name} = {value!r} is not allowed; it must be > 0")
    return v


def _check_fits(box, halflen, radius):
    # a fiber longer than the periodic box would touch its own image
    need = 2.0 * (halflen + radius)
    if np.any(box.lengths <= need):
        raise BuildError(f"box side lengths {box.lengths.tolist()} must exceed the segment "
                         f"length with caps 2(halflen + radius) = {need}")


def rods(n_fibers, rp, box, seed, halflen=1.0, orientation=None):
    """Rigid one-segment fibers (rods) of aspect ratio r_p = L/d = halflen/radius
    at uniformly random positions in the box.

    orientation: None or "random" = uniformly random orientation per rod (random
    unit quaternion); an axis (3 numbers) or a quaternion (4 numbers) = the same
    orientation for every rod. seed: integer >= 0; the same seed gives the same
    configuration. Rods may overlap (non-overlapping placement comes with the
    contact builders). Returns (segments, Box)."""
    n = _check_positive("n_fibers", n_fibers, integer=True)
    rp = _check_positive("rp", rp)
    halflen = _check_positive("halflen", halflen)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise BuildError(f"seed = {seed!r} must be an integer >= 0")
    box = Box.make(box)
    radius = halflen / rp
    _check_fits(box, halflen, radius)
    fixed = None
    if orientation is not None and not (isinstance(orientation, str) and orientation == "random"):
        if isinstance(orientation, str):
            raise BuildError(f"orientation {orientation!r} is unknown; give 'random', an axis "
                             f"(3 numbers) or a quaternion (4 numbers)")
        fixed = _orientation_quaternion(orientation)
    rng = np.random.default_rng(int(seed))
    lo, L = np.asarray(box.lo, dtype=float), box.lengths
    segs = []
    for k in range(n):
        # per rod: position, then orientation (one stream, so rod k does not
        # depend on how later rods are drawn)
        x = lo + L * rng.random(3)
        q = fixed.copy() if fixed is not None else random_quaternion(rng)
        segs.append(Segment(fiber=k + 1, radius=radius, halflen=halflen, quat=q, x=x))
    return segs, box


def single(orientation, box, halflen=1.0, radius=0.07, position=None):
    """One segment with the given orientation (axis or quaternion) at position
    (default: the box centre). Returns (segments, Box)."""
    halflen = _check_positive("halflen", halflen)
    radius = _check_positive("radius", radius)
    box = Box.make(box)
    _check_fits(box, halflen, radius)
    q = _orientation_quaternion(orientation)
    x = box.center() if position is None else np.asarray(position, dtype=float).reshape(3)
    return [Segment(fiber=1, radius=radius, halflen=halflen, quat=q, x=x)], box


def write_rods(path, n_fibers, rp, box, seed, halflen=1.0, orientation=None):
    """Write rods(...) to path. Returns the list of Segments."""
    segs, b = rods(n_fibers, rp, box, seed, halflen=halflen, orientation=orientation)
    L = 2.0 * halflen
    title = (f"rigid rods (lammps_fiber.build rods): N = {len(segs)}, r_p = {rp}, "
             f"L = {L}, seed = {seed}, nL^3 = {number_density_nL3(len(segs), L, b.volume):.6g}")
    write_data(path, segs, b, title=title)
    return segs


def write_single(path, orientation, box, halflen=1.0, radius=0.07, position=None):
    """Write one segment (orientation: axis p (3) or quaternion (4)). Returns [Segment]."""
    segs, b = single(orientation, box, halflen=halflen, radius=radius, position=position)
    p = segs[0].axis
    title = (f"one segment (lammps_fiber.build single): halflen {halflen}, radius {radius}, "
             f"axis p = ({p[0]:.10g}, {p[1]:.10g}, {p[2]:.10g})")
    write_data(path, segs, b, title=title)
    return segs


# ---------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------

def _positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not (math.isfinite(v) and v > 0.0):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be > 0")
    return v


def _positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
    if v <= 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be >= 1")
    return v


def _seed(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
    if v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; the seed must be >= 0")
    return v


def _add_box(p, default=None):
    p.add_argument("--box", type=_positive_float, nargs="+", metavar="L", required=default is None,
                   default=default,
                   help="box side length (cube) or three lengths Lx Ly Lz; the box is "
                        "centred at the origin")


def _args_rods(p):
    p.add_argument("--n", type=_positive_int, required=True, help="number of rods (>= 1)")
    p.add_argument("--rp", type=_positive_float, required=True,
                   help="aspect ratio r_p = L/d = halflen/radius (> 0)")
    _add_box(p)
    p.add_argument("--seed", type=_seed, required=True, help="random seed (integer >= 0)")
    p.add_argument("--halflen", type=_positive_float, default=1.0,
                   help="half-length l of a rod (default 1, so L = 2)")
    p.add_argument("--axis", type=float, nargs=3, metavar=("PX", "PY", "PZ"),
                   help="give every rod this axis instead of a random orientation")


def _run_rods(a):
    segs = write_rods(a.output, a.n, a.rp, a.box, a.seed, halflen=a.halflen, orientation=a.axis)
    b = Box.make(a.box)
    L = 2.0 * a.halflen
    return (f"wrote {a.output}: {len(segs)} rods, r_p = {a.rp:g}, L = {L:g}, radius "
            f"{segs[0].radius:g}, box {' x '.join(f'{v:g}' for v in b.lengths)}, "
            f"nL^3 = {number_density_nL3(len(segs), L, b.volume):.4g}")


def _args_single(p):
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--axis", type=float, nargs=3, metavar=("PX", "PY", "PZ"),
                   help="segment axis p (normalised by the builder)")
    g.add_argument("--quat", type=float, nargs=4, metavar=("QW", "QX", "QY", "QZ"),
                   help="orientation quaternion (w x y z), body e3 = axis")
    _add_box(p, default=[10.0])
    p.add_argument("--halflen", type=_positive_float, default=1.0, help="half-length (default 1)")
    p.add_argument("--radius", type=_positive_float, default=0.07,
                   help="radius b (default 0.07: r_e = 0.7 l/b = 10 for halflen 1)")


def _run_single(a):
    segs = write_single(a.output, a.axis if a.axis is not None else a.quat, a.box,
                        halflen=a.halflen, radius=a.radius)
    p = segs[0].axis
    return (f"wrote {a.output}: one segment, halflen {a.halflen:g}, radius {a.radius:g}, "
            f"axis p = ({p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g})")


# sub-command name -> (help, add_arguments, run); later builders add entries here
BUILDERS = {
    "rods": ("rigid one-segment fibers at random positions and orientations", _args_rods, _run_rods),
    "single": ("one segment with a given axis or quaternion", _args_single, _run_single),
}


def _parser():
    ap = argparse.ArgumentParser(
        prog="python3 -m lammps_fiber.build",
        description="Write LAMMPS data files (atom_style fiberseg) for FIBER.")
    sub = ap.add_subparsers(dest="builder", metavar="BUILDER")
    sub.required = True
    for name, (hlp, add, _) in BUILDERS.items():
        p = sub.add_parser(name, help=hlp, description=hlp)
        add(p)
        p.add_argument("-o", "--output", required=True, help="data file to write")
    return ap


def main(argv=None):
    ap = _parser()
    a = ap.parse_args(argv)
    try:
        msg = BUILDERS[a.builder][2](a)
    except BuildError as exc:
        ap.exit(2, f"{ap.prog} {a.builder}: error: {exc}\n")
    print(msg)
    return 0


if __name__ == "__main__":
    sys.exit(main())
