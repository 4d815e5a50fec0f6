# SPDX-License-Identifier: GPL-2.0-only
"""Kept points: the steady-state values of every finished suspension point of
a study, written beside its table as OUT/TAG_points.json, so that a study can
be reduced again (more seeds, more points, a new figure) after the point
directories are gone: their samples and restart files are large and stay out
of version control, this file is small and is committed with the table.

A point is taken from the file when its directory is not in OUT/TAG (a
directory, finished or not, always wins) and the file's spec of it is the same
run as the one asked for (Point.same_run); --overwrite ignores the file.
Each entry holds the point's spec, its values (rows.point_values), its g(r)
(PointResult.pair_distribution with the ideal-gas pair counts, for the studies
that draw it), the version of FIBER that ran it where the point recorded one,
and the version that reduced it.
"""

import json
import math
import os

import numpy as np

from .point import Point

__all__ = ["KeptPoint", "kept_path", "load_kept", "write_kept", "entry_of"]


class KeptPoint:
    """A finished point known only by its kept entry: what rows.combine and
    the studies' reductions read of a PointResult (point, n_fibers,
    wall_per_strain, pair_distribution(expected=True)) and its values; no
    samples and no snapshot."""

    snapshot = None

    def __init__(self, entry):
        self.point = Point.from_dict(entry["spec"])
        self.values = dict(entry["values"])
        self.n_fibers = int(self.values["n_fibers"])
        self.wall_per_strain = float(self.values["cost_s_per_strain"])
        self.gr = entry.get("gr")
        self.run_by = entry.get("run_by")

    def pair_distribution(self, r_max_over_L=None, expected=False):
        if self.gr is None or r_max_over_L is not None:
            return None
        r, g, err, ideal = (np.array(col, dtype=float) for col in self.gr)
        return (r, g, err, ideal) if expected else (r, g, err)


def kept_path(out, tag):
    return os.path.join(out, f"{tag}_points.json")


def _clean(v):
    """JSON without NaN (not JSON): nan and inf become null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if hasattr(v, "tolist"):
        return _clean(v.tolist())
    return v


def _nan(v):
    if v is None:
        return float("nan")
    if isinstance(v, dict):
        return {k: _nan(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_nan(x) for x in v]
    return v


def load_kept(path):
    """name -> entry of the kept file at path ({} if there is none)."""
    if not os.path.exists(path):
        return {}
    with open(path) as fh:
        doc = json.load(fh)
    out = {}
    for name, e in doc.get("points", {}).items():    # null is nan in the numbers, None in the spec
        out[name] = dict(e, values=_nan(e["values"]), gr=_nan(e["gr"]) if e.get("gr") else None)
    return out


def write_kept(path, tag, entries):
    """Write the entries (name -> entry), sorted by name, atomically."""
    about = f"{tag}: the steady-state values of each finished point (lammps_fiber.study.kept)"
    lines = [f" {json.dumps(name)}: {json.dumps(_clean(entries[name]), sort_keys=True)}"
             for name in sorted(entries)]    # one point per line
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        fh.write("{\"about\": " + json.dumps(about) + ",\n\"points\": {\n" + ",\n".join(lines) + "\n}}\n")
    os.replace(tmp, path)


def entry_of(res, values, run_by, reduced_by):
    """The kept entry of a point loaded from its directory."""
    gr = res.pair_distribution(expected=True)
    return {"spec": res.point.to_dict(), "values": values, "run_by": run_by, "reduced_by": reduced_by,
            "gr": None if gr is None else [list(map(float, col)) for col in gr]}
