# SPDX-License-Identifier: GPL-2.0-only
"""Shared helpers for the script tests: run lmp_fiber, write data files."""
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

BUILD = os.environ.get("FIBER_BUILD_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build"))
LMP = os.path.join(BUILD, "lmp_fiber")
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe"]


def run_lmp(script, workdir, nprocs=1, env=None, timeout=300):
    """Run lmp_fiber on the input text; returns (returncode, stdout+stderr)."""
    path = os.path.join(workdir, "in.test")
    with open(path, "w") as f:
        f.write(script)
    cmd = [LMP, "-in", path, "-log", "none", "-nocite"]
    if nprocs > 1:
        cmd = MPIRUN + ["-np", str(nprocs)] + cmd
    full_env = dict(os.environ, OMP_NUM_THREADS="1")
    if env:
        full_env.update(env)
    try:
        p = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout,
                           env=full_env, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired as e:
        return None, (e.stdout or "") if isinstance(e.stdout, str) else ""
    return p.returncode, p.stdout + p.stderr


def quat_from_axis(p):
    n = math.sqrt(sum(c * c for c in p))
    px, py, pz = (c / n for c in p)
    c = math.sqrt(0.5 * (1.0 + pz))
    if c < 1e-12:
        return (0.0, 1.0, 0.0, 0.0)
    return (c, -py / (2 * c), px / (2 * c), 0.0)


def write_rods(path, n, box, radius, halflen, seed):
    """n one-segment fibers at random positions and orientations."""
    rng = random.Random(seed)
    with open(path, "w") as f:
        f.write("FIBER test rods\n\n%d atoms\n1 atom types\n\n" % n)
        f.write("0 %g xlo xhi\n0 %g ylo yhi\n0 %g zlo zhi\n0 0 0 xy xz yz\n\nAtoms # fiberseg\n\n" % (box, box, box))
        for k in range(n):
            q = quat_from_axis([rng.gauss(0, 1) for _ in range(3)])
            x = [rng.uniform(0, box) for _ in range(3)]
            f.write("%d %d 1 %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n"
                    % ((k + 1, k + 1, radius, halflen) + tuple(q) + tuple(x)))


def read_dump(path):
    """The last snapshot of a dump custom file with the atom ID first: {id: [the other columns]}."""
    rows = {}
    with open(path) as f:
        lines = f.read().split("ITEM: TIMESTEP")[-1].splitlines()
    start = [i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    for l in lines[start + 1:]:
        v = l.split()
        rows[int(v[0])] = [float(c) for c in v[1:]]
    return rows


class Results:
    def __init__(self):
        self.passed = 0
        self.failed = 0
        self.scratch = []

    def workdir(self, prefix):
        """A scratch directory, removed by finish() when every check passed (kept for a look otherwise)."""
        d = tempfile.mkdtemp(prefix=prefix)
        self.scratch.append(d)
        return d

    def check(self, ok, name, detail=""):
        if ok:
            self.passed += 1
            print("PASS %s" % name)
        else:
            self.failed += 1
            print("FAIL %s %s" % (name, detail))

    def finish(self):
        print("%d passed, %d failed" % (self.passed, self.failed))
        for d in self.scratch:
            if self.failed:
                print("kept for inspection: %s" % d)
            else:
                shutil.rmtree(d, ignore_errors=True)
        sys.exit(1 if self.failed else 0)
