# SPDX-License-Identifier: GPL-2.0-only
"""The outputs of a finished point, joined over its run parts and averaged
over the steady state.

Window (the paper averages >= 500 strain units after steady state, Sec. II):
samples with strain >= max(window_from x total strain, the MSER start of
eta_sp), see timeseries.time_average; window_from is 1/3 by default (strain
500-1500 of the paper's 1500) and 1/2 for --quick.

Contacts per fiber, two definitions (the paper does not give its own,
MODEL.md 2.6): n_c = 2 N_c / N_fib with N_c the pairs within the gap cutoff
h < h_c = b; n_c_loaded = 2 (sticking + sliding) / N_fib, the contacts with
friction rows (the friction range: h < b/4 by default, h < b with friction
out to the gap cutoff; only where mu_s > 0).
"""

import json
import math
import os
import re
from dataclasses import dataclass, field

import numpy as np

from .. import analysis
from .point import Point, part_files
from .scene import SERIES_COLUMNS

__all__ = ["PointResult", "load_point", "GR_BIN"]

GR_BIN = analysis.FLOC_BIN      # g(r) bins of 0.02 L: the first one is the floc bin


@dataclass
class PointResult:
    point: Point
    strain: np.ndarray                 # strain of each sample
    series: dict                       # column name -> samples
    n_fibers: int
    wall_per_strain: float             # LAMMPS loop time per strain unit (s)
    window_from: float
    avg: dict = field(default_factory=dict)     # name -> TimeAverage
    com_steps: np.ndarray = None
    com: np.ndarray = None             # (frames, N_fib, 3) fiber centres
    snapshot: str = None               # the dump file of the last part with snapshots, if any
    _gr: dict = field(default_factory=dict, repr=False)    # pair_distribution's results by its arguments

    @property
    def window(self):
        a = self.avg["eta_sp"]
        return a.t0, a.t1

    def value(self, name):
        return self.avg[name].mean

    def error(self, name):
        return self.avg[name].error

    def pair_distribution(self, r_max_over_L=None, expected=False):
        """g(r) of the fiber centres over the frames in the averaging window:
        (r/L, g, g_err) with bins of 0.02 L up to 0.44 of the cell side (below
        half the smallest width of the sheared cell, tilt <= half a side);
        expected=True adds the ideal-gas pair count per bin."""
        key = (r_max_over_L, expected)    # the floc bin, the kept entry and fig10 ask again
        if key not in self._gr:
            self._gr[key] = self._pair_distribution(r_max_over_L, expected)
        return self._gr[key]

    def _pair_distribution(self, r_max_over_L, expected):
        sc = self.point.scene
        if self.com is None or len(self.com) == 0:
            return None
        L, c = sc.length, sc.cell
        r_max = 0.44 * c if r_max_over_L is None else min(r_max_over_L * L, 0.44 * c)
        nb = max(1, int(r_max / (GR_BIN * L)))
        edges = np.arange(nb + 1) * GR_BIN * L
        t = self.com_steps * self.point.dt
        t0 = self.window[0]
        pd = analysis.PairDistribution(edges)
        for k in np.flatnonzero(t >= t0 - 1e-9):
            pd.add(self.com[k], analysis.sheared_box((c, c, c), t[k]))
        if pd.frames == 0:
            return None
        r, g, err = pd.result()
        if expected:
            return r / L, g, err, pd.expected_pairs()
        return r / L, g, err

    def floc(self):
        """(g(0.01 L), its error, ideal-gas pairs in r < 0.02 L over the
        window's frames): the first bin of pair_distribution."""
        gr = self.pair_distribution(r_max_over_L=analysis.FLOC_BIN, expected=True)
        if gr is None:
            return float("nan"), float("nan"), 0.0
        return float(gr[1][0]), float(gr[2][0]), float(gr[3][0])


