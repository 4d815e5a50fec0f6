#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Tests of the Python side of FIBER (python/lammps_fiber). A plain script:

    FIBER_BUILD_DIR=<build dir> PYTHONPATH=<repo>/python /usr/bin/python3 tests/python/test_module.py

Prints one line per check and 'N passed, M failed' at the end; exit code 0 if
all passed, 1 otherwise. LAMMPS errors end the process (no LAMMPS_EXCEPTIONS),
so every check that expects an error runs in a subprocess with a timeout.
"""

import math
import os
import sys

from harness import BUILD, PY, SUB_ENV, TMP, check, main, run_sub, test

import numpy as np

for _f in ("libfiber.so", "lmp_fiber"):
    if not os.path.isfile(os.path.join(BUILD, _f)):
        print(f"test_module.py: {os.path.join(BUILD, _f)} does not exist; set FIBER_BUILD_DIR to "
              f"the build directory (cmake --build <dir>)")
        print("0 passed, 1 failed")
        sys.exit(1)
def rel(a, b):
    return abs(a - b) / abs(b)


# ---------------------------------------------------------------------------
# library location and registration
# ---------------------------------------------------------------------------

@test
def test_import_and_library_path():
    import lammps_fiber
    path = lammps_fiber.library_path()
    check("library_path() exists", os.path.isfile(path), path)
    want = os.environ.get("FIBER_LIBRARY") or os.path.join(BUILD, "libfiber.so")
    check(f"library_path() is {'FIBER_LIBRARY' if os.environ.get('FIBER_LIBRARY') else 'FIBER_BUILD_DIR'}'s",
          os.path.samefile(path, want), f"{path} vs {want}")
    # FIBER_LIBRARY wins over FIBER_BUILD_DIR: point it at a copy elsewhere
    import shutil
    copy = os.path.join(TMP, "elsewhere", "libfiber.so")
    os.makedirs(os.path.dirname(copy), exist_ok=True)
    shutil.copy(path, copy)
    old = os.environ.get("FIBER_LIBRARY")
    os.environ["FIBER_LIBRARY"] = copy
    try:
        check("FIBER_LIBRARY takes precedence over FIBER_BUILD_DIR",
              lammps_fiber.library_path() == os.path.abspath(copy), lammps_fiber.library_path())
    finally:
        if old is None:
            os.environ.pop("FIBER_LIBRARY")
        else:
            os.environ["FIBER_LIBRARY"] = old
    for var, value in (("FIBER_LIBRARY", os.path.join(TMP, "no_such_libfiber.so")),
                       ("FIBER_BUILD_DIR", os.path.join(TMP, "no_such_build"))):
        old = {k: os.environ.get(k) for k in ("FIBER_LIBRARY", "FIBER_BUILD_DIR")}
        os.environ.pop("FIBER_LIBRARY", None)
        os.environ[var] = value
        try:
            lammps_fiber.library_path()
            check(f"bad {var} raises FiberLibraryError", False, "no error")
        except lammps_fiber.FiberLibraryError as exc:
            check(f"bad {var} raises FiberLibraryError naming it (no fall-back)",
                  os.path.basename(value) in str(exc), str(exc)[:110])
        finally:
            for k, v in old.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v


@test
def test_missing_library_subprocess():
    env = dict(SUB_ENV, FIBER_LIBRARY=os.path.join(TMP, "missing.so"))
    r = run_sub([PY, "-c", "import lammps_fiber; lammps_fiber.lammps(['-log','none','-screen','none'])"],
                env=env)
    check("lammps() without libfiber: nonzero exit and a clear message",
          r.returncode != 0 and "missing.so" in r.stderr and "FIBER_LIBRARY" in r.stderr,
          r.stderr.strip().splitlines()[-1][:140] if r.stderr else f"rc={r.returncode}")


def one_segment_input(data, steps=10, dt=0.01, extra=""):
    return f"""
