# SPDX-License-Identifier: GPL-2.0-only
"""Run a LAMMPS input with the FIBER styles, through the Python module or the
lmp_fiber executable, with index variables given as -var (used by the
examples and studies), and show the progress of long runs: strain done and
the estimated time to the end, on one refreshed line of stderr.

Progress is shown when stderr is a terminal and CI is not set; the
environment variable FIBER_PROGRESS=0 turns it off, FIBER_PROGRESS=1 on
(then also into a file or pipe, one line per update)."""
import ctypes
import os
import re
import subprocess
import sys
import threading
import time

from . import _repo_root, installed_dir, lammps


def default_exe():
    """lmp_fiber of $FIBER_BUILD_DIR, else of the installed FIBER, else of <repo>/build."""
    bdir = os.environ.get("FIBER_BUILD_DIR") or installed_dir("bin") or os.path.join(_repo_root(), "build")
    return os.path.join(bdir, "lmp_fiber")


class Progress:
    """Progress of a run of 'steps' time steps of 'strain_per_step' strain
    units each (dt times the shear rate): show(step) prints the strain done and
    the ETA. enabled is False when progress is not wanted (see the module)."""

    def __init__(self, steps, strain_per_step, label="run", stream=None, every=1.0):
        self.steps, self.dstrain, self.label = max(int(steps), 1), float(strain_per_step), label
        self.stream = stream or sys.stderr
        self.every = every            # seconds between updates
        self.enabled = self.wanted(self.stream)
        self.t0 = time.monotonic()
        self.last_text = ""

    @staticmethod
    def wanted(stream):
        flag = os.environ.get("FIBER_PROGRESS", "")
        if flag in ("0", "1"):
            return flag == "1"
        return bool(getattr(stream, "isatty", lambda: False)()) and not os.environ.get("CI")

    def text(self, step, now=None):
        now = time.monotonic() if now is None else now
        done = min(max(step, 0), self.steps)
        rate = done / (now - self.t0) if now > self.t0 and done > 0 else 0.0
        eta = f"{_clock((self.steps - done) / rate)}" if rate > 0 else "?"
        return (f"{self.label}: strain {done * self.dstrain:.4g} of {self.steps * self.dstrain:.4g} "
                f"({100.0 * done / self.steps:.0f} %), ETA {eta}")

    def show(self, step):
        if not self.enabled:
            return
        self.last_text = self.text(step)
        tty = getattr(self.stream, "isatty", lambda: False)()
        self.stream.write(("\r" + self.last_text + "\033[K") if tty else self.last_text + "\n")
        self.stream.flush()

    def done(self):
        if self.enabled and self.last_text and getattr(self.stream, "isatty", lambda: False)():
            self.stream.write("\n")
            self.stream.flush()


def _clock(seconds):
    seconds = int(round(seconds))
    h, m, s = seconds // 3600, seconds // 60 % 60, seconds % 60
    return f"{h}h{m:02d}m" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


_THERMO_STEP = re.compile(r"^\s*(\d+)\s")


def last_thermo_step(log):
    """Step of the last thermo line in a LAMMPS log file (None if none yet)."""
    try:
        with open(log, errors="replace") as fh:
            lines = fh.readlines()[-200:]
    except OSError:
        return None
    step, in_thermo = None, False
    for line in lines:
        if line.lstrip().startswith("Step"):
            in_thermo = True
        elif in_thermo and _THERMO_STEP.match(line):
            step = int(_THERMO_STEP.match(line).group(1))
        elif line.startswith("Loop time"):
            in_thermo = False
    return step


def _watch(progress, current_step, stop):
    while not stop.wait(progress.every):
        step = current_step()
        if step is not None:
            progress.show(step)


def run_input(input_file, variables, log, exe=None, timeout=3600, progress=None):
    """Run input_file with -var NAME VALUE for each item of variables and the
    given log file, screen off. exe None: in-process via lammps_fiber.lammps();
    "auto": default_exe(); else the path of an lmp_fiber executable.
    progress: a Progress, updated every second from the time step of the run
    (in-process) or from the thermo lines of the log (executable)."""
    args = ["-log", log, "-screen", "none"]
    for k, v in variables.items():
        args += ["-var", k, str(v)]
    stop = threading.Event()
    watcher = None
    step_of = None    # the run's current step, for the watcher and the final show

    def watch(current_step):
        nonlocal watcher, step_of
        step_of = current_step
        if progress is not None and progress.enabled:
            watcher = threading.Thread(target=_watch, args=(progress, current_step, stop), daemon=True)
            watcher.start()

    def finish():
        # the step the run ended at, shown once more: a run shorter than one
        # update still reports its strain
        if watcher is not None:
            stop.set()
            watcher.join()
            step = step_of()
            if step is not None:
                progress.show(step)

    try:
        if exe:
            path = default_exe() if exe == "auto" else exe
            if not os.path.isfile(path):
                sys.exit(f"run.py: {path} not found; build it (cmake --build {_repo_root()}/build) or "
                         f"give --exe PATH")
            watch(lambda: last_thermo_step(log))
            subprocess.run([path, "-in", input_file] + args, check=True, timeout=timeout)
            finish()
        else:
            L = lammps(cmdargs=args)
            # the step counter itself, read while L.file runs (ctypes releases the GIL)
            L.lib.lammps_extract_global.restype = ctypes.c_void_p
            ptr = L.lib.lammps_extract_global(L.lmp, b"ntimestep")
            counter = ctypes.c_int64.from_address(ptr) if ptr else None
            watch(lambda: counter.value if counter is not None else None)
            L.file(input_file)
            finish()    # before close frees the counter
            L.close()
    finally:
        stop.set()
        if watcher is not None:
            watcher.join()
            progress.done()


def strain_progress(strain, dt, gdot=1.0, label="run"):
    """The Progress of a run over 'strain' strain units at time step dt and shear rate gdot."""
    return Progress(round(strain / (dt * gdot)), dt * gdot, label=label)


def add_exe_option(parser):
    """The --exe option every example takes."""
    parser.add_argument("--exe", nargs="?", const="auto", default=None,
                        help="run the lmp_fiber executable (default path: $FIBER_BUILD_DIR or "
                             "<repo>/build) instead of the Python module")


def require(parser, args, positive=(), counts=()):
    """Refuse example options out of range: each of 'positive' must be > 0,
    each of 'counts' >= 1 (parser.error names the option and its value)."""
    for name in positive:
        if not getattr(args, name) > 0:
            parser.error(f"--{name} = {getattr(args, name)} must be > 0")
    for name in counts:
        if getattr(args, name) < 1:
            parser.error(f"--{name} = {getattr(args, name)} must be >= 1")