def _loop_time(d):
    """(seconds, steps) of all 'Loop time of X on P procs for N steps' lines."""
    sec = steps = 0.0
    pat = re.compile(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps")
    k = 0
    while os.path.exists(os.path.join(d, f"log.part{k}")):
        with open(os.path.join(d, f"log.part{k}"), errors="replace") as fh:
            for m in pat.finditer(fh.read()):
                sec += float(m.group(1))
                steps += int(m.group(2))
        k += 1
    return sec, steps


def load_point(d, window_from=1.0 / 3.0):
    """PointResult of the finished point in directory d."""
    with open(os.path.join(d, "spec.json")) as fh:
        point = Point.from_dict(json.load(fh))
    files = part_files(d, "series")
    if not files:
        raise FileNotFoundError(f"{d} has no series.part0.dat")
    tab = analysis.merge_parts([analysis.load_columns(f) for f in files])
    sc = point.scene
    nfib = getattr(sc, "n_fibers", 1)
    sec, steps = _loop_time(d)
    wall = sec / (steps * point.dt) if steps else float("nan")
    strain = tab[:, 0] * point.dt
    if sc.kind != "suspension":
        cols = ["step", "ex", "ey", "ez", "max_joint_gap", "max_psi"]
        series = {c: tab[:, i] for i, c in enumerate(cols)}
        return PointResult(point, strain, series, nfib, wall, window_from)
    series = {c: tab[:, i] for i, c in enumerate(SERIES_COLUMNS)}
    series["n_c"] = 2.0 * series["n_contacts"] / nfib
    if sc.mu_s > 0:
        series["n_c_loaded"] = 2.0 * (series["sticking"] + series["sliding"]) / nfib
    else:
        series["n_c_loaded"] = np.full(len(strain), np.nan)
    series["sticking_per_fiber"] = 2.0 * series["sticking"] / nfib
    # slender-body viscosity of the sampled segment orientations (paper Eq. 12
    # without its "-1", MODEL.md 5.3, with the exact finite-lambda term of
    # analysis.eta_sp_slender_body): for rigid rods (one segment) eta_sp without
    # the contacts' part; jointed fibers: nan (their segments are not the fiber)
    if sc.nseg == 1:
        lam = float(analysis.jeffery_lambda(0.7 * sc.rp))
        pref = analysis.slender_body_prefactor(sc.nl3_actual, sc.rp)
        series["eta_sp_sb"] = pref * (series["px2pz2"] + (1.0 - lam) * (
            series["px2_pz2_half"] - 2.0 * series["px2pz2"]))
    else:
        series["eta_sp_sb"] = np.full(len(strain), np.nan)
    res = PointResult(point, strain, series, nfib, wall, window_from)
    # the first sample (step 0) is the start-up solve: not part of the run
    keep = strain > 0
    eta = series["eta_sp"][keep]
    for name in ("eta_sp", "n1", "n_c", "n_c_loaded", "sticking_per_fiber", "sxz_contact",
                 "mean_dtheta", "largest_cluster", "eta_sp_sb"):
        x = series[name][keep]
        if np.all(np.isnan(x)):
            res.avg[name] = analysis.TimeAverage(math.nan, math.nan, math.nan, math.nan, 0,
                                                 math.nan, False, False)
        else:
            res.avg[name] = analysis.time_average(strain[keep], x, window_from, detect=eta)
    snaps = [os.path.join(d, f) for f in sorted(os.listdir(d)) if f.startswith("snap.part") and f.endswith(".dump")]
    if snaps:
        res.snapshot = max(snaps, key=lambda f: int(f.rsplit(".part", 1)[1].split(".")[0]))
    cfiles = part_files(d, "com")
    if cfiles:
        steps_all, frames = [], []
        for f in cfiles:
            s, fr = analysis.load_ave_time_vector(f)
            if len(s):
                if steps_all:
                    # a later part replaces the frames after its restart step
                    keep_prev = [i for i, x in enumerate(steps_all) if x < s[0]]
                    steps_all = [steps_all[i] for i in keep_prev]
                    frames = [frames[i] for i in keep_prev]
                steps_all += list(s)
                frames += list(fr)
        if frames:
            res.com_steps = np.array(steps_all)
            res.com = np.array(frames)
    return res