units           lj
atom_style      fiberseg
read_data       {data}
comm_modify     vel yes cutoff 2.5
atom_modify     sort 0 0.0
fix             flow all deform 1 xz erate 1.0 remap v
fix             move all fiber/inertialess eta0 1.0 scheme ab2
compute         p all property/atom px py pz
compute         sig all stress/slenderbody
timestep        {dt}
{extra}
run             {steps}
"""


@test
def test_styles_registered_and_jeffery_step():
    import lammps_fiber
    from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR
    from lammps_fiber import analysis, build
    data = os.path.join(TMP, "data.one")
    p0 = np.array([0.6, 0.5, 0.1]) / np.linalg.norm([0.6, 0.5, 0.1])
    build.write_single(data, p0, 10.0, halflen=1.0, radius=0.07)
    L = lammps_fiber.lammps(cmdargs=["-log", "none", "-screen", "none"])
    check("lammps() returns a lammps.lammps object", type(L).__name__ == "lammps")
    L.commands_string(one_segment_input(data, steps=10, dt=0.01))
    check("10-step run with fiberseg + fiber/inertialess + stress/slenderbody",
          L.get_natoms() == 1 and int(L.get_thermo("step")) == 10)
    wmax = L.extract_fix("move", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 2)
    check("fix fiber/inertialess output f_move[3] (max |omega|) > 0", wmax > 0.0, f"{wmax:.6g}")
    parr = L.numpy.extract_compute("p", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)
    p = np.array(parr[0], dtype=float)
    r_e = 0.7 * 1.0 / 0.07
    pex = analysis.jeffery_orbit(p0, r_e, [0.1])[0]
    # AB2 (first step Euler) at dt = 0.01: O(dt^2) error
    check("p after 10 steps follows the exact Jeffery orbit (1e-5)",
          np.max(np.abs(p - pex)) < 1e-5, f"|dp| = {np.max(np.abs(p - pex)):.2e}")
    # compute stress/slenderbody: for one rod, Eq. 11 from p with the rod's lambda
    sig = L.extract_compute("sig", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
    eta = sig[6]
    rp = 1.0 / 0.07
    expect = analysis.eta_sp_slender_body(analysis.nL3(1, 2.0, 1000.0), rp, p,
                                          lam=analysis.jeffery_lambda(r_e))
    check("compute stress/slenderbody eta_sp = Eq. 11 from p (1e-9)", rel(eta, expect) < 1e-9,
          f"{eta:.10g} vs {expect:.10g}")
    L.close()


@test
def test_positional_cmdargs_and_rotation_rate():
    """A list as the only positional argument is cmdargs; the C++ lambda of the
    rotation rate agrees with analysis.spheroid_resistance."""
    import lammps_fiber
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    from lammps_fiber import analysis, build
    data = os.path.join(TMP, "data.flow")
    build.write_single(data, (1.0, 0.0, 0.0), 10.0, halflen=1.0, radius=0.1)
    L = lammps_fiber.lammps(["-log", "none", "-screen", "none"])
    # fix deform sets the box rate from the length of the run (zero for 'run 0'),
    # so take one tiny step
    L.commands_string(one_segment_input(data, steps=1, dt=1e-10))
    # p along the flow: omega = Omega + lambda p x (E p) = (0, (1 - lambda)/2, 0)
    w = L.extract_fix("move", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 2)
    s = analysis.spheroid_resistance(7.0)
    check("|omega| of a rod along the flow = (1 - YH/YC)/2 (C++ vs Python, 1e-12)",
          abs(w - 0.5 * (1.0 - s.YH / s.YC)) < 1e-12, f"{w:.15g}")
    L.close()


@test
def test_builder_file_read_by_lammps():
    import lammps_fiber
    from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY
    from lammps_fiber import build
    data = os.path.join(TMP, "data.rods")
    segs = build.write_rods(data, 25, 10.0, (12.0, 10.0, 8.0), seed=3)
    back = build.read_data(data)
    check("read_data() returns what write_rods wrote",
          np.allclose(back["x"], [s.x for s in segs], rtol=0, atol=1e-14) and
          np.allclose(back["quat"], [s.quat for s in segs], rtol=0, atol=1e-15) and
          np.allclose(back["box"].lengths, [12, 10, 8]))
    L = lammps_fiber.lammps(cmdargs=["-log", "none", "-screen", "none"])
    L.commands_string(f"""
