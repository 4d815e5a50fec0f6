# SPDX-License-Identifier: GPL-2.0-only
"""The simulated scenes of the studies: a data file from the builders and the
LAMMPS commands of one run part (the input syntax of doc/*.rst only).

SuspensionScene: the paper's sheared suspension (Sec. II): jointed fibers of
N_seg segments of half-length l = 1 (L = 2 N_seg), aspect ratio r_p (radius
b = N_seg / r_p), equilibrium shape (theta_eq, phi_eq), random and
overlap-free in a cubic cell of side zeta L, with

    pair_style  fiber/friction normal implicit [friction_cutoff h_f]
    pair_coeff  * * scaled 900 20 mu_s 0       F = 900 pi eta0 l b gdot, a = 20/b, mu_k = 0
    fix         fiber/inertialess eta0 1.0     heun with implicit hinges (the defaults)
    fix         fiber/joint seff S_eff         (N_seg > 1; N_seg = 1 is the rigid rod)

in simple shear (fix deform xz erate 1, so strain = time). Friction range:
"loaded" is the pair style's default (friction rows for a h < 5, i.e.
h < b/4); "gap" gives friction to every contact of the gap cutoff h_c = b
(friction_cutoff b). Contacts for <n_c>: pairs with h < h_c = b (compute
pair fiber/friction, value 1), <n_c> = 2 N_c / N_fib.

OrbitScene: one straight stiff fiber (paper Appendix, Fig. 12), as in
examples/orbit_nseg: S_eff = 0.2, scheme euler, the sum of the segment axes
written every few steps.
"""

import math
from dataclasses import asdict, dataclass, field

from .. import build

__all__ = ["SuspensionScene", "OrbitScene", "scene_from_dict", "SERIES_COLUMNS",
           "FRICTION_RANGES"]

HALFLEN = 1.0
FRICTION_RANGES = ("loaded", "gap")
# time integration of the suspensions (fix fiber/inertialess scheme); None: the fix's default, heun
SCHEMES = (None, "heun", "euler")

# columns of series.part<k>.dat (fix ave/time), in this order
SERIES_COLUMNS = ["step", "sxx", "syy", "szz", "sxy", "sxz", "syz", "eta_sp", "n1", "sxz_contact",
                  "n_contacts", "normal_force", "sticking", "sliding", "clusters", "largest_cluster",
                  "max_disp", "max_gap_change", "mean_dtheta", "max_joint_gap", "px2pz2",
                  "px2_pz2_half"]


