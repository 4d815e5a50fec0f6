# SPDX-License-Identifier: GPL-2.0-only
"""Every time-integration choice of fix fiber/inertialess, as a user writes
it, on jointed fibers in frictional contact: scheme (default, euler, heun,
ab2) x sub-steps (none, substep, substep with drift), with the other
keywords (predictor, reuse_factor, reneighbor) cycled over them, in a scene
with implicit hinges and normal forces (dt gdot 0.01) and one with explicit
ones (dt gdot 2e-4, below the explicit hinge limit of MODEL.md 7.1). Each
combination runs twice in a row (run, run: init twice) and writes a restart.

A combination the docs allow must run cleanly on 1 and 2 ranks with the same
trajectory (1e-10 of the box, as test_mpi) and finite output, and continue
on 2 ranks from its restart and from that of the defaults (which holds the
per-atom history of ab2, the scheme at construction); one they do not allow (ab2 with implicit hinges
or normal forces, substep or drift with ab2) must stop with the ERROR that names
the conflict, on every rank count. Never a signal, a hang or an ERROR after
the run (e.g. at exit)."""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fibertest import Results, read_dump, run_lmp  # noqa: E402

SCENE = """
units lj
atom_style fiberseg
bond_style zero
read_data {data}
bond_coeff *
special_bonds lj 0.0 1.0 1.0
pair_style fiber/friction normal {normal}
pair_coeff * * scaled 900 20 20
timestep {dt}
fix flow all deform 1 xz erate 1.0 remap v flip yes
fix move all fiber/inertialess eta0 1.0{keywords}
fix joint all fiber/joint seff 0.05 hinges {hinges}
compute sig all stress/slenderbody
thermo_style custom step c_sig[7] f_move[5] f_move[9] f_joint[3]
thermo_modify format float %.17g
thermo {half}
run {half}
run {half}
write_restart end.restart
write_dump all custom final.dump id x y z modify sort id format float %.17g
"""

# the continuation from the restart (the pair style and the fixes are given again)
RESTART = SCENE.replace("read_data {data}", "read_restart {restart}").replace(
    "bond_style zero\n", "").replace("bond_coeff *\n", "").replace(
    "run {half}\nrun {half}\nwrite_restart end.restart\n", "run {half}\n").replace(
    "write_dump all custom final.dump", "write_dump all custom cont.dump")

SCENES = {    # hinges and normal forces, time step, steps per run
    "implicit": dict(hinges="implicit", normal="implicit", dt=0.01, half=50),
    "explicit": dict(hinges="explicit", normal="explicit", dt=0.0002, half=50),
}
SCHEMES = ("", "euler", "heun", "ab2")
STEPPING = ("", " substep 2", " substep 2 drift 5e-4")
OTHERS = ("", " predictor solve", " reuse_factor 1e-8", " reneighbor lammps", " predictor refine reuse_factor no")


def expected_error(scene, scheme, stepping):
    """The ERROR text the docs promise for a combination they do not allow, else None"""
    resolved = scheme or ("heun" if scene == "implicit" else "ab2")
    if resolved == "ab2" and scene == "implicit":
        return "does not damp the stiff implicit"
    if resolved == "ab2" and "substep" in stepping:
        return "substep needs scheme heun or euler"
    if "drift" in stepping and resolved == "ab2":
        return "drift bounds the joint gaps a heun or euler step leaves"
    return None


def thermo_finite(log):
    """the thermo rows of the log (lines after a 'Step' header) hold only finite numbers"""
    rows, on = 0, False
    for l in log.splitlines():
        w = l.split()
        if w[:1] == ["Step"]:
            on = True
            continue
        if on and w and w[0].isdigit():
            if not all(math.isfinite(float(c)) for c in w):
                return False
            rows += 1
        else:
            on = False
    return rows > 0


def main():
    res = Results()
    base = res.workdir("fiber_keywords_")
    data = os.path.join(base, "fibers.data")
    repo = os.path.join(os.path.dirname(__file__), "..", "..")
    subprocess.run([sys.executable, "-m", "lammps_fiber.build", "fibers", "--nseg", "5", "--rp", "30", "--nl3", "15",
                    "--zeta", "2", "--theta", "0.3", "--phi", "0.2", "--seed", "4", "-o", data],
                   check=True, env=dict(os.environ, PYTHONPATH=os.path.join(repo, "python")), capture_output=True)
    k = 0
    for scene, s in SCENES.items():
        defaults = None    # the restart of the scene's defaults (ab2 per-atom history: written at construction)
        for scheme in SCHEMES:
            for stepping in STEPPING:
                keywords = (" scheme " + scheme if scheme else "") + stepping + OTHERS[k % len(OTHERS)]
                k += 1
                name = "%s:%s" % (scene, keywords or " (defaults)")
                err = expected_error(scene, scheme, stepping)
                out = {}
                for np in (1, 2):
                    d = os.path.join(base, "%d_np%d" % (k, np))
                    os.makedirs(d)
                    rc, log = run_lmp(SCENE.format(data=data, keywords=keywords, **s), d, nprocs=np, timeout=300)
                    if err:
                        res.check(rc not in (None, 0) and "ERROR" in log and err in log and "signal" not in log,
                                  "%s on %d rank(s): stops with the ERROR '%s'" % (name, np, err), log[-1500:])
                        continue
                    clean = rc == 0 and "ERROR" not in log and "signal" not in log.lower()
                    res.check(clean and thermo_finite(log), "%s on %d rank(s): runs cleanly, finite output" % (name, np),
                              "rc %s\n%s" % (rc, log[-1500:]))
                    if clean:
                        out[np] = read_dump(os.path.join(d, "final.dump"))
                    if clean and np == 2:
                        own = os.path.join(d, "end.restart")
                        defaults = defaults or own
                        for restart, which in ((own, "its restart"), (defaults, "the defaults' restart")):
                            rc, log = run_lmp(RESTART.format(restart=restart, keywords=keywords, **s), d, nprocs=np,
                                              timeout=300)
                            res.check(rc == 0 and "ERROR" not in log and thermo_finite(log),
                                      "%s: continues from %s on 2 ranks" % (name, which), "rc %s\n%s" % (rc, log[-1500:]))
                if len(out) == 2:
                    one, two = out[1], out[2]
                    dmax = max(abs(a - b) for i in one for a, b in zip(one[i], two.get(i, [math.inf] * 3)))
                    res.check(set(one) == set(two) and dmax < 1e-10 * 20.0,
                              "%s: trajectories 1 vs 2 ranks" % name, "max diff %g" % dmax)
    res.finish()


if __name__ == "__main__":
    main()
