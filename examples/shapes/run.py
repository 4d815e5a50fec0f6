#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""A U-shaped and a helical fiber in simple shear: run in.shapes for both,
print the shape numbers (MODEL.md 4.5) at the start and the end and the
output of fix fiber/joint, check that output against the dumped segments, and
draw shapes.png (the fibers in 3D at a few strains).

    /usr/bin/python3 run.py            # LAMMPS through lammps_fiber.lammps()
    /usr/bin/python3 run.py --exe      # LAMMPS as the lmp_fiber executable
    /usr/bin/python3 run.py --help

Exit code 0 if the initial shapes are those of MODEL.md 4.5, the joints stay
closed and the values of fix fiber/joint agree with the angles recomputed from
the dump.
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

NSEG, RP, HALFLEN = 5, 75.0, 1.0
AXIS = (0.9, 0.4, -0.3)                # first-segment axis at the start, out of the x-z plane
BOX = 20.0                             # cube of side 2L, centred at the origin
CENTROID = (0.0, 0.0, -0.5 * BOX)      # on the lower z face, where U = gdot (z - zlo) = 0
# name, label, theta_eq, phi_eq, (end-to-end/L, R_g/L) of MODEL.md 4.5
SHAPES = [("u", "U shape", 0.3, 0.0, (0.912, 0.2710)),
          ("helix", "helix", 0.8, 0.7, (0.648, 0.2214))]
PNG = "shapes.png"


def files(name):
    return {"data": f"data.shapes_{name}", "out": f"shapes_{name}.dat",
            "dump": f"shapes_{name}.dump", "log": f"log.shapes_{name}"}


def run_lammps(a, name, theta, phi):
    f = files(name)
    var = {"theta": theta, "phi": phi, "seff": a.seff, "strain": a.strain, "dt": a.dt,
           "every": a.every, "dumpevery": a.dumpevery, "data": f["data"], "out": f["out"],
           "dump": f["dump"]}
    run_input("in.shapes", var, f["log"], exe=a.exe, progress=strain_progress(a.strain, a.dt, label=name))


# ---------------------------------------------------------------------------
# quaternions (w, x, y, z), body -> lab, as in src/FIBER/fiber_hinge.h
# ---------------------------------------------------------------------------