@dataclass
class SuspensionScene:
    nseg: int = 5
    rp: float = 75.0
    theta: float = 0.0
    phi: float = 0.0
    nl3: float = None            # concentration nL^3, or
    phi_volume: float = None     # the volume fraction Phi (nL^3 = 4 Phi r_p^2/pi)
    zeta: float = 2.0            # cell side / L
    seed: int = 1
    seff: float = 0.05           # None: rigid (N_seg = 1, no joints)
    mu_s: float = 0.0
    friction: str = "loaded"     # friction range, FRICTION_RANGES
    min_gap: float = 0.5         # smallest initial surface gap, in radii b
    substep: float = None        # fix fiber/inertialess substep (e-folds); None: whole steps
    drift: float = None          # fix fiber/inertialess drift (with substep); None: no bound
    scheme: str = None           # fix fiber/inertialess scheme (heun, euler); None: the fix's default (heun here)
    reuse_factor: float = None   # fix fiber/inertialess reuse_factor (0 < tol < 1); None: the fix's default
    snapshots: bool = False      # dump the segments (render recipe) at every checkpoint
    kind: str = field(default="suspension", init=False)

    def __post_init__(self):
        if (self.nl3 is None) == (self.phi_volume is None):
            raise ValueError("give exactly one of nl3 and phi_volume")
        if self.friction not in FRICTION_RANGES:
            raise ValueError(f"friction range {self.friction!r} is unknown; allowed: "
                             f"{', '.join(FRICTION_RANGES)}")
        if self.nseg > 1 and self.seff is None:
            raise ValueError("jointed fibers need seff")
        if self.substep is not None and not self.substep > 0:
            raise ValueError(f"substep {self.substep!r} is not allowed; give e-folds > 0 or None")
        if self.drift is not None and not (self.drift > 0 and self.substep):
            raise ValueError(f"drift {self.drift!r} is not allowed; give a bound > 0 together with substep, or None")
        if self.scheme not in SCHEMES:
            raise ValueError(f"scheme {self.scheme!r} is unknown; allowed: {', '.join(s for s in SCHEMES if s)} or None")
        if self.reuse_factor is not None and not 0.0 < self.reuse_factor < 1.0:
            raise ValueError(f"reuse_factor {self.reuse_factor!r} is not allowed; give a relative residual in (0, 1) or None")

    @property
    def length(self):
        return 2.0 * HALFLEN * self.nseg

    @property
    def radius(self):
        return build.fiber_radius(self.nseg, self.rp, HALFLEN)

    @property
    def cell(self):
        return self.zeta * self.length

    @property
    def n_fibers(self):
        nl3 = self.nl3 if self.nl3 is not None else build.nl3_from_volume_fraction(
            self.phi_volume, self.rp)
        return int(math.floor(nl3 * self.zeta ** 3 + 0.5))

    @property
    def nl3_actual(self):
        return self.n_fibers / self.zeta ** 3

    def build(self, path):
        """Write the data file (random, overlap-free, gaps > min_gap b); returns
        the builder's info (n_fibers, nl3, phi_volume, ...)."""
        info = {}
        build.write_fibers(path, self.nseg, self.rp, self.zeta, self.seed, nl3=self.nl3,
                           phi_volume=self.phi_volume, theta_eq=self.theta, phi_eq=self.phi,
                           halflen=HALFLEN, min_gap=round(self.min_gap * self.radius, 6),
                           info=info)
        return info

    def commands(self, part, restart, dt, sample_every, com_every, snap_every=0):
        """LAMMPS commands of run part 'part' up to (not including) the runs:
        read the data file (part 0) or the restart file, styles, sampling;
        snap_every > 0: snapshots of the segments, snap.part<k>.dump, for
        lammps_fiber.render (doc/fiber_render.rst)."""
        b = self.radius
        lines = [f"# FIBER study point: {self.describe()}", "units           lj",
                 "atom_style      fiberseg"]
        if restart:
            lines.append(f"read_restart    {restart}")
        else:
            lines += ["bond_style      zero                    # the joints are bonds",
                      "read_data       data.fibers"]
        lines += ["bond_coeff      *",
                  "special_bonds   lj 0.0 1.0 1.0          # joined segments do not interact",
                  "atom_modify     sort 0 0.0"]
        fr = f" friction_cutoff {b:.10g}" if self.friction == "gap" else ""
        lines += [f"pair_style      fiber/friction normal implicit{fr}",
                  f"pair_coeff      * * scaled 900 20 {self.mu_s:g} 0.0",
                  "fix             flow all deform 1 xz erate 1.0 remap v flip yes",
                  "fix             move all fiber/inertialess eta0 1.0"
                  + (f" scheme {self.scheme}" if self.scheme else "")
                  + (f" substep {self.substep:g}" if self.substep else "")
                  + (f" drift {self.drift:g}" if self.drift and self.nseg > 1 else "")
                  + (f" reuse_factor {self.reuse_factor:g}" if self.reuse_factor is not None else "")]
        if self.nseg > 1:
            lines.append(f"fix             joint all fiber/joint seff {self.seff:g}")
            dtheta, jgap = "f_joint[1]", "f_joint[3]"
        else:
            lines.append("variable        zero equal 0")
            dtheta = jgap = "v_zero"
        lines += ["compute         sig all stress/slenderbody",
                  "compute         P all pair fiber/friction",
                  "# segment orientation moments of the slender-body viscosity (paper Eq. 12)",
                  "compute         p all property/atom px py pz",
                  "variable        p4 atom c_p[1]*c_p[1]*c_p[3]*c_p[3]",
                  "variable        p2 atom 0.5*(c_p[1]*c_p[1]+c_p[3]*c_p[3])",
                  "compute         pp all reduce ave v_p4 v_p2",
                  f"fix             series all ave/time {sample_every} 1 {sample_every} &",
                  "                c_sig[1] c_sig[2] c_sig[3] c_sig[4] c_sig[5] c_sig[6] c_sig[7] c_sig[8] c_sig[13] &",
                  "                c_P[1] c_P[2] f_move[5] f_move[6] f_move[9] f_move[10] f_move[2] f_move[12] &",
                  f"                {dtheta} {jgap} c_pp[1] c_pp[2] file series.part{part}.dat format \" %.10g\" &",
                  f"                title2 \"# {' '.join(SERIES_COLUMNS)}\""]
        if com_every:
            lines += ["compute         fib all chunk/atom molecule",
                      "compute         com all com/chunk fib",
                      f"fix             coms all ave/time {com_every} 1 {com_every} c_com[*] mode vector &",
                      f"                file com.part{part}.dat"]
        if snap_every:
            lines += ["compute         orient all property/atom qx qy qz qw",
                      "compute         seg all property/atom halflen radius",
                      "variable        shapex atom c_seg[2]",
                      "variable        shapez atom 2*c_seg[1]",
                      "compute         contact all fiber/contact/atom",
                      f"dump            snap all custom {snap_every} snap.part{part}.dump id mol x y z radius &",
                      "                c_orient[1] c_orient[2] c_orient[3] c_orient[4] v_shapex v_shapez &",
                      "                c_contact[2] c_contact[3] c_contact[4]"]
        lines += [f"timestep        {dt:.10g}",
                  "thermo_style    custom step time c_sig[7] c_P[1] f_move[5] f_move[6] f_move[10]",
                  "thermo_modify   norm no",
                  f"thermo          {sample_every * 20}"]
        return "\n".join(lines) + "\n"

    def describe(self):
        conc = f"nL^3 {self.nl3:g}" if self.nl3 is not None else f"Phi {self.phi_volume:g}"
        stiff = "rigid" if self.seff is None else f"S_eff {self.seff:g}"
        return (f"N_seg {self.nseg}, r_p {self.rp:g}, theta_eq {self.theta:g}, phi_eq {self.phi:g}, "
                f"{conc} ({self.n_fibers} fibers, zeta {self.zeta:g}), {stiff}, mu_s {self.mu_s:g}, "
                f"friction {self.friction}, seed {self.seed}"
                + (f", scheme {self.scheme}" if self.scheme else "")
                + (f", substep {self.substep:g}" if self.substep else "")
                + (f", drift {self.drift:g}" if self.drift and self.nseg > 1 else "")
                + (f", reuse_factor {self.reuse_factor:g}" if self.reuse_factor is not None else ""))

    def to_dict(self):
        d = asdict(self)
        d["kind"] = self.kind
        return d


