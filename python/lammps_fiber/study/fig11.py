# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 11: specific viscosity against 1/S_eff (a dimensionless shear rate)
at nL^3 = 15, r_p = 75, N_seg = 5 for (A) helices (0.8, 0.7) with mu_s = 20,
(B) the same helices with mu_s = 1 and (C) U fibers (0.1, 0) with mu_s = 20
(the caption's "(0.1, 0.20)" read as (theta_eq, phi_eq, mu_s) = (0.1, 0, 20),
MODEL.md 6). The paper does not list its abscissae; the set here spans
1/S_eff = 10 - 3000 around the floc threshold ~400 it quotes."""

from .base import Study, Table
from .report import finish_figure, setup_matplotlib
from .rows import COMMON_COLUMNS, combine

SYSTEMS = {"A": ("(A) helix, mu_s 20", 0.8, 0.7, 20.0),
           "B": ("(B) helix, mu_s 1", 0.8, 0.7, 1.0),
           "C": ("(C) U 0.1, mu_s 20", 0.1, 0.0, 20.0)}
INV_SEFF = [10.0, 30.0, 100.0, 300.0, 1000.0, 3000.0]
PAPER_FLOC_INV = 400.0     # (A) flocculates for 1/S_eff <~ 400


class Fig11(Study):
    name = "fig11"
    title = "eta_sp vs 1/S_eff: (A) helix mu_s 20, (B) helix mu_s 1, (C) U mu_s 20 (nL^3 15)"
    paper = ["(A) flocculates below 1/S_eff ~ 400 and shear-thins over the whole range",
             "(B), (C) homogeneous, low-rate plateau then thinning, eta_sp(B) > eta_sp(C) at low "
             "1/S_eff; all three meet at large 1/S_eff"]
    quick_strain = 5.0

    def points(self, opts):
        if opts.quick:
            grid = [("A", 20.0), ("A", 2000.0), ("B", 20.0), ("C", 20.0)]
        else:
            grid = [(s, x) for s in SYSTEMS for x in INV_SEFF]
        pts = []
        for sysname, inv in grid:
            label, theta, phi, mu = SYSTEMS[sysname]
            for seed in self.seeds(opts):
                pts.append(self.suspension(
                    opts, f"{sysname}_inv{inv:g}_s{seed}",
                    {"system": sysname, "theta_eq": theta, "phi_eq": phi, "mu_s": mu,
                     "inv_seff": inv, "seed": seed},
                    nseg=5, rp=75.0, theta=theta, phi=phi, nl3=15.0,
                    zeta=1.5 if opts.quick else 2.0, seed=seed, seff=1.0 / inv, mu_s=mu))
        return pts

    def reduce(self, opts, points, results):
        rows = [r for _, r in combine(points, results, lambda p: (p["system"], p["inv_seff"]))]
        cols = ["system", "theta_eq", "phi_eq", "mu_s", "inv_seff", "eta_sp"] + COMMON_COLUMNS
        return [Table("", cols, rows)]

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        rows = tables[0].rows
        fig, ax = plt.subplots(figsize=(6.8, 4.5))
        for k, (sysname, (label, *_)) in enumerate(SYSTEMS.items()):
            rr = sorted((r for r in rows if r["system"] == sysname), key=lambda r: r["inv_seff"])
            if not rr:
                continue
            ax.errorbar([r["inv_seff"] for r in rr], [r["eta_sp"] for r in rr],
                        yerr=[r["eta_sp_err"] for r in rr], marker="os^"[k], color=f"C{k}",
                        capsize=3, label=label)
            for r in rr:
                if r["floc"] == 1:
                    ax.plot([r["inv_seff"]], [r["eta_sp"]], "s", ms=12, mfc="none", mec="C3")
        ax.plot([], [], "s", ms=10, mfc="none", mec="C3", label=r"floc: $g(0.01L) \geq 3$")
        ax.axvline(PAPER_FLOC_INV, color="gold", lw=2, ls="--",
                   label=r"paper: (A) flocs for $1/S_{eff} \lesssim 400$")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$1/S_{eff}$")
        ax.set_ylabel(r"$\eta_{sp}$")
        ax.legend(fontsize=8, frameon=False)
        finish_figure(fig, path, opts, rows, r"Fig. 11: $nL^3$ = 15, $r_p$ = 75", ax=ax)

    def checks(self, opts, tables, results):
        rows = {(r["system"], r["inv_seff"]): r for r in tables[0].rows}
        out = []
        invs = sorted({x for s, x in rows if s == "A"})
        if len(invs) >= 2:
            lo, hi = rows[("A", invs[0])], rows[("A", invs[-1])]
            out.append((hi["eta_sp"] < lo["eta_sp"],
                        f"(A) shear-thins: eta_sp {lo['eta_sp']:.3f} at 1/S_eff {invs[0]:g} -> "
                        f"{hi['eta_sp']:.3f} at {invs[-1]:g}"))
        x = invs[0] if invs else None
        a, b, c = rows.get(("A", x)), rows.get(("B", x)), rows.get(("C", x))
        if a and b:
            out.append((a["eta_sp"] > b["eta_sp"],
                        f"1/S_eff {x:g}: friction raises the helices' eta_sp, (A) {a['eta_sp']:.3f} "
                        f"> (B) {b['eta_sp']:.3f}"))
        if b and c:
            # helices never align with the flow, the U nearly does (paper Sec. III D)
            out.append((b["eta_sp"] > c["eta_sp"],
                        f"1/S_eff {x:g}: (B) helices above (C) U fibers ({b['eta_sp']:.3f} > "
                        f"{c['eta_sp']:.3f})"))
        return out


STUDY = Fig11()
