#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Dilute rigid rods in shear: run in.rods, compare the time-averaged eta_sp of
compute stress/slenderbody with the slender-body (Batchelor) value computed from
the simulation's own orientations, plot rods.png.

    /usr/bin/python3 run.py            # LAMMPS through lammps_fiber.lammps()
    /usr/bin/python3 run.py --exe      # LAMMPS as the lmp_fiber executable
    /usr/bin/python3 run.py --help

Exit code 0 if the compute agrees with Eq. 11 evaluated from the dumped
orientations (with the rods' Jeffery lambda) within --tol.
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
from lammps_fiber import analysis, build
from lammps_fiber.run import add_exe_option, require, run_input, strain_progress

import numpy as np

HALFLEN, RE_FACTOR = 1.0, 0.7
DATA, SERIES, AVG, DUMP, LOG, PNG = ("data.rods", "rods_series.dat", "rods_avg.dat",
                                        "rods_p.dump", "log.rods", "rods.png")


def lammps_vars(a):
    return {"gdot": a.gdot, "strain": a.strain, "dt": a.dt, "nevery": a.nevery, "data": DATA}


def run_lammps(a):
    run_input("in.rods", lammps_vars(a), LOG, exe=a.exe,
              progress=strain_progress(a.strain, a.dt, a.gdot, "rods"))


def plot(strain, eta, eta_sb, eta_lam, n1, n1_lam, means, T):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 6.2), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    ax.plot(strain, eta, color="C0", lw=1.8, label=r"compute stress/slenderbody")
    ax.plot(strain[::6], eta_lam[::6], "o", ms=3.5, mfc="none", color="k",
            label=r"Eq. 11 from orientations, $\lambda = \lambda(r_e)$")
    ax.plot(strain, eta_sb, color="C1", lw=1.2, ls="--",
            label=r"slender body $\frac{\pi nL^3}{6\ln 2r_p}\langle p_x^2p_z^2\rangle$")
    ax.axhline(means[0], color="C0", lw=0.9, ls=":")
    ax.axhline(means[1], color="C1", lw=0.9, ls=":")
    ax.text(strain[-1], means[0], f"{means[0]:.4f}", color="C0", va="bottom", ha="left", fontsize=8)
    ax.text(strain[-1], means[1], f"{means[1]:.4f}", color="C1", va="top", ha="left", fontsize=8)
    ax.set_ylim(0.0, 1.4 * max(eta.max(), eta_sb.max()))
    ax.set_ylabel(r"$\eta_{sp} = \sigma^p_{xz}/(\eta_0\dot\gamma)$")
    ax.set_title(rf"dilute rigid rods, $r_p = 20$, $nL^3 = {means[2]:g}$ "
                 rf"(dotted: time averages; Jeffery period $T\dot\gamma = {T:.1f}$)", fontsize=10)
    ax.legend(fontsize=8, loc="upper center", frameon=False, ncol=2)
    bx.plot(strain, n1, color="C2", lw=1.5, label="compute stress/slenderbody")
    bx.plot(strain[::6], n1_lam[::6], "o", ms=3.5, mfc="none", color="k",
            label="from orientations")
    bx.axhline(0.0, color="0.5", lw=0.6)
    bx.set_ylim(1.15 * n1.min(), 1.7 * n1.max())
    bx.set_ylabel(r"$N_1/(\eta_0\dot\gamma)$")
    bx.set_xlabel(r"strain $\dot\gamma t$")
    bx.legend(fontsize=8, loc="upper center", frameon=False, ncol=2)
    fig.tight_layout()
    fig.savefig(PNG, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_exe_option(ap)
    ap.add_argument("--n", type=int, default=200, help="number of rods (default 200)")
    ap.add_argument("--rp", type=float, default=20.0, help="aspect ratio r_p = l/b (default 20)")
    ap.add_argument("--box", type=float, default=8.0, help="cubic box side (default 8)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the configuration (default 1)")
    ap.add_argument("--periods", type=float, default=4.0,
                    help="run length in Jeffery periods (default 4)")
    ap.add_argument("--dt", type=float, default=0.01, help="time step (default 0.01)")
    ap.add_argument("--nevery", type=int, default=50, help="sampling interval, steps (default 50)")
    ap.add_argument("--gdot", type=float, default=1.0, help="shear rate (default 1)")
    ap.add_argument("--tol", type=float, default=1e-6,
                    help="pass tolerance of compute vs Eq. 11 from orientations (relative)")
    ap.add_argument("--no-plot", action="store_true", help="skip rods.png")
    a = ap.parse_args()
    require(ap, a, positive=("rp", "box", "periods", "dt", "gdot", "tol"), counts=("n", "nevery"))
    os.chdir(HERE)

    r_e = RE_FACTOR * a.rp                 # one segment: r_ps = r_p
    lam = float(analysis.jeffery_lambda(r_e))
    T = float(analysis.jeffery_period_theory(r_e))       # strain units
    a.strain = round(a.periods * T, 6)
    try:
        build.write_rods(DATA, a.n, a.rp, a.box, a.seed, halflen=HALFLEN)
    except build.BuildError as exc:
        ap.error(str(exc))
    L_fib = 2.0 * HALFLEN
    nl3 = analysis.nL3(a.n, L_fib, a.box ** 3)
    nsteps = int(round(a.strain / (a.gdot * a.dt)))
    for f in (SERIES, AVG, DUMP):
        if os.path.exists(f):
            os.remove(f)
    t0 = time.time()
    run_lammps(a)
    wall = time.time() - t0

    # compute stress/slenderbody: every sample, and fix ave/time's average of the run
    ser = analysis.load_columns(SERIES)
    avg = analysis.load_columns(AVG)[-1]
    steps_dump, frames, cols = analysis.load_dump(DUMP)
    P = frames[:, :, 1:4]
    if not np.array_equal(steps_dump, ser[:, 0].astype(int)):
        sys.exit("run.py: the dump and the stress series were not sampled at the same steps")
    use = ser[:, 0] > 0                    # the samples fix avg averages (steps > 0)
    strain = ser[:, 0] * a.dt * a.gdot
    eta, n1 = ser[:, 1], ser[:, 2]
    eta_sb = analysis.eta_sp_slender_body(nl3, a.rp, P, axis=1)            # lambda = 1
    eta_lam = analysis.eta_sp_slender_body(nl3, a.rp, P, lam=lam, axis=1)  # rods' lambda
    n1_lam = analysis.n1_slender_body(nl3, a.rp, P, lam=lam, axis=1)

    m_blk = avg[7]                         # time average of fix ave/time
    m_eta, m_sb, m_lam = eta[use].mean(), eta_sb[use].mean(), eta_lam[use].mean()
    m_n1, m_n1l = n1[use].mean(), n1_lam[use].mean()
    pxz = np.mean(P[use, :, 0] ** 2 * P[use, :, 2] ** 2)
    corr = np.mean(0.5 * (P[use, :, 0] ** 2 + P[use, :, 2] ** 2)
                   - 2.0 * P[use, :, 0] ** 2 * P[use, :, 2] ** 2)
    pref = analysis.slender_body_prefactor(nl3, a.rp)
    dev_lam = np.max(np.abs(eta - eta_lam)) / abs(m_eta)
    how = "lmp_fiber executable" if a.exe else "Python module lammps_fiber"

    print(f"FIBER dilute rigid rods: {a.n} rods, r_p = {a.rp:g} (l = {HALFLEN:g}, "
          f"b = {HALFLEN / a.rp:g}), r_e = 0.7 r_p = {r_e:g}, lambda = {lam:.6f}")
    print(f"  box {a.box:g}^3, nL^3 = {nl3:.4g}, seed {a.seed}; {nsteps} steps (strain "
          f"{a.strain:.2f} = {a.periods:g} Jeffery periods, dt {a.dt:g}) via the {how}: {wall:.1f} s")
    print(f"  time averages over {int(use.sum())} samples every {a.nevery * a.dt * a.gdot:g} "
          f"strain\n")
    W = 48
    print(f"  {'eta_sp = sigma^p_xz/(eta0 gdot), time average':{W}s} {'value':>10s} {'vs compute':>11s}")
    print(f"  {'compute stress/slenderbody via fix ave/time':{W}s} {m_blk:10.6f}")
    print(f"  {'slender body: pi nL^3/(6 ln 2r_p) <px^2 pz^2>':{W}s} {m_sb:10.6f} "
          f"{m_sb / m_blk - 1:+11.2%}")
    print(f"  {'Eq. 11 with the rods lambda (+ 1-lambda term)':{W}s} {m_lam:10.6f} "
          f"{m_lam / m_blk - 1:+11.1e}")
    print(f"\n  from the orientations: <px^2 pz^2> = {pxz:.5f}, "
          f"<(px^2+pz^2)/2 - 2 px^2 pz^2> = {corr:.5f}; pi nL^3/(6 ln 2r_p) = {pref:.5f}")
    print(f"  finite-lambda term (MODEL.md 5.2): Jeffery rods with lambda < 1 lag the affine")
    print(f"  rotation, adding (1-lambda) x {corr:.4f} = {(1 - lam) * corr:.5f} to {pxz:.5f}, "
          f"i.e. {(1 - lam) * corr / pxz:+.1%} over the lambda = 1 slender-body value")
    print(f"  N1/(eta0 gdot), time mean: compute {m_n1:.2e}, from orientations "
          f"(2 lambda - 1) x slender body {m_n1l:.2e}")
    print(f"  largest |compute - Eq. 11 from orientations| over all samples: {dev_lam:.1e} of eta_sp")
    if not a.no_plot:
        plot(strain, eta, eta_sb, eta_lam, n1, n1_lam, (m_blk, m_sb, round(nl3, 4)), T)
        print(f"\n  wrote {PNG}, {SERIES}, {AVG}, {DUMP}")
    ok = dev_lam < a.tol and abs(m_blk / m_eta - 1) < 1e-6
    print(f"\n  {'PASS' if ok else 'FAIL'}: compute stress/slenderbody equals Eq. 11 from the "
          f"orientations within {a.tol:g}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
