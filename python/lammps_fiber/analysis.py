# SPDX-License-Identifier: GPL-2.0-only
"""Theory and post-processing for FIBER runs (numpy only; no LAMMPS needed).

Also re-exported here: lammps_fiber.structure (pair distribution g(r) of fiber
centres in a sheared cell, floc criterion), lammps_fiber.timeseries (time
averages with block errors, steady-state detector) and lammps_fiber.fits
(Bingham and power-law fits, N1, unit conversions, replicate statistics).

Flow convention (MODEL.md 1.2): simple shear U = (gdot z, 0, 0); x = flow,
z = gradient, y = vorticity. Spheroid aspect ratio r_e, fiber aspect ratio r_p.

Jeffery orbits (MODEL.md 3.3). With lambda = (r^2-1)/(r^2+1), the unnormalised
vector q obeying q' = B q, B = W + lambda E, gives p = q/|q|. For this shear

    q_x' = (1+lambda) gdot/2 q_z,   q_z' = -(1-lambda) gdot/2 q_x,   q_y' = 0,

so (1-lambda) q_x^2 + (1+lambda) q_z^2, i.e. q_x^2 + r^2 q_z^2, and q_y are
invariants. Dividing by |q| gives the orbit constant

    C = sqrt(p_x^2 + r^2 p_z^2) / |p_y|

(C = 0: spinning about the vorticity axis; C = inf: tumbling in the shear
plane). q_x, q_z oscillate harmonically at w = gdot r/(r^2+1), so the period is
T gdot = 2 pi (r + 1/r) and p_x changes sign every T/2.
"""

import math

import numpy as np

__all__ = [
    "SpheroidResistance", "spheroid_resistance", "slender_resistance", "jeffery_lambda",
    "jeffery_period_theory", "jeffery_orbit", "orbit_constant", "zero_crossings",
    "period_from_crossings", "eta_sp_slender_body", "n1_slender_body",
    "slender_body_prefactor", "cox_equivalent_aspect_ratio", "chain_effective_aspect_ratio",
    "chain_period", "cox_period",
    "load_columns", "load_dump", "nL3",
]


# ---------------------------------------------------------------------------
# spheroid resistance functions (Kim & Karrila; MODEL.md 3.1, 3.5)
# ---------------------------------------------------------------------------

class SpheroidResistance(tuple):
    """(XA, YA, XC, YC, YH) of a prolate spheroid; also .lam = YH/YC."""
    __slots__ = ()
    _fields = ("XA", "YA", "XC", "YC", "YH")

    def __new__(cls, XA, YA, XC, YC, YH):
        return tuple.__new__(cls, (XA, YA, XC, YC, YH))

    XA = property(lambda s: s[0])
    YA = property(lambda s: s[1])
    XC = property(lambda s: s[2])
    YC = property(lambda s: s[3])
    YH = property(lambda s: s[4])
    lam = property(lambda s: s[4] / s[3])

    def __repr__(self):
        return "SpheroidResistance(" + ", ".join(
            f"{k}={v:.6g}" for k, v in zip(self._fields, self)) + ")"


def _denominators(e2):
    """D1 = -2e + (1+e^2) L, D2 = 2e + (3e^2-1) L, D3 = 2e - (1-e^2) L, each divided
    by 2 e^3 (series near the sphere, closed form otherwise; as in the C++ code)."""
    if e2 < 0.01:
        d1 = d2 = d3 = 0.0
        pw = 1.0
        for k in range(1, 41):
            a, b = 1.0 / (2 * k + 1), 1.0 / (2 * k - 1)
            d1 += pw * (a + b)
            d2 += pw * (3.0 * b - a)
            d3 += pw * (b - a)
            pw *= e2
        return d1, d2, d3
    e = math.sqrt(e2)
    e3 = e2 * e
    L = math.log1p(e) - math.log1p(-e)
    return ((-2.0 * e + (1.0 + e2) * L) / (2.0 * e3),
            (2.0 * e + (3.0 * e2 - 1.0) * L) / (2.0 * e3),
            (2.0 * e - (1.0 - e2) * L) / (2.0 * e3))


def spheroid_resistance(r_e):
    """Exact resistance functions X^A, Y^A, X^C, Y^C, Y^H of a prolate spheroid of
    aspect ratio r_e >= 1 (MODEL.md 3.1; all 1 for a sphere except Y^H = 0)."""
    r = float(r_e)
    if not (math.isfinite(r) and r >= 1.0):
        raise ValueError(f"spheroid aspect ratio r_e = {r_e!r} must be finite and >= 1")
    e2 = 1.0 - 1.0 / (r * r)
    d1, d2, d3 = _denominators(e2)
    return SpheroidResistance((4.0 / 3.0) / d1, (8.0 / 3.0) / d2, (2.0 / 3.0) * (1.0 - e2) / d3,
                              (2.0 / 3.0) * (2.0 - e2) / d1, (2.0 / 3.0) * e2 / d1)


