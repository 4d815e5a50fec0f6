# SPDX-License-Identifier: GPL-2.0-only
"""Configuration builders: LAMMPS data files for atom_style fiberseg.

One segment is one atom. Atoms lines are

    atom-ID fiber-ID atom-type radius half-length qw qx qy qz x y z ix iy iz

with the unit quaternion q = (qw, qx, qy, qz) rotating the body frame to the
lab frame; the segment axis is p = R(q) e3, and image flags ix iy iz such that
the unwrapped centres x + (ix Lx, iy Ly, iz Lz) of a fiber form a contiguous
chain. Boxes are written triclinic ("0 0 0 xy xz yz") so that fix deform can
shear them. Multi-segment fibers carry one bond (type 1) per joint, "bond-ID 1
i j": the + end x_i + l p_i of segment i is the - end x_j - l p_j of segment j
(j follows i along the fiber). No Bond Coeffs section is written: inputs give
"bond_style zero" before read_data and "bond_coeff *" after it.

Layout of this module (new builders plug in the same way):
  * geometry helpers: quat_from_axis, quat_axis, random_quaternion, Box
  * Segment records and write_data(), the one writer of the file format
    (it already takes bonds, for the jointed multi-segment fibers to come);
    read_data() reads the Atoms section back
  * builders that return a list of Segments: rods(), single() (one segment),
    and for jointed fibers in their equilibrium shape (MODEL.md 4.4)
    fiber_shape(), single_fiber() and the suspension builder fibers()
    (random, overlap-free; geometry.py holds the segment-segment distance and
    the cell list)
  * write_* wrappers: write_rods(), write_single(), write_single_fiber(),
    write_fibers()
  * the command line: one sub-command per builder, registered in BUILDERS

    python3 -m lammps_fiber.build rods --n 50 --rp 10 --box 20 --seed 1 -o data.rods
    python3 -m lammps_fiber.build single --axis 0.6 0.5 0.1 --box 10 --halflen 1 \\
        --radius 0.07 -o data.single
    python3 -m lammps_fiber.build fibers --nseg 5 --rp 75 --nl3 20 --zeta 2 \\
        --theta 0.1 --phi 0 --seed 1 -o data.fibers
    python3 -m lammps_fiber.build fiber --nseg 5 --rp 75 --theta 0.3 --axis 1 0 0 \\
        --box 20 -o data.fiber

Lengths are in the units of the input script; the examples use the internal
units of MODEL.md 1.6 (half-length 1, so a one-segment fiber has L = 2).
Random configurations are reproducible: the same seed gives the same file.
"""

import argparse
import itertools
import math
import os
import sys
from dataclasses import dataclass, field

import numpy as np

from .geometry import CellList, image_shifts, minimum_image, segment_closest, segment_distance

