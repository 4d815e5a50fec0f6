#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Tests of the study driver (python3 -m lammps_fiber.study): --help lists
every study; an interrupted study continued with --resume gives the run of an
uninterrupted one; existing points are neither overwritten nor mixed with
another run; the CSV header names the version and the strain; the progress
line stays off when the output is not a terminal. A plain script:

    FIBER_BUILD_DIR=<build dir> PYTHONPATH=<repo>/python /usr/bin/python3 tests/python/test_study.py
"""

import os
import signal
import subprocess
import sys
import time

from harness import PY, SUB_ENV, TMP, check, main, run_sub, test

import numpy as np

from lammps_fiber import analysis
from lammps_fiber.study import STUDIES
from lammps_fiber.study.point import part_files
from lammps_fiber.study.report import default_range_rows, read_csv, sub_step_variants, write_csv
from lammps_fiber.study.scene import SERIES_COLUMNS

# one U-fiber point of the quick fig6 set, five checkpoints over strain 5
POINT = ["fig6", "--quick", "--only", "u_mu5", "--checkpoint", "1", "--no-plot"]


def study(args, timeout=300):
    return run_sub([PY, "-m", "lammps_fiber.study"] + args, timeout=timeout)


def series(out):
    d = os.path.join(out, "fig6", "u_mu5_s1")
    return analysis.merge_parts([analysis.load_columns(f) for f in part_files(d, "series")]), d


@test
def test_help_lists_the_studies():
    r = study(["--help"])
    check("--help exits 0 and lists fig4 ... fig12 with the paper's results",
          r.returncode == 0 and all(f"  {s} " in r.stdout for s in STUDIES) and "paper:" in r.stdout,
          r.stderr[-300:])


@test
def test_resume_continues_an_interrupted_study():
    a = os.path.join(TMP, "whole")
    r = study(POINT + ["--out", a])
    check("uninterrupted point runs (exit 0)", r.returncode == 0, r.stdout[-500:] + r.stderr[-500:])
    check("no carriage return in the output when it is not a terminal", "\r" not in r.stdout)
    b = os.path.join(TMP, "broken")
    proc = subprocess.Popen([PY, "-m", "lammps_fiber.study"] + POINT + ["--out", b], env=SUB_ENV,
                            cwd=TMP, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    d = os.path.join(b, "fig6", "u_mu5_s1")
    t0 = time.time()
    while time.time() - t0 < 120:
        if os.path.isdir(d) and any(f.startswith("restart.") and f.endswith(".lmp") and f != "restart.tmp"
                                    for f in os.listdir(d)):
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)          # as Ctrl-C: the driver stops its workers
    out, _ = proc.communicate(timeout=60)
    interrupted = not os.path.exists(os.path.join(d, "done.json"))
    check("interrupting the driver (SIGINT) stops the point before its end", interrupted,
          out[-400:])
    check("the interrupted driver says how to continue (--resume)", "--resume" in out, out[-400:])
    r = study(POINT + ["--out", b])
    check("running again without --resume refuses to touch the points (exit 2)",
          r.returncode == 2 and "--resume" in r.stderr, r.stderr[-300:])
    r = study(POINT + ["--out", b, "--strain", "6", "--resume"])
    check("--resume refuses a point directory that holds another run (exit 2)",
          r.returncode == 2 and "different run" in r.stderr, r.stderr[-300:])
    r = study(POINT + ["--out", b, "--resume"])
    check("--resume finishes the study (exit 0)", r.returncode == 0, r.stdout[-500:] + r.stderr[-500:])
    sa, _ = series(a)
    sb, db = series(b)
    parts = len(part_files(db, "series"))
    check("the resumed point ran in more than one part", parts >= 2, f"{parts} parts")
    same_steps = sa.shape == sb.shape and np.array_equal(sa[:, 0], sb[:, 0])
    check("resumed and uninterrupted runs have the same samples", same_steps, f"{sa.shape} {sb.shape}")
    if same_steps:
        # the trajectory continues bitwise from the restart file, and at a
        # restart step merge_parts keeps the sample of the step that wrote it
        check("every sample of the resumed run is bitwise equal to the uninterrupted one",
              np.array_equal(sa, sb),
              f"max difference {np.max(np.abs(sa - sb)):.3e}" if sa.shape == sb.shape else "")
    ha, ra = read_csv(os.path.join(a, "fig6.csv"))
    hb, rb = read_csv(os.path.join(b, "fig6.csv"))
    check("the CSV header names the FIBER version, the strain and the window",
          any(h.startswith("FIBER ") for h in ha) and any("strain per point 5" in h for h in ha)
          and any("averages over strain" in h for h in ha), "\n".join(ha[:3]))
    ea, eb = float(ra[0]["eta_sp"]), float(rb[0]["eta_sp"])
    check("eta_sp of the resumed study equals the uninterrupted one", ea == eb, f"{ea} {eb}")


def run_variant(name, args, tag, keywords):
    """Fig. 6's point u_mu5 at strain 2 with the options args, into TMP/name:
    checks that it runs and that its fix fiber/inertialess line ends in
    keywords; returns the output directory and the header of TAG.csv."""
    out = os.path.join(TMP, name)
    r = study(["fig6", "--quick", "--only", "u_mu5", "--no-plot", "--strain", "2", *args, "--out", out])
    check(f"a study with {' '.join(args)} runs (exit 0)", r.returncode == 0, r.stdout[-500:] + r.stderr[-500:])
    with open(os.path.join(out, tag, "u_mu5_s1", "in.part0")) as f:
        text = f.read()
    check(f"the point's fix fiber/inertialess has {keywords}",
          f"fix             move all fiber/inertialess eta0 1.0 {keywords}\n" in text)
    head, _ = read_csv(os.path.join(out, tag + ".csv"))
    return out, head


@test
def test_substep_reaches_the_input_and_the_header():
    out, head = run_variant("substep", ["--substep", "2"], "fig6_substep2", "substep 2")
    check("the CSV header names the sub-steps", any("fix fiber/inertialess substep 2" in h for h in head),
          "\n".join(head))
    r = study(["fig6", "--quick", "--only", "u_mu5", "--no-plot", "--strain", "2", "--out", out, "--resume"])
    check("whole steps in the same directory are a study of their own (exit 0)", r.returncode == 0,
          r.stdout[-500:] + r.stderr[-500:])
    whole, _ = read_csv(os.path.join(out, "fig6.csv"))
    sub, _ = read_csv(os.path.join(out, "fig6_substep2.csv"))
    check("... beside the sub-stepped one, which it leaves as it was",
          any("none (whole steps)" in h for h in whole) and sub == head, "\n".join(whole))
    r = study(["fig6", "--quick", "--only", "u_mu5", "--strain", "1", "--out", os.path.join(TMP, "short")])
    check("a strain too short for the steady-state detection is refused (exit 2, says how long)",
          r.returncode == 2 and "--strain 2 or more" in r.stderr and "Traceback" not in r.stderr, r.stderr[-300:])
    r = study(["fig6", "--quick", "--substep", "0"])
    check("--substep 0 is refused (exit 2)", r.returncode == 2 and "--substep" in r.stderr, r.stderr[-300:])


@test
def test_drift_reaches_the_input_and_the_header():
    _, head = run_variant("drift", ["--substep", "2", "--drift", "5e-4"], "fig6_substep2_drift0.0005",
                          "substep 2 drift 0.0005")
    check("the CSV header names the drift bound", any("substep 2 drift 0.0005" in h for h in head), "\n".join(head))
    r = study(["fig6", "--quick", "--drift", "5e-4"])
    check("--drift without --substep is refused (exit 2)", r.returncode == 2 and "--drift" in r.stderr, r.stderr[-300:])


@test
def test_scheme_euler_reaches_the_input_and_the_header():
    _, head = run_variant("euler", ["--substep", "2", "--drift", "5e-4", "--scheme", "euler"],
                          "fig6_substep2_drift0.0005_euler", "scheme euler substep 2 drift 0.0005")
    check("the CSV header names the scheme", "time integration: fix fiber/inertialess scheme euler" in head,
          "\n".join(head))


@test
def test_reuse_factor_reaches_the_input_and_the_header():
    out, head = run_variant("reuse", ["--substep", "2", "--reuse-factor", "1e-4"], "fig6_substep2_reuse0.0001",
                            "substep 2 reuse_factor 0.0001")
    check("the CSV header names the tolerance", "kept factorisations: fix fiber/inertialess reuse_factor 0.0001" in head,
          "\n".join(head))
    for bad in ("0", "1", "-1e-4"):
        r = study(["fig6", "--quick", "--reuse-factor", bad])
        check(f"--reuse-factor {bad} is refused (exit 2)", r.returncode == 2 and "--reuse-factor" in r.stderr,
              r.stderr[-300:])
    from lammps_fiber.study import fig6
    from lammps_fiber.study.base import Options
    got = fig6.STUDY.tag(Options(substep=2.0, drift=5e-4, scheme="euler", reuse_factor=1e-6, dt=0.008))
    check("the tolerance has its own tag, before the time step's",
          got == "fig6_substep2_drift0.0005_euler_reuse1e-06_dt0.008", got)
    cols = ["mu_s", "eta_sp"]
    write_csv(os.path.join(out, "fig5_substep2.csv"), cols, [{"mu_s": 20.0, "eta_sp": 1.5}],
              ["sub-steps: fix fiber/inertialess substep 2"])
    write_csv(os.path.join(out, "fig5_substep2_reuse0.0001.csv"), cols, [{"mu_s": 20.0, "eta_sp": 1.6}],
              ["sub-steps: fix fiber/inertialess substep 2"])
    a = sub_step_variants(os.path.join(out, "fig5_substep2.png"), "fig5")
    check("the default tolerance's figure labels the other tolerance's table with it",
          a == [("substep 2, reuse_factor 0.0001", [{"mu_s": 20.0, "eta_sp": 1.6}])], repr(a))


@test
def test_a_figure_finds_the_other_sub_step_setting_beside_it():
    out = os.path.join(TMP, "variants")
    cols = ["theta_eq", "eta_sp"]
    write_csv(os.path.join(out, "fig5.csv"), cols, [{"theta_eq": 0.4, "eta_sp": 0.3}],
              ["sub-steps: none (whole steps)"])
    write_csv(os.path.join(out, "fig5_substep2.csv"), cols, [{"theta_eq": 0.5, "eta_sp": 0.9}],
              ["sub-steps: fix fiber/inertialess substep 2"])
    write_csv(os.path.join(out, "fig6.csv"), cols, [{"theta_eq": 0.1, "eta_sp": 0.1}], ["sub-steps: none (whole steps)"])
    a = sub_step_variants(os.path.join(out, "fig5_substep2.png"), "fig5")
    b = sub_step_variants(os.path.join(out, "fig5.png"), "fig5")
    check("the sub-stepped figure finds the whole steps, and only those",
          a == [("whole steps", [{"theta_eq": 0.4, "eta_sp": 0.3}])], repr(a))
    check("the whole-step figure finds the sub-steps", b == [("substep 2", [{"theta_eq": 0.5, "eta_sp": 0.9}])], repr(b))
    write_csv(os.path.join(out, "fig5.csv"), cols, [{"theta_eq": 0.4, "eta_sp": 0.3}], ["a table from before --substep"])
    c = sub_step_variants(os.path.join(out, "fig5_substep2.png"), "fig5")
    check("a table without a sub-steps line is whole steps", c and c[0][0] == "whole steps", repr(c))


@test
def test_another_time_step_is_a_variant_of_its_own():
    # a run at another dt writes its own points, CSV and figure (a run into
    # the same --out must not replace the default step's kept points), and
    # a figure beside it labels it with its step
    from lammps_fiber.study import fig6, fig12
    from lammps_fiber.study.base import Options
    cases = [(fig6.STUDY, Options(substep=2.0, drift=5e-4), "fig6_substep2_drift0.0005"),
             (fig6.STUDY, Options(substep=2.0, drift=5e-4, dt=0.004), "fig6_substep2_drift0.0005"),
             (fig6.STUDY, Options(substep=2.0, drift=5e-4, dt=0.008), "fig6_substep2_drift0.0005_dt0.008"),
             (fig6.STUDY, Options(dt=0.002, friction="gap"), "fig6_friction_gap_dt0.002"),
             (fig12.STUDY, Options(dt=0.01), "fig12"), (fig12.STUDY, Options(dt=0.004), "fig12_dt0.004")]
    for study, opts, want in cases:
        got = study.tag(opts)
        check(f"{study.name} with dt {opts.dt}: tag {want}", got == want, got)
    out = os.path.join(TMP, "dt_variants")
    cols = ["mu_s", "eta_sp"]
    write_csv(os.path.join(out, "fig5_substep2.csv"), cols, [{"mu_s": 20.0, "eta_sp": 1.5}],
              ["sub-steps: fix fiber/inertialess substep 2"])
    write_csv(os.path.join(out, "fig5_substep2_dt0.008.csv"), cols, [{"mu_s": 20.0, "eta_sp": 1.4}],
              ["sub-steps: fix fiber/inertialess substep 2"])
    a = sub_step_variants(os.path.join(out, "fig5_substep2.png"), "fig5")
    check("the default step's figure labels the other step's table with it",
          a == [("substep 2, dt gdot 0.008", [{"mu_s": 20.0, "eta_sp": 1.4}])], repr(a))


@test
def test_a_gap_range_figure_finds_the_default_range_table_of_its_sub_step_setting():
    from lammps_fiber.study import fig6
    from lammps_fiber.study.base import Options
    out = os.path.join(TMP, "ranges")
    cols = ["shape", "mu_s", "eta_sp"]
    write_csv(os.path.join(out, "fig6_substep2.csv"), cols, [{"shape": "helix", "mu_s": 0.0, "eta_sp": 0.2}], [])
    write_csv(os.path.join(out, "fig6.csv"), cols, [{"shape": "helix", "mu_s": 0.0, "eta_sp": 0.9}], [])
    gap = Options(friction="gap", substep=2.0)
    a = default_range_rows(os.path.join(out, "fig6_friction_gap_substep2.png"), fig6.STUDY, gap)
    check("the gap figure reads the default range with the same sub-steps, labels as text",
          a == [{"shape": "helix", "mu_s": 0.0, "eta_sp": 0.2}], repr(a))
    b = default_range_rows(os.path.join(out, "fig6_substep2.png"), fig6.STUDY, Options(substep=2.0))
    c = default_range_rows(os.path.join(out, "fig6_friction_gap_drift0.001.png"), fig6.STUDY,
                           Options(friction="gap", substep=None, drift=1e-3))
    check("a default-range figure draws no other range; a missing table gives none", b == [] and c == [],
          repr((b, c)))
    # both figures draw a gap run beside the default one, taking mu_s 0 from it
    from lammps_fiber.study import fig4
    from lammps_fiber.study.base import Table
    common = {"eta_sp_err": 0.001, "floc": 0.0, "n_c": 0.5, "n_c_loaded": 0.1, "strain": 10.0}
    for study, key, system, own_mu in ((fig6.STUDY, "shape", "helix", [5.0]),
                                       (fig4.STUDY, "system", "u0.1", [20.0])):
        def row(mu, eta):
            return dict(common, **{key: system, "mu_s": mu, "nl3": 20.0, "eta_sp": eta})
        ref = [row(0.0, 0.2), row(own_mu[0], 0.3)]
        write_csv(os.path.join(out, f"{study.name}.csv"), list(ref[0]), ref, [])
        png = os.path.join(out, f"{study.name}_friction_gap.png")
        study.plot(Options(friction="gap"), [Table("", [], [row(m, 0.4) for m in own_mu])], {}, png)
        check(f"{study.name}: the gap figure is drawn with the default range beside it", os.path.getsize(png) > 0)


@test
def test_nice_workers_run_at_that_niceness_in_their_own_session():
    import subprocess
    from lammps_fiber.study.driver import lowered_priority
    probe = ("import os; g = open('/proc/self/autogroup').read().split() if os.path.exists('/proc/self/autogroup') "
             "else ['', 'nice', 'none']; print(os.nice(0), os.getsid(0) == os.getpid(), g[-1])")
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, start_new_session=True,
                       preexec_fn=lowered_priority(7))
    nice, own_session, group = r.stdout.split()
    check("a worker runs at the niceness asked for, in a session of its own",
          int(nice) == max(7, os.nice(0)) and own_session == "True", r.stdout + r.stderr)
    check("its autogroup (where the kernel has one) gets that niceness too", group in ("7", "none"), r.stdout)
    bad = study(["fig5", "--nice", "0"])
    check("--nice outside 1-19 is refused (exit 2)", bad.returncode == 2 and "--nice" in bad.stderr,
          bad.stderr[-300:])


@test
def test_fig9_fits_scale_with_their_misfit_and_report_the_common_range():
    # exact lines sigma = a(Phi) + 0.05 / S_eff with a = 100 Phi^3: intercepts
    # and beta come back exactly; Phi 0.005 lacks 1/S_eff 400, so the common
    # range ends at 200; a bent line (chi2/dof > 1) gets errors scaled by
    # sqrt(chi2/dof)
    from lammps_fiber.study import fig9
    stress = []
    for phi in (0.002, 0.003, 0.005):
        for inv in (20.0, 50.0, 100.0, 200.0, 400.0):
            if phi == 0.005 and inv == 400.0:
                continue
            stress.append({"phi_volume": phi, "nl3": 1.0, "strain": 10.0, "inv_seff": inv,
                           "stress": 100.0 * phi ** 3 + 0.05 * inv, "stress_err": 0.01})
    rows = [fig9._bingham_row(phi, [r for r in stress if r["phi_volume"] == phi]) for phi in (0.002, 0.003, 0.005)]
    check("exact lines: the intercepts are 100 Phi^3",
          all(abs(r["intercept"] / (100.0 * r["phi_volume"] ** 3) - 1.0) < 1e-6 for r in rows), repr(rows))
    fit = fig9._beta_fit(rows)
    check("exact lines: beta = 3", fit is not None and abs(fit.beta - 3.0) < 1e-6, repr(fit))
    bent = [dict(r, stress=r["stress"] * (1.0 - 1e-4 * r["inv_seff"])) for r in stress if r["phi_volume"] == 0.002]
    plain = analysis.bingham_fit([r["inv_seff"] for r in bent], [r["stress"] for r in bent],
                                 [r["stress_err"] / 1.96 for r in bent])
    row = fig9._bingham_row(0.002, bent)
    k = (plain.chi2 / plain.dof) ** 0.5
    check("a bent line: chi2/dof > 1 and the intercept's error scaled by its square root",
          k > 1.0 and abs(row["intercept_err"] - k * plain.intercept_err) < 1e-12 * row["intercept_err"],
          f"{k} {row['intercept_err']} {plain.intercept_err}")
    common, crows, cfit = fig9._common_range_fits(rows, stress)
    check("the common range is the 1/S_eff every Phi has", common == [20.0, 50.0, 100.0, 200.0], repr(common))
    check("exact lines: the same intercepts and beta = 3 on the common range",
          all(c["n_points"] == 4 and abs(c["intercept"] - r["intercept"]) < 1e-9 for c, r in zip(crows, rows))
          and abs(cfit.beta - 3.0) < 1e-6, repr(crows))


@test
def test_kept_points_reduce_again_without_their_directories():
    import shutil
    a = os.path.join(TMP, "kept_a")
    args = ["fig6", "--quick", "--only", "u_mu5", "--no-plot", "--strain", "2"]
    r = study(args + ["--out", a])
    check("a point runs and is kept (exit 0, fig6_points.json)",
          r.returncode == 0 and os.path.exists(os.path.join(a, "fig6_points.json")), r.stdout[-500:] + r.stderr[-500:])
    b = os.path.join(TMP, "kept_b")
    os.makedirs(b)
    shutil.copy(os.path.join(a, "fig6_points.json"), b)
    r = study(args + ["--out", b])
    _, rows_a = read_csv(os.path.join(a, "fig6.csv"))
    head_b, rows_b = read_csv(os.path.join(b, "fig6.csv"))
    check("only the kept file: the point is not run again and gives the same row",
          r.returncode == 0 and not os.path.exists(os.path.join(b, "fig6", "u_mu5_s1")) and rows_a == rows_b
          and "taken from fig6_points.json" in r.stdout, r.stdout[-500:] + r.stderr[-500:])
    check("the header says which points are kept and what ran them",
          any("1 of the 1 points from fig6_points.json" in h and "run by: FIBER" in h for h in head_b), "\n".join(head_b))
    r = study(args + ["--out", b, "--window-from", "0.25"])
    check("another averaging window of a kept point is refused, with the window it has (exit 2)",
          r.returncode == 2 and "--window-from 0.5" in r.stderr and "Traceback" not in r.stderr, r.stderr[-400:])
    c = os.path.join(TMP, "kept_c")
    os.makedirs(c)
    shutil.copy(os.path.join(a, "fig6_points.json"), c)
    r = study(["fig6", "--quick", "--only", "u_mu5", "--no-plot", "--strain", "3", "--out", c])
    check("a kept entry of another run (strain 2, not 3) is not used: the point runs",
          r.returncode == 0 and os.path.exists(os.path.join(c, "fig6", "u_mu5_s1", "done.json")), r.stdout[-500:])


@test
def test_the_floc_criterion_decides_only_outside_the_error_of_g():
    from lammps_fiber.study.base import Options
    from lammps_fiber.study.kept import KeptPoint
    from lammps_fiber.study.rows import combine
    from lammps_fiber.study import get_study
    pts = [p for p in get_study("fig6").points(Options()) if p.params["seed"] == 1][:5]
    base = {"eta_sp": 0.1, "n1": 0.0, "n_c": 1.0, "n_c_loaded": 0.5, "sticking_per_fiber": 0.1,
            "mean_dtheta": 0.0, "eta_sp_sb": float("nan"), "eta_sp_err": 0.01, "n1_err": 0.01,
            "largest_cluster_frac": 0.1, "strain": 5.0, "window_from": 2.5, "window_to": 5.0, "steady": 1,
            "n_fibers": 20, "cost_s_per_strain": 0.1}
    cases = [(33.0, 2.0, 50.0, 1), (0.7, 0.6, 50.0, 0), (3.2, 4.0, 50.0, None), (5.0, 1.0, 5.0, None),
             (2.5, 0.4, 50.0, 0)]
    results = {p.name: KeptPoint({"spec": p.to_dict(), "values": dict(base, g_001L=g, g_001L_err=e, floc_pairs=n)})
               for p, (g, e, n, _) in zip(pts, cases)}
    rows = [r for _, r in combine(pts, results, lambda q: (q["shape"], q["mu_s"]))]
    got = [None if r["floc"] != r["floc"] else r["floc"] for r in rows]
    check("floc: 1 (33 +- 2), 0 (0.7 +- 0.6), undecided (3.2 +- 4: 3 within the error; 5 +- 1 with 5 ideal "
          "pairs), 0 (2.5 +- 0.4)", got == [c[3] for c in cases], repr(got))


@test
def test_fig9_reduces_kept_points_and_a_phi_with_one_point_has_no_line():
    # exact Bingham lines stress = 100 Phi^3 + 0.05/S_eff at Phi 0.002-0.007
    # (stress = eta_sp / S_eff), and Phi 0.01 at 1/S_eff 100 only
    from lammps_fiber.study import get_study
    from lammps_fiber.study.base import Options
    from lammps_fiber.study.kept import KeptPoint
    st, opts = get_study("fig9"), Options(substep=2.0, drift=5e-4)
    pts = [p for p in st.points(opts) if p.params["seed"] == 1
           and (p.scene.phi_volume < 0.0099 or p.params["inv_seff"] == 100.0)]
    results = {}
    for p in pts:
        phi, inv = p.scene.phi_volume, p.params["inv_seff"]
        eta = (100.0 * phi ** 3 + 0.05 * inv) / inv
        v = {"eta_sp": eta, "eta_sp_err": 1e-3 * eta, "n1": 0.0, "n1_err": 0.0, "n_c": 1.0, "n_c_loaded": 0.5,
             "sticking_per_fiber": 0.1, "mean_dtheta": 0.0, "eta_sp_sb": float("nan"), "g_001L": 0.5,
             "g_001L_err": 0.1, "floc_pairs": 50.0, "largest_cluster_frac": 0.01, "strain": 1500.0,
             "window_from": 500.0, "window_to": 1500.0, "steady": 1, "n_fibers": 100, "cost_s_per_strain": 0.1}
        results[p.name] = KeptPoint({"spec": p.to_dict(), "values": v})
    rows = st.reduce(opts, pts, results)[0].rows
    one = [r for r in rows if r["phi_volume"] == 0.01][0]
    check("Phi 0.01 with one point: no line", one["n_points"] == 1 and "intercept" not in one, repr(one))
    check("beta = 3 from the four lines, on their full and on their common range (all five 1/S_eff)",
          abs(rows[0]["beta"] - 3.0) < 1e-6 and abs(rows[0]["beta_common"] - 3.0) < 1e-6
          and rows[0]["common_inv_seff_max"] == 400.0, repr(rows[0]))


@test
def test_only_runs_the_points_in_the_order_given():
    from types import SimpleNamespace as P
    from lammps_fiber.study.driver import only_order
    pts = [P(name=n) for n in ("a_mu0_s1", "a_mu20_s1", "b_mu0_s1", "b_mu20_s1", "c_mu0_s1")]
    got = [p.name for p in only_order(pts, ["c_mu0_s1", "b_", "a_mu0"])]
    check("--only runs its points in the order given, a prefix's points in the study's order",
          got == ["c_mu0_s1", "b_mu0_s1", "b_mu20_s1", "a_mu0_s1"] and len(got) == 4, repr(got))


@test
def test_a_cost_limited_point_runs_to_its_strain_unless_told_otherwise():
    from lammps_fiber.study.base import Options
    from lammps_fiber.study.fig7 import COST_LIMITED_STRAIN, STUDY as FIG7
    short = {f"rp{rp:g}_rate{x:g}_s1": s for (rp, x), s in COST_LIMITED_STRAIN.items()}
    pts = FIG7.points(Options())
    got = {p.name: (p.strain, p.checkpoint) for p in pts}
    check("Fig. 7 by default: the cost-limited points run to their strain, the others to 1500",
          short and all(got[n][0] == s for n, s in short.items())
          and all(v[0] == 1500.0 for n, v in got.items() if n not in short), repr({n: got[n] for n in short}))
    check("... with checkpoints every 50 strain units (at most the strain)",
          all(v[1] == min(50.0, v[0]) for v in got.values()), repr(sorted(set(got.values()))))
    told = {p.name: p.strain for p in FIG7.points(Options(strain=400.0))}
    check("--strain decides for every point", set(told.values()) == {400.0}, repr(set(told.values())))
    quick = {p.strain for p in FIG7.points(Options(quick=True))}
    check("--quick runs the quick strain", quick == {FIG7.quick_strain}, repr(quick))

if __name__ == "__main__":
    sys.exit(main())
