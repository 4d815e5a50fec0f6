#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Shear a suspension of flexible, frictional fibers (the base scene of
Switzer & Klingenberg 2003) for a short strain: build it, run in.suspension
in parts, print eta_sp, <n_c> and the sticking contacts over strain, plot
suspension.png.

    /usr/bin/python3 run.py            # LAMMPS through lammps_fiber.lammps(), a line per part
    /usr/bin/python3 run.py --exe      # one run of the lmp_fiber executable, the table after it
    /usr/bin/python3 run.py --help

Exit code 0 if the run is sound (joint drift per step < 1e-3 l), contacts
stick (mu_s > 0) and eta_sp is finite with a positive mean.
"""

import argparse
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
try:
    import lammps_fiber    # noqa: F401
except ImportError:
    sys.path.insert(0, os.path.join(REPO, "python"))
import lammps_fiber
from lammps_fiber import analysis, build, render
from lammps_fiber.run import add_exe_option, require, run_input

import numpy as np

NSEG, RP, HALFLEN = 5, 75.0, 1.0
DATA, OUT, LOG, PNG = "data.suspension", "suspension.dat", "log.suspension", "suspension.png"
SNAP, FIBERS_PNG = "suspension.dump", "suspension_fibers.png"
COLS = ["step", "eta", "n1", "nc", "stick", "slide", "largest", "gap"]
GAP_TOL = 1e-3       # joint drift of one step before its projection, in l


def table_line(a, s, t0, t1, nfib, wall):
    sel = (s["strain"] > t0) & (s["strain"] <= t1 + 1e-9)
    m = {k: float(np.mean(s[k][sel])) for k in ("eta", "n1", "nc", "stick", "slide")}
    return (f"  {t0:5.1f}-{t1:5.1f}  {m['eta']:8.4f}  {m['n1']:8.4f}  {2 * m['nc'] / nfib:6.3f}  "
            f"{m['stick']:7.1f}  {m['slide']:7.1f}  {s['largest'][sel].max():5.0f}/{nfib * NSEG}"
            + (f"  {wall:6.1f}" if wall is not None else ""))


def load(a):
    d = analysis.load_columns(OUT)
    s = {k: d[:, i] for i, k in enumerate(COLS)}
    s["strain"] = s["step"] * a.dt
    return s


def plot(s, a, nfib):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx, cx) = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    t = s["strain"][1:]
    ax.plot(t, s["eta"][1:], lw=0.8, color="C0")
    ax.set_ylabel(r"$\eta_{sp}$")
    bx.plot(t, 2 * s["nc"][1:] / nfib, lw=0.8, color="C1", label=r"$h < b$ (gap cutoff)")
    bx.plot(t, 2 * (s["stick"][1:] + s["slide"][1:]) / nfib, lw=0.8, color="C2",
            label=r"with friction rows ($h < b/4$)")
    bx.set_ylabel(r"contacts per fiber $\langle n_c\rangle$")
    bx.legend(fontsize=8, frameon=False)
    cx.plot(t, s["stick"][1:], lw=0.8, color="C3", label="sticking")
    cx.plot(t, s["slide"][1:], lw=0.8, color="C4", label="sliding")
    cx.set_ylabel("contacts")
    cx.set_xlabel(r"strain $\dot\gamma t$")
    cx.legend(fontsize=8, frameon=False)
    ax.set_title(rf"{nfib} fibers, $N_{{seg}}$ = {NSEG}, $r_p$ = {RP:g}, $\theta_{{eq}}$ = {a.theta:g}, "
                 rf"$nL^3$ = {a.nl3:g}, $S_{{eff}}$ = {a.seff:g}, $\mu_s$ = {a.mu:g}", fontsize=9)
    fig.tight_layout()
    fig.savefig(PNG, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_exe_option(ap)
    ap.add_argument("--strain", type=float, default=30.0, help="total strain (default 30)")
    ap.add_argument("--part", type=float, default=2.0,
                    help="strain per printed line (default 2)")
    ap.add_argument("--mu", type=float, default=20.0, help="static friction mu_s (default 20)")
    ap.add_argument("--theta", type=float, default=0.1, help="theta_eq of the U shape (default 0.1)")
    ap.add_argument("--nl3", type=float, default=20.0, help="concentration nL^3 (default 20)")
    ap.add_argument("--zeta", type=float, default=2.0, help="cell side / L (default 2)")
    ap.add_argument("--seff", type=float, default=0.05, help="S_eff (default 0.05)")
    ap.add_argument("--dt", type=float, default=0.004, help="time step dt gdot (default 0.004)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the configuration (default 1)")
    ap.add_argument("--no-plot", action="store_true", help="skip suspension.png")
    a = ap.parse_args()
    require(ap, a, positive=("strain", "part", "nl3", "zeta", "seff", "dt"))
    if a.mu < 0 or a.seed < 0:
        ap.error("--mu and --seed must be >= 0")
    os.chdir(HERE)
    b = build.fiber_radius(NSEG, RP, HALFLEN)
    gap = round(0.5 * b, 4)
    info = {}
    build.write_fibers(DATA, NSEG, RP, a.zeta, a.seed, nl3=a.nl3, theta_eq=a.theta, phi_eq=0.0,
                       halflen=HALFLEN, min_gap=gap, info=info)
    nfib = info["n_fibers"]
    nevery = 25
    part = int(round(a.part / a.dt / nevery)) * nevery
    nparts = max(1, int(round(a.strain / (part * a.dt))))
    print(f"FIBER suspension: {nfib} fibers of {NSEG} segments (r_p {RP:g}, theta_eq {a.theta:g}, "
          f"S_eff {a.seff:g}) at nL^3 {info['nl3']:.4g} in a cell of side {a.zeta:g} L, "
          f"mu_s {a.mu:g}, mu_k 0")
    print(f"  data: python3 -m lammps_fiber.build fibers --nseg {NSEG} --rp {RP:g} --theta {a.theta:g} "
          f"--phi 0 --nl3 {a.nl3:g} --zeta {a.zeta:g} --seed {a.seed} --min-gap {gap:g} -o {DATA}")
    print(f"  shear: strain {nparts * part * a.dt:g} in {nparts * part} steps (dt gdot {a.dt:g}), "
          f"via the {'lmp_fiber executable' if a.exe else 'Python module lammps_fiber'}")
    print(f"\n  {'strain':>11s}  {'eta_sp':>8s}  {'N1':>8s}  {'<n_c>':>6s}  {'stick':>7s}  "
          f"{'slide':>7s}  {'cluster':>9s}" + ("" if a.exe else f"  {'wall s':>6s}"))
    var = {"mu": a.mu, "seff": a.seff, "dt": a.dt, "nevery": nevery, "data": DATA, "out": OUT}
    t_start = time.time()
    if a.exe:
        run_input("in.suspension", dict(var, nsteps=nparts * part), LOG, exe=a.exe)
        s = load(a)
        for k in range(nparts):
            print(table_line(a, s, k * part * a.dt, (k + 1) * part * a.dt, nfib, None))
    else:
        L = lammps_fiber.lammps(cmdargs=["-log", LOG, "-screen", "none"] +
                                sum((["-var", k, str(v)] for k, v in var.items()), []))
        L.file("in.suspension")
        L.command(f"dump snap all custom {nparts * part} {SNAP} ${{snapcols}}")    # start and end
        for k in range(nparts):
            t0 = time.time()
            L.command(f"run {part}")
            s = load(a)
            print(table_line(a, s, k * part * a.dt, (k + 1) * part * a.dt, nfib, time.time() - t0),
                  flush=True)
        L.close()
    wall = time.time() - t_start
    s = load(a)
    print(f"  (means over each strain interval; <n_c> = 2 N_c / N_fib with N_c the pairs within the "
          f"gap cutoff h < b;\n   stick/slide: contacts with friction rows (h < b/4); cluster: "
          f"segments in the largest friction cluster, its maximum)")
    half = s["strain"] > 0.5 * s["strain"][-1]
    eta = s["eta"][half]
    print(f"\n  second half (strain {0.5 * s['strain'][-1]:g}-{s['strain'][-1]:g}): eta_sp = "
          f"{eta.mean():.4f} +- {analysis.block_error(eta, 5):.4f} (5 blocks), <n_c> = "
          f"{2 * s['nc'][half].mean() / nfib:.3f}, sticking contacts per fiber "
          f"{2 * s['stick'][half].mean() / nfib:.3f}; {wall:.1f} s")
    print("  This is the start-up transient of a random configuration. The paper's numbers are "
          "steady states\n  after strain 1500: python3 -m lammps_fiber.study fig4 (... fig12), see "
          "studies/README.md")
    checks = [(s["gap"].max() < GAP_TOL, f"run sound: joint drift per step {s['gap'].max():.1e} l "
                                         f"< {GAP_TOL:g} l"),
              (bool(np.all(np.isfinite(s["eta"])) and eta.mean() > 0.0),
               f"eta_sp finite at every sample, its mean over the second half > 0 ({eta.mean():.4f})")]
    if a.mu > 0:
        checks.append((s["stick"].max() > 0, f"contacts stick (up to {s['stick'].max():.0f} at once)"))
    if not a.no_plot:
        plot(s, a, nfib)
        snap = render.read_snapshot(SNAP)
        labels, sizes = render.clusters(snap)
        fig = render.render(snap, color="fiber", size=(900, 750),
                            title=f"strain {s['strain'][-1]:g}: the {nfib} fibers (a color each); the largest "
                                  f"cluster of touching fibers (gap < b/4) holds {max(sizes)}")
        fig.savefig(FIBERS_PNG)
        print(f"\n  wrote {PNG}, {FIBERS_PNG} (the fibers at the end), {SNAP}, {OUT}, {LOG}")
    ok = all(c for c, _ in checks)
    for c, text in checks:
        print(f"  {'ok  ' if c else 'FAIL'} {text}")
    print(f"  {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