units lj
atom_style fiberseg
read_data {data}
compute p all property/atom px py pz radius
run 0
""")
    check("LAMMPS reads the builder's file (natoms)", L.get_natoms() == 25, str(L.get_natoms()))
    ids = np.array(L.numpy.extract_atom("id"))[:25]
    x = np.array(L.numpy.extract_atom("x"))[:25]
    parr = np.array(L.numpy.extract_compute("p", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[:25]
    order = np.argsort(ids)
    want_p = np.array([s.axis for s in segs])
    check("positions and axes in LAMMPS equal the builder's",
          np.allclose(x[order], back["x"], atol=1e-12) and
          np.allclose(parr[order, :3], want_p, atol=1e-12))
    check("radius = halflen / r_p", np.allclose(parr[:, 3], 0.1))
    box = L.extract_box()    # boxlo, boxhi, xy, yz, xz, periodicity, box_change
    check("box is triclinic, zero tilt, 12 x 10 x 8",
          L.extract_global("triclinic") == 1 and list(box[2:5]) == [0.0, 0.0, 0.0] and
          np.allclose(np.array(box[1]) - np.array(box[0]), [12, 10, 8]), str(box[:5]))
    L.close()


@test
def test_extract_fiber_fields():
    """numpy access to every fiberseg field: against the data file, compute
    property/atom, the joints (rest rotations, neighbours) after a run."""
    import lammps_fiber
    from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY
    from lammps_fiber import build
    data = os.path.join(TMP, "data.fields")
    build.write_fibers(data, nseg=3, rp=20, zeta=2.0, seed=4, nl3=1.0, theta_eq=0.3, phi_eq=0.2)
    want = build.read_data(data)
    L = lammps_fiber.lammps(["-log", "none", "-screen", "none"])
    L.commands_string(f"""units lj