def slender_resistance(r_e):
    """Slender-body asymptotics of the resistance functions (MODEL.md 3.5)."""
    lg = math.log(2.0 * r_e)
    yc = (1.0 / 3.0) / (lg - 0.5)
    return SpheroidResistance((2.0 / 3.0) / (lg - 0.5), (4.0 / 3.0) / (lg + 0.5),
                              2.0 / (3.0 * r_e ** 2), yc, yc)


def jeffery_lambda(r_e):
    """Shape factor lambda = (r^2-1)/(r^2+1) = Y^H/Y^C."""
    r2 = np.asarray(r_e, dtype=float) ** 2
    return (r2 - 1.0) / (r2 + 1.0)


def jeffery_period_theory(r_e, gamma_dot=1.0):
    """Jeffery period T = 2 pi (r_e + 1/r_e) / gamma_dot."""
    r = np.asarray(r_e, dtype=float)
    return 2.0 * np.pi * (r + 1.0 / r) / gamma_dot


def jeffery_orbit(p0, r_e, t, gamma_dot=1.0):
    """Exact Jeffery orbit p(t) (array (len(t), 3)) from p(0) = p0, for U = (gdot z, 0, 0):
    q_x = q_x0 cos wt + r q_z0 sin wt, q_z = q_z0 cos wt - (q_x0/r) sin wt, q_y = q_y0,
    w = gdot r/(r^2+1), p = q/|q|."""
    p0 = np.asarray(p0, dtype=float)
    p0 = p0 / np.linalg.norm(p0)
    r = float(r_e)
    wt = gamma_dot * r / (r * r + 1.0) * np.asarray(t, dtype=float)
    c, s = np.cos(wt), np.sin(wt)
    q = np.stack([p0[0] * c + r * p0[2] * s, np.full_like(wt, p0[1]), p0[2] * c - p0[0] / r * s],
                 axis=-1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def orbit_constant(p, r_e):
    """Jeffery orbit constant C = sqrt(p_x^2 + r^2 p_z^2)/|p_y| of p ((3,) or (N, 3));
    inf for p_y = 0 (orbit in the shear plane)."""
    p = np.asarray(p, dtype=float)
    num = np.sqrt(p[..., 0] ** 2 + (float(r_e) * p[..., 2]) ** 2)
    with np.errstate(divide="ignore"):
        return num / np.abs(p[..., 1])


# ---------------------------------------------------------------------------
# time series
# ---------------------------------------------------------------------------

def zero_crossings(t, y):
    """Times where y changes sign, by linear interpolation between the two samples
    around the change (samples exactly 0 are skipped, so a touch of 0 without a
    sign change is not a crossing)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    nz = np.flatnonzero(y != 0.0)
    if len(nz) < 2:
        return np.empty(0)
    i, j = nz[:-1], nz[1:]
    flip = np.sign(y[i]) != np.sign(y[j])
    i, j = i[flip], j[flip]
    return t[i] - y[i] * (t[j] - t[i]) / (y[j] - y[i])


def period_from_crossings(t, px):
    """Orbit period from the zero crossings of p_x, which are T/2 apart.
    Fits t_k = t_0 + k T/2 by least squares (uses every crossing; needs >= 2).
    Returns (T, crossings); T is nan when fewer than two crossings are found."""
    tc = zero_crossings(t, px)
    if len(tc) < 2:
        return float("nan"), tc
    k = np.arange(len(tc), dtype=float)
    slope = np.polyfit(k, tc, 1)[0]
    return 2.0 * float(slope), tc


def load_columns(path):
    """Numeric columns of a LAMMPS output file (fix print, fix ave/time, thermo-like):
    lines starting with '#' and non-numeric lines are skipped. Returns a 2D array."""
    rows = []
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            try:
                rows.append([float(w) for w in s.split()])
            except ValueError:
                continue
    if not rows:
        raise ValueError(f"{path} contains no numeric rows")
    n = min(len(r) for r in rows)
    return np.array([r[:n] for r in rows])


def load_dump(path):
    """Read a LAMMPS 'dump custom' text file whose frames all hold the same atoms
    (e.g. 'dump_modify sort id'). Returns (steps, data, columns): steps (nframes,),
    data (nframes, natoms, ncols) and the column names of 'ITEM: ATOMS'."""
    steps, rows, columns, natoms = [], [], None, None
    with open(path) as fh:
        it = iter(fh)
        for line in it:
            if line.startswith("ITEM: TIMESTEP"):
                steps.append(int(next(it)))
            elif line.startswith("ITEM: NUMBER OF ATOMS"):
                n = int(next(it))
                if natoms is not None and n != natoms:
                    raise ValueError(f"{path}: frame {len(steps)} has {n} atoms, not {natoms}")
                natoms = n
            elif line.startswith("ITEM: ATOMS"):
                columns = line.split()[2:]
                for _ in range(natoms):
                    rows.append(next(it).split())
    if not steps:
        raise ValueError(f"{path} contains no dump frames")
    data = np.array(rows, dtype=float).reshape(len(steps), natoms, len(columns))
    return np.array(steps), data, columns


# ---------------------------------------------------------------------------
# dilute-suspension stress (MODEL.md 5)
# ---------------------------------------------------------------------------

def nL3(n_fibers, fiber_length, volume):
    """Concentration nL^3 = N_fib L^3 / V."""
    return n_fibers * fiber_length ** 3 / volume


def slender_body_prefactor(nl3, r_p):
    """pi nL^3 / (6 ln 2 r_p), the Batchelor prefactor of <pppp>:E / (eta0 gdot)."""
    return math.pi * nl3 / (6.0 * math.log(2.0 * r_p))


def eta_sp_slender_body(nl3, r_p, p, lam=1.0, axis=None):
    """Specific viscosity of rigid rods from their orientations p (array (..., 3)):

        eta_sp = pi nL^3/(6 ln 2 r_p) < p_x^2 p_z^2 + (1-lam)[(p_x^2+p_z^2)/2 - 2 p_x^2 p_z^2] >

    lam = 1 (default) is the slender-body/Batchelor value (MODEL.md 5.3, without
    the seed's "-1"); lam = jeffery_lambda(r_e) is what Eq. 11 gives for rods that
    rotate with Jeffery's lambda < 1 (the rotation-lag term p pdot of 5.2 is then
    (1-lam) times the affine one; derivation in examples/rods/README.md).
    The mean is over every axis (all leading dimensions) unless axis is given."""
    p = np.asarray(p, dtype=float)
    px2, pz2 = p[..., 0] ** 2, p[..., 2] ** 2
    val = px2 * pz2 + (1.0 - lam) * (0.5 * (px2 + pz2) - 2.0 * px2 * pz2)
    return slender_body_prefactor(nl3, r_p) * np.mean(val, axis=axis)


def n1_slender_body(nl3, r_p, p, lam=1.0, axis=None):
    """First normal stress difference N1/(eta0 gdot) of rigid rods, same model:
    pi nL^3/(6 ln 2 r_p) (2 lam - 1) < p_x p_z (p_x^2 - p_z^2) >."""
    p = np.asarray(p, dtype=float)
    val = p[..., 0] * p[..., 2] * (p[..., 0] ** 2 - p[..., 2] ** 2)
    return slender_body_prefactor(nl3, r_p) * (2.0 * lam - 1.0) * np.mean(val, axis=axis)


# ---------------------------------------------------------------------------
# equivalent aspect ratios (MODEL.md 3.4)
# ---------------------------------------------------------------------------

def cox_equivalent_aspect_ratio(r_p):
    """Cox's equivalent ellipsoidal aspect ratio of a cylinder, 1.24 r_p / sqrt(ln r_p)."""
    return 1.24 * r_p / math.sqrt(math.log(r_p))


def chain_period(r_p, n_seg, re_factor=0.7):
    """(r_e of a segment, r_eff of the chain, T gdot) of a straight rigid chain of
    n_seg segments of a fiber of aspect ratio r_p, segment spheroids
    r_e = re_factor r_p / n_seg (MODEL.md 3.4; paper Appendix, Fig. 12)."""
    r_e = re_factor * r_p / n_seg
    r_eff = chain_effective_aspect_ratio(r_e, n_seg)
    return r_e, r_eff, float(jeffery_period_theory(r_eff))


def cox_period(r_p):
    """Cox's (1971) orbit period T gdot = 2 pi (r_e + 1/r_e) of a cylinder of
    aspect ratio r_p, r_e = 1.24 r_p / sqrt(ln r_p) (paper Eqs. A1-A2)."""
    return float(jeffery_period_theory(cox_equivalent_aspect_ratio(r_p)))


def chain_effective_aspect_ratio(r_e, n_seg):
    """Effective Jeffery aspect ratio of a straight rigid chain of n_seg spheroids
    without hydrodynamic interactions: r_eff^2 = r_e^2 + (N^2-1)(r_e^2+1) Y^A/(4 Y^C)."""
    s = spheroid_resistance(r_e)
    return math.sqrt(r_e ** 2 + 0.25 * (n_seg ** 2 - 1) * (r_e ** 2 + 1.0) * s.YA / s.YC)


# ---------------------------------------------------------------------------
# suspension analysis, one module per job, all reachable from here:
# structure (g(r) of fiber centres, floc criterion), timeseries (block
# errors, steady state, restart parts), fits (Bingham and power-law fits of
# Fig. 9, N1 and the unit conversions of Fig. 7, replicate statistics)
# ---------------------------------------------------------------------------

from . import fits as _fits, structure as _structure, timeseries as _timeseries    # noqa: E402
from .fits import *          # noqa: E402,F401,F403
from .structure import *     # noqa: E402,F401,F403
from .timeseries import *    # noqa: E402,F401,F403

__all__ += _structure.__all__ + _timeseries.__all__ + _fits.__all__
