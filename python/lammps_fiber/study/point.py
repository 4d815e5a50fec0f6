# SPDX-License-Identifier: GPL-2.0-only
"""One point of a study: a scene run for a given strain, in its own
directory, in parts that checkpoint with write_restart.

    python3 -m lammps_fiber.study.point DIR       (the worker the driver starts)

DIR/spec.json describes the point (Point.to_dict()). The worker builds
DIR/data.fibers if it is missing, and runs part k (k = the number of parts
started before) from the newest checkpoint DIR/restart.<step>.lmp if there is
one, else from the data file,
through the LAMMPS Python module (lammps_fiber.lammps) or, if the spec names
one, the lmp_fiber executable. A part runs "run N upto" to every checkpoint,
writing the restart file each time to restart.tmp and renaming it to
restart.<step>.lmp (a rename is atomic: an interruption never leaves a
half-written checkpoint; the newest one is used). When the last step is
reached it writes DIR/done.json.

Outputs of part k: in.part<k>, log.part<k>, series.part<k>.dat (fix
ave/time, scene.SERIES_COLUMNS), com.part<k>.dat (fiber centres, if
sampled), snap.part<k>.dump (the segments at every checkpoint, if the scene
asks for snapshots). An interrupted part leaves samples past its last checkpoint; the
next part repeats those steps, and timeseries.merge_parts() keeps the
repeated ones (and, at the restart step itself, the sample of the step that
wrote the restart).
"""

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field

from .scene import scene_from_dict

__all__ = ["Point", "PointError", "run_point", "part_files", "last_step", "main"]


class PointError(RuntimeError):
    """A point could not be run; the message says why."""


@dataclass
class Point:
    """name: unique in the study (directory name); scene: a scene object;
    strain: total strain; dt: time step (strain per step); sample: strain
    between samples of the series; com: strain between samples of the fiber
    centres (0: none); checkpoint: strain between restart files; params:
    the point's values for the CSV rows (what the study varies)."""
    name: str
    scene: object
    strain: float
    dt: float
    sample: float = 0.1
    com: float = 0.0
    checkpoint: float = 50.0
    params: dict = field(default_factory=dict)
    exe: str = None

    def steps(self, strain):
        return int(round(strain / self.dt))

    @property
    def nsteps(self):
        # a whole number of samples
        k = self.sample_every
        return max(k, int(round(self.strain / self.dt / k)) * k)

    @property
    def sample_every(self):
        return max(1, self.steps(self.sample))

    @property
    def com_every(self):
        return max(1, self.steps(self.com)) if self.com > 0 else 0

    @property
    def checkpoint_every(self):
        k = self.sample_every
        return max(k, int(round(self.checkpoint / self.dt / k)) * k)

    def to_dict(self):
        return {"name": self.name, "scene": self.scene.to_dict(), "strain": self.strain,
                "dt": self.dt, "sample": self.sample, "com": self.com,
                "checkpoint": self.checkpoint, "params": self.params, "exe": self.exe}

    @classmethod
    def from_dict(cls, d):
        d = dict(d)
        d["scene"] = scene_from_dict(d["scene"])
        return cls(**d)

    def same_run(self, other):
        """Whether other describes the same run (the executable may differ)."""
        a, b = self.to_dict(), other.to_dict()
        a.pop("exe")
        b.pop("exe")
        return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def part_files(d, stem):
    """The existing files <stem>.part<k>.dat of a point directory, by k."""
    out = []
    k = 0
    while os.path.exists(os.path.join(d, f"{stem}.part{k}.dat")):
        out.append(os.path.join(d, f"{stem}.part{k}.dat"))
        k += 1
    return out