atom_style fiberseg
bond_style zero
read_data {data}
bond_coeff *
comm_modify cutoff 7
compute p all property/atom px py pz
fix move all fiber/inertialess eta0 1.0 scheme euler
fix joint all fiber/joint kappa 1.0
run 0
""")
    ids = np.array(L.numpy.extract_atom("id"))[:L.extract_global("nlocal")]
    o = np.argsort(ids)
    q = lammps_fiber.extract_fiber(L, "quat")
    check("quat: (nlocal, 4), the data file's unit quaternions",
          q.shape == (len(ids), 4) and np.allclose(q[o], want["quat"], atol=1e-15))
    check("halflen: the data file's", np.array_equal(lammps_fiber.extract_fiber(L, "halflen")[o], want["halflen"]))
    parr = np.array(L.numpy.extract_compute("p", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[:len(ids)]
    check("p = compute property/atom px py pz", np.allclose(lammps_fiber.extract_fiber(L, "p"), parr, atol=1e-15))
    prev, nxt = lammps_fiber.extract_fiber(L, "prev"), lammps_fiber.extract_fiber(L, "next")
    bonds = {(int(i), int(j)) for _, i, j in want["bonds"]}
    check("prev/next: the joints of the Bonds section",
          {(int(p_), int(t)) for p_, t in zip(prev, ids) if p_} == bonds and
          {(int(t), int(n_)) for t, n_ in zip(ids, nxt) if n_} == bonds)
    rest = lammps_fiber.extract_fiber(L, "rest")
    qd = {int(t): q[k] for k, t in enumerate(ids)}
    err = 0.0
    for k, t in enumerate(ids):
        if prev[k]:
            a = qd[int(prev[k])] * np.array([1, -1, -1, -1])    # conjugate
            err = max(err, np.max(np.abs(build.quat_multiply(a, q[k]) - rest[k])))
    check("rest = q_prev^* q of the initial shape (fix fiber/joint)", err < 1e-12 and np.any(prev), f"{err:.1e}")
    try:
        lammps_fiber.extract_fiber(L, "omega_fiber")
        check("unknown field raises FiberLibraryError", False)
    except lammps_fiber.FiberLibraryError as exc:
        check("unknown field raises FiberLibraryError naming the known ones", "quat" in str(exc))
    L.close()
    A = lammps_fiber.lammps(["-log", "none", "-screen", "none"])
    A.commands_string("units lj\natom_style atomic\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
                      "create_atoms 1 single 0.5 0.5 0.5\n")
    try:
        lammps_fiber.extract_fiber(A, "quat")
        check("atom_style atomic: FiberLibraryError", False)
    except lammps_fiber.FiberLibraryError as exc:
        check("atom_style atomic: FiberLibraryError", "fiberseg" in str(exc))
    A.close()


@test
def test_progress():
    """strain done and ETA of long runs; quiet unless a terminal or FIBER_PROGRESS=1."""
    import io
    from lammps_fiber import build
    from lammps_fiber.run import Progress, run_input
    old = {k: os.environ.pop(k, None) for k in ("FIBER_PROGRESS", "CI")}
    try:
        class Tty(io.StringIO):
            def isatty(self):
                return True
        check("quiet into a pipe or file", not Progress(10, 0.1, stream=io.StringIO()).enabled)
        check("shown on a terminal", Progress(10, 0.1, stream=Tty()).enabled)
        os.environ["CI"] = "true"
        check("quiet in CI, also on a terminal", not Progress(10, 0.1, stream=Tty()).enabled)
        os.environ["FIBER_PROGRESS"] = "1"
        out = io.StringIO()
        pr = Progress(100, 0.1, label="test", stream=out)
        text = pr.text(50, now=pr.t0 + 30.0)
        check("half-way after 30 s: strain 5 of 10 (50 %), ETA 30s", text == "test: strain 5 of 10 (50 %), ETA 30s", text)
        os.environ["FIBER_PROGRESS"] = "0"
        check("FIBER_PROGRESS=0 turns it off", not Progress(10, 0.1, stream=Tty()).enabled)
        os.environ["FIBER_PROGRESS"] = "1"
        data = os.path.join(TMP, "data.progress")
        build.write_single(data, (1, 0, 0), 10.0)
        inp = os.path.join(TMP, "in.progress")
        with open(inp, "w") as fh:
            fh.write(one_segment_input(data, steps=40000, dt=1e-4))
        for exe in (None, os.path.join(BUILD, "lmp_fiber")):
            out = io.StringIO()
            pr = Progress(40000, 1e-4, label="run", stream=out, every=0.05)
            run_input(inp, {}, os.path.join(TMP, "log.progress"), exe=exe, progress=pr)
            lines = out.getvalue().splitlines()
            steps = [float(ln.split()[2]) for ln in lines]
            check(f"run_input ({'lmp_fiber' if exe else 'in-process'}) reports the growing strain of the run",
                  len(lines) >= 1 and all(ln.startswith("run: strain ") for ln in lines) and
                  steps == sorted(steps) and 0 < steps[-1] <= 4.0, f"{len(lines)} lines, last {lines[-1:]}")
    finally:
        for k, v in old.items():
            os.environ.pop(k, None)
            if v is not None:
                os.environ[k] = v


@test
def test_clear_needs_fiber_register():
    """'clear' recreates LAMMPS's style maps; fiber_register restores the styles."""
    from lammps_fiber import build
    data = os.path.join(TMP, "data.clear")
    build.write_single(data, (0, 0, 1), 10.0)
    inp = os.path.join(TMP, "in.clear")
    with open(inp, "w") as fh:
        fh.write(f"units lj\natom_style fiberseg\nread_data {data}\nclear\nfiber_register\n"
                 f"units lj\natom_style fiberseg\nread_data {data}\nprint 'CLEAR-OK'\n")
    r = run_sub([os.path.join(BUILD, "lmp_fiber"), "-in", inp, "-log", "none"])
    check("lmp_fiber: clear + fiber_register + atom_style fiberseg works",
          r.returncode == 0 and "CLEAR-OK" in r.stdout, r.stdout[-200:] if r.returncode else "")


# ---------------------------------------------------------------------------
# builder
# ---------------------------------------------------------------------------

@test
def test_builder_reproducible():
    from lammps_fiber import build
    a, b, c = (os.path.join(TMP, f"data.seed{k}") for k in "abc")
    build.write_rods(a, 40, 15.0, 20.0, seed=7)
    build.write_rods(b, 40, 15.0, 20.0, seed=7)
    build.write_rods(c, 40, 15.0, 20.0, seed=8)
    check("same seed gives the same file", open(a).read() == open(b).read())
    check("another seed gives another file", open(a).read() != open(c).read())
    s1, _ = build.rods(10, 15.0, 20.0, seed=7)
    s2, _ = build.rods(40, 15.0, 20.0, seed=7)
    check("rod k does not depend on how many rods follow",
          all(np.array_equal(u.x, v.x) and np.array_equal(u.quat, v.quat) for u, v in zip(s1, s2)))