@dataclass
class OrbitScene:
    """One straight stiff fiber on its Jeffery orbit (Fig. 12)."""
    nseg: int = 5
    rp: float = 75.0
    seff: float = 0.2
    axis: tuple = (-0.3, 0.5, 0.8)     # start out of the shear plane (examples/orbit_nseg)
    kind: str = field(default="orbit", init=False)

    @property
    def length(self):
        return 2.0 * HALFLEN * self.nseg

    def build(self, path):
        box = 2.0 * self.length
        # centroid on the lower z face, where U = gdot (z - zlo) vanishes: the
        # fiber stays put instead of crossing the periodic cell
        build.write_single_fiber(path, self.nseg, self.rp, self.axis, box, halflen=HALFLEN,
                                 centroid=(0.0, 0.0, -0.5 * box))
        return {"n_fibers": 1}

    def commands(self, part, restart, dt, sample_every, com_every):
        lines = [f"# FIBER study point: {self.describe()}", "units           lj",
                 "atom_style      fiberseg"]
        if restart:
            lines.append(f"read_restart    {restart}")
        else:
            lines += ["bond_style      zero", "read_data       data.fibers"]
        lines += ["bond_coeff      *",
                  f"comm_modify     vel yes cutoff {self.length + 1:g}",
                  "atom_modify     sort 0 0.0",
                  "neigh_modify    delay 0 every 1 check yes",
                  "fix             flow all deform 1 xz erate 1.0 remap v",
                  "fix             move all fiber/inertialess eta0 1.0 scheme euler",
                  f"fix             joint all fiber/joint seff {self.seff:g}",
                  "compute         p all property/atom px py pz",
                  "compute         e all reduce sum c_p[1] c_p[2] c_p[3]",
                  f"fix             series all ave/time {sample_every} 1 {sample_every} c_e[1] c_e[2] c_e[3] "
                  f"f_joint[3] f_joint[6] file series.part{part}.dat format \" %.12g\"",
                  f"timestep        {dt:.10g}",
                  f"thermo          {sample_every * 1000}"]
        return "\n".join(lines) + "\n"

    def describe(self):
        return f"one straight fiber, N_seg {self.nseg}, r_p {self.rp:g}, S_eff {self.seff:g}"

    def to_dict(self):
        d = asdict(self)
        d["kind"] = self.kind
        d["axis"] = list(self.axis)
        return d


def scene_from_dict(d):
    d = dict(d)
    kind = d.pop("kind")
    if kind == "suspension":
        return SuspensionScene(**d)
    if kind == "orbit":
        d["axis"] = tuple(d["axis"])
        return OrbitScene(**d)
    raise ValueError(f"unknown scene kind {kind!r}")
