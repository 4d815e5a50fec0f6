# SPDX-License-Identifier: GPL-2.0-only
"""Shared frame of the plain-script Python tests: paths, the registry of test
functions, check(), subprocesses with a timeout, and main() printing
'N passed, M failed' (exit code 0 only if all passed)."""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
BUILD = os.path.abspath(os.environ.get("FIBER_BUILD_DIR", os.path.join(REPO, "build")))
if "FIBER_BUILD_DIR" not in os.environ:
    os.environ["FIBER_BUILD_DIR"] = BUILD
try:
    import lammps_fiber    # noqa: F401
except ImportError:
    sys.path.insert(0, os.path.join(REPO, "python"))

PASSED, FAILED, TESTS = [], [], []
TMP = tempfile.mkdtemp(prefix="fiber_pytest_")
PY = sys.executable
SUB_ENV = dict(os.environ, PYTHONPATH=os.pathsep.join(
    [os.path.join(REPO, "python")] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))


def check(name, cond, detail=""):
    (PASSED if cond else FAILED).append(name)
    print(f"[{'PASS' if cond else 'FAIL'}] {name}" + (f": {detail}" if detail else ""))
    return cond


def test(fn):
    """Register a test function (run by main() in definition order)."""
    TESTS.append(fn)
    return fn


def run_sub(args, timeout=60, env=None):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout,
                          env=env or SUB_ENV, cwd=TMP)


def main():
    for fn in TESTS:
        print(f"--- {fn.__name__}")
        t0 = time.perf_counter()
        try:
            fn()
        except Exception as exc:    # noqa: BLE001  (an exception fails that test)
            check(fn.__name__, False, f"raised {type(exc).__name__}: {exc}")
            traceback.print_exc()
        print(f"    ({time.perf_counter() - t0:.1f} s)")
    if FAILED:
        print(f"\nfailed: {'; '.join(FAILED)}\n(files kept in {TMP})")
    else:
        shutil.rmtree(TMP, ignore_errors=True)
    print(f"\n{len(PASSED)} passed, {len(FAILED)} failed")
    return 0 if not FAILED else 1