@test
def test_builder_geometry():
    from lammps_fiber import build
    segs, box = build.rods(4000, 10.0, (30.0, 20.0, 10.0), seed=11, halflen=1.5)
    x = np.array([s.x for s in segs])
    q = np.array([s.quat for s in segs])
    p = build.quat_axis(q)
    check("positions inside the box", np.all(x >= np.array(box.lo)) and np.all(x < np.array(box.hi)))
    check("unit quaternions", np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-14))
    check("radius = halflen/rp, halflen as given",
          all(abs(s.radius - 0.15) < 1e-15 and s.halflen == 1.5 for s in segs))
    m2 = p.T @ p / len(p)
    check("orientations isotropic: |<p>| < 0.05, <pp> = I/3 within 0.03",
          np.linalg.norm(p.mean(axis=0)) < 0.05 and np.max(np.abs(m2 - np.eye(3) / 3)) < 0.03,
          f"<p> = {np.round(p.mean(axis=0), 3)}, max|<pp> - I/3| = {np.max(np.abs(m2 - np.eye(3) / 3)):.3f}")
    fixed, _ = build.rods(5, 10.0, 20.0, seed=1, orientation=(0, 1, 0))
    check("orientation=axis gives every rod that axis",
          all(np.allclose(s.axis, [0, 1, 0], atol=1e-15) for s in fixed))
    rng = np.random.default_rng(5)
    axes = list(rng.normal(size=(50, 3))) + [np.array([0, 0, 1.0]), np.array([0, 0, -1.0]),
                                             np.array([1e-9, 0, -1.0])]
    err = max(np.max(np.abs(build.quat_axis(build.quat_from_axis(a)) - a / np.linalg.norm(a)))
              for a in axes)
    check("quat_from_axis(p) rotates e3 onto p (incl. p = +-e3)", err < 1e-14, f"{err:.1e}")
    for bad, kw in (("n_fibers=0", dict(n_fibers=0)), ("rp=-1", dict(rp=-1.0)),
                    ("seed=-2", dict(seed=-2)), ("box too small", dict(box=2.0)),
                    ("n_fibers=2.5", dict(n_fibers=2.5)), ("orientation='up'", dict(orientation="up"))):
        args = dict(n_fibers=5, rp=10.0, box=20.0, seed=1)
        args.update(kw)
        try:
            build.rods(**args)
            check(f"rods({bad}) raises BuildError", False, "no error")
        except build.BuildError as exc:
            check(f"rods({bad}) raises BuildError", True, str(exc)[:90])


@test
def test_builder_cli():
    out = os.path.join(TMP, "data.cli")
    base = [PY, "-m", "lammps_fiber.build"]
    r = run_sub(base + ["rods", "--n", "50", "--rp", "10", "--box", "20", "--seed", "1", "-o", out])
    check("CLI rods writes a file (exit 0)", r.returncode == 0 and os.path.isfile(out),
          r.stdout.strip())
    from lammps_fiber import build
    check("CLI file = write_rods with the same arguments",
          build.read_data(out)["x"].tolist() ==
          [s.x.tolist() for s in build.rods(50, 10.0, 20.0, seed=1)[0]])
    cases = [
        (["rods", "--n", "-5", "--rp", "10", "--box", "20", "--seed", "1", "-o", out], "--n"),
        (["rods", "--n", "5", "--rp", "zero", "--box", "20", "--seed", "1", "-o", out], "--rp"),
        (["rods", "--n", "5", "--rp", "10", "--box", "20", "--seed", "-1", "-o", out], "seed"),
        (["rods", "--n", "5", "--rp", "10", "--box", "1", "--seed", "1", "-o", out], "box"),
        (["rods", "--n", "5", "--rp", "10", "--box", "20", "20", "--seed", "1", "-o", out], "box"),
        (["rods", "--n", "5", "--rp", "10", "--box", "20", "--seed", "1"], "-o"),
        (["rods", "--n", "5", "--rp", "10", "--box", "20", "--seed", "1",
          "-o", os.path.join(TMP, "nodir", "x")], "does not exist"),
        (["single", "--axis", "0", "0", "0", "-o", out], "axis"),
        (["helix", "-o", out], "invalid choice"),
    ]
    for args, word in cases:
        r = run_sub(base + args)
        check(f"CLI error for {' '.join(args[:9])}: nonzero exit, message names '{word}'",
              r.returncode != 0 and "error" in r.stderr and word in r.stderr
              and "Traceback" not in r.stderr,
              r.stderr.strip().splitlines()[-1][:110] if r.stderr else f"rc={r.returncode}")


