# SPDX-License-Identifier: GPL-2.0-only
"""Study outputs: the CSV files (a '#' header with the parameters, the strain
and the FIBER version, then one row per point), the replicate statistics of
rows that differ only by seed, and small plotting helpers for the paper's
quoted numbers."""

import csv
import math
import os
import re
import subprocess

import numpy as np

from .. import __version__, _repo_root, analysis

__all__ = ["fiber_version", "write_csv", "read_csv", "sub_step_variants", "default_range_rows",
           "combine_seeds", "paper_marker", "setup_matplotlib", "finish_figure", "fmt"]


def fiber_version():
    """lammps_fiber's version and, in a git checkout, the commit (+ 'dirty')."""
    v = f"FIBER {__version__}"
    try:
        root = _repo_root()
        c = subprocess.run(["git", "-C", root, "describe", "--always", "--dirty", "--abbrev=10"],
                           capture_output=True, text=True, timeout=10)
        if c.returncode == 0 and c.stdout.strip():
            v += f" (git {c.stdout.strip()})"
    except (OSError, subprocess.SubprocessError):
        pass
    return v


def fmt(v):
    """A CSV cell: floats with 6 significant digits, nan as 'nan'."""
    if isinstance(v, (bool, np.bool_)):
        return str(int(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return "nan" if not math.isfinite(v) else f"{float(v):.6g}"
    return str(v)


def write_csv(path, columns, rows, header_lines):
    """Write rows (dicts) with the given columns; header_lines become '# ...'."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as fh:
        for h in header_lines:
            for line in str(h).splitlines():
                fh.write(f"# {line}\n")
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            w.writerow([fmt(r.get(c, float("nan"))) for c in columns])
    os.replace(tmp, path)


def read_csv(path):
    """(header lines without '# ', rows as dicts of strings)."""
    head, body = [], []
    with open(path) as fh:
        for line in fh:
            (head if line.startswith("#") else body).append(line)
    rows = list(csv.DictReader(body))
    return [h[2:].rstrip("\n") for h in head], rows


def sub_step_variants(png_path, name):
    """The tables of study 'name' run with the other sub-step setting and
    lying beside png_path (OUT/name.csv, OUT/name_substep<E>.csv, not the one
    being drawn): [(label, rows)], rows as dicts of floats, for figures that
    show both; label columns stay text."""
    import glob
    out = os.path.dirname(os.path.abspath(png_path))
    own = os.path.splitext(os.path.basename(png_path))[0]
    found = []
    whole = os.path.join(out, f"{name}.csv")
    for path in ([whole] if os.path.exists(whole) else []) + sorted(glob.glob(os.path.join(out, f"{name}_substep*.csv"))):
        tag = os.path.splitext(os.path.basename(path))[0]
        if tag == own:
            continue
        head, rows = read_csv(path)
        # tables written before --substep existed have no such line: whole steps
        line = next((h for h in head if h.startswith("sub-steps: ")), "sub-steps: none")
        label = "whole steps" if "none" in line else line[len("sub-steps: "):].replace("fix fiber/inertialess ", "")
        dt = re.search(r"_dt([0-9.e+-]+)$", tag)    # another time step (--dt): say which
        if re.search(r"_euler(_|$)", tag):    # scheme euler (--scheme)
            label += ", scheme euler"
        reuse = re.search(r"_reuse([0-9.e+-]+)(_|$)", tag)    # --reuse-factor
        if reuse:
            label += f", reuse_factor {reuse.group(1)}"
        if dt:
            label += f", dt gdot {dt.group(1)}"
        found.append((label, _numbers(rows)))
    return found


def default_range_rows(png_path, study, opts):
    """For a figure of a run with friction out to the gap cutoff: the rows of
    the same study with the default friction range and the same sub-step
    options, from its table beside png_path (OUT/TAG.csv), as dicts of
    floats; [] for a default-range run or where that table is missing. A
    figure shows the sensitivity to the range with both, and takes the
    mu_s = 0 points (the same run with either range: no friction rows) from
    it."""
    import dataclasses
    if opts.friction == "loaded":
        return []
    path = os.path.join(os.path.dirname(os.path.abspath(png_path)),
                        study.tag(dataclasses.replace(opts, friction="loaded")) + ".csv")
    if not os.path.exists(path):
        return []
    return _numbers(read_csv(path)[1])


def _numbers(rows):
    """Rows read from a CSV as dicts of floats; label columns stay text."""
    return [{k: _number_or_text(v) for k, v in r.items()} for r in rows]


def _number_or_text(v):
    try:
        return float(v)
    except ValueError:
        return v    # a label column (e.g. fig8's system)


def combine_seeds(items, key, value):
    """Group (params, result) items by key(params) and combine the replicates
    of value(result) -> (mean, error). With several seeds the error is the
    paper's: the 95 % confidence half-width of the replicate means (Student
    t); with one seed, 1.96 times the blocking standard error of its time
    mean. Returns {key: (mean, err95, n_seeds)}."""
    groups = {}
    for params, res in items:
        groups.setdefault(key(params), []).append(value(res))
    out = {}
    for k, vals in groups.items():
        means = [m for m, _ in vals]
        if len(vals) > 1:
            m, h, n = analysis.replicate_mean(means)
        else:
            m, e = vals[0]
            m, h, n = m, 1.96 * e, 1
        out[k] = (m, h, n)
    return out


def setup_matplotlib():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def paper_marker(ax, x, y, label=None, **kw):
    """A number the paper quotes: a black star with a label."""
    style = dict(marker="*", ms=13, color="gold", mec="k", ls="none", zorder=5)
    style.update(kw)
    ax.plot(np.atleast_1d(x), np.atleast_1d(y), label=label, **style)


def finish_figure(fig, path, opts, rows, title, ax=None):
    """Title the figure with the strains of its rows (and '(quick)'), save it
    to path and close it; ax: title that axes instead of the whole figure."""
    import matplotlib.pyplot as plt
    strains = ", ".join(f"{s:g}" for s in sorted({r["strain"] for r in rows}, reverse=True))
    text = rf"{title}; strain {strains}{' (quick)' if opts.quick else ''}"
    if ax is not None:
        ax.set_title(text, fontsize=9)
    else:
        fig.suptitle(text, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
