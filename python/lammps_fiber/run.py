# SPDX-License-Identifier: GPL-2.0-only
"""Run a LAMMPS input with the FIBER styles, through the Python module or the
lmp_fiber executable, with index variables given as -var (used by the
examples)."""
import os
import subprocess
import sys

from . import _repo_root, installed_dir, lammps


def default_exe():
    """lmp_fiber of $FIBER_BUILD_DIR, else of the installed FIBER, else of <repo>/build."""
    bdir = os.environ.get("FIBER_BUILD_DIR") or installed_dir("bin") or os.path.join(_repo_root(), "build")
    return os.path.join(bdir, "lmp_fiber")


def run_input(input_file, variables, log, exe=None, timeout=3600):
    """Run input_file with -var NAME VALUE for each item of variables and the
    given log file, screen off. exe None: in-process via lammps_fiber.lammps();
    "auto": default_exe(); else the path of an lmp_fiber executable."""
    args = ["-log", log, "-screen", "none"]
    for k, v in variables.items():
        args += ["-var", k, str(v)]
    if exe:
        path = default_exe() if exe == "auto" else exe
        if not os.path.isfile(path):
            sys.exit(f"run.py: {path} not found; build it (cmake --build {_repo_root()}/build) or "
                     f"give --exe PATH")
        subprocess.run([path, "-in", input_file] + args, check=True, timeout=timeout)
    else:
        L = lammps(cmdargs=args)
        L.file(input_file)
        L.close()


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
