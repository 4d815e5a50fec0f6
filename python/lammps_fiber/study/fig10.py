# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 10: pair distribution function g(r) of the fiber centres of mass of
a flocculated (mu_s = 20) and a homogeneous (mu_s = 1) suspension after
strain 1500, (N_seg, r_p, nL^3, S_eff) = (5, 75, 15, 0.05). The text gives
helical fibers (theta_eq, phi_eq) = (0.8, 0.7); the caption says (0.1, 0),
which stays homogeneous with mu_s = 20 in Fig. 11 (C): the text's helix is
used (MODEL.md 6). g is normalised to 1 for uniformly placed centres
(structure.py); flocculated means g(0.01 L) >= 3 (Schmid et al. 2000), here
over r < 0.02 L.

FIG10.csv: one row per mu_s; fig10_gr.csv: the g(r) curves (bins of 0.02 L)."""

import numpy as np

from .base import Study, Table
from .report import finish_figure, setup_matplotlib
from .results import GR_BIN
from .rows import COMMON_COLUMNS, combine

MUS = [1.0, 20.0]
NEAR = 0.2      # g averaged over r < 0.2 L: the near field, with more pairs than the floc bin


class Fig10(Study):
    name = "fig10"
    title = "g(r) of fiber centres: helices (0.8, 0.7), nL^3 15, S_eff 0.05, mu_s 1 and 20"
    paper = ["mu_s 20 flocculates (g(0.01 L) >= 3, the criterion of Schmid et al.); "
             "mu_s 1 homogeneous (g ~ 1 at all r)"]
    quick_strain = 10.0

    def points(self, opts):
        pts = []
        for mu in MUS:
            for seed in self.seeds(opts):
                pts.append(self.suspension(
                    opts, f"mu{mu:g}_s{seed}", {"mu_s": mu, "seed": seed},
                    com=0.25 if opts.quick else 1.0,
                    nseg=5, rp=75.0, theta=0.8, phi=0.7, nl3=15.0,
                    zeta=1.5 if opts.quick else 2.0, seed=seed, seff=0.05, mu_s=mu, snapshots=True))
        return pts

    def reduce(self, opts, points, results):
        rows = [r for _, r in combine(points, results, lambda p: p["mu_s"])]
        curves = []
        for r in rows:
            gs = []
            for p in points:
                if p.params["mu_s"] == r["mu_s"] and p.name in results:
                    gr = results[p.name].pair_distribution(expected=True)
                    if gr is not None:
                        gs.append(gr)
            if not gs:
                continue
            # seeds pooled by their pair counts: g = sum(counts)/sum(ideal)
            rr = gs[0][0]
            ideal = np.sum([g[3] for g in gs], axis=0)
            g = np.sum([g[1] * g[3] for g in gs], axis=0) / ideal
            # standard errors pooled like the counts; reported at 95 % (1.96x), as g_001L_err
            err = np.sqrt(np.sum([(g_[2] * g_[3]) ** 2 for g_ in gs], axis=0)) / ideal
            for x, y, e, n in zip(rr, g, err, ideal):
                curves.append({"mu_s": r["mu_s"], "r_over_L": x, "g": y, "g_err": 1.96 * e,
                               "ideal_pairs": n})
            near = rr < NEAR
            r["g_near"] = float(np.sum(g[near] * ideal[near]) / np.sum(ideal[near]))
            r["g_near_err"] = 1.96 * float(np.sqrt(np.sum((err[near] * ideal[near]) ** 2)) / np.sum(ideal[near]))
        cols = (["mu_s", "g_001L", "g_001L_err", "floc", "g_near", "g_near_err", "eta_sp"]
                + [c for c in COMMON_COLUMNS if c not in ("g_001L", "g_001L_err", "floc")])
        head = [f"g_near: g over r < {NEAR:g} L (bins of {GR_BIN:g} L pooled by their ideal-gas pairs); "
                "g_near_err at 95 % (1.96 x the standard error of the blocks of the window's frames)"]
        return [Table("", cols, rows, head),
                Table("gr", ["mu_s", "r_over_L", "g", "g_err", "ideal_pairs"], curves,
                      [f"g(r) of the fiber centres over the averaging window, bins of {GR_BIN:g} L; g_err at "
                       "95 % (1.96 x the standard error of the blocks of the window's frames); "
                       "ideal_pairs: pairs a homogeneous suspension puts in the bin over the window"])]

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        rows, curves = tables[0].rows, tables[1].rows
        fig, ax = plt.subplots(figsize=(6.5, 4.3))
        for k, mu in enumerate(sorted({c["mu_s"] for c in curves})):
            cc = [c for c in curves if c["mu_s"] == mu]
            ax.errorbar([c["r_over_L"] for c in cc], [c["g"] for c in cc],
                        yerr=[c["g_err"] for c in cc], color=f"C{k}", marker="o", ms=3, capsize=2,
                        lw=1, label=rf"$\mu_s$ = {mu:g}")
        ax.axhline(1.0, color="0.5", lw=0.8, ls=":", label="homogeneous (g = 1)")
        ax.axhline(3.0, color="gold", lw=2, ls="--",
                   label=r"paper: floc when $g(0.01L) \geq 3$ ($\mu_s$ 20 flocs, 1 does not)")
        ax.axvline(0.01, color="0.6", lw=0.8)
        ax.set_xlabel(r"$r/L$ (fiber centres of mass)")
        ax.set_ylabel(r"$g(r)$")
        ax.set_ylim(0.0, None)
        ax.legend(fontsize=8, frameon=False)
        finish_figure(fig, path, opts, rows, r"Fig. 10: helices (0.8, 0.7), $nL^3$ = 15, $S_{eff}$ = 0.05",
                      ax=ax)
        self.plot_fibers(opts, results, path[:-len(".png")])

    def plot_fibers(self, opts, results, stem):
        """The paper's Fig. 10 (b, c): the fibers of the first seed of each
        mu_s at its last snapshot, colored by cluster of touching fibers,
        STEM_fibers_mu<mu_s>.png. Returns the files written."""
        from .. import render
        written = []
        for mu in MUS:
            names = sorted(n for n, r in results.items() if r.point.params.get("mu_s") == mu and r.snapshot)
            if not names:
                continue
            res = results[names[0]]
            snap = render.read_snapshot(res.snapshot)
            labels, sizes = render.clusters(snap)
            fig = render.render(snap, color="cluster", size=(900, 750), title=(
                f"Fig. 10 {'(c)' if mu >= 5 else '(b)'}: helices (0.8, 0.7), nL^3 15, mu_s {mu:g}, strain "
                f"{snap.step * res.point.dt:g}{' (quick)' if opts.quick else ''}; the largest cluster of "
                f"touching fibers holds {max(sizes)} of {res.n_fibers}"))
            path = f"{stem}_fibers_mu{mu:g}.png"
            fig.savefig(path)
            written.append(path)
        return written

    def checks(self, opts, tables, results):
        rows = {r["mu_s"]: r for r in tables[0].rows}
        out = []
        if 1.0 in rows and 20.0 in rows:
            a, b = rows[1.0], rows[20.0]
            # friction locks touching helices into clusters that draw their
            # centres together: the start of a floc. Seeds 1-3 of the quick
            # set (strain 10): g(r < 0.2 L) 0.68-0.92 at mu_s 1 against
            # 0.88-1.30 at 20 (2-4 sigma apart), clusters 2.1-3.6x larger,
            # eta_sp 2.9-7x higher
            out.append((b["g_near"] > a["g_near"],
                        f"g over r < {NEAR:g} L higher with mu_s 20 than with 1: "
                        f"{b['g_near']:.3f} +- {b['g_near_err']:.3f} vs {a['g_near']:.3f} +- "
                        f"{a['g_near_err']:.3f}"))
            out.append((b["largest_cluster_frac"] > 1.5 * a["largest_cluster_frac"],
                        f"largest friction cluster: {a['largest_cluster_frac']:.2f} (mu_s 1) vs "
                        f"{b['largest_cluster_frac']:.2f} (mu_s 20) of the segments (> 1.5x)"))
            out.append((b["eta_sp"] > 2.0 * a["eta_sp"],
                        f"eta_sp {a['eta_sp']:.3f} (mu_s 1) vs {b['eta_sp']:.3f} (mu_s 20) (> 2x)"))
        return out


STUDY = Fig10()
