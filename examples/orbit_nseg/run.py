#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Orbit period of a straight stiff fiber vs the number of segments (paper
Appendix, Fig. 12): run in.orbit_nseg for every (r_p, N_seg), measure the
period from the zero crossings of the end-to-end vector's x component,
compare with the closed form of MODEL.md 3.4 and with Cox (1971), print the
table and plot orbit_nseg.png.

    /usr/bin/python3 run.py            # LAMMPS through lammps_fiber.lammps()
    /usr/bin/python3 run.py --exe      # LAMMPS as the lmp_fiber executable
    /usr/bin/python3 run.py --rp 75 --nseg 5     # one case
    /usr/bin/python3 run.py --help

Exit code 0 if every period agrees with the closed form within --tol and, when
those cases are run, the deviations from Cox at (r_p, N_seg) = (75, 5) and
(150, 5) are the paper's 0.5 % and 11 % (to 0.1 and 0.5 percentage points).
"""

import argparse
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
from lammps_fiber import analysis, build
from lammps_fiber.run import add_exe_option, require, run_input, strain_progress

import numpy as np

HALFLEN, RE_FACTOR = 1.0, 0.7       # l = 1; r_e = 0.7 l/b = 0.7 r_p/N_seg (fix default)
P0 = (-0.3, 0.5, 0.8)               # initial fiber axis (normalised), out of the x-z plane
OUTDIR = "out"                      # per-case data, series and logs
TABLE, PNG = "orbit_nseg.dat", "orbit_nseg.png"
PAPER = {(75, 5): 0.5, (150, 5): 11.0}          # % deviation from Cox, paper Appendix
PAPER_TOL = {(75, 5): 0.1, (150, 5): 0.5}       # percentage points


def closed_form(rp, nseg):
    """(r_e of a segment, r_eff of the chain, T gdot) of MODEL.md 3.4."""
    return analysis.chain_period(rp, nseg, RE_FACTOR)


cox_period = analysis.cox_period


def case_name(rp, nseg):
    return f"rp{rp:g}_n{nseg}"


def run_case(a, rp, nseg, strain):
    """Write the data file of one straight fiber and run in.orbit_nseg; returns
    (series path, wall time)."""
    name = case_name(rp, nseg)
    data = os.path.join(OUTDIR, f"data.{name}")
    out = os.path.join(OUTDIR, f"orbit_e.{name}.dat")
    log = os.path.join(OUTDIR, f"log.{name}")
    L_fib = 2.0 * HALFLEN * nseg
    # cube of side 2L; the centroid on the lower z face, where U = gdot (z - zlo)
    # vanishes: the fiber stays (almost) put instead of crossing the periodic
    # box thousands of times
    box = 2.0 * L_fib
    build.write_single_fiber(data, nseg, rp, P0, box, halflen=HALFLEN,
                             centroid=(0.0, 0.0, -0.5 * box))
    if os.path.exists(out):
        os.remove(out)
    var = {"nseg": nseg, "strain": strain, "dt": a.dt, "every": a.every, "seff": a.seff,
           "data": data, "out": out}
    t0 = time.time()
    run_input("in.orbit_nseg", var, log, exe=a.exe, progress=strain_progress(strain, a.dt, label=name))
    return out, time.time() - t0


def plot(rows, rps):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7.5, 7.4), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    nmax = max(r["nseg"] for r in rows)
    for k, rp in enumerate(rps):
        col = f"C{k}"
        mine = [r for r in rows if r["rp"] == rp]
        n = np.array([r["nseg"] for r in mine])
        T = np.array([r["T"] for r in mine])
        Tcox = cox_period(rp)
        # closed form as a smooth line in N (r_e = 0.7 r_p / N stays > 1 here)
        nn = np.linspace(1.0, max(nmax, 10), 200)
        nn = nn[RE_FACTOR * rp / nn >= 1.0]
        Tc = np.array([float(analysis.jeffery_period_theory(
            analysis.chain_effective_aspect_ratio(RE_FACTOR * rp / x, x))) for x in nn])
        ax.plot(nn, Tc, color=col, lw=1.0, label=rf"closed form, $r_p = {rp:g}$")
        ax.axhline(Tcox, color=col, lw=1.2, ls="--", label=rf"Cox, $r_p = {rp:g}$")
        ax.plot(n, T, "o", color=col, ms=7, mfc="none", mew=1.6,
                label=rf"FIBER, $r_p = {rp:g}$")
        bx.plot(nn, 100 * (Tc / Tcox - 1), color=col, lw=1.0)
        bx.plot(n, 100 * (T / Tcox - 1), "o", color=col, ms=7, mfc="none", mew=1.6,
                label=rf"$r_p = {rp:g}$")
    first = True
    for (rp, nseg), dev in PAPER.items():
        if rp in rps:
            bx.plot([nseg], [dev], "*", color="k", ms=15, zorder=1,
                    label="paper: 0.5 %, 11 %" if first else None)
            first = False
    bx.axhline(0.0, color="0.5", lw=0.6)
    ax.set_ylabel(r"orbit period $T\dot\gamma$")
    ax.set_title(r"straight stiff fiber of $N_{seg}$ segments in shear "
                 r"(paper Fig. 12; $S_{eff} = $" + f"{rows[0]['seff']:g})", fontsize=10)
    ax.legend(fontsize=7.5, ncol=3, loc="upper center", frameon=False,
              bbox_to_anchor=(0.5, 1.0))
    lo = min(min(r["T"] for r in rows), min(cox_period(rp) for rp in rps))
    hi = max(max(r["T"] for r in rows), max(cox_period(rp) for rp in rps))
    ax.set_ylim(0.8 * lo, 1.32 * hi)
    bx.set_ylabel(r"$T/T_{\rm Cox} - 1$ (%)")
    bx.set_xlabel(r"number of segments $N_{seg}$")
    bx.legend(fontsize=7.5, ncol=4, loc="upper right", frameon=False)
    bx.set_xticks(sorted({r["nseg"] for r in rows}))
    fig.tight_layout()
    fig.savefig(PNG, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_exe_option(ap)
    ap.add_argument("--rp", type=float, nargs="+", default=[75.0, 100.0, 150.0],
                    help="fiber aspect ratios r_p (default 75 100 150)")
    ap.add_argument("--nseg", type=int, nargs="+", default=[1, 2, 3, 5, 7, 10],
                    help="numbers of segments (default 1 2 3 5 7 10)")
    ap.add_argument("--periods", type=float, default=2.0,
                    help="run length in closed-form periods (default 2: 5 zero crossings)")
    ap.add_argument("--dt", type=float, default=0.01, help="time step (default 0.01)")
    ap.add_argument("--every", type=int, default=5, help="output interval in steps (default 5)")
    ap.add_argument("--seff", type=float, default=0.2, help="hinge stiffness S_eff (default 0.2)")
    ap.add_argument("--tol", type=float, default=1e-3,
                    help="pass tolerance on |T/T_closed - 1| (default 1e-3)")
    ap.add_argument("--no-plot", action="store_true", help="skip orbit_nseg.png")
    a = ap.parse_args()
    require(ap, a, positive=("periods", "dt", "seff", "tol"), counts=("every",))
    if any(n < 1 for n in a.nseg):
        ap.error("--nseg values must be >= 1")
    if a.periods < 0.6:
        ap.error("--periods must be >= 0.6 (two zero crossings of e_x)")
    for rp in a.rp:
        for n in a.nseg:
            if not RE_FACTOR * rp / n >= 1.0:
                ap.error(f"r_p = {rp:g}, N_seg = {n}: segment spheroid r_e = 0.7 r_p/N_seg "
                         f"= {RE_FACTOR * rp / n:.3g} < 1")
    os.chdir(HERE)
    os.makedirs(OUTDIR, exist_ok=True)
    rps = sorted(set(a.rp))
    nsegs = sorted(set(a.nseg))
    how = "lmp_fiber executable" if a.exe else "Python module lammps_fiber"

    print(f"FIBER orbit period vs N_seg: one straight fiber, l = {HALFLEN:g}, b = l N_seg / r_p, "
          f"r_e = 0.7 r_p/N_seg, S_eff = {a.seff:g} (implicit hinges)")
    p0 = np.asarray(P0) / np.linalg.norm(P0)
    print(f"  start axis ({p0[0]:.4f}, {p0[1]:.4f}, {p0[2]:.4f}), shear rate 1, dt {a.dt:g}, "
          f"scheme euler, {a.periods:g} closed-form periods per case, via the {how}")

    rows, wall_total, t_all = [], 0.0, time.time()
    for rp in rps:
        for n in nsegs:
            r_e, r_eff, Tc = closed_form(rp, n)
            strain = round(a.periods * Tc + 2.0, 2)
            out, wall = run_case(a, rp, n, strain)
            wall_total += wall
            d = analysis.load_columns(out)
            t, e = d[:, 0], d[:, 1:4]
            T, cross = analysis.period_from_crossings(t, e[:, 0])
            # Jeffery orbit constant of the end-to-end direction with r_eff: its
            # change over the run is the orbit drift of the (first-order) Euler
            # scheme
            C = analysis.orbit_constant(e / np.linalg.norm(e, axis=1)[:, None], r_eff)
            rows.append({"rp": rp, "nseg": n, "r_e": r_e, "r_eff": r_eff, "T": T, "Tc": Tc,
                         "Tcox": cox_period(rp), "ncross": len(cross), "steps":
                         int(round(strain / a.dt)), "wall": wall, "dtheta": d[:, 4].max(),
                         "gap": d[:, 5].max(), "psi": d[:, 6].max(), "seff": a.seff,
                         "dC": C[-1] / C[0] - 1.0})

    print(f"  {len(rows)} runs, {sum(r['steps'] for r in rows)} steps in all: "
          f"{wall_total:.1f} s of LAMMPS\n")
    hdr = (f"  {'r_p':>4s} {'N':>3s} {'r_e,s':>6s} {'r_eff':>6s} {'T model':>9s} "
           f"{'closed form':>11s} {'rel.err':>9s} {'T Cox':>7s} {'vs Cox':>8s} "
           f"{'paper':>6s} {'max|psi|':>9s} {'max gap':>8s} {'dC/C':>7s}")
    print(hdr)
    ok = True
    lines = ["# r_p N_seg r_e_s r_eff T_model T_closed rel_err T_cox dev_cox_percent "
             "max_psi max_gap zero_crossings orbit_constant_change  (FIBER examples/orbit_nseg)"]
    for r in rows:
        err = r["T"] / r["Tc"] - 1.0
        dev = 100.0 * (r["T"] / r["Tcox"] - 1.0)
        key = (int(round(r["rp"])), r["nseg"])
        paper = f"{PAPER[key]:5.1f}%" if key in PAPER else ""
        good = math.isfinite(err) and abs(err) < a.tol
        if key in PAPER:
            good = good and abs(dev - PAPER[key]) <= PAPER_TOL[key]
        ok = ok and good
        print(f"  {r['rp']:4g} {r['nseg']:3d} {r['r_e']:6.2f} {r['r_eff']:6.2f} {r['T']:9.3f} "
              f"{r['Tc']:11.3f} {err:+9.1e} {r['Tcox']:7.2f} {dev:+7.2f}% {paper:>6s} "
              f"{r['psi']:9.1e} {r['gap']:8.1e} {100 * r['dC']:+6.2f}%{'' if good else '  <-- FAIL'}")
        lines.append(f"{r['rp']:g} {r['nseg']} {r['r_e']:.6g} {r['r_eff']:.8g} {r['T']:.8g} "
                     f"{r['Tc']:.8g} {err:.4e} {r['Tcox']:.8g} {dev:.5f} {r['psi']:.4e} "
                     f"{r['gap']:.4e} {r['ncross']} {r['dC']:.4e}")
    with open(TABLE, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n  T model: from the zero crossings of e_x, e = sum_i p_i (least-squares fit, "
          "crossings T/2 apart);")
    print("  closed form: T gdot = 2 pi (r_eff + 1/r_eff), r_eff^2 = r_e^2 + (N^2-1)/4 "
          "(r_e^2+1) Y^A/Y^C (MODEL.md 3.4);")
    print("  vs Cox: T/T_Cox - 1, T_Cox gdot = 2 pi (r_e + 1/r_e), r_e = 1.24 r_p/sqrt(ln r_p); "
          "paper: the Appendix's values;")
    print("  max|psi|: largest hinge deviation (rad), max gap: largest joint gap (f_joint[3], "
          "after the post-step projection), over the run;")
    print("  dC/C: change of the Jeffery orbit constant C = sqrt(e_x^2 + r_eff^2 e_z^2)/|e_y| "
          "over the run (Euler drift, O(dt))")
    for key in PAPER:
        r = [x for x in rows if (int(round(x["rp"])), x["nseg"]) == key]
        if r:
            dev = 100.0 * (r[0]["T"] / r[0]["Tcox"] - 1.0)
            print(f"  r_p = {key[0]}, N_seg = {key[1]}: model period {dev:+.2f} % from Cox "
                  f"(paper: {PAPER[key]:g} %)")
    if not a.no_plot:
        plot(rows, rps)
        print(f"\n  wrote {PNG}, {TABLE} and {OUTDIR}/ (data files, e(t) series, logs)")
    else:
        print(f"\n  wrote {TABLE} and {OUTDIR}/")
    print(f"  total run time {time.time() - t_all:.1f} s")
    print(f"\n  {'PASS' if ok else 'FAIL'}: periods within {a.tol:g} of the closed form"
          + (", paper's deviations from Cox reproduced" if any(
              (int(round(r['rp'])), r['nseg']) in PAPER for r in rows) else ""))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