__all__ = [
    "Box", "Segment", "BuildError",
    "quat_from_axis", "quat_axis", "random_quaternion", "quat_multiply", "quat_to_matrix",
    "quat_eq", "write_data", "read_data", "rods", "single", "write_rods", "write_single",
    "fiber_shape", "shape_numbers", "single_fiber", "fibers", "write_single_fiber",
    "write_fibers", "fiber_radius", "nl3_from_volume_fraction", "volume_fraction_from_nl3",
    "min_surface_gap", "segment_closest", "segment_distance",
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


def quat_to_matrix(q):
    """Rotation matrix R(q) (body -> lab) of the unit quaternion q = (w, x, y, z);
    its third column is quat_axis(q). For quaternions a, b:
    quat_to_matrix(quat_multiply(a, b)) = quat_to_matrix(a) @ quat_to_matrix(b)."""
    w, x, y, z = np.asarray(q, dtype=float)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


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
    """One segment (atom). x is the centre as written (inside the box for the
    fiber builders), image the integer image flags: the unwrapped centre is
    x + image * box lengths (boxes start with zero tilt)."""
    fiber: int
    radius: float
    halflen: float
    quat: np.ndarray
    x: np.ndarray
    type: int = 1
    image: np.ndarray = field(default_factory=lambda: np.zeros(3, dtype=int))

    @property
    def axis(self):
        return quat_axis(self.quat)

    def unwrapped(self, box):
        """Centre with the image flags applied (zero-tilt box)."""
        return np.asarray(self.x, dtype=float) + np.asarray(self.image) * Box.make(box).lengths


def number_density_nL3(n_fibers, fiber_length, volume):
    """Concentration nL^3 = (N_fib / V) L^3 (MODEL.md 1.1)."""
    return n_fibers * fiber_length ** 3 / volume


def _fmt(v):
    return repr(float(v)) if v != 0.0 else "0"


def write_data(path, segments, box, bonds=(), n_bond_types=None, title=None,
               n_atom_types=None):
    """Write a LAMMPS data file for atom_style fiberseg.

    segments: list of Segment (atom IDs are 1..N in list order); every Atoms
    line ends with the segment's image flags;
    bonds: list of (bond_type, atom_i, atom_j), the joints of jointed fibers
    (empty for rigid rods); n_bond_types: the "bond types" header (default: the
    largest bond type; give 1 to keep "bond_coeff *" valid without bonds).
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
        img = np.asarray(s.image).reshape(-1)
        if img.size != 3 or np.any(img != np.round(img)):
            raise BuildError(f"segment {i}: image flags {img.tolist()} must be 3 integers")
        lines.append(" ".join([str(i), str(int(s.fiber)), str(int(s.type)), _fmt(s.radius),
                               _fmt(s.halflen)] + [_fmt(c) for c in q] + [_fmt(c) for c in x]
                              + [str(int(k)) for k in img]))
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
    """Read the box, the Atoms section and the Bonds section of a fiberseg data
    file. Returns a dict with numpy arrays id, fiber, type, radius, halflen,
    quat (N,4), x (N,3), image (N,3) (zeros if the file has none), x_unwrapped
    (N,3) (x + image * box lengths; zero tilt assumed), axis (N,3), bonds (M,3)
    of (type, i, j) in file order, and box (a Box)."""
    with open(path) as fh:
        text = fh.read().splitlines()
    lo, hi, tilt = [0.0] * 3, [0.0] * 3, (0.0, 0.0, 0.0)
    rows, bonds, section = [], [], None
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
            img = [float(w) for w in words[12:15]] if len(words) >= 15 else [0.0] * 3
            rows.append([float(w) for w in words[:12]] + img)
        elif section == "Bonds":
            bonds.append([int(w) for w in words[1:4]])
    a = np.array(rows, dtype=float).reshape(-1, 15)
    a = a[np.argsort(a[:, 0])]
    quat = a[:, 5:9]
    box = Box(tuple(lo), tuple(hi), tilt)
    image = a[:, 12:15].astype(int)
    return {"id": a[:, 0].astype(int), "fiber": a[:, 1].astype(int), "type": a[:, 2].astype(int),
            "radius": a[:, 3], "halflen": a[:, 4], "quat": quat, "x": a[:, 9:12],
            "image": image, "x_unwrapped": a[:, 9:12] + image * box.lengths,
            "axis": quat_axis(quat / np.linalg.norm(quat, axis=1)[:, None]),
            "bonds": np.array(bonds, dtype=int).reshape(-1, 3), "box": box}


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
    configuration. Rods may overlap (fibers(nseg=1, ...) places rods without
    overlaps, radius halflen/r_p there too). Returns (segments, Box)."""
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
# jointed fibers in their equilibrium shape (MODEL.md 1.1, 1.5, 4.2, 4.4, 7.7)
# ---------------------------------------------------------------------------

def _check_int(name, value, minimum):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise BuildError(f"{name} = {value!r} must be an integer >= {minimum}")
    if value < minimum:
        raise BuildError(f"{name} = {value!r} is not allowed; it must be >= {minimum}")
    return int(value)


def _check_seed(seed):
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise BuildError(f"seed = {seed!r} must be an integer >= 0")
    return int(seed)


def _check_angles(theta_eq, phi_eq):
    try:
        theta, phi = float(theta_eq), float(phi_eq)
    except (TypeError, ValueError):
        raise BuildError(f"theta_eq = {theta_eq!r} and phi_eq = {phi_eq!r} must be numbers")
    if not (math.isfinite(theta) and 0.0 <= theta < math.pi):
        raise BuildError(f"theta_eq = {theta_eq!r} is not allowed; the equilibrium bending "
                         f"angle must be in [0, pi)")
    if not (math.isfinite(phi) and -math.pi <= phi <= math.pi):
        raise BuildError(f"phi_eq = {phi_eq!r} is not allowed; the equilibrium twist angle "
                         f"must be in [-pi, pi]")
    return theta, phi


def fiber_radius(nseg, rp, halflen=1.0):
    """Radius b of a fiber of nseg segments of half-length l and aspect ratio
    r_p = L/(2b), L = 2 l nseg (MODEL.md 1.1): b = l nseg / r_p."""
    return halflen * nseg / rp


def nl3_from_volume_fraction(phi_volume, rp):
    """nL^3 = 4 Phi r_p^2 / pi (MODEL.md 1.1; Phi = n pi b^2 L)."""
    return 4.0 * phi_volume * rp * rp / math.pi


def volume_fraction_from_nl3(nl3, rp):
    """Phi = pi nL^3 / (4 r_p^2), the inverse of nl3_from_volume_fraction."""
    return math.pi * nl3 / (4.0 * rp * rp)


def quat_eq(theta_eq, phi_eq):
    """Quaternion of the equilibrium relative rotation Q_eq = R_e1(theta_eq)
    R_e3(phi_eq) (MODEL.md 4.2): (c_t c_p, s_t c_p, -s_t s_p, c_t s_p) with
    c_t = cos(theta_eq/2), s_t = sin(theta_eq/2), c_p = cos(phi_eq/2),
    s_p = sin(phi_eq/2). Equal to quat_multiply of the two axis rotations."""
    ct, st = math.cos(0.5 * theta_eq), math.sin(0.5 * theta_eq)
    cp, sp = math.cos(0.5 * phi_eq), math.sin(0.5 * phi_eq)
    return np.array([ct * cp, st * cp, -st * sp, ct * sp])


def fiber_shape(nseg, halflen=1.0, theta_eq=0.0, phi_eq=0.0, q1=(1.0, 0.0, 0.0, 0.0)):
    """Equilibrium shape of one fiber (MODEL.md 4.4): R_1 = R(q1),
    R_j = R_{j-1} Q_eq (q_j = q_{j-1} (x) q_eq, renormalised), p_j = R_j e3,
    r_1 = 0, r_j = r_{j-1} + l (p_{j-1} + p_j), then the centroid moved to 0.
    Returns (quats (nseg, 4), centres (nseg, 3), axes (nseg, 3)); the axes are
    quat_axis(quats), and the joints close to rounding: r_j + l p_j = r_{j+1} - l p_{j+1}."""
    nseg = _check_int("nseg", nseg, 1)
    halflen = _check_positive("halflen", halflen)
    theta, phi = _check_angles(theta_eq, phi_eq)
    return _shape(nseg, halflen, quat_eq(theta, phi),
                  _orientation_quaternion(q1, "first-segment orientation"))


def _shape(nseg, halflen, qe, q):
    """fiber_shape() without the checks: unit quaternions qe (Q_eq) and q (R_1)."""
    quats = np.empty((nseg, 4))
    quats[0] = q
    for j in range(1, nseg):
        qj = quat_multiply(quats[j - 1], qe)
        quats[j] = qj / np.linalg.norm(qj)
    axes = quat_axis(quats)
    r = np.zeros((nseg, 3))
    for j in range(1, nseg):
        r[j] = r[j - 1] + halflen * (axes[j - 1] + axes[j])
    r -= r.mean(axis=0)
    return quats, r, axes


def shape_numbers(centres, axes, halflen):
    """Shape of one fiber from its (unwrapped) segment centres and axes, in
    order along the fiber (MODEL.md 4.5). Returns a dict: L = 2 l N_seg,
    end_to_end = |(r_N + l p_N) - (r_1 - l p_1)|, rg = radius of gyration of
    the centres, and end_to_end_over_L, rg_over_L."""
    r = np.asarray(centres, dtype=float).reshape(-1, 3)
    p = np.asarray(axes, dtype=float).reshape(-1, 3)
    L = 2.0 * halflen * len(r)
    e2e = float(np.linalg.norm(r[-1] + halflen * p[-1] - (r[0] - halflen * p[0])))
    rg = float(np.sqrt(np.mean(np.sum((r - r.mean(axis=0)) ** 2, axis=1))))
    return {"L": L, "end_to_end": e2e, "rg": rg, "end_to_end_over_L": e2e / L,
            "rg_over_L": rg / L}


def _wrap(x, box):
    """Centres x (k, 3) wrapped into [lo, hi) of a zero-tilt box, and the image
    flags (k, 3) with x = wrapped + image * lengths (to rounding)."""
    lo, L = np.asarray(box.lo, dtype=float), box.lengths
    img = np.floor((x - lo) / L)
    xw = x - img * L
    # rounding can leave a coordinate at hi (or just below lo)
    hi_side = xw >= lo + L
    xw = np.where(hi_side, xw - L, xw)
    img = img + hi_side
    lo_side = xw < lo
    xw = np.where(lo_side, xw + L, xw)
    img = img - lo_side
    return xw, img.astype(int)


def _self_overlap(centres, axes, halflen, radius):
    """Smallest surface gap between non-adjacent segments of one fiber
    (inf if there are none)."""
    n = len(centres)
    i, j = np.triu_indices(n, k=2)
    if i.size == 0:
        return math.inf
    d = segment_distance(centres[i], axes[i], halflen, centres[j], axes[j], halflen)
    return float(np.min(d)) - 2.0 * radius


def _self_lattice(centres, lengths, reach):
    """Nonzero lattice vectors (k, 3) of a zero-tilt periodic box under which a
    fiber with these (unwrapped) centres can come within `reach` (centre to
    centre) of its own image: |T| < max |r_i - r_j| + reach."""
    lengths = np.asarray(lengths, dtype=float)
    c = np.asarray(centres, dtype=float)
    extent = float(np.max(np.linalg.norm(c[:, None, :] - c[None, :, :], axis=-1))) + reach
    kmax = np.ceil(extent / lengths).astype(int)
    ks = np.array(list(itertools.product(*[range(-k, k + 1) for k in kmax])), dtype=float)
    T = ks * lengths
    keep = np.any(ks != 0, axis=1) & (np.linalg.norm(T, axis=1) < extent)
    return T[keep]


def _self_image_gap(centres, axes, halflen, radius, lattice, reach):
    """Smallest surface gap between the segments of one fiber (unwrapped
    centres) and the segments of its own periodic images (lattice: nonzero
    shifts from _self_lattice); inf if none is within reach."""
    if len(lattice) == 0:
        return math.inf
    dr = centres[:, None, None, :] - centres[None, :, None, :] + lattice[None, None, :, :]
    a, j, k = np.nonzero(np.sum(dr * dr, axis=-1) < reach * reach)
    if a.size == 0:
        return math.inf
    d = segment_distance(dr[a, j, k], axes[a], halflen, 0.0, axes[j], halflen)
    return float(np.min(d)) - 2.0 * radius


def _fiber_segments(fiber_id, quats, centres, radius, halflen, box):
    xw, img = _wrap(centres, box)
    return [Segment(fiber=fiber_id, radius=radius, halflen=halflen, quat=quats[k].copy(),
                    x=xw[k], image=img[k]) for k in range(len(quats))]


def _joint_bonds(nseg, n_fibers):
    """Bonds (type 1, i, i + 1) within each fiber, atom IDs 1-based and
    consecutive per fiber."""
    return [(1, f * nseg + k + 1, f * nseg + k + 2) for f in range(n_fibers) for k in range(nseg - 1)]


def single_fiber(nseg, rp, orientation, box, theta_eq=0.0, phi_eq=0.0, halflen=1.0,
                 centroid=None):
    """One fiber of nseg segments in its equilibrium shape (theta_eq, phi_eq),
    aspect ratio r_p (radius b = halflen nseg / r_p), first segment with the
    given orientation (an axis, 3 numbers, or a quaternion, 4 numbers), centroid
    of the segment centres at `centroid` (default: the box centre). Centres are
    wrapped into the box with image flags. Returns (segments, Box, bonds)."""
    nseg = _check_int("nseg", nseg, 1)
    rp = _check_positive("rp", rp)
    halflen = _check_positive("halflen", halflen)
    theta, phi = _check_angles(theta_eq, phi_eq)
    box = Box.make(box)
    radius = fiber_radius(nseg, rp, halflen)
    _check_fits(box, halflen, radius)
    q1 = _orientation_quaternion(orientation, "first-segment orientation")
    quats, rel, axes = fiber_shape(nseg, halflen, theta, phi, q1)
    _check_shape(rel, axes, halflen, radius, theta, phi)
    c = box.center() if centroid is None else np.asarray(centroid, dtype=float).reshape(-1)
    if c.size != 3 or not np.all(np.isfinite(c)):
        raise BuildError(f"centroid {c.tolist()} must be 3 finite numbers")
    reach = 2.0 * (halflen + radius)
    gap = _self_image_gap(rel, axes, halflen, radius, _self_lattice(rel, box.lengths, reach), reach)
    if gap <= 0.0:
        raise BuildError(f"box side lengths {box.lengths.tolist()} are too small: the fiber "
                         f"overlaps its own periodic image (gap {gap:.3g})")
    segs = _fiber_segments(1, quats, c + rel, radius, halflen, box)
    return segs, box, _joint_bonds(nseg, 1)


def _check_shape(rel, axes, halflen, radius, theta, phi):
    gap = _self_overlap(rel, axes, halflen, radius)
    if gap < 0.0:
        raise BuildError(f"the equilibrium shape (theta_eq = {theta:g}, phi_eq = {phi:g}) "
                         f"overlaps itself: non-adjacent segments have surface gap {gap:.3g}; "
                         f"use a smaller theta_eq or fewer segments")


def fibers(nseg, rp, zeta, seed, nl3=None, phi_volume=None, theta_eq=0.0, phi_eq=0.0,
           halflen=1.0, max_tries=1000, min_gap=0.0, info=None):
    """A suspension of jointed fibers in their equilibrium shape at random
    positions and orientations without overlaps (MODEL.md 1.5, 4.4, 7.7).

    nseg segments of half-length halflen per fiber (L = 2 halflen nseg), aspect
    ratio r_p (radius b = halflen nseg / r_p); cubic periodic cell of side
    zeta L centred at the origin; N_fib = round(nL^3 zeta^3) fibers, with nl3
    given or computed from the volume fraction phi_volume (nL^3 = 4 Phi r_p^2/pi);
    exactly one of the two. Each fiber: centroid uniform in the cell, first
    segment a uniformly random rotation, R_j = R_{j-1} Q_eq(theta_eq, phi_eq).
    A trial is accepted if every segment has surface gap h = d - 2b > min_gap
    (default 0) to every segment of the fibers placed before it and to its own
    periodic images (minimum image, cell list); at most max_tries trials per
    fiber, else BuildError. The same seed gives the same configuration.

    Returns (segments, Box, bonds): fibers 1..N_fib, atom IDs consecutive per
    fiber, one bond (1, i, i+1) per joint, centres wrapped into the cell with
    image flags. If info is a dict it receives n_fibers, nl3 (the actual
    N_fib / zeta^3), phi_volume, radius, L, trials, rejected, min_gap."""
    nseg = _check_int("nseg", nseg, 1)
    rp = _check_positive("rp", rp)
    zeta = _check_positive("zeta", zeta)
    halflen = _check_positive("halflen", halflen)
    theta, phi = _check_angles(theta_eq, phi_eq)
    seed = _check_seed(seed)
    max_tries = _check_int("max_tries", max_tries, 1)
    try:
        min_gap = float(min_gap)
    except (TypeError, ValueError):
        raise BuildError(f"min_gap = {min_gap!r} is not a number")
    if not (math.isfinite(min_gap) and min_gap >= 0.0):
        raise BuildError(f"min_gap = {min_gap!r} is not allowed; it must be >= 0")
    if (nl3 is None) == (phi_volume is None):
        raise BuildError("give exactly one of nl3 (number density nL^3) and phi_volume "
                         "(volume fraction)")
    if phi_volume is not None:
        try:
            phi_volume = float(phi_volume)
        except (TypeError, ValueError):
            raise BuildError(f"phi_volume = {phi_volume!r} is not a number")
        if not (math.isfinite(phi_volume) and 0.0 < phi_volume < 1.0):
            raise BuildError(f"phi_volume = {phi_volume!r} is not allowed; the volume fraction "
                             f"must be in (0, 1)")
        nl3 = nl3_from_volume_fraction(phi_volume, rp)
    else:
        try:
            nl3 = float(nl3)
        except (TypeError, ValueError):
            raise BuildError(f"nl3 = {nl3!r} is not a number")
        if not (math.isfinite(nl3) and nl3 > 0.0):
            raise BuildError(f"nl3 = {nl3!r} is not allowed; the concentration nL^3 must be > 0")
    n_fib = int(math.floor(nl3 * zeta ** 3 + 0.5))
    if n_fib < 1:
        raise BuildError(f"nL^3 zeta^3 = {nl3 * zeta ** 3:.4g} rounds to no fiber; raise the "
                         f"concentration or zeta")
    if volume_fraction_from_nl3(n_fib / zeta ** 3, rp) >= 1.0:
        raise BuildError(f"nL^3 = {n_fib / zeta ** 3:.4g} at r_p = {rp:g} is a volume fraction "
                         f"Phi = {volume_fraction_from_nl3(n_fib / zeta ** 3, rp):.3g} >= 1: the "
                         f"fibers cannot fit without overlaps")
    L = 2.0 * halflen * nseg
    radius = fiber_radius(nseg, rp, halflen)
    box = Box.make(zeta * L)
    reach = 2.0 * (halflen + radius) + min_gap     # centre distance beyond which h > min_gap
    if np.any(box.lengths <= reach):
        raise BuildError(f"cell side zeta L = {zeta * L:g} must exceed a segment length with "
                         f"caps 2(l + b) + min_gap = {reach:g}; raise zeta")
    # the shape itself
    qe = quat_eq(theta, phi)
    _, rel0, axes0 = _shape(nseg, halflen, qe, np.array([1.0, 0.0, 0.0, 0.0]))
    _check_shape(rel0, axes0, halflen, radius, theta, phi)

    lengths, lo = box.lengths, np.asarray(box.lo, dtype=float)
    shifts = image_shifts(lengths, reach)
    lattice = _self_lattice(rel0, lengths, reach)    # a fiber near its own images
    cells = CellList(lo, lengths, reach)
    n_all = n_fib * nseg
    c_all = np.empty((n_all, 3))
    p_all = np.empty((n_all, 3))
    q_all = np.empty((n_all, 4))
    rng = np.random.default_rng(seed)
    trials = 0
    for f in range(n_fib):
        for attempt in range(max_tries):
            trials += 1
            # per trial: centroid, then orientation (one stream)
            x0 = lo + lengths * rng.random(3)
            quats, rel, axes = _shape(nseg, halflen, qe, random_quaternion(rng))
            centres = x0 + rel
            if len(lattice) and _self_image_gap(rel, axes, halflen, radius, lattice,
                                                reach) <= min_gap:
                continue
            cand = cells.near(centres)
            if cand.size:
                dr = minimum_image(centres[:, None, :] - c_all[None, cand, :], lengths)
                dr = dr[:, :, None, :] + shifts[None, None, :, :]      # (nseg, M, S, 3)
                near = np.sum(dr * dr, axis=-1) < reach * reach
                if np.any(near):
                    a, m, s = np.nonzero(near)
                    d = segment_distance(dr[a, m, s], axes[a], halflen, 0.0, p_all[cand[m]], halflen)
                    if np.min(d) - 2.0 * radius <= min_gap:
                        continue
            k0 = f * nseg
            c_all[k0:k0 + nseg], p_all[k0:k0 + nseg], q_all[k0:k0 + nseg] = centres, axes, quats
            cells.add(centres, np.arange(k0, k0 + nseg))
            break
        else:
            raise BuildError(
                f"no overlap-free placement for fiber {f + 1} of {n_fib} in max_tries = {max_tries} "
                f"trials (nL^3 = {n_fib / zeta ** 3:.4g}, Phi = "
                f"{volume_fraction_from_nl3(n_fib / zeta ** 3, rp):.3g}, r_p = {rp:g}, "
                f"theta_eq = {theta:g}); lower the concentration, raise max_tries or zeta")
    segs = []
    for f in range(n_fib):
        k0 = f * nseg
        segs += _fiber_segments(f + 1, q_all[k0:k0 + nseg], c_all[k0:k0 + nseg], radius,
                                halflen, box)
    if info is not None:
        nl3_actual = n_fib / zeta ** 3
        info.update(n_fibers=n_fib, nl3=nl3_actual,
                    phi_volume=volume_fraction_from_nl3(nl3_actual, rp), radius=radius, L=L,
                    trials=trials, rejected=trials - n_fib, min_gap=min_gap)
    return segs, box, _joint_bonds(nseg, n_fib)


def min_surface_gap(segments, box, same_fiber=False):
    """Smallest surface gap h = d - b_i - b_j over all pairs of segments of
    different fibers, every periodic image within reach included (zero-tilt
    box; brute force over all pairs). With same_fiber=True, also pairs of one
    fiber that are not joined (by atom order: non-adjacent segments, and any
    segment against the periodic images of its fiber, from the unwrapped
    centres). Returns inf if no pair is within reach."""
    box = Box.make(box)
    n = len(segments)
    if n == 0:
        return math.inf
    lengths = box.lengths
    c = np.array([s.unwrapped(box) for s in segments], dtype=float).reshape(-1, 3)
    p = np.array([s.axis for s in segments], dtype=float).reshape(-1, 3)
    l = np.array([s.halflen for s in segments], dtype=float)
    b = np.array([s.radius for s in segments], dtype=float)
    fid = np.array([s.fiber for s in segments])
    reach = 2.0 * (l.max() + b.max())
    shifts = image_shifts(lengths, reach)
    best = math.inf
    for i in range(n - 1):
        j = np.arange(i + 1, n)
        j = j[fid[j] != fid[i]]
        if j.size == 0:
            continue
        dr = minimum_image(c[i] - c[j], lengths)[:, None, :] + shifts[None, :, :]
        m, k = np.nonzero(np.sum(dr * dr, axis=-1) < reach * reach)
        if m.size:
            d = segment_distance(dr[m, k], p[i], l[i], 0.0, p[j[m]], l[j[m]])
            best = min(best, float(np.min(d - b[i] - b[j[m]])))
    if same_fiber:
        for f in np.unique(fid):
            idx = np.nonzero(fid == f)[0]
            lat = np.vstack([np.zeros((1, 3)), _self_lattice(c[idx], lengths, reach)])
            dr = c[idx][:, None, None, :] - c[idx][None, :, None, :] + lat[None, None, :, :]
            ii, jj = np.meshgrid(idx, idx, indexing="ij")
            use = np.sum(dr * dr, axis=-1) < reach * reach
            use[:, :, 0] &= np.abs(ii - jj) > 1        # unshifted: not joined, not itself
            a, q, k = np.nonzero(use)
            if a.size:
                ia, iq = idx[a], idx[q]
                d = segment_distance(dr[a, q, k], p[ia], l[ia], 0.0, p[iq], l[iq])
                best = min(best, float(np.min(d - b[ia] - b[iq])))
    return best


def _fiber_title(kind, nseg, rp, theta, phi, halflen, extra=""):
    return (f"{kind} (lammps_fiber.build): N_seg = {nseg}, r_p = {rp:g}, halflen = {halflen:g}, "
            f"L = {2 * halflen * nseg:g}, theta_eq = {theta:g}, phi_eq = {phi:g}{extra}; "
            f"bond_style zero + bond_coeff * for the joints")


def write_single_fiber(path, nseg, rp, orientation, box, theta_eq=0.0, phi_eq=0.0,
                       halflen=1.0, centroid=None):
    """Write single_fiber(...) to path. Returns (segments, bonds)."""
    segs, b, bonds = single_fiber(nseg, rp, orientation, box, theta_eq=theta_eq, phi_eq=phi_eq,
                                  halflen=halflen, centroid=centroid)
    write_data(path, segs, b, bonds=bonds, n_bond_types=1,
               title=_fiber_title("one fiber", nseg, rp, theta_eq, phi_eq, halflen))
    return segs, bonds


def write_fibers(path, nseg, rp, zeta, seed, nl3=None, phi_volume=None, theta_eq=0.0, phi_eq=0.0,
                 halflen=1.0, max_tries=1000, min_gap=0.0, info=None):
    """Write fibers(...) to path. Returns (segments, bonds); info as in fibers()."""
    inf = {} if info is None else info
    segs, b, bonds = fibers(nseg, rp, zeta, seed, nl3=nl3, phi_volume=phi_volume,
                            theta_eq=theta_eq, phi_eq=phi_eq, halflen=halflen,
                            max_tries=max_tries, min_gap=min_gap, info=inf)
    extra = (f", N_fib = {inf['n_fibers']}, zeta = {zeta:g}, nL^3 = {inf['nl3']:.6g}, "
             f"Phi = {inf['phi_volume']:.4g}, seed = {seed}")
    write_data(path, segs, b, bonds=bonds, n_bond_types=1,
               title=_fiber_title("fiber suspension", nseg, rp, theta_eq, phi_eq, halflen, extra))
    return segs, bonds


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


def _angle(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return v


def _args_shape(p):
    p.add_argument("--nseg", type=_positive_int, default=5,
                   help="segments per fiber N_seg (default 5)")
    p.add_argument("--rp", type=_positive_float, required=True,
                   help="fiber aspect ratio r_p = L/(2b), L = 2 halflen N_seg; radius "
                        "b = halflen N_seg / r_p")
    p.add_argument("--theta", type=_angle, default=0.0,
                   help="equilibrium bending angle theta_eq in [0, pi) (default 0: straight)")
    p.add_argument("--phi", type=_angle, default=0.0,
                   help="equilibrium twist angle phi_eq in [-pi, pi] (default 0; theta > 0 "
                        "and phi = 0: U shape, phi != 0: helix)")
    p.add_argument("--halflen", type=_positive_float, default=1.0,
                   help="segment half-length l (default 1)")


def _args_fibers(p):
    _args_shape(p)
    p.add_argument("--zeta", type=_positive_float, required=True,
                   help="cubic periodic cell of side zeta L (MODEL.md 1.5: 1.5 to 4)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--nl3", type=float,
                   help="concentration nL^3 (> 0); N_fib = round(nL^3 zeta^3)")
    g.add_argument("--phi-volume", type=float, dest="phi_volume",
                   help="volume fraction Phi in (0, 1), nL^3 = 4 Phi r_p^2 / pi")
    p.add_argument("--seed", type=_seed, required=True, help="random seed (integer >= 0)")
    p.add_argument("--max-tries", type=_positive_int, default=1000, dest="max_tries",
                   help="random trial placements per fiber before giving up (default 1000)")
    p.add_argument("--min-gap", type=float, default=0.0, dest="min_gap",
                   help="required surface gap h between fibers (default 0: h > 0)")


def _run_fibers(a):
    info = {}
    segs, bonds = write_fibers(a.output, a.nseg, a.rp, a.zeta, a.seed, nl3=a.nl3,
                               phi_volume=a.phi_volume, theta_eq=a.theta, phi_eq=a.phi,
                               halflen=a.halflen, max_tries=a.max_tries, min_gap=a.min_gap,
                               info=info)
    return (f"wrote {a.output}: {info['n_fibers']} fibers x {a.nseg} segments = {len(segs)} atoms, "
            f"{len(bonds)} bonds; L = {info['L']:g}, radius {info['radius']:.6g}, cell "
            f"{a.zeta * info['L']:g}, nL^3 = {info['nl3']:.4g}, Phi = {info['phi_volume']:.4g}; "
            f"{info['trials']} trials ({info['rejected']} rejected)")


def _args_fiber(p):
    _args_shape(p)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--axis", type=float, nargs=3, metavar=("PX", "PY", "PZ"),
                   help="axis p_1 of the first segment (shortest rotation from e3)")
    g.add_argument("--quat", type=float, nargs=4, metavar=("QW", "QX", "QY", "QZ"),
                   help="orientation quaternion R_1 of the first segment (w x y z)")
    p.add_argument("--box", type=_positive_float, nargs="+", metavar="L",
                   help="box side length (cube) or Lx Ly Lz, centred at the origin "
                        "(default: a cube of side 2 L)")
    p.add_argument("--centroid", type=float, nargs=3, metavar=("X", "Y", "Z"),
                   help="centroid of the segment centres (default: the box centre)")


def _run_fiber(a):
    box = a.box if a.box is not None else [4.0 * a.halflen * a.nseg]
    segs, bonds = write_single_fiber(a.output, a.nseg, a.rp,
                                     a.axis if a.axis is not None else a.quat, box,
                                     theta_eq=a.theta, phi_eq=a.phi, halflen=a.halflen,
                                     centroid=a.centroid)
    b = Box.make(box)
    sh = shape_numbers([s.unwrapped(b) for s in segs], [s.axis for s in segs], a.halflen)
    return (f"wrote {a.output}: one fiber of {len(segs)} segments, {len(bonds)} bonds, radius "
            f"{segs[0].radius:.6g}, end-to-end/L = {sh['end_to_end_over_L']:.4f}, "
            f"R_g/L = {sh['rg_over_L']:.4f}")


# sub-command name -> (help, add_arguments, run); later builders add entries here
BUILDERS = {
    "rods": ("rigid one-segment fibers at random positions and orientations", _args_rods, _run_rods),
    "single": ("one segment with a given axis or quaternion", _args_single, _run_single),
    "fibers": ("suspension of jointed fibers in their equilibrium shape, random and "
               "overlap-free, in a cubic periodic cell", _args_fibers, _run_fibers),
    "fiber": ("one jointed fiber in its equilibrium shape with a given first-segment "
              "orientation", _args_fiber, _run_fiber),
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