# ---------------------------------------------------------------------------
# analysis
# ---------------------------------------------------------------------------

@test
def test_resistance_table():
    from lammps_fiber import analysis
    # MODEL.md 3.5 (exact values)
    table = {
        4.9: (0.36049, 0.47756, 2.9457e-2, 0.18775, 0.17274, 0.920032),
        10.5: (0.25985, 0.37593, 6.1629e-3, 0.13111, 0.12875, 0.982022),
        14.0: (0.23429, 0.34781, 3.4427e-3, 0.11774, 0.11655, 0.989848),
        21.0: (0.20548, 0.31460, 1.5212e-3, 0.10297, 0.10251, 0.995475),
        52.5: (0.16043, 0.25870, 2.4220e-4, 0.08025, 0.08019, 0.999275),
    }
    for r, want in table.items():
        s = analysis.spheroid_resistance(r)
        got = tuple(s) + (s.lam,)
        worst = max(rel(g, w) for g, w in zip(got, want))
        check(f"resistance functions r_e = {r} match MODEL.md 3.5", worst < 6e-5, f"worst rel {worst:.1e}")
    s = analysis.spheroid_resistance(10.5)
    check("r_e = 10.5: X^A 0.25985 Y^A 0.37593 X^C 6.1629e-3 Y^C 0.13111 Y^H 0.12875",
          all(abs(g - w) <= 0.5 * 10 ** (math.floor(math.log10(w)) - 4)
              for g, w in zip(s, (0.25985, 0.37593, 6.1629e-3, 0.13111, 0.12875))),
          repr(s))
    sph = analysis.spheroid_resistance(1.0)
    check("sphere: X^A = Y^A = X^C = Y^C = 1, Y^H = 0",
          np.allclose(tuple(sph)[:4], 1.0, atol=1e-15) and sph.YH == 0.0)
    near = analysis.spheroid_resistance(1.0 + 1e-7)
    check("continuous at the sphere (series branch)", np.allclose(tuple(near)[:4], 1.0, atol=1e-6))
    r0 = 1.0 / math.sqrt(0.99)    # e^2 = 0.01, where the series branch ends
    lo, mid, hi = (analysis.spheroid_resistance(r0 * (1 + k * 1e-9)) for k in (-1, 0, 1))
    # lo uses the series, mid and hi the closed form: a jump would show in the
    # second difference (smooth part ~ 1e-18)
    worst = max(abs(a - 2 * b + c) / b for a, b, c in zip(lo, mid, hi))
    check("series and closed-form branches join smoothly at e^2 = 0.01", worst < 1e-12, f"{worst:.1e}")
    s, sl = analysis.spheroid_resistance(1e4), analysis.slender_resistance(1e4)
    check("slender-body asymptotics at r_e = 1e4 (XA, YA, YC, YH within 1 %, XC 1 %)",
          max(rel(x, y) for x, y in zip(s, sl)) < 0.01, repr(sl))
    check("lambda = YH/YC = (r^2-1)/(r^2+1) (1e-13)",
          all(abs(analysis.spheroid_resistance(r).lam - analysis.jeffery_lambda(r)) < 1e-13
              for r in (1.01, 1.5, 3.0, 10.5, 100.0, 1e3)))
    try:
        analysis.spheroid_resistance(0.5)
        check("r_e < 1 raises ValueError", False)
    except ValueError:
        check("r_e < 1 raises ValueError", True)


