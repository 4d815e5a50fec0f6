# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 8: specific viscosity against nL^3 for shorter fibers, r_p = 35:
rigid rods (N_seg 1, S_eff infinite, mu_s 20), straight flexible fibers
(N_seg 5, S_eff 0.7, theta_eq 0, mu_s 20) and slightly U-shaped ones
(theta_eq 0.1), compared in the paper with Chaouche & Koch's (2001) nylon
data (r_p 36, S_eff ~ 0.8). Those data are not reproduced here (they would
have to be digitised from the original); the figure marks the paper's
statements about them instead."""

from .base import Study, Table
from .report import finish_figure, setup_matplotlib, sub_step_variants
from .rows import columns, combine

SYSTEMS = {"rigid": ("rigid rods (N_seg 1)", 1, 0.0, None),
           "straight": ("straight flexible, S_eff 0.7", 5, 0.0, 0.7),
           "u0.1": (r"U $\theta_{eq}$ 0.1, S_eff 0.7", 5, 0.1, 0.7)}
NL3 = [5.0, 10.0, 20.0, 30.0, 40.0]
PAPER_U_FACTOR = 10.0     # "overpredict eta_sp by nearly an order of magnitude"


class Fig8(Study):
    name = "fig8"
    title = "eta_sp vs nL^3 at r_p 35: rigid rods, straight flexible and U (0.1) fibers, mu_s 20"
    paper = ["rigid rods and straight flexible fibers near Chaouche & Koch's data",
             "slightly U-shaped fibers (theta_eq 0.1) an order of magnitude above"]
    quick_strain = 5.0

    def points(self, opts):
        if opts.quick:
            grid = [("rigid", 20.0), ("u0.1", 20.0)]
        else:
            grid = [(s, c) for s in SYSTEMS for c in NL3]
        pts = []
        for sysname, nl3 in grid:
            label, nseg, theta, seff = SYSTEMS[sysname]
            zeta = (2.0 if opts.quick else 3.0) if nseg == 1 else (1.5 if opts.quick else 2.0)
            for seed in self.seeds(opts):
                pts.append(self.suspension(
                    opts, f"{sysname}_nL3-{nl3:g}_s{seed}",
                    {"system": sysname, "nl3": nl3, "n_seg": nseg, "theta_eq": theta,
                     "seff": "inf" if seff is None else seff, "mu_s": 20.0, "seed": seed},
                    nseg=nseg, rp=35.0, theta=theta, phi=0.0, nl3=nl3, zeta=zeta, seed=seed,
                    seff=seff, mu_s=20.0))
        return pts

    def reduce(self, opts, points, results):
        rows = [r for _, r in combine(points, results, lambda p: (p["system"], p["nl3"]))]
        cols = columns(["system", "nl3", "n_seg", "theta_eq", "seff", "mu_s", "eta_sp"],
                       {"eta_sp_err": ["eta_sp_sb"]})
        return [Table("", cols, rows)]

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        rows = tables[0].rows
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.5, 4.3))
        by = {}
        for k, (sysname, (label, *_)) in enumerate(SYSTEMS.items()):
            rr = sorted((r for r in rows if r["system"] == sysname), key=lambda r: r["nl3"])
            if not rr:
                continue
            by[sysname] = {r["nl3"]: r for r in rr}
            ax.errorbar([r["nl3"] for r in rr], [r["eta_sp"] for r in rr],
                        yerr=[r["eta_sp_err"] for r in rr], marker="os^"[k], color=f"C{k}",
                        capsize=3, label=label)
        # the points run with the other sub-step setting, where their CSV lies
        # beside this figure (U 0.1 at nL^3 40 needs sub-steps)
        for label, other in sub_step_variants(path, self.name):
            for k, sysname in enumerate(SYSTEMS):
                rr = sorted((r for r in other if r["system"] == sysname), key=lambda r: r["nl3"])
                if not rr:
                    continue
                ax.errorbar([r["nl3"] for r in rr], [r["eta_sp"] for r in rr], yerr=[r["eta_sp_err"] for r in rr],
                            marker="os^"[k], ls="none", mfc="none", color=f"C{k}", capsize=3,
                            label=f"{SYSTEMS[sysname][0]}, {label}")
                if "rigid" in by:
                    cs = [r for r in rr if r["nl3"] in by["rigid"]]
                    bx.plot([r["nl3"] for r in cs], [r["eta_sp"] / by["rigid"][r["nl3"]]["eta_sp"] for r in cs],
                            "os^"[k], mfc="none", color=f"C{k}", label=f"{SYSTEMS[sysname][0]} / rigid, {label}")
        ax.set_yscale("log")
        ax.set_xlabel(r"$nL^3$")
        ax.set_ylabel(r"$\eta_{sp}$")
        ax.legend(fontsize=8, frameon=False, title="Chaouche & Koch (2001) data not included",
                  title_fontsize=7)
        if "rigid" in by:
            for sysname, k in (("straight", 1), ("u0.1", 2)):
                if sysname in by:
                    cs = sorted(set(by[sysname]) & set(by["rigid"]))
                    bx.plot(cs, [by[sysname][c]["eta_sp"] / by["rigid"][c]["eta_sp"] for c in cs],
                            marker="os^"[k], color=f"C{k}", label=f"{SYSTEMS[sysname][0]} / rigid")
        bx.axhline(PAPER_U_FACTOR, color="gold", lw=2, ls="--",
                   label="paper: U ~ an order of magnitude above (the data)")
        bx.axhline(1.0, color="0.5", lw=0.8, ls=":", label="paper: straight ~ rigid ~ data")
        bx.set_yscale("log")
        bx.set_xlabel(r"$nL^3$")
        bx.set_ylabel(r"$\eta_{sp}$ / $\eta_{sp}$(rigid rods)")
        bx.legend(fontsize=8, frameon=False)
        finish_figure(fig, path, opts, rows, r"Fig. 8: $r_p$ = 35, $\mu_s$ = 20")

    def checks(self, opts, tables, results):
        rows = {(r["system"], r["nl3"]): r for r in tables[0].rows}
        out = []
        for (sysname, c), r in sorted(rows.items()):
            rig = rows.get(("rigid", c))
            if sysname == "rigid":
                # rigid rods follow slender-body theory for their own orientations
                # (the paper: near the data of Chaouche & Koch)
                q = r["eta_sp"] / r["eta_sp_sb"]
                out.append((abs(q - 1.0) < 0.05, f"rigid rods, nL^3 {c:g}: eta_sp / slender-body "
                                                 f"value of their orientations = {q:.3f} (within 5 %)"))
            elif sysname == "u0.1" and rig:
                # the factor ~10 is a steady state: the rods align over their
                # Jeffery period (154 strain units) while U fibers keep
                # turning; a short run shows only the order (U/rigid 1.3-3.4
                # over seeds 1-3 at strain 5)
                out.append((r["eta_sp"] > rig["eta_sp"],
                            f"nL^3 {c:g}: U fibers (theta_eq 0.1) more viscous than rigid rods "
                            f"({r['eta_sp']:.4f} vs {rig['eta_sp']:.4f}, ratio "
                            f"{r['eta_sp'] / rig['eta_sp']:.2f}; paper ~10 at steady state)"))
        return out


STUDY = Fig8()
