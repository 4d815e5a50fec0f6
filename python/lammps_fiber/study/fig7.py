# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 7: (a) specific viscosity and (b) N1/E_Y against the dimensionless
shear rate eta0 gdot/E_Y for r_p = 75, 100, 150 at Phi = 0.003 (nL^3 = 21.5,
38.2, 85.9), (N_seg, theta_eq, phi_eq, mu_s) = (5, 0.1, 0, 20), after strain
1500. The shear rate enters only through S_eff = pi / (64 r_p^4 eta0 gdot/E_Y)
(MODEL.md 1.3): the contact law scales with gdot, so the run is the same
scene at another stiffness. The paper does not list its abscissae; the set
here spans the plotted decades up to the 3e-7 it quotes for r_p = 150."""

import math

from .. import analysis
from .base import Study, Table
from .report import finish_figure, paper_marker, setup_matplotlib
from .rows import COMMON_COLUMNS, combine

RPS = [75.0, 100.0, 150.0]
PHI = 0.003
RATES = [1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 3e-7]      # eta0 gdot / E_Y
PAPER_DTHETA = (150.0, 3e-7, 0.086)                # <|theta - theta_eq|> quoted in Sec. IV
# (r_p, eta0 gdot/E_Y) -> the strain the point runs to by default, where the
# paper's 1500 costs more than this study can spend (studies/README.md,
# bench/floc_size.sh). r_p 150 at 1e-9: by strain 70 one floc holds ~3000
# of the 3440 segments, its factor ~1.6e7 multiply-adds, and a step takes
# 10-30 sub-steps: 0.3-0.65 s per step, 30-70 h for strain 1500 on one core.
# At 3e-9: a floc of 1500-2700 segments from strain ~150 on, 20-50 ms per
# step, 13.6 s of loop time per strain unit (4.5 h to strain 1200, 5.7 h
# to 1500); strain 1200 still averages 800 strain units (the paper: >= 500)
COST_LIMITED_STRAIN = {(150.0, 1e-9): 150.0, (150.0, 3e-9): 1200.0}


class Fig7(Study):
    name = "fig7"
    title = "eta_sp and N1/E_Y vs eta0 gdot/E_Y for r_p 75, 100, 150 (Phi 0.003, U 0.1, mu_s 20)"
    paper = ["shear thinning for every r_p, stronger with r_p; weak r_p dependence at high rate",
             "N1/E_Y rises with r_p, more at low shear rates",
             "<|theta - theta_eq|> = 0.086 at eta0 gdot/E_Y = 3e-7, r_p = 150"]
    quick_strain = 5.0

    def points(self, opts):
        if opts.quick:
            grid = [(75.0, x) for x in (1e-8, 3e-7)]
        else:
            grid = [(rp, x) for rp in RPS for x in RATES]
        pts = []
        for rp, x in grid:
            seff = float(analysis.seff_from_eta0_gdot_over_EY(rp, x))
            for seed in self.seeds(opts):
                pts.append(self.suspension(
                    opts, f"rp{rp:g}_rate{x:g}_s{seed}",
                    {"r_p": rp, "eta0_gdot_over_EY": x, "seff": seff, "phi_volume": PHI,
                     "seed": seed},
                    nseg=5, rp=rp, theta=0.1, phi=0.0, phi_volume=PHI,
                    zeta=1.5 if opts.quick else 2.0, seed=seed, seff=seff, mu_s=20.0,
                    cost_limit=COST_LIMITED_STRAIN.get((rp, x))))
        return pts

    def reduce(self, opts, points, results):
        rows = [r for _, r in combine(points, results, lambda p: (p["r_p"], p["eta0_gdot_over_EY"]))]
        for r in rows:
            r["nl3"] = 4.0 * PHI * r["r_p"] ** 2 / math.pi
            r["n1_over_EY"] = float(analysis.n1_over_EY(r["n1"], r["r_p"], r["seff"]))
            r["n1_over_EY_err"] = float(analysis.n1_over_EY(r["n1_err"], r["r_p"], r["seff"]))
        cols = (["r_p", "eta0_gdot_over_EY", "seff", "phi_volume", "nl3", "eta_sp", "n1_over_EY",
                 "n1_over_EY_err"] + COMMON_COLUMNS)
        return [Table("", cols, rows)]

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        rows = tables[0].rows
        fig, axs = plt.subplots(1, 3, figsize=(13, 4.2))
        longest = max((r["strain"] for r in rows), default=0.0)
        for k, rp in enumerate(RPS):
            rr = sorted((r for r in rows if r["r_p"] == rp), key=lambda r: r["eta0_gdot_over_EY"])
            if not rr:
                continue
            x = [r["eta0_gdot_over_EY"] for r in rr]
            lab = rf"$r_p$ = {rp:g} ($nL^3$ = {rr[0]['nl3']:.3g})"
            axs[0].errorbar(x, [r["eta_sp"] for r in rr], yerr=[r["eta_sp_err"] for r in rr],
                            marker="os^"[k], color=f"C{k}", capsize=3, label=lab)
            axs[1].errorbar(x, [r["n1_over_EY"] for r in rr], yerr=[r["n1_over_EY_err"] for r in rr],
                            marker="os^"[k], color=f"C{k}", capsize=3, label=lab)
            axs[2].plot(x, [r["mean_dtheta"] for r in rr], marker="os^"[k], color=f"C{k}", label=lab)
            for r in rr:    # a point shorter than the others (COST_LIMITED_STRAIN) says so
                if r["strain"] < 0.99 * longest:
                    for ax, y in zip(axs, ("eta_sp", "n1_over_EY", "mean_dtheta")):
                        ax.plot([r["eta0_gdot_over_EY"]], [r[y]], marker="o", ms=13, mfc="none",
                                color=f"C{k}")
                        ax.annotate(f"strain {r['strain']:g}", (r["eta0_gdot_over_EY"], r[y]),
                                    textcoords="offset points", xytext=(8, -12), fontsize=7,
                                    color=f"C{k}")
        paper_marker(axs[2], PAPER_DTHETA[1], PAPER_DTHETA[2], color="C2",
                     label=r"paper: 0.086 at $3\times10^{-7}$, $r_p$ = 150")
        for ax, yl in zip(axs, (r"$\eta_{sp}$", r"$N_1/E_Y$", r"$\langle|\theta-\theta_{eq}|\rangle$")):
            ax.set_xscale("log")
            ax.set_xlabel(r"$\eta_0\dot\gamma/E_Y$")
            ax.set_ylabel(yl)
            ax.legend(fontsize=7, frameon=False)
        axs[0].set_yscale("log")
        n1 = [r["n1_over_EY"] for r in rows]
        if all(v > 0 for v in n1):
            axs[1].set_yscale("log")
        axs[2].set_yscale("log")
        finish_figure(fig, path, opts, rows,
                      r"Fig. 7: $\Phi$ = 0.003, U fibers $\theta_{eq}$ = 0.1, $\mu_s$ = 20")

    def checks(self, opts, tables, results):
        out = []
        for rp in RPS:
            rr = sorted((r for r in tables[0].rows if r["r_p"] == rp),
                        key=lambda r: r["eta0_gdot_over_EY"])
            if len(rr) < 2:
                continue
            lo, hi = rr[0], rr[-1]
            # hinge deflection under the same flow grows as the stiffness drops
            out.append((hi["mean_dtheta"] > 3.0 * lo["mean_dtheta"],
                        f"r_p {rp:g}: <|theta - theta_eq|> grows with eta0 gdot/E_Y "
                        f"({lo['mean_dtheta']:.2e} -> {hi['mean_dtheta']:.2e}, > 3x)"))
            out.append((hi["eta_sp"] < lo["eta_sp"],
                        f"r_p {rp:g}: shear thinning, eta_sp falls from eta0 gdot/E_Y "
                        f"{lo['eta0_gdot_over_EY']:g} to {hi['eta0_gdot_over_EY']:g} "
                        f"({lo['eta_sp']:.4f} -> {hi['eta_sp']:.4f})"))
        return out


STUDY = Fig7()
