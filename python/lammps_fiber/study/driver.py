# SPDX-License-Identifier: GPL-2.0-only
"""Run a study: prepare the point directories, run up to --jobs points at once
as worker subprocesses (python3 -m lammps_fiber.study.point DIR; a LAMMPS
error ends only its worker), show progress, then reduce, write the CSV
files and the figure, and evaluate the study's checks.

Layout of the output directory OUT:
  OUT/TAG.csv, OUT/TAG.png             the study's table and figure (TAG = FIG,
                                       FIG_friction_gap, FIG_substep<E>, ...)
  OUT/TAG_<suffix>.csv                 further tables (g(r) curves, ...)
  OUT/TAG_points.json                  the steady-state values of every finished
                                       suspension point (study.kept): a point
                                       with no directory is taken from it, so
                                       a study grows over runs on other machines
  OUT/TAG/<point>/                     one directory per point (spec.json,
                                       data file, inputs, logs, samples,
                                       the newest checkpoint restart.<step>.lmp)
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field

from .. import _repo_root
from .point import Point, last_step, part_files
from .report import fiber_version, write_csv
from .kept import KeptPoint, entry_of, kept_path, load_kept, write_kept
from .results import load_point
from .base import CONTACTS, ERRORS
from .rows import FLOC_NOTE, point_values

__all__ = ["StudyError", "Outcome", "run_study", "Progress", "default_out"]


class StudyError(RuntimeError):
    """The study cannot run as asked; the message says why and what to do."""


@dataclass
class Outcome:
    tag: str
    csv: list = field(default_factory=list)
    png: str = None
    checks: list = field(default_factory=list)
    failed: list = field(default_factory=list)
    results: dict = field(default_factory=dict)

    @property
    def ok(self):
        return not self.failed and all(ok for ok, _ in self.checks)


def default_out(opts):
    """<repo>/studies/results (…/quick with --quick)."""
    base = os.path.join(_repo_root(), "studies", "results")
    return os.path.join(base, "quick") if opts.quick else base


class Progress:
    """One status line, rewritten in place on a terminal; silent otherwise.
    Lines passed to line() are printed in both cases."""

    def __init__(self, stream=None, live=None):
        self.stream = stream or sys.stdout
        self.live = self.stream.isatty() if live is None else live
        self._width = 0

    def status(self, text):
        if not self.live:
            return
        cols = shutil.get_terminal_size((100, 20)).columns - 1
        text = text[:cols]
        self.stream.write("\r" + text + " " * max(0, self._width - len(text)))
        self.stream.flush()
        self._width = len(text)

    def line(self, text):
        if self.live and self._width:
            self.stream.write("\r" + " " * self._width + "\r")
            self._width = 0
        self.stream.write(text + "\n")
        self.stream.flush()


def _hms(sec):
    sec = int(round(sec))
    if sec < 60:
        return f"{sec} s"
    if sec < 3600:
        return f"{sec // 60} min {sec % 60:02d} s"
    return f"{sec // 3600} h {(sec % 3600) // 60:02d} min"


def _progress_step(d):
    files = part_files(d, "series")
    if not files:
        return 0
    s = last_step(files[-1])
    return s or 0


def _prepare(points, base, opts):
    """Point directories: new ones get spec.json; existing ones are continued
    (--resume, same run), replaced (--overwrite) or refused."""
    os.makedirs(base, exist_ok=True)
    busy = []
    for p in points:
        d = os.path.join(base, p.name)
        spec = os.path.join(d, "spec.json")
        if os.path.exists(spec):
            with open(spec) as fh:
                old = Point.from_dict(json.load(fh))
            if opts.overwrite:
                shutil.rmtree(d)
            elif opts.resume:
                if not old.same_run(p):
                    raise StudyError(f"{d} holds a different run ({old.scene.describe()}, strain "
                                     f"{old.strain:g}, dt {old.dt:g}) than the one asked for; give "
                                     f"another --out, or --overwrite to discard it")
                with open(spec, "w") as fh:      # the executable may change on resume
                    json.dump(p.to_dict(), fh, indent=1)
                continue
            else:
                busy.append(d)
                continue
        os.makedirs(d, exist_ok=True)
        with open(spec, "w") as fh:
            json.dump(p.to_dict(), fh, indent=1)
    if busy:
        raise StudyError(f"{len(busy)} point(s) of this study exist already in {base} (e.g. "
                         f"{busy[0]}); give --resume to continue them, --overwrite to start again, "
                         f"or another --out")


def _kept_points(points, kept, base, avg_from):
    """name -> KeptPoint for the points that have no directory in base and a
    kept entry of the same run, averaged over the same window."""
    out = {}
    for p in points:
        e = kept.get(p.name)
        if e is None or os.path.exists(os.path.join(base, p.name)):
            continue
        if not Point.from_dict(e["spec"]).same_run(p):
            continue
        if abs(e.get("avg_from", avg_from) - avg_from) > 1e-12:
            raise StudyError(f"{p.name} is kept averaged over strain >= {e['avg_from']:g} x its strain, not "
                             f"{avg_from:g} x; its samples are gone (no directory in {base}), so it "
                             f"cannot be averaged again: give --window-from {e['avg_from']:g}")
        out[p.name] = KeptPoint(e)
    return out


def _keep(results, kept, base, out, tag, opts):
    """Write OUT/TAG_points.json: the kept entries read, those of the
    suspension points loaded from their directories in their place (a
    point's newest run wins)."""
    fresh = {}
    for name, res in results.items():
        if isinstance(res, KeptPoint) or res.point.scene.kind != "suspension":
            continue
        run_by = None
        try:
            with open(os.path.join(base, name, "done.json")) as fh:
                run_by = json.load(fh).get("version")
        except (OSError, ValueError):
            pass
        fresh[name] = dict(entry_of(res, point_values(res), run_by, fiber_version()), avg_from=opts.avg_from)
    if fresh:
        write_kept(kept_path(out, tag), tag, {**kept, **fresh})


def _worker_env():
    env = dict(os.environ)
    pydir = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    env["PYTHONPATH"] = pydir + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def lowered_priority(nice):
    """A preexec_fn for the workers: run the worker and all it starts at
    niceness `nice` (or the driver's, if that is higher). Each worker runs in a session of its own (so
    that an interrupt ends its whole process group), and with Linux's
    autogroup scheduling the CPU is shared between sessions first, so the
    nice value of a process alone does not yield to other sessions: the
    worker's autogroup gets the same niceness (where the kernel has one)."""
    def lower():
        os.nice(max(0, nice - os.nice(0)))
        try:
            with open("/proc/self/autogroup", "w") as fh:
                fh.write(str(min(19, nice)))
        except OSError:
            pass                  # no autogroup scheduling: the process's nice value is enough
    return lower


def _run_points(points, base, opts, progress, tag):
    """Run every unfinished point, at most opts.jobs at once. Returns the
    names of the points that failed (with the reason)."""
    todo = [p for p in points if not os.path.exists(os.path.join(base, p.name, "done.json"))]
    n_all, n_done = len(points), len(points) - len(todo)
    if n_done:
        progress.line(f"{tag}: {n_done} of {n_all} points finished before, {len(todo)} to run")
    env = _worker_env()
    running = {}          # name -> (Popen, point, t_start, step_start, log file)
    failed = []
    t0 = time.time()
    advanced = 0.0        # strain run in this session, finished points
    total = sum((p.nsteps - _progress_step(os.path.join(base, p.name))) * p.dt for p in todo)
    pending = list(todo)
    try:
        while pending or running:
            while pending and len(running) < max(1, opts.jobs):
                p = pending.pop(0)
                d = os.path.join(base, p.name)
                out = open(os.path.join(d, "worker.log"), "a")
                proc = subprocess.Popen([sys.executable, "-m", "lammps_fiber.study.point", d],
                                        stdout=out, stderr=subprocess.STDOUT, env=env,
                                        start_new_session=True,
                                        preexec_fn=lowered_priority(opts.nice) if opts.nice else None)
                running[p.name] = (proc, p, time.time(), _progress_step(d), out)
            time.sleep(0.5)
            for name in list(running):
                proc, p, ts, s0, out = running[name]
                if proc.poll() is None:
                    continue
                out.close()
                del running[name]
                d = os.path.join(base, name)
                n_done += 1
                advanced += (p.nsteps - s0) * p.dt
                if proc.returncode == 0 and os.path.exists(os.path.join(d, "done.json")):
                    w = time.time() - ts
                    progress.line(f"  [{n_done}/{n_all}] {name}: strain {p.nsteps * p.dt:g} "
                                  f"({(p.nsteps - s0) * p.dt:g} now) in {_hms(w)}")
                else:
                    with open(os.path.join(d, "worker.log"), errors="replace") as fh:
                        tail = fh.read()[-600:].strip()
                    failed.append((name, f"exit status {proc.returncode}: {tail}"))
                    progress.line(f"  [{n_done}/{n_all}] {name}: FAILED (exit status "
                                  f"{proc.returncode}; see {os.path.join(d, 'worker.log')})")
            now = time.time()
            run_strain = 0.0
            parts = []
            for name, (proc, p, ts, s0, out) in running.items():
                s = _progress_step(os.path.join(base, name))
                run_strain += max(0, s - s0) * p.dt
                parts.append(f"{name} {s * p.dt:.4g}/{p.nsteps * p.dt:g}")
            done_strain = advanced + run_strain
            rate = done_strain / (now - t0) if now > t0 else 0.0
            eta = _hms((total - done_strain) / rate) if rate > 0 else "?"
            progress.status(f"{tag}: {n_done}/{n_all} done; {'; '.join(parts)}; "
                            f"{rate:.3g} strain/s; ETA {eta}")
    except KeyboardInterrupt:
        for proc, *_ in running.values():
            try:
                os.killpg(proc.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        progress.line(f"{tag}: interrupted; continue with the same command and --resume "
                      f"(each point restarts from its last checkpoint)")
        raise
    return failed


def only_order(points, only):
    """The points selected by --only, in the order the user gave them (so a
    queue can put its cheap points first); the points one entry selects (a
    prefix) keep the study's order among themselves."""
    def first(p):
        return next((i for i, o in enumerate(only) if p.name == o or p.name.startswith(o)), None)
    chosen = [(first(p), k, p) for k, p in enumerate(points)]
    return [p for i, _, p in sorted(c for c in chosen if c[0] is not None)]


def run_study(study, opts, progress=None):
    """Run the study with the given Options. Returns an Outcome; raises
    StudyError for a request that cannot be carried out."""
    progress = progress or Progress()
    out = os.path.abspath(opts.out or default_out(opts))
    tag = study.tag(opts)
    if opts.friction != "loaded" and not study.uses_friction_range:
        raise StudyError(f"{study.name} has no friction-range variant (only fig4 and fig6 do)")
    points = study.points(opts)
    run_order = points
    if opts.only:
        run_order = only_order(points, opts.only)
        if not run_order:
            raise StudyError(f"--only {' '.join(opts.only)} selects no point of {study.name}")
        chosen = {p.name for p in run_order}
        points = [p for p in points if p.name in chosen]    # the study's order, for the tables
    names = [p.name for p in points]
    if len(set(names)) != len(names):
        raise StudyError(f"{study.name}: point names are not unique")
    for p in points:    # MSER-5 (timeseries.steady_state) needs 4 batches of 5 samples after the start
        samples = int(p.nsteps * p.dt / p.sample + 1e-9) if p.scene.kind == "suspension" else None
        if samples is not None and samples < 20:
            raise StudyError(f"strain {p.nsteps * p.dt:g} gives {samples} samples of {p.name} (one every "
                             f"{p.sample:g} strain); the steady-state detection needs at least 20: give "
                             f"--strain {20 * p.sample:g} or more")
    base = os.path.join(out, tag)
    kept = {} if opts.overwrite else load_kept(kept_path(out, tag))
    from_kept = _kept_points(points, kept, base, opts.avg_from)
    _prepare([p for p in points if p.name not in from_kept], base, opts)
    strains = sorted({p.nsteps * p.dt for p in points})
    progress.line(f"{tag}: {study.title}; {len(points)} points, strain "
                  f"{', '.join(f'{s:g}' for s in strains)} each, dt gdot {points[0].dt:g}; "
                  f"output {out}")
    if from_kept:
        progress.line(f"{tag}: {len(from_kept)} of them finished in an earlier run and are taken from "
                      f"{os.path.basename(kept_path(out, tag))} (no directory in {base})")
    failed = _run_points([p for p in run_order if p.name not in from_kept], base, opts, progress, tag)
    outcome = Outcome(tag, failed=failed)
    bad = {n for n, _ in failed}
    results = {}
    for p in points:
        if p.name in from_kept:
            results[p.name] = from_kept[p.name]
        elif p.name not in bad:
            results[p.name] = load_point(os.path.join(base, p.name), opts.avg_from)
    outcome.results = results
    if not results:
        return outcome
    _keep(results, kept, base, out, tag, opts)
    tables = study.reduce(opts, [p for p in points if p.name in results], results)
    cost = [r.wall_per_strain for r in results.values()]
    head = [f"{fiber_version()}: python3 -m lammps_fiber.study {study.name}"
            + (f" ({' '.join(opts.argv)})" if opts.argv else ""),
            f"{study.name}: {study.title}"]
    head += [f"paper: {s}" for s in study.paper]
    head += [f"strain per point {', '.join(f'{s:g}' for s in strains)}"
             f"{' (--quick: reduced strain and set, one seed)' if opts.quick else ''}; "
             f"dt gdot {points[0].dt:g}; samples every {points[0].sample:g} strain",
             f"averages over strain >= max({opts.avg_from:.3g} x strain, MSER start of eta_sp)"
             f"; steady = 1 where MSER finds steady state before the window",
             f"friction range: {opts.friction} ({'a h < 5, h < b/4: pair_style fiber/friction default' if opts.friction == 'loaded' else 'friction out to the gap cutoff h_c = b: friction_cutoff b'})",
             f"sub-steps: {f'fix fiber/inertialess substep {opts.substep:g}' if opts.substep else 'none (whole steps)'}"
             f"{f' drift {opts.drift:g} (jointed fibers)' if opts.drift else ''}",
             f"time integration: fix fiber/inertialess scheme {opts.scheme or 'heun'}",
             f"kept factorisations: fix fiber/inertialess reuse_factor {opts.reuse_factor:g}"
             if opts.reuse_factor is not None else "kept factorisations: fix fiber/inertialess reuse_factor 1e-12 (its default)",
             CONTACTS, ERRORS,
             f"LAMMPS loop time per strain unit: {min(cost):.3g} - {max(cost):.3g} s "
             f"(this machine)"]
    if from_kept:
        builds = sorted({r.run_by or "not recorded" for r in from_kept.values()})
        head.append(f"{len(from_kept)} of the {len(results)} points from {os.path.basename(kept_path(out, tag))} "
                    f"(finished in earlier runs; run by: {'; '.join(builds)})")
    for t in tables:
        path = os.path.join(out, f"{tag}{('_' + t.suffix) if t.suffix else ''}.csv")
        notes = [FLOC_NOTE] if "floc" in t.columns else []
        write_csv(path, t.columns, t.rows, head + notes + t.header)
        outcome.csv.append(path)
    if opts.plot:
        png = os.path.join(out, f"{tag}.png")
        study.plot(opts, tables, results, png)
        outcome.png = png
    outcome.checks = study.checks(opts, tables, results)
    return outcome
