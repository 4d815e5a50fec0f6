# SPDX-License-Identifier: GPL-2.0-only
"""Command line: python3 -m lammps_fiber.study FIG [options] (see --help)."""

import argparse
import os
import sys

from . import STUDIES, get_study
from .base import DEFAULT_DT, Options
from .driver import StudyError, run_study
from .scene import FRICTION_RANGES


def _parser():
    lines = []
    for name in STUDIES:
        st = get_study(name)
        lines.append(f"  {name:6s} {st.title}")
        for s in st.paper:
            lines.append(f"  {'':6s}   paper: {s}")
    ap = argparse.ArgumentParser(
        prog="python3 -m lammps_fiber.study",
        description="Run a figure of Switzer & Klingenberg, J. Rheol. 47, 759 (2003) as a study: "
                    "build the suspensions, shear them with LAMMPS, average the steady state, write "
                    "OUT/FIG.csv and OUT/FIG.png (with the paper's numbers marked).",
        epilog="studies:\n" + "\n".join(lines) + "\n\nA study that is interrupted continues from "
               "the last checkpoint of each point with the same command and --resume. Exit "
               "status: 0 if every point ran (and, with --quick, every check passed), 1 "
               "otherwise, 2 for a bad request.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fig", metavar="FIG", choices=STUDIES, help="the study: " + ", ".join(STUDIES))
    ap.add_argument("--strain", type=float,
                    help="strain of every point (default: the paper's 1500; --quick: the study's "
                         "reduced strain)")
    ap.add_argument("--quick", action="store_true",
                    help="reduced strain, reduced set of points, one seed: the test-suite mode, "
                         "with checks of the trends a short run can show")
    ap.add_argument("--jobs", type=int, default=1, help="points run at once (default 1)")
    ap.add_argument("--nice", type=int, metavar="N",
                    help="run the points at niceness N (1-19), so that a long study yields the CPU to "
                         "other work (default: unchanged)")
    ap.add_argument("--out", help="output directory (default <repo>/studies/results, "
                                  "--quick: <repo>/studies/results/quick)")
    ap.add_argument("--resume", action="store_true",
                    help="continue the points found in the output directory (finished ones are "
                         "kept, interrupted ones continue from their last restart file)")
    ap.add_argument("--overwrite", action="store_true",
                    help="discard points found in the output directory and start again")
    ap.add_argument("--seeds", type=int, help="random configurations per point (default: the "
                                              "study's; --quick: 1)")
    ap.add_argument("--dt", type=float,
                    help=f"time step dt gdot (default {DEFAULT_DT:g} for suspensions, 0.01 for fig12); "
                         "another step writes FIG..._dtDT.*, beside the default's")
    ap.add_argument("--friction-range", dest="friction", choices=FRICTION_RANGES, default="loaded",
                    help="which contacts have friction rows: 'loaded' (a h < 5, the pair style's "
                         "default) or 'gap' (friction out to the gap cutoff h_c = b); fig4 and "
                         "fig6 only; 'gap' writes FIG_friction_gap.*")
    ap.add_argument("--substep", type=float, metavar="E",
                    help="take the steps in which a contact's normal force would change by more than E "
                         "e-folds in sub-steps (fix fiber/inertialess substep; default: whole steps); "
                         "2 keeps the helix flocs running at dt gdot 0.004 (bench/README.md); writes FIG_substepE.*")
    ap.add_argument("--drift", type=float, metavar="D",
                    help="with --substep: take a step again in sub-steps when it leaves a joint open by more "
                         "than D segment half-lengths (fix fiber/inertialess drift; 5e-4 keeps the helix flocs' "
                         "joint gaps below 1e-3, bench/README.md); writes FIG_substepE_driftD.*")
    ap.add_argument("--scheme", choices=("heun", "euler"),
                    help="time integration of the suspensions (fix fiber/inertialess scheme; default heun, "
                         "two velocity solves per step); euler takes one per step, first order (bench/README.md "
                         "measures what it costs in accuracy); writes FIG..._euler.*")
    ap.add_argument("--reuse-factor", dest="reuse_factor", type=float, metavar="TOL",
                    help="relative residual of the solves of large friction clusters on kept factorisations "
                         "(fix fiber/inertialess reuse_factor; default that fix's 1e-12); looser tolerances make "
                         "the settled flocs cheaper (bench/README.md measures what they cost in accuracy); "
                         "writes FIG..._reuseTOL.*")
    ap.add_argument("--window-from", dest="window_from", type=float,
                    help="averaging window starts at this fraction of the strain at the earliest "
                         "(default 1/3, --quick 1/2; later if the steady state starts later)")
    ap.add_argument("--checkpoint", type=float,
                    help="strain between restart files (default 50, --quick half the strain)")
    ap.add_argument("--only", nargs="+", metavar="POINT",
                    help="run only these points, in this order (names or name prefixes, see --list)")
    ap.add_argument("--list", action="store_true", help="list the points and exit")
    ap.add_argument("--exe", nargs="?", const="auto", default=None,
                    help="run the lmp_fiber executable (default path: $FIBER_BUILD_DIR or "
                         "<repo>/build) instead of the LAMMPS Python module")
    ap.add_argument("--no-plot", action="store_true", help="skip FIG.png")
    return ap


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = _parser()
    a = ap.parse_args(argv)
    if a.jobs < 1:
        ap.error(f"--jobs = {a.jobs} must be >= 1")
    if a.nice is not None and not 1 <= a.nice <= 19:
        ap.error(f"--nice = {a.nice} must be in 1-19 (a study can only lower its priority)")
    for k in ("strain", "dt", "checkpoint"):
        v = getattr(a, k)
        if v is not None and not v > 0:
            ap.error(f"--{k} = {v} must be > 0")
    if a.seeds is not None and a.seeds < 1:
        ap.error(f"--seeds = {a.seeds} must be >= 1")
    if a.window_from is not None and not 0.0 <= a.window_from < 1.0:
        ap.error(f"--window-from = {a.window_from} must be in [0, 1)")
    if a.resume and a.overwrite:
        ap.error("--resume and --overwrite exclude each other")
    exe = a.exe
    if exe == "auto":
        from ..run import default_exe
        exe = default_exe()
    if exe and not os.path.isfile(exe):
        ap.error(f"--exe: {exe} not found; build it (cmake --build build) or give its path")
    study = get_study(a.fig)
    if a.substep is not None and not a.substep > 0:
        ap.error(f"--substep {a.substep:g}: give e-folds > 0")
    if a.reuse_factor is not None and not 0.0 < a.reuse_factor < 1.0:
        ap.error(f"--reuse-factor {a.reuse_factor:g}: give a relative residual in (0, 1)")
    if a.drift is not None and not (a.drift > 0 and a.substep):
        ap.error(f"--drift {a.drift:g}: give a bound > 0, together with --substep (it takes steps again in sub-steps)")
    opts = Options(quick=a.quick, strain=a.strain, seeds=a.seeds, dt=a.dt, friction=a.friction, substep=a.substep,
                   drift=a.drift, scheme=a.scheme, reuse_factor=a.reuse_factor,
                   jobs=a.jobs, nice=a.nice, out=a.out, resume=a.resume, overwrite=a.overwrite,
                   exe=os.path.abspath(exe) if exe else None, only=a.only,
                   window_from=a.window_from, checkpoint=a.checkpoint, plot=not a.no_plot,
                   argv=argv)
    if a.list:
        for p in study.points(opts):
            print(f"{p.name:32s} strain {p.nsteps * p.dt:g}  {p.scene.describe()}")
        return 0
    try:
        outcome = run_study(study, opts)
    except StudyError as exc:
        print(f"python3 -m lammps_fiber.study {a.fig}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    for name, why in outcome.failed:
        print(f"  FAILED {name}: {why}")
    for path in outcome.csv + ([outcome.png] if outcome.png else []):
        print(f"  wrote {path}")
    if outcome.checks:
        print("  checks" + (" (the trends a quick run can show)" if opts.quick else ""))
        for ok, text in outcome.checks:
            print(f"    {'ok  ' if ok else 'FAIL'} {text}")
    good = not outcome.failed and (not opts.quick or all(ok for ok, _ in outcome.checks))
    print(f"  {'PASS' if good else 'FAIL'}: {outcome.tag}")
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())
