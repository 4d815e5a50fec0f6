#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""cmake --install into a fresh prefix P, then use FIBER only from there:
P/bin/lmp_fiber runs without any library path set and lists the FIBER styles
(-h), finds the installed potentials by name; /usr/bin/python3 with
PYTHONPATH=P/lib/python3.X/dist-packages imports lammps_fiber, which loads
P/lib/libfiber.so; a tiny CMake project builds against find_package(FIBER).
The other route, src/FIBER copied into a LAMMPS source tree: its Install.sh
copies every source but the plugin's registration into src/, each of which
then compiles against the LAMMPS headers alone (-fsyntax-only), and
'Install.sh 0' removes them again. Prints 'N passed, M failed'."""
import concurrent.futures
import glob
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fibertest import BUILD, Results  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CONSUMER = os.path.join(HERE, "..", "install")
PACKAGE = os.path.join(HERE, "..", "..", "src", "FIBER")
# the environment of a user: none of the build's variables
CLEAN = {k: v for k, v in os.environ.items()
         if k not in ("FIBER_BUILD_DIR", "FIBER_LIBRARY", "PYTHONPATH", "LD_LIBRARY_PATH", "LAMMPS_POTENTIALS")}
CLEAN["OMP_NUM_THREADS"] = "1"


def run(cmd, cwd, env=CLEAN, timeout=300):
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout,
                       stdin=subprocess.DEVNULL)
    return p.returncode, p.stdout + p.stderr


def lammps_source_dir():
    """src/ of the LAMMPS source the build used (FIBER_LAMMPS_SOURCE_CACHE)"""
    with open(os.path.join(BUILD, "CMakeCache.txt")) as f:
        cache = dict(ln.split("=", 1) for ln in f.read().splitlines() if "=" in ln and not ln.startswith(("#", "//")))
    found = glob.glob(os.path.join(cache.get("FIBER_LAMMPS_SOURCE_CACHE:PATH", "/none"), "lammps-*", "src"))
    return found[0] if found else None


def check_copy_route(res, top):
    """src/FIBER in a LAMMPS-like src/ tree: sh Install.sh 1, compile, sh Install.sh 0"""
    src = os.path.join(top, "src")
    shutil.copytree(PACKAGE, os.path.join(src, "FIBER"))
    want = sorted(f for f in os.listdir(PACKAGE) if f.endswith((".cpp", ".h")) and not f.startswith("fiber_register."))
    rc, log = run(["sh", "Install.sh", "1"], os.path.join(src, "FIBER"))
    got = sorted(f for f in os.listdir(src) if os.path.isfile(os.path.join(src, f)))
    res.check(rc == 0 and got == want, "Install.sh 1 copies every source of src/FIBER but fiber_register.* into src/",
              f"rc {rc} {log[-500:]}; missing {sorted(set(want) - set(got))}, extra {sorted(set(got) - set(want))}")
    lammps_src = lammps_source_dir()
    res.check(lammps_src is not None, "the build's LAMMPS source tree", BUILD)
    if lammps_src:
        def compile_one(name):
            cmd = ["mpicxx", "-std=c++17", "-fsyntax-only", "-Wno-psabi", "-I" + src, "-I" + lammps_src,
                   "-I/usr/include/eigen3", name]
            return name, run(cmd, src)
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            results = list(pool.map(compile_one, [f for f in got if f.endswith(".cpp")]))
        bad = [(name, log[-600:]) for name, (rc, log) in results if rc != 0]
        res.check(results and not bad, f"the {len(results)} copied sources compile in src/ against the LAMMPS headers "
                  "alone (no FIBER build definitions)", str(bad[:2]))
    rc, log = run(["sh", "Install.sh", "0"], os.path.join(src, "FIBER"))
    left = [f for f in os.listdir(src) if os.path.isfile(os.path.join(src, f))]
    res.check(rc == 0 and not left, "Install.sh 0 removes them from src/ again", f"rc {rc}, left {left}")


def main():
    res = Results()
    top = tempfile.mkdtemp(prefix="fiber_install_")
    prefix = os.path.join(top, "P")
    rc, log = run(["cmake", "--install", os.path.abspath(BUILD), "--prefix", prefix], top)
    res.check(rc == 0, "cmake --install --prefix P", log[-1500:])
    pydirs = glob.glob(os.path.join(prefix, "lib", "python3*", "dist-packages"))
    for rel in ("bin/lmp_fiber", "lib/libfiber.so", "include/fiber/fiber_register.h",
                "lib/cmake/FIBER/FIBERConfig.cmake", "share/fiber/potentials/switzer2003.fiber",
                "share/fiber/potentials/README.md", "share/doc/fiber/pair_fiber_friction.rst",
                "share/doc/fiber/README.md", "share/fiber/examples/jeffery/run.py"):
        res.check(os.path.isfile(os.path.join(prefix, rel)), "installed " + rel)
    res.check(len(pydirs) == 1 and os.path.isfile(os.path.join(pydirs[0], "lammps_fiber", "__init__.py")),
              "installed the Python package in P/lib/python3.X/dist-packages", str(pydirs))

    work = os.path.join(top, "run")
    os.makedirs(work)
    exe = os.path.join(prefix, "bin", "lmp_fiber")
    rc, log = run([exe, "-h"], work)
    res.check(rc == 0 and "fiberseg" in log and "fiber/inertialess" in log and "fiber_register" in log,
              "P/bin/lmp_fiber -h runs (RUNPATH to P/lib) and lists the FIBER styles", log[-800:])
    with open(os.path.join(work, "data.one"), "w") as f:
        f.write("one\n\n1 atoms\n1 atom types\n\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n0 0 0 xy xz yz\n\n"
                "Atoms # fiberseg\n\n1 1 1 0.05 1.0 1 0 0 0 5 5 5\n")
    with open(os.path.join(work, "in.one"), "w") as f:
        f.write("units lj\natom_style fiberseg\nread_data data.one\nspecial_bonds lj 0.0 1.0 1.0\n"
                "pair_style fiber/friction\npair_coeff * * file switzer2003.fiber switzer2003\n"
                "fix flow all deform 1 xz erate 1.0 remap v\nfix move all fiber/inertialess eta0 1.0\nrun 2\n")
    rc, log = run([exe, "-in", "in.one", "-log", "none"], work)
    want = os.path.join(os.path.realpath(prefix), "share", "fiber", "potentials", "switzer2003.fiber")
    res.check(rc == 0 and "Reading pair fiber/friction potential file " + want in log,
              "the installed lmp_fiber finds the installed potentials by name", log[-800:])

    env = dict(CLEAN, PYTHONPATH=pydirs[0] if pydirs else "")
    code = ("import lammps_fiber; L = lammps_fiber.lammps(['-log', 'none', '-screen', 'none']); "
            "L.command('atom_style fiberseg'); "
            "print('LIB', lammps_fiber.library_path()); print('PKG', lammps_fiber.__file__); "
            "from lammps_fiber.run import default_exe; print('EXE', default_exe())")
    rc, log = run(["/usr/bin/python3", "-c", code], work, env=env)
    lines = dict(ln.split(" ", 1) for ln in log.splitlines() if ln[:4] in ("LIB ", "PKG ", "EXE "))
    res.check(rc == 0 and os.path.samefile(lines.get("LIB", "/"), os.path.join(prefix, "lib", "libfiber.so"))
              and lines.get("PKG", "").startswith(prefix)
              and os.path.samefile(lines.get("EXE", "/"), exe),
              "PYTHONPATH=P/lib/python3.X/dist-packages: lammps_fiber loads P/lib/libfiber.so, runs P/bin/lmp_fiber",
              log[-800:])

    build = os.path.join(top, "consumer")
    rc, log = run(["cmake", "-S", os.path.abspath(CONSUMER), "-B", build, "-DCMAKE_PREFIX_PATH=" + prefix], top)
    res.check(rc == 0, "find_package(FIBER) in a consumer project", log[-1500:])
    if rc == 0:
        rc, log = run(["cmake", "--build", build], top)
        res.check(rc == 0, "the consumer links FIBER::fiber", log[-1500:])
        rc, log = run([os.path.join(build, "consumer")], top)
        res.check(rc == 0 and "fiberseg registered 1, 1 segment" in log and prefix in log,
                  "the consumer registers the styles of the installed libfiber", log[-800:])
    check_copy_route(res, top)
    if not res.failed:
        shutil.rmtree(top, ignore_errors=True)
    res.finish()


if __name__ == "__main__":
    main()
