# SPDX-License-Identifier: GPL-2.0-only
"""Rows of the suspension studies: the steady-state values of one point, and
the combination of the points that differ only by seed."""

import math

import numpy as np

from .. import analysis
from .kept import KeptPoint

__all__ = ["point_values", "combine", "columns", "COMMON_COLUMNS", "FLOC_MIN_PAIRS", "FLOC_NOTE"]

FLOC_MIN_PAIRS = 10.0
FLOC_NOTE = ("floc: 1 if g(0.01 L) >= 3 (Schmid et al. 2000), g(0.01 L) taken over r < 0.02 L and "
             "the window's frames; nan where a homogeneous suspension would put fewer than "
             f"{FLOC_MIN_PAIRS:g} pairs there (too few fibers x frames to decide) or where 3 lies "
             "within the 95 % interval g_001L +- g_001L_err (blocks of the window's frames)")

# what every suspension row carries after the study's own columns
COMMON_COLUMNS = ["eta_sp_err", "n1", "n1_err", "n_c", "n_c_loaded", "sticking_per_fiber",
                  "mean_dtheta", "g_001L", "g_001L_err", "floc", "largest_cluster_frac",
                  "strain", "window_from", "window_to", "steady", "seeds", "n_fibers",
                  "zeta", "nl3_actual", "cost_s_per_strain"]

def columns(first, after=None):
    """The study's own columns, then COMMON_COLUMNS with extra columns placed
    after the named ones (after: {common column: [extra columns]})."""
    out = list(first)
    for c in COMMON_COLUMNS:
        out.append(c)
        out += (after or {}).get(c, [])
    return out


# quantities combined over seeds: (name, error name or None)
_COMBINED = [("eta_sp", "eta_sp_err"), ("n1", "n1_err"), ("n_c", None), ("n_c_loaded", None),
             ("sticking_per_fiber", None), ("mean_dtheta", None), ("g_001L", None),
             ("largest_cluster_frac", None), ("eta_sp_sb", None)]


def point_values(res):
    """Steady-state values of one suspension point (PointResult): the means,
    1.96 x the blocking standard error of eta_sp and N1, g(0.01 L) over the
    window's frames and the floc criterion; of a KeptPoint, its kept values."""
    if isinstance(res, KeptPoint):
        return dict(res.values)
    v = {name: res.value(name) for name in ("eta_sp", "n1", "n_c", "n_c_loaded",
                                            "sticking_per_fiber", "mean_dtheta", "eta_sp_sb")}
    v["eta_sp_err"] = 1.96 * res.error("eta_sp")
    v["n1_err"] = 1.96 * res.error("n1")
    g, ge, ideal = res.floc()
    v["g_001L"], v["g_001L_err"], v["floc_pairs"] = g, 1.96 * ge, ideal    # 95 %, as the other errors
    v["largest_cluster_frac"] = res.value("largest_cluster") / (res.n_fibers * res.point.scene.nseg)
    t0, t1 = res.window
    a = res.avg["eta_sp"]
    v.update(strain=res.strain[-1], window_from=t0, window_to=t1, steady=int(a.steady),
             n_fibers=res.n_fibers, cost_s_per_strain=res.wall_per_strain)
    return v


def combine(points, results, key):
    """Rows from the finished points grouped by key(point.params) (the seed
    left out): means over seeds; errors of eta_sp and N1 as in
    report.combine_seeds (95 % over seeds, else 1.96 x blocking error);
    floc = 1 if g(0.01 L) >= 3 (on the seed mean). Returns a list of
    (params of the first point of the group, row dict), in point order."""
    groups, order = {}, []
    for p in points:
        if p.name not in results:
            continue
        k = key(p.params)
        if k not in groups:
            groups[k] = []
            order.append(k)
        groups[k].append((p, point_values(results[p.name])))
    out = []
    for k in order:
        items = groups[k]
        row = dict(items[0][0].params)
        row.pop("seed", None)
        vals = [v for _, v in items]
        for name, err in _COMBINED:
            xs = np.array([v[name] for v in vals], dtype=float)
            if len(vals) > 1:
                m, h, _ = analysis.replicate_mean(xs)
                row[name] = m
                if err:
                    row[err] = h
            else:
                row[name] = float(xs[0])
                if err:
                    row[err] = vals[0][err]
        g = row["g_001L"]
        row["g_001L_err"] = (vals[0]["g_001L_err"] if len(vals) == 1 else
                             analysis.replicate_mean([v["g_001L"] for v in vals])[1])
        # the criterion decides only where a homogeneous suspension would put
        # enough pairs in r < 0.02 L over the window (Poisson error <= 1/3),
        # and where the 95 % interval of g(0.01 L) lies on one side of 3
        ideal = sum(v["floc_pairs"] for v in vals)
        decided = (math.isfinite(g) and ideal >= FLOC_MIN_PAIRS
                   and abs(g - analysis.FLOC_THRESHOLD) > row["g_001L_err"])
        row["floc"] = int(analysis.is_flocculated(g)) if decided else float("nan")
        for name in ("strain", "window_from", "window_to", "n_fibers"):
            row[name] = vals[0][name]
        row["nl3_actual"] = row["n_fibers"] / row["zeta"] ** 3      # N_fib rounds nL^3 zeta^3
        row["steady"] = int(all(v["steady"] for v in vals))
        row["seeds"] = len(vals)
        row["cost_s_per_strain"] = float(np.mean([v["cost_s_per_strain"] for v in vals]))
        out.append((items[0][0].params, row))
    return out