def last_step(path):
    """Step of the last complete sample line of a series file (None if none)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            size = fh.tell()
            fh.seek(max(0, size - 4096))
            tail = fh.read().decode(errors="replace")
    except OSError:
        return None
    for line in reversed(tail.splitlines()[:-1] if not tail.endswith("\n") else tail.splitlines()):
        s = line.strip()
        if s and not s.startswith("#"):
            try:
                return int(float(s.split()[0]))
            except ValueError:
                return None
    return None


def _restart_step(d):
    """Step of the newest checkpoint restart.<step>.lmp in d (None if none)."""
    steps = []
    for f in os.listdir(d):
        if f.startswith("restart.") and f.endswith(".lmp"):
            try:
                steps.append(int(f[len("restart."):-len(".lmp")]))
            except ValueError:
                pass
    return max(steps) if steps else None


def _input(point, part, start):
    """The input of one part: set-up, then "run N upto" to each checkpoint,
    each followed by write_restart to a temporary name and a rename to
    restart.<step>.lmp (atomic), then removal of the previous one."""
    restart = f"restart.{start}.lmp" if start > 0 else None
    snap = {"snap_every": point.checkpoint_every} if getattr(point.scene, "snapshots", False) else {}
    text = point.scene.commands(part, restart, point.dt, point.sample_every, point.com_every, **snap)
    lines = [text.rstrip("\n")]
    ck = point.checkpoint_every
    prev = start if start > 0 else None
    target = (start // ck + 1) * ck
    while True:
        t = min(target, point.nsteps)
        lines += [f"run             {t} upto",
                  "write_restart   restart.tmp",
                  f"shell           mv restart.tmp restart.{t}.lmp"]
        if prev is not None:
            lines.append(f"shell           rm restart.{prev}.lmp")
        prev = t
        if t >= point.nsteps:
            break
        target += ck
    return "\n".join(lines) + "\n"


def run_point(d):
    """Run (or continue) the point in directory d; returns the wall time of
    this call. Raises PointError if LAMMPS fails or stops short."""
    with open(os.path.join(d, "spec.json")) as fh:
        point = Point.from_dict(json.load(fh))
    if os.path.exists(os.path.join(d, "done.json")):
        return 0.0
    here = os.getcwd()
    os.chdir(d)
    try:
        t0 = time.time()
        if not os.path.exists("data.fibers"):
            info = point.scene.build("data.fibers.tmp")
            os.replace("data.fibers.tmp", "data.fibers")
            with open("build.json", "w") as fh:
                json.dump(info, fh)
        start = _restart_step(".") or 0
        part = len(part_files(".", "series"))
        if start >= point.nsteps:
            part = max(part - 1, 0)
        else:
            with open(f"in.part{part}", "w") as fh:
                fh.write(_input(point, part, start))
            with open("parts.json", "a") as fh:
                fh.write(json.dumps({"part": part, "start": start}) + "\n")
            _run_lammps(point, f"in.part{part}", f"log.part{part}")
        end = _restart_step(".")
        if end != point.nsteps:
            raise PointError(f"{d}: LAMMPS stopped at step {end}, not {point.nsteps} "
                             f"(see {os.path.join(d, f'log.part{part}')})")
        wall = time.time() - t0
        from .report import fiber_version
        with open("done.json", "w") as fh:
            json.dump({"steps": point.nsteps, "strain": point.nsteps * point.dt,
                       "wall_last_part": wall, "parts": part + 1, "version": fiber_version()}, fh)
        return wall
    finally:
        os.chdir(here)


def _run_lammps(point, infile, log):
    if point.exe:
        if not os.path.isfile(point.exe):
            raise PointError(f"lmp_fiber executable {point.exe} not found")
        r = subprocess.run([point.exe, "-in", infile, "-log", log, "-screen", "none"])
        if r.returncode != 0:
            raise PointError(f"{point.exe} -in {infile} exited with status {r.returncode} "
                             f"(see {log})")
        return
    import lammps_fiber
    L = lammps_fiber.lammps(cmdargs=["-log", log, "-screen", "none"])
    try:
        L.file(infile)
    finally:
        L.close()


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python3 -m lammps_fiber.study.point DIR", file=sys.stderr)
        return 2
    try:
        run_point(argv[0])
    except PointError as exc:
        print(f"lammps_fiber.study.point: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