def qconj(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def angles(quats, q_eq):
    """Per joint: |theta - theta_eq|, |phi - phi_eq| (swing-twist, MODEL.md 4.2)
    and |psi| = |Log(Q_eq^* Q)| (4.3) of a chain of quaternions (nseg, 4)."""
    th_eq, ph_eq = swing_twist(q_eq)
    out = []
    for j in range(1, len(quats)):
        Q = build.quat_multiply(qconj(quats[j - 1]), quats[j])
        th, ph = swing_twist(Q)
        dph = (ph - ph_eq + math.pi) % (2 * math.pi) - math.pi
        D = build.quat_multiply(qconj(q_eq), Q)
        if D[0] < 0:
            D = -D
        psi = 2.0 * math.atan2(np.linalg.norm(D[1:]), D[0])
        out.append((abs(th - th_eq), abs(dph), psi))
    return np.array(out)


def swing_twist(Q):
    Q = np.asarray(Q, dtype=float) / np.linalg.norm(Q)
    pz = build.quat_axis(Q)               # R(Q) e3
    theta = math.acos(max(-1.0, min(1.0, pz[2])))
    if Q[0] < 0:
        Q = -Q
    phi = 2.0 * math.atan2(Q[3], Q[0])
    return theta, (phi - 2 * math.pi if phi > math.pi else phi)


def analyse(a, name, theta, phi):
    """Shape numbers and joint angles of every dumped frame, and the fix output."""
    f = files(name)
    steps, fr, cols = analysis.load_dump(f["dump"])
    c = {k: i for i, k in enumerate(cols)}
    X = fr[:, :, [c["xu"], c["yu"], c["zu"]]]
    P = fr[:, :, [c["c_p[1]"], c["c_p[2]"], c["c_p[3]"]]]
    Qt = fr[:, :, [c["c_p[4]"], c["c_p[5]"], c["c_p[6]"], c["c_p[7]"]]]
    q_eq = build.quat_eq(theta, phi)
    shape, ang, gap = [], [], []
    for k in range(len(steps)):
        shape.append(build.shape_numbers(X[k], P[k], HALFLEN))
        ang.append(angles(Qt[k], q_eq))
        g = (X[k, :-1] + HALFLEN * P[k, :-1]) - (X[k, 1:] - HALFLEN * P[k, 1:])
        gap.append(np.linalg.norm(g, axis=1).max())
    ang = np.array(ang)                   # (frames, joints, 3)
    fix = analysis.load_columns(f["out"])
    strain_fix = fix[:, 0]
    strain = steps * a.dt
    # the fix's values at the dumped steps (fix print every 'every' steps)
    idx = np.searchsorted(np.round(strain_fix / a.dt).astype(int), steps)
    if np.any(idx >= len(fix)) or not np.array_equal(np.round(strain_fix[idx] / a.dt).astype(int), steps):
        sys.exit("run.py: --dumpevery must be a multiple of --every")
    ref = fix[idx]
    dev = {"theta": np.max(np.abs(ang[:, :, 0].mean(axis=1) - ref[:, 1])),
           "phi": np.max(np.abs(ang[:, :, 1].mean(axis=1) - ref[:, 2])),
           "psi": np.max(np.abs(ang[:, :, 2].max(axis=1) - ref[:, 6]))}
    return {"steps": steps, "strain": strain, "X": X, "P": P, "shape": shape,
            "e2e": np.array([s["end_to_end_over_L"] for s in shape]),
            "rg": np.array([s["rg_over_L"] for s in shape]),
            "gap": np.array(gap), "fix": fix, "dev": dev}


def plot(results, a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import cm

    ncol = len(a.show)
    fig = plt.figure(figsize=(2.3 * ncol + 0.6, 8.6))
    gs = fig.add_gridspec(3, ncol, height_ratios=[1.0, 1.0, 0.85], hspace=0.25, wspace=0.02)
    lim = 0.55 * 2 * HALFLEN * NSEG
    colors = cm.viridis(np.linspace(0.0, 0.85, NSEG))
    for row, (name, label, theta, phi, _) in enumerate(SHAPES):
        r = results[name]
        for col, s in enumerate(a.show):
            k = int(np.argmin(np.abs(r["strain"] - s)))
            ax = fig.add_subplot(gs[row, col], projection="3d")
            X, P = r["X"][k], r["P"][k]
            X = X - X.mean(axis=0)
            for j in range(NSEG):
                e0, e1 = X[j] - HALFLEN * P[j], X[j] + HALFLEN * P[j]
                ax.plot(*zip(e0, e1), color=colors[j], lw=4.5, solid_capstyle="round")
            # shadow on the x-y plane (bottom of the panel) to help the eye
            for j in range(NSEG):
                e0, e1 = X[j] - HALFLEN * P[j], X[j] + HALFLEN * P[j]
                ax.plot([e0[0], e1[0]], [e0[1], e1[1]], [-lim, -lim], color="0.75", lw=2)
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
            ax.set_zlim(-lim, lim)
            ax.set_box_aspect((1, 1, 1))
            ax.view_init(elev=18, azim=-62)
            ax.set_xticklabels([])
            ax.set_yticklabels([])
            ax.set_zticklabels([])
            ax.set_xlabel("x (flow)", fontsize=7, labelpad=-12)
            ax.set_ylabel("y (vort.)", fontsize=7, labelpad=-12)
            ax.set_zlabel("z (grad.)", fontsize=7, labelpad=-12)
            ax.set_title(rf"$\dot\gamma t = {r['strain'][k]:g}$, $R_e/L = {r['e2e'][k]:.3f}$",
                         fontsize=8, pad=-2)
            if col == 0:
                ax.text2D(-0.08, 0.5, rf"{label}" + "\n" + rf"$\theta_{{eq}} = {theta:g}$, "
                          rf"$\phi_{{eq}} = {phi:g}$", transform=ax.transAxes, rotation=90,
                          ha="center", va="center", fontsize=9)
    sub = gs[2, :].subgridspec(1, 2, wspace=0.22)
    bx = fig.add_subplot(sub[0, 0])
    cx = fig.add_subplot(sub[0, 1])
    for k, (name, label, theta, phi, ref) in enumerate(SHAPES):
        r = results[name]
        fx = r["fix"]
        bx.plot(fx[:, 0], fx[:, 1], color=f"C{k}", lw=1.3, label=rf"{label}: mean $|\theta-\theta_{{eq}}|$")
        bx.plot(fx[:, 0], fx[:, 2], color=f"C{k}", lw=1.0, ls="--",
                label=rf"{label}: mean $|\phi-\phi_{{eq}}|$")
        cx.plot(r["strain"], r["e2e"], color=f"C{k}", lw=1.3, label=rf"{label}: $R_e/L$")
        cx.plot(r["strain"], r["rg"], color=f"C{k}", lw=1.0, ls="--", label=rf"{label}: $R_g/L$")
        cx.axhline(ref[0], color=f"C{k}", lw=0.6, ls=":")
        cx.axhline(ref[1], color=f"C{k}", lw=0.6, ls=":")
    bx.set_xlabel(r"strain $\dot\gamma t$")
    bx.set_ylabel("hinge deviation (rad)")
    bx.set_ylim(0.0, 1.45 * max(results[n]["fix"][:, 1:3].max() for n in results))
    bx.legend(fontsize=7, frameon=False, loc="upper center", ncol=2)
    cx.set_xlabel(r"strain $\dot\gamma t$")
    cx.set_ylabel("shape (dotted: at rest)")
    cx.legend(fontsize=7, frameon=False, ncol=4, loc="upper center")
    cx.set_ylim(0.0, 1.2)
    fig.suptitle(rf"curved fibers in shear: $N_{{seg}} = {NSEG}$, $r_p = {RP:g}$, "
                 rf"$S_{{eff}} = {a.seff:g}$ (segments coloured from first to last)", fontsize=10,
                 y=0.995)
    fig.subplots_adjust(left=0.06, right=0.99, top=0.95, bottom=0.06)
    fig.savefig(PNG, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_exe_option(ap)
    ap.add_argument("--strain", type=float, default=100.0, help="total strain (default 100)")
    ap.add_argument("--dt", type=float, default=0.002, help="time step (default 0.002)")
    ap.add_argument("--seff", type=float, default=0.05, help="stiffness S_eff (default 0.05)")
    ap.add_argument("--every", type=int, default=10,
                    help="output interval of fix fiber/joint's values, steps (default 10)")
    ap.add_argument("--dumpevery", type=int, default=250,
                    help="dump interval, steps (default 250; a multiple of --every)")
    ap.add_argument("--show", type=float, nargs="+", default=[0, 25, 50, 75, 100],
                    help="strains drawn in shapes.png (default 0 25 50 75 100)")
    ap.add_argument("--no-plot", action="store_true", help="skip shapes.png")
    a = ap.parse_args()
    require(ap, a, positive=("strain", "dt", "seff"))
    if a.every < 1 or a.dumpevery < 1 or a.dumpevery % a.every:
        ap.error("--every and --dumpevery must be >= 1, --dumpevery a multiple of --every")
    if len(a.show) < 2:
        ap.error("--show needs at least two strains")
    os.chdir(HERE)
    how = "lmp_fiber executable" if a.exe else "Python module lammps_fiber"
    nsteps = int(round(a.strain / a.dt))
    b = build.fiber_radius(NSEG, RP, HALFLEN)
    kb = 8 * NSEG ** 4 * a.seff
    print(f"FIBER curved fibers in shear: N_seg = {NSEG}, r_p = {RP:g} (l = {HALFLEN:g}, "
          f"b = {b:.6g}, L = {2 * HALFLEN * NSEG:g}), S_eff = {a.seff:g} "
          f"(kappa_b = 8 N^4 S_eff = {kb:g}, kappa_t = 0.67 kappa_b)")
    p0 = np.asarray(AXIS) / np.linalg.norm(AXIS)
    print(f"  first segment axis ({p0[0]:.4f}, {p0[1]:.4f}, {p0[2]:.4f}) at the start; "
          f"{nsteps} steps (strain {a.strain:g}, dt {a.dt:g}, scheme euler, implicit hinges) "
          f"per fiber via the {how}")

    results, ok, wall = {}, True, 0.0
    for name, label, theta, phi, ref in SHAPES:
        f = files(name)
        segs, _ = build.write_single_fiber(f["data"], NSEG, RP, AXIS, BOX, theta_eq=theta,
                                           phi_eq=phi, halflen=HALFLEN, centroid=CENTROID)
        for k in ("out", "dump"):
            if os.path.exists(f[k]):
                os.remove(f[k])
        t0 = time.time()
        run_lammps(a, name, theta, phi)
        wall += time.time() - t0
        r = analyse(a, name, theta, phi)
        r["data_shape"] = build.shape_numbers([s.unwrapped(BOX) for s in segs],
                                              [s.axis for s in segs], HALFLEN)
        results[name] = r
    print(f"  LAMMPS: {wall:.1f} s for both\n")

    W = 26
    print(f"  {'shape numbers (MODEL 4.5)':{W}s} {'':8s} {'MODEL':>7s} {'data':>7s} "
          f"{'start':>7s} {'end':>7s} {'min':>7s} {'max':>7s}")
    for name, label, theta, phi, ref in SHAPES:
        r = results[name]
        for j, (key, lab) in enumerate((("e2e", "end-to-end/L"), ("rg", "R_g/L"))):
            v = r[key]
            d0 = r["data_shape"]["end_to_end_over_L" if key == "e2e" else "rg_over_L"]
            tag = f"{label} ({theta:g}, {phi:g})" if j == 0 else ""
            mref = f"{ref[j]:7.3f}" if j == 0 else f"{ref[j]:7.4f}"    # digits of MODEL.md 4.5
            print(f"  {tag:{W}s} {lab:>12s} {mref} {d0:7.4f} {v[0]:7.4f} {v[-1]:7.4f} "
                  f"{v.min():7.4f} {v.max():7.4f}")
            ok = ok and abs(d0 - ref[j]) < 5e-4 and abs(v[0] - ref[j]) < 5e-4

    print(f"\n  fix fiber/joint (f_joint[1..6]) {'':10s} {'start':>10s} {'end':>10s} "
          f"{'time mean':>10s} {'max':>10s}")
    names = ["[1] mean |theta-theta_eq|", "[2] mean |phi-phi_eq|", "[3] max joint gap (*)",
             "[4] max residual", "[5] joints", "[6] max |psi|"]
    for name, label, theta, phi, ref in SHAPES:
        fx = results[name]["fix"]
        print(f"  {label} (theta_eq {theta:g}, phi_eq {phi:g})")
        for k, nm in enumerate(names, start=1):
            col = fx[:, k]
            fmt = "10.0f" if k == 5 else "10.3e"
            print(f"    {nm:38s} {col[0]:{fmt}} {col[-1]:{fmt}} {col.mean():{fmt}} {col.max():{fmt}}")

    print("  (*) measured after the post-step projection, hence round-off")
    print("\n  check against the dumped segments (every dump frame)")
    for name, label, theta, phi, ref in SHAPES:
        r = results[name]
        d = r["dev"]
        good = max(d.values()) < 1e-8 and r["gap"].max() < 1e-9
        ok = ok and good
        print(f"    {label:9s} max joint gap from the dump {r['gap'].max():.1e}; |fix - dump| for mean "
              f"|dtheta| {d['theta']:.1e}, mean |dphi| {d['phi']:.1e}, max |psi| {d['psi']:.1e}"
              f"{'' if good else '  <-- FAIL'}")
    if not a.no_plot:
        plot(results, a)
        print(f"\n  wrote {PNG}, shapes_u.dat/.dump, shapes_helix.dat/.dump")
    print(f"\n  {'PASS' if ok else 'FAIL'}: initial shapes as in MODEL.md 4.5, joints closed, "
          f"fix fiber/joint output equals the angles recomputed from the dump")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