@test
def test_jeffery_theory():
    from lammps_fiber import analysis
    check("jeffery_period_theory(10.5) = 2 pi (10.5 + 1/10.5) = 66.572",
          abs(analysis.jeffery_period_theory(10.5) - 66.5718) < 1e-4 and
          abs(analysis.jeffery_period_theory(2.0) - 5 * math.pi) < 1e-13,
          f"{analysis.jeffery_period_theory(10.5):.6f}")
    r = 10.0
    t = np.linspace(0.0, 300.0, 30001)
    p0 = np.array([0.6, 0.5, 0.1]) / np.linalg.norm([0.6, 0.5, 0.1])
    p = analysis.jeffery_orbit(p0, r, t)
    # the orbit solves Jeffery's equation (central differences)
    lam = analysis.jeffery_lambda(r)
    G = np.zeros((3, 3)); G[0, 2] = 1.0
    E, W = 0.5 * (G + G.T), 0.5 * (G - G.T)
    rhs = p @ W.T + lam * (p @ E.T - np.einsum("ni,ij,nj->n", p, E, p)[:, None] * p)
    dp = (p[2:] - p[:-2]) / (t[2] - t[0])
    check("jeffery_orbit solves pdot = W p + lambda (E p - (p.E.p) p)",
          np.max(np.abs(dp - rhs[1:-1])) < 1e-5, f"{np.max(np.abs(dp - rhs[1:-1])):.1e}")
    C = analysis.orbit_constant(p, r)
    check("orbit constant conserved on the exact orbit, C(p0) = 2.33238",
          np.max(np.abs(C / C[0] - 1)) < 1e-12 and abs(C[0] - 2.3323807579) < 1e-9, f"{C[0]:.10f}")
    T, tc = analysis.period_from_crossings(t, p[:, 0])
    check("period from p_x zero crossings = theory (1e-8)",
          rel(T, analysis.jeffery_period_theory(r)) < 1e-8 and len(tc) == 9, f"T = {T:.10f}, {len(tc)} crossings")
    check("crossings are T/2 apart", np.allclose(np.diff(tc), T / 2, rtol=1e-8))
    tt = np.linspace(0, 10, 101)
    zc = analysis.zero_crossings(tt, np.sin(tt + 0.05))
    check("zero_crossings of sin(t + 0.05) at k pi - 0.05 (linear interpolation)",
          np.allclose(zc, np.pi * np.arange(1, 4) - 0.05, atol=1e-4), str(np.round(zc, 5)))
    T_nan, _ = analysis.period_from_crossings(tt[:5], np.ones(5))
    check("period_from_crossings without crossings gives nan", math.isnan(T_nan))
    check("orbit constant: 0 about the vorticity axis, inf in the shear plane",
          analysis.orbit_constant([0, 1, 0], r) == 0.0 and
          math.isinf(analysis.orbit_constant([1, 0, 0], r)))


@test
def test_slender_body_stress():
    from lammps_fiber import analysis
    # in-plane Jeffery orbit, orbit averages of MODEL.md 3.3
    for r, want in ((10.5, 0.0397), (52.5, 0.00917)):
        T = analysis.jeffery_period_theory(r)
        t = np.linspace(0.0, T, 400001)[:-1]
        p = analysis.jeffery_orbit([1.0, 0.0, 0.0], r, t)
        avg = np.mean(p[:, 0] ** 2 * p[:, 2] ** 2)
        check(f"<px^2 pz^2> over an in-plane orbit, r = {r}: {want}", abs(avg - want) < 0.012 * want,
              f"{avg:.5f}")
    p = np.array([[math.sqrt(0.5), 0.0, math.sqrt(0.5)]])
    nl3, rp = 20.0, 75.0
    want = math.pi * nl3 / (6 * math.log(150.0)) * 0.25
    check("eta_sp^sb = pi nL^3/(6 ln 2r_p) <px^2 pz^2> (p at 45 degrees)",
          rel(analysis.eta_sp_slender_body(nl3, rp, p), want) < 1e-14)
    lam = 0.9
    want_l = math.pi * nl3 / (6 * math.log(150.0)) * (0.25 + 0.1 * (0.5 - 0.5))
    check("finite-lambda term vanishes at 45 degrees in the shear plane",
          rel(analysis.eta_sp_slender_body(nl3, rp, p, lam=lam), want_l) < 1e-14)
    p2 = np.array([[1.0, 0.0, 0.0]])
    check("finite-lambda term for p along the flow = (1-lambda)/2 x prefactor",
          rel(analysis.eta_sp_slender_body(nl3, rp, p2, lam=lam),
              math.pi * nl3 / (6 * math.log(150.0)) * 0.05) < 1e-14)
    check("nL^3 = N L^3 / V", analysis.nL3(200, 2.0, 512.0) == 3.125)
    check("Cox r_e(75) = 44.76 and chain r_eff(10.5, 5) = 44.99 (MODEL.md 3.4)",
          abs(analysis.cox_equivalent_aspect_ratio(75) - 44.76) < 0.005 and
          abs(analysis.chain_effective_aspect_ratio(10.5, 5) - 44.99) < 0.005)


if __name__ == "__main__":
    sys.exit(main())
