#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Specific viscosity and contacts per fiber against the static friction
coefficient mu_s, for suspensions of U-shaped and helical fibers (a small
version of Fig. 6 of Switzer & Klingenberg 2003, MODEL.md 6 V12): build one
suspension per shape with the fiber builder, run in.friction for every mu_s,
print time averages of eta_sp, <n_c> = 2 N_c / N_fib and the friction solve's
output, check them, and draw friction.png.

    /usr/bin/python3 run.py            # short runs (the ctest mode), LAMMPS through lammps_fiber.lammps()
    /usr/bin/python3 run.py --exe      # LAMMPS as the lmp_fiber executable
    /usr/bin/python3 run.py --full     # the paper-like runs (hours)
    /usr/bin/python3 run.py --help

Exit code 0 if every run stays sound (joint gaps small), sticking contacts
appear exactly when mu_s > 0 and become more frequent at the largest mu_s,
the helices have more contacts per fiber than the U-shaped fibers at every
mu_s, and (if the largest mu_s is >= 5) static friction at that mu_s raises
the viscosity of the helices at least twofold over mu_s = 0.
"""

import argparse
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
import lammps_fiber
from lammps_fiber import analysis, build
from lammps_fiber.run import add_exe_option, require, run_input, strain_progress

import numpy as np

NSEG, RP, HALFLEN = 5, 75.0, 1.0
L_FIB = 2 * HALFLEN * NSEG
# name, label, theta_eq, phi_eq (Fig. 6 of the paper)
SHAPES = [("u", "U shape", 0.1, 0.0), ("helix", "helix", 0.8, 0.7)]
# the paper's steady-state contacts per fiber (gamma = 1500, nL^3 = 20): mu_s -> <n_c>_ss
PAPER_NC = {"u": {5.0: 0.08}, "helix": {5.0: 2.3}}
MODES = {   # mu_s values, strain, zeta, nL^3
    "short": {"mu": [0.0, 1.0, 5.0, 20.0], "strain": 5.0, "zeta": 1.5, "nl3": 20.0},
    "full": {"mu": [0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0], "strain": 100.0, "zeta": 2.0, "nl3": 20.0},
}
COLS = ["step", "eta", "nc", "stick", "slide", "passes", "clusters", "largest", "gap", "disp"]
GAP_TOL = 1e-3           # largest joint gap before the projection, in units of l
ETA_GAIN = 2.0           # eta_sp(helix, largest mu_s >= 5) / eta_sp(helix, 0) at least


def files(prefix, name, mu=None):
    f = {"data": f"data.{prefix}_{name}"}
    if mu is not None:
        tag = f"{prefix}_{name}_mu{mu:g}"
        f.update(out=f"{tag}.dat", log=f"log.{tag}")
    return f


def build_data(a, path, theta, phi):
    """The suspension, written by the command-line builder."""
    cmd = [sys.executable, "-m", "lammps_fiber.build", "fibers", "--nseg", str(NSEG),
           "--rp", f"{RP:g}", "--theta", f"{theta:g}", "--phi", f"{phi:g}", "--nl3", f"{a.nl3:g}",
           "--zeta", f"{a.zeta:g}", "--seed", str(a.seed), "--min-gap", f"{a.min_gap:g}", "-o", path]
    env = dict(os.environ)
    pydir = os.path.dirname(os.path.dirname(os.path.abspath(lammps_fiber.__file__)))
    env["PYTHONPATH"] = pydir + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if r.returncode:
        sys.exit(f"run.py: the builder failed:\n{r.stderr.strip()}")
    return "python3 " + " ".join(cmd[1:])


def run_lammps(a, f, mu):
    var = {"mu": mu, "seff": a.seff, "strain": a.strain, "dt": a.dt, "nevery": a.nevery,
           "data": f["data"], "out": f["out"]}
    run_input("in.friction", var, f["log"], exe=a.exe,
              progress=strain_progress(a.strain, a.dt, label=os.path.basename(f["log"])))


def blocks_se(x, nblock=5):
    """Standard error of the mean of a time series from nblock block means."""
    if len(x) < 2 * nblock:
        return float("nan")
    m = np.array([b.mean() for b in np.array_split(x, nblock)])
    return float(m.std(ddof=1) / math.sqrt(nblock))


def analyse(a, f, nfib):
    d = analysis.load_columns(f["out"])
    if d.shape[1] != len(COLS):
        sys.exit(f"run.py: {f['out']} has {d.shape[1]} columns, expected {len(COLS)}")
    s = {k: d[:, i] for i, k in enumerate(COLS)}
    strain = s["step"] * a.dt
    nsteps = int(round(a.strain / a.dt / a.nevery)) * a.nevery
    if int(round(s["step"][-1])) != nsteps:
        sys.exit(f"run.py: {f['out']} ends at step {s['step'][-1]:g}, not {nsteps}")
    run = s["step"] > 0                                # all samples after the start
    win = strain > a.avg_from * strain[-1]             # the averaging window
    nc = 2.0 * s["nc"] / nfib
    ncont = np.maximum(s["stick"] + s["slide"], 1e-300)
    return {
        "strain": strain, "eta_t": s["eta"], "nc_t": nc, "stick_t": s["stick"],
        "eta": s["eta"][win].mean(), "eta_se": blocks_se(s["eta"][win]),
        "nc": nc[win].mean(), "nc_se": blocks_se(nc[win]),
        "stick": s["stick"][win].mean(), "slide": s["slide"][win].mean(),
        "stick_run": s["stick"][run].mean(), "stick_any": s["stick"].max(),
        "stick_frac": np.mean(np.where(s["stick"][win] + s["slide"][win] > 0,
                                       s["stick"][win] / ncont[win], 0.0)),
        "clusters": s["clusters"][win].mean(), "largest": s["largest"][run].max(),
        "largest_mean": s["largest"][win].mean(), "passes": s["passes"][run].max(),
        "gap": s["gap"].max(), "disp": s["disp"][run].max(), "nwin": int(win.sum()),
    }


def plot(res, a, nfib, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(2, 2, figsize=(10, 7.4))
    (ax, bx), (cx, dx) = axs
    for k, (name, label, theta, phi) in enumerate(SHAPES):
        mus = a.mu
        eta = [res[name][m]["eta"] for m in mus]
        eta_e = np.nan_to_num([res[name][m]["eta_se"] for m in mus])
        nc = [res[name][m]["nc"] for m in mus]
        nc_e = np.nan_to_num([res[name][m]["nc_se"] for m in mus])
        lab = rf"{label} ($\theta_{{eq}}$ {theta:g}, $\phi_{{eq}}$ {phi:g})"
        ax.errorbar(mus, eta, yerr=eta_e, color=f"C{k}", marker="o", ms=5, capsize=3, label=lab)
        bx.errorbar(mus, nc, yerr=nc_e, color=f"C{k}", marker="o", ms=5, capsize=3, label=lab)
        for m, v in PAPER_NC[name].items():
            bx.plot([m], [v], marker="*", ms=13, color=f"C{k}", mec="k", ls="none",
                    label=rf"paper, $\gamma = 1500$: {v:g}")
        for j, m in enumerate(mus):
            r = res[name][m]
            ls = "-" if name == "helix" else "--"
            col = plt.cm.viridis(j / max(1, len(mus) - 1))
            cx.plot(r["strain"][1:], r["eta_t"][1:], color=col, lw=0.9, ls=ls,
                    label=rf"{label}, $\mu_s = {m:g}$")
            dx.plot(r["strain"][1:], r["nc_t"][1:], color=col, lw=0.9, ls=ls)
    for x in (ax, bx):
        x.set_xscale("symlog", linthresh=1.0)
        x.set_xlim(-0.1, 1.6 * max(a.mu))
        x.set_xlabel(r"static friction coefficient $\mu_s$ ($\mu_k = 0$)")
        x.legend(fontsize=7.5, frameon=False, loc="upper left")
    ax.set_ylabel(r"$\eta_{sp}$ (time average)")
    ax.set_ylim(0.0, None)
    bx.set_ylabel(r"$\langle n_c\rangle = 2N_c/N_{fib}$ (time average)")
    bx.set_ylim(0.0, None)
    for x in (cx, dx):
        x.axvspan(a.avg_from * a.strain, a.strain, color="0.92", zorder=0)
        x.set_xlabel(r"strain $\dot\gamma t$ (grey: averaging window)")
        x.set_xlim(0.0, a.strain)
    cx.set_ylabel(r"$\eta_{sp}$")
    cx.set_ylim(0.0, None)
    cx.legend(fontsize=6.5, frameon=False, ncol=2, loc="upper left")
    dx.set_ylabel(r"$\langle n_c\rangle$")
    dx.set_ylim(0.0, None)
    fig.suptitle(rf"friction: $N_{{seg}} = {NSEG}$, $r_p = {RP:g}$, $S_{{eff}} = {a.seff:g}$, "
                 rf"$nL^3 = {nfib * L_FIB ** 3 / (a.zeta * L_FIB) ** 3:.3g}$ ({nfib} fibers, "
                 rf"$\zeta = {a.zeta:g}$), strain {a.strain:g}, $\Delta t\dot\gamma = {a.dt:g}$"
                 "\n(a small version of Fig. 6 of Switzer & Klingenberg 2003)", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_exe_option(ap)
    ap.add_argument("--full", action="store_true",
                    help="paper-like runs: mu_s 0 0.5 1 2 5 10 20, strain 100, zeta 2 (160 fibers); "
                         "several hours; outputs prefixed friction_full")
    ap.add_argument("--mu", type=float, nargs="+",
                    help="static friction coefficients (default 0 1 5 20; --full: 0 0.5 1 2 5 10 20)")
    ap.add_argument("--strain", type=float, help="strain of each run (default 5; --full: 100)")
    ap.add_argument("--zeta", type=float, help="cell side over L (default 1.5; --full: 2)")
    ap.add_argument("--nl3", type=float, help="concentration nL^3 (default 20)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the configurations (default 1)")
    ap.add_argument("--dt", type=float, default=0.002, help="time step (default 0.002)")
    ap.add_argument("--seff", type=float, default=0.05, help="stiffness S_eff (default 0.05)")
    ap.add_argument("--nevery", type=int, default=25, help="sampling interval, steps (default 25)")
    ap.add_argument("--avg-from", type=float, default=0.5, dest="avg_from",
                    help="time averages over strain > AVG_FROM x strain (default 0.5)")
    ap.add_argument("--no-plot", action="store_true", help="skip the picture")
    a = ap.parse_args()
    mode = MODES["full" if a.full else "short"]
    for k in ("mu", "strain", "zeta", "nl3"):
        if getattr(a, k) is None:
            setattr(a, k, mode[k])
    a.mu = sorted(set(a.mu))
    require(ap, a, positive=("strain", "zeta", "nl3", "dt", "seff"))
    if min(a.mu) < 0:
        ap.error("--mu values must be >= 0")
    if a.nevery < 1 or a.seed < 0:
        ap.error("--nevery must be >= 1 and --seed >= 0")
    if not 0.0 <= a.avg_from < 1.0:
        ap.error("--avg-from must be in [0, 1)")
    os.chdir(HERE)
    prefix = "friction_full" if a.full else "friction"
    png = f"{prefix}.png"
    b = build.fiber_radius(NSEG, RP, HALFLEN)
    a.min_gap = round(0.5 * b, 4)            # start without close pairs (h > b/2)
    how = "lmp_fiber executable" if a.exe else "Python module lammps_fiber"
    nsteps = int(round(a.strain / a.dt / a.nevery)) * a.nevery
    print(f"FIBER friction: N_seg = {NSEG}, r_p = {RP:g} (l = {HALFLEN:g}, b = {b:.6g}, "
          f"L = {L_FIB:g}), S_eff = {a.seff:g}; contacts F = 900 pi eta0 l b gdot, a = 20/b, "
          f"mu_k = 0, gap cutoff h_c = b")

    res, nfib, wall = {}, {}, {}
    for name, label, theta, phi in SHAPES:
        fd = files(prefix, name)
        cmd = build_data(a, fd["data"], theta, phi)
        dat = build.read_data(fd["data"])
        nfib[name] = len(np.unique(dat["fiber"]))
        print(f"  {label}: {cmd}")
    nf = nfib["u"]
    nl3 = analysis.nL3(nf, L_FIB, (a.zeta * L_FIB) ** 3)
    print(f"  {nf} fibers of each shape in a cell of side {a.zeta:g} L = {a.zeta * L_FIB:g} "
          f"(nL^3 = {nl3:.4g}), seed {a.seed}; per run {nsteps} steps (strain {a.strain:g}, "
          f"dt {a.dt:g}, scheme heun, implicit hinges and normal forces) via the {how}")
    for name, label, theta, phi in SHAPES:
        res[name] = {}
        for mu in a.mu:
            f = files(prefix, name, mu)
            if os.path.exists(f["out"]):
                os.remove(f["out"])
            t0 = time.time()
            run_lammps(a, f, mu)
            wall[(name, mu)] = time.time() - t0
            res[name][mu] = analyse(a, f, nfib[name])
    total = sum(wall.values())
    print(f"  LAMMPS: {total:.1f} s for {len(wall)} runs")
    print(f"  time averages over strain {a.avg_from * a.strain:g}-{a.strain:g} "
          f"(+- standard error of 5 block means); 'max' columns over the whole run\n")

    hdr = (f"  {'shape':8s} {'mu_s':>5s} {'eta_sp':>15s} {'<n_c>':>13s} {'paper':>6s} "
           f"{'stick':>6s} {'slide':>6s} {'st.frac':>7s} {'clust':>6s} {'largest':>8s} "
           f"{'passes':>6s} {'gap/l':>8s} {'disp/b':>6s} {'wall s':>6s}")
    print(hdr)
    print(f"  {'':8s} {'':5s} {'':15s} {'':13s} {'(ss)':>6s} {'(mean)':>6s} {'(mean)':>6s} "
          f"{'':7s} {'(mean)':>6s} {'(max)':>8s} {'(max)':>6s} {'(max)':>8s} {'(max)':>6s}")
    for name, label, theta, phi in SHAPES:
        for mu in a.mu:
            r = res[name][mu]
            paper = PAPER_NC[name].get(mu)
            ps = f"{paper:6.2f}" if paper is not None else f"{'-':>6s}"
            print(f"  {name:8s} {mu:5g} {r['eta']:7.4f} +-{r['eta_se']:6.4f} "
                  f"{r['nc']:6.3f} +-{r['nc_se']:5.3f} {ps} {r['stick']:6.1f} {r['slide']:6.1f} "
                  f"{r['stick_frac']:7.2f} {r['clusters']:6.1f} {r['largest']:4.0f}/{5 * nfib[name]:<3d} "
                  f"{r['passes']:6.0f} {r['gap']:8.1e} {r['disp'] / b:6.3f} {wall[(name, mu)]:6.1f}")
    print("  paper: <n_c>_ss at mu_s = 5 after strain 1500 (nL^3 = 20), the target of --full;"
          " stick/slide: f_move[5]/[6], clust: f_move[9],\n  largest: f_move[10] (segments in the"
          " largest cluster / all), passes: f_move[7], gap: f_joint[3], disp: f_move[2] (b = l/15)")

    # ---- checks ---------------------------------------------------------------------------
    checks = []
    worst = max(r["gap"] for s in res.values() for r in s.values())
    checks.append((worst < GAP_TOL, f"runs sound: largest joint gap before the projection "
                                    f"{worst:.1e} l < {GAP_TOL:g} l"))
    for name, label, theta, phi in SHAPES:
        r0 = [res[name][m] for m in a.mu if m == 0.0]
        if r0:
            checks.append((r0[0]["stick_any"] == 0.0,
                           f"{label}, mu_s = 0: no sticking contact at any sample "
                           f"(max {r0[0]['stick_any']:g})"))
        pos = [m for m in a.mu if m > 0.0]
        for m in pos:
            checks.append((res[name][m]["stick_run"] > 0.0,
                           f"{label}, mu_s = {m:g}: sticking contacts appear "
                           f"(mean {res[name][m]['stick_run']:.2f} over the run)"))
        if len(pos) >= 2:
            lo, hi = res[name][pos[0]]["stick"], res[name][pos[-1]]["stick"]
            checks.append((hi > lo, f"{label}: more sticking contacts at mu_s = {pos[-1]:g} than at "
                                    f"{pos[0]:g} ({hi:.1f} > {lo:.1f})"))
    for m in a.mu:
        h, u = res["helix"][m]["nc"], res["u"][m]["nc"]
        checks.append((h > u, f"mu_s = {m:g}: helix more contacts per fiber than U "
                              f"({h:.3f} > {u:.3f})"))
    top = max(a.mu)
    if 0.0 in a.mu and top >= 5.0:
        e0, e = res["helix"][0.0]["eta"], res["helix"][top]["eta"]
        checks.append((e > ETA_GAIN * e0, f"helix, mu_s = {top:g}: friction raises eta_sp "
                                          f"{e / e0:.2f}x over mu_s = 0 (> {ETA_GAIN:g}x)"))
    print("\n  checks")
    for good, text in checks:
        print(f"    {'ok  ' if good else 'FAIL'} {text}")
    ok = all(g for g, _ in checks)
    if not a.no_plot:
        plot(res, a, nf, png)
        print(f"\n  wrote {png}, {prefix}_<u|helix>_mu<mu_s>.dat, log.{prefix}_*")
    print(f"\n  {'PASS' if ok else 'FAIL'}: sticking exactly when mu_s > 0, helices in more contact "
          f"than U fibers, friction thickens the helix suspension")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
