#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Jeffery orbit of one rigid segment: run in.jeffery, measure the orbit period
and the orbit constant, compare with Jeffery's theory, plot jeffery.png.

    /usr/bin/python3 run.py            # LAMMPS through lammps_fiber.lammps()
    /usr/bin/python3 run.py --exe      # LAMMPS as the lmp_fiber executable
    /usr/bin/python3 run.py --help

Exit code 0 if period and orbit constant agree with theory within --tol.
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
from lammps_fiber import analysis, build
from lammps_fiber.run import add_exe_option, require, run_input, strain_progress

import numpy as np

HALFLEN, RADIUS, RE_FACTOR = 1.0, 0.07, 0.7    # r_e = 0.7 l/b = 10 (fix default)
P0 = (0.6, 0.5, 0.1)                           # initial axis (normalised), out of the x-z plane
BOX = 10.0
DATA, OUT, LOG, PNG = "data.jeffery", "jeffery_p.dat", "log.jeffery", "jeffery.png"


def lammps_vars(a):
    return {"gdot": a.gdot, "strain": a.strain, "dt": a.dt, "every": a.every,
            "out": OUT, "data": DATA}


def run_lammps(a):
    run_input("in.jeffery", lammps_vars(a), LOG, exe=a.exe, timeout=600,
              progress=strain_progress(a.strain, a.dt, a.gdot, "jeffery"))


def plot(t, p, p_exact, t_cross_theory, T_theory, C, C_theory, r_e):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 6.2), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 1]})
    colors = ("C0", "C1", "C2")
    for k, name in enumerate("xyz"):
        ax.plot(t, p[:, k], color=colors[k], lw=1.6, label=f"$p_{name}$ (FIBER)")
        ax.plot(t, p_exact[:, k], color="k", lw=0.8, ls="--",
                label="exact Jeffery orbit" if k == 0 else None)
    for j, tc in enumerate(t_cross_theory):
        ax.axvline(tc, color="0.6", lw=0.7, ls=":",
                   label=r"theory: $p_x = 0$ every $T/2$" if j == 0 else None)
    if len(t_cross_theory) >= 3:
        t0, t1 = t_cross_theory[0], t_cross_theory[2]
        ax.annotate("", xy=(t1, -1.08), xytext=(t0, -1.08),
                    arrowprops=dict(arrowstyle="<->", color="k", lw=1))
        ax.text(0.5 * (t0 + t1), -1.05, rf"$T\dot\gamma = 2\pi(r_e + 1/r_e) = {T_theory:.2f}$",
                ha="center", va="bottom", fontsize=9)
    ax.set_ylim(-1.2, 1.45)
    ax.set_ylabel("orientation $p$")
    ax.set_title(rf"Jeffery orbit, one segment, $r_e = {r_e:g}$, "
                 rf"$U = (\dot\gamma z, 0, 0)$", fontsize=11)
    ax.legend(loc="upper center", fontsize=8, ncol=3, frameon=False)
    bx.plot(t, C / C_theory - 1.0, color="C3", lw=1.2)
    bx.set_ylabel(r"$C/C_{\rm theory} - 1$")
    bx.set_xlabel(r"strain $\dot\gamma t$")
    bx.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    fig.tight_layout()
    fig.savefig(PNG, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_exe_option(ap)
    ap.add_argument("--strain", type=float, default=200.0, help="total strain (default 200)")
    ap.add_argument("--dt", type=float, default=0.005, help="time step (default 0.005)")
    ap.add_argument("--every", type=int, default=10, help="output interval in steps (default 10)")
    ap.add_argument("--gdot", type=float, default=1.0, help="shear rate (default 1)")
    ap.add_argument("--tol", type=float, default=1e-3, help="pass tolerance on relative errors")
    ap.add_argument("--no-plot", action="store_true", help="skip jeffery.png")
    a = ap.parse_args()
    require(ap, a, positive=("strain", "dt", "gdot", "tol"), counts=("every",))
    os.chdir(HERE)

    r_e = RE_FACTOR * HALFLEN / RADIUS
    seg = build.write_single(DATA, P0, BOX, halflen=HALFLEN, radius=RADIUS)[0]
    p0 = seg.axis
    nsteps = int(round(a.strain / (a.gdot * a.dt)))
    if os.path.exists(OUT):
        os.remove(OUT)
    t_start = time.time()
    run_lammps(a)
    wall = time.time() - t_start

    d = analysis.load_columns(OUT)
    t, p = d[:, 0], d[:, 1:4]    # t is the strain gdot*t
    T_theory = float(analysis.jeffery_period_theory(r_e))      # in strain units
    C_theory = float(analysis.orbit_constant(p0, r_e))
    T_meas, crossings = analysis.period_from_crossings(t, p[:, 0])
    C = analysis.orbit_constant(p, r_e)
    p_exact = analysis.jeffery_orbit(p0, r_e, t)
    dense = np.linspace(t[0], t[-1], 200001)
    t_cross_theory = analysis.zero_crossings(dense, analysis.jeffery_orbit(p0, r_e, dense)[:, 0])

    err_T = T_meas / T_theory - 1.0
    err_C = C.mean() / C_theory - 1.0
    drift_C = np.max(np.abs(C / C_theory - 1.0))
    dev_p = np.max(np.linalg.norm(p - p_exact, axis=1))
    how = "lmp_fiber executable" if a.exe else "Python module lammps_fiber"
    print(f"FIBER Jeffery orbit: one segment, l = {HALFLEN:g}, b = {RADIUS:g}, "
          f"r_e = 0.7 l/b = {r_e:g}, shear rate {a.gdot:g}")
    print(f"  p0 = ({p0[0]:.4f}, {p0[1]:.4f}, {p0[2]:.4f}), {nsteps} steps (strain {a.strain:g}, "
          f"dt {a.dt:g}) via the {how}: {wall:.2f} s")
    print(f"  {len(crossings)} zero crossings of p_x, spacing T/2\n")
    print(f"  {'quantity':34s} {'measured':>12s} {'theory':>12s} {'rel. error':>11s}")
    print(f"  {'period T*gdot = 2 pi (r_e + 1/r_e)':34s} {T_meas:12.5f} "
          f"{T_theory:12.5f} {err_T:11.2e}")
    print(f"  {'orbit constant C (time mean)':34s} {C.mean():12.6f} {C_theory:12.6f} {err_C:11.2e}")
    print(f"  {'orbit constant, max |C/C0 - 1|':34s} {'':12s} {'':12s} {drift_C:11.2e}")
    print(f"  {'max |p(t) - p_exact(t)|':34s} {dev_p:12.2e}")
    if not a.no_plot:
        plot(t, p, p_exact, t_cross_theory, T_theory, C, C_theory, r_e)
        print(f"\n  wrote {PNG} (p_x, p_y, p_z vs strain, theory dashed) and {OUT}")
    ok = np.isfinite(T_meas) and abs(err_T) < a.tol and drift_C < a.tol
    print(f"\n  {'PASS' if ok else 'FAIL'}: period and orbit constant within {a.tol:g} of theory")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
