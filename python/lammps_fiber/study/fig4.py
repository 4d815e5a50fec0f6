# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 4: steady-state specific viscosity against the concentration nL^3 for
straight rigid rods (N_seg = 1), straight flexible fibers and U-shaped
fibers (theta_eq 0.1, 0.3; N_seg = 5, S_eff = 0.05), r_p = 75, without
(mu_s = 0) and with (mu_s = 20) static friction; error bars from replicate
runs (95 %). Run also with --friction-range gap (friction out to the gap
cutoff): the paper's "unchanged by friction" for rigid rods rests on which
contacts have friction."""

import math

from .base import Study, Table
from .report import default_range_rows, finish_figure, setup_matplotlib
from .rows import columns, combine

# name -> (label, N_seg, theta_eq, S_eff)
SYSTEMS = {"rigid": ("straight rigid (N_seg 1)", 1, 0.0, None),
           "straight": ("straight flexible", 5, 0.0, 0.05),
           "u0.1": (r"U, $\theta_{eq}$ 0.1", 5, 0.1, 0.05),
           "u0.3": (r"U, $\theta_{eq}$ 0.3", 5, 0.3, 0.05)}
NL3 = [5.0, 10.0, 20.0, 30.0, 40.0]
# <|theta_i - theta_eq|> the paper quotes for the runs of Fig. 4 (Sec. III A)
PAPER_DTHETA = {"straight": 6e-4, "u0.1": 4.6e-3, "u0.3": 1.6e-2}
MUS = [0.0, 20.0]


class Fig4(Study):
    name = "fig4"
    title = "eta_sp vs nL^3: straight rigid, straight flexible and U fibers, mu_s 0 and 20"
    paper = ["eta_sp linear in nL^3 for straight fibers; unchanged by mu_s = 20 for rigid rods",
             "U (theta_eq 0.1) about twice straight at nL^3 = 40 (mu_s 0)",
             "with mu_s = 20, U more than doubles for nL^3 >= 30 (super-linear in nL^3)"]
    quick_strain = 10.0
    default_seeds = 3
    uses_friction_range = True

    def _set(self, opts):
        if opts.quick:
            # rigid rods at three concentrations (cheap: one segment per fiber),
            # and the jointed fibers at the densest one in the smaller cell
            return ([("rigid", c, m) for c in (10.0, 20.0, 40.0) for m in MUS]
                    + [("straight", 40.0, 0.0), ("u0.1", 40.0, 0.0), ("u0.1", 40.0, 20.0)])
        return [(s, c, m) for s in SYSTEMS for c in NL3 for m in MUS]

    def points(self, opts):
        pts = []
        for sysname, nl3, mu in self._set(opts):
            label, nseg, theta, seff = SYSTEMS[sysname]
            # rods (L = 2 l) are cheap: a larger cell for a larger sample
            # (zeta 3: 135-1080 rods); jointed fibers zeta 2 (1.5 with --quick)
            zeta = (2.0 if opts.quick else 3.0) if nseg == 1 else (1.5 if opts.quick else 2.0)
            for seed in self.seeds(opts):
                pts.append(self.suspension(
                    opts, f"{sysname}_nL3-{nl3:g}_mu{mu:g}_s{seed}",
                    {"system": sysname, "nl3": nl3, "theta_eq": theta, "n_seg": nseg,
                     "mu_s": mu, "seed": seed},
                    nseg=nseg, rp=75.0, theta=theta, phi=0.0, nl3=nl3, zeta=zeta, seed=seed,
                    seff=seff, mu_s=mu))
        return pts

    def reduce(self, opts, points, results):
        rows = [r for _, r in combine(points, results,
                                      lambda p: (p["system"], p["nl3"], p["mu_s"]))]
        for r in rows:
            r["paper_mean_dtheta"] = PAPER_DTHETA.get(r["system"], float("nan"))
        cols = columns(["system", "nl3", "theta_eq", "n_seg", "mu_s", "eta_sp"],
                       {"eta_sp_err": ["eta_sp_sb"], "mean_dtheta": ["paper_mean_dtheta"]})
        return [Table("", cols, rows)]

    @staticmethod
    def _get(rows, system, nl3, mu):
        for r in rows:
            if r["system"] == system and r["nl3"] == nl3 and r["mu_s"] == mu:
                return r
        return None

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        own = tables[0].rows
        # with --friction-range gap: the default range's table beside this one,
        # drawn dotted; its mu_s = 0 points stand for the missing ones here
        ref = default_range_rows(path, self, opts)
        rows = own + [r for r in ref if r["mu_s"] == 0.0 and not self._get(own, r["system"], r["nl3"], 0.0)]
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.4))
        for k, (sysname, (label, *_)) in enumerate(SYSTEMS.items()):
            for mu in MUS:
                rr = sorted((r for r in rows if r["system"] == sysname and r["mu_s"] == mu),
                            key=lambda r: r["nl3"])
                if not rr:
                    continue
                ax.errorbar([r["nl3"] for r in rr], [r["eta_sp"] for r in rr],
                            yerr=[r["eta_sp_err"] for r in rr], color=f"C{k}", marker="os^v"[k],
                            mfc="none" if mu == 0 else f"C{k}", ls="-" if mu else "--", capsize=3,
                            label=rf"{label}, $\mu_s$ = {mu:g}")
            rr = sorted((r for r in ref if r["system"] == sysname and r["mu_s"] == 20.0
                         and self._get(own, sysname, r["nl3"], 20.0)), key=lambda r: r["nl3"])
            if rr:
                ax.errorbar([r["nl3"] for r in rr], [r["eta_sp"] for r in rr],
                            yerr=[r["eta_sp_err"] for r in rr], color=f"C{k}", marker="os^v"[k],
                            mfc="w", ls=":", capsize=3, alpha=0.7)
        if ref:
            ax.plot([], [], "o:", color="0.4", mfc="w", label=r"dotted: $\mu_s$ = 20, default friction range")
        ax.set_xlabel(r"$nL^3$")
        ax.set_ylabel(r"$\eta_{sp}$")
        ax.legend(fontsize=7, frameon=False, ncol=2)
        # ratios against the paper's statements
        cs = sorted({r["nl3"] for r in rows})
        for sysname, k in (("rigid", 0), ("straight", 1), ("u0.1", 2), ("u0.3", 3)):
            for table, style, what in ((rows, "-", False), (ref, ":", True)):
                xs, ys = [], []
                for c in cs:
                    a, b = self._get(table, sysname, c, 20.0), self._get(rows, sysname, c, 0.0)
                    if a and b and b["eta_sp"] > 0 and self._get(own, sysname, c, 20.0):
                        xs.append(c)
                        ys.append(a["eta_sp"] / b["eta_sp"])
                if xs:
                    bx.plot(xs, ys, marker="os^v"[k], color=f"C{k}", ls=style, mfc="w" if what else f"C{k}",
                            label=None if what else rf"{SYSTEMS[sysname][0]}: $\mu_s$ 20 / $\mu_s$ 0")
        xs, ys = [], []
        for c in cs:
            a, b = self._get(rows, "u0.1", c, 0.0), self._get(rows, "straight", c, 0.0)
            if a and b and b["eta_sp"] > 0:
                xs.append(c)
                ys.append(a["eta_sp"] / b["eta_sp"])
        if xs:
            bx.plot(xs, ys, "k--", marker="x", label=r"U 0.1 / straight flexible ($\mu_s$ 0)")
        bx.plot([40], [2.0], "*", ms=14, color="gold", mec="k", label="paper: U / straight = 2 at $nL^3$ 40")
        bx.plot([30, 40], [2.0, 2.0], "^", ms=9, color="C2", mec="k",
                label=r"paper: U 0.1, $\mu_s$ 20 / 0 > 2 for $nL^3 \geq$ 30")
        bx.axhline(1.0, color="C0", lw=0.8, ls=":", label="paper: rigid rods, friction changes nothing")
        if ref:
            bx.plot([], [], "o:", color="0.4", mfc="w", label="dotted: default friction range")
        bx.set_xlabel(r"$nL^3$")
        bx.set_ylabel(r"ratio of $\eta_{sp}$")
        bx.legend(fontsize=7, frameon=False)
        fr = "" if opts.friction == "loaded" else "; friction out to the gap cutoff (dotted: default range)"
        finish_figure(fig, path, opts, own, rf"Fig. 4: $r_p$ = 75, $S_{{eff}}$ = 0.05 (flexible), "
                      rf"open: $\mu_s$ = 0, filled: $\mu_s$ = 20{fr}")

    def checks(self, opts, tables, results):
        rows = tables[0].rows
        out = []
        rig = sorted((r for r in rows if r["system"] == "rigid" and r["mu_s"] == 0.0),
                     key=lambda r: r["nl3"])
        for r in rig:
            # "consistent with slender body theory" (paper Sec. III A): eta_sp of
            # the rods equals the Batchelor value of their own sampled
            # orientations (Eq. 12; MODEL.md 5.3) but for the contacts' part,
            # so eta_sp / nL^3 is one orientation moment at every concentration
            q = r["eta_sp"] / r["eta_sp_sb"]
            out.append((abs(q - 1.0) < 0.05,
                        f"rigid rods, nL^3 {r['nl3']:g}, mu_s 0: eta_sp / slender-body value of the "
                        f"rods' orientations = {q:.3f} (within 5 % of 1)"))
        worst = 0.0
        pairs = 0
        for r in rows:
            if r["system"] == "rigid" and r["mu_s"] == 20.0:
                b = self._get(rows, "rigid", r["nl3"], 0.0)
                if b:
                    worst = max(worst, abs(r["eta_sp"] / b["eta_sp"] - 1.0))
                    pairs += 1
        if pairs:
            # same start with and without friction: only friction differs
            out.append((worst < 0.05, f"rigid rods: eta_sp changed by mu_s = 20 by at most "
                                      f"{100 * worst:.1f} % (< 5 %; the paper: unchanged)"))
        for c in sorted({r["nl3"] for r in rows}):
            u, u20 = self._get(rows, "u0.1", c, 0.0), self._get(rows, "u0.1", c, 20.0)
            if u and u20:
                out.append((u20["eta_sp"] > u["eta_sp"],
                            f"nL^3 {c:g}: friction raises eta_sp of U fibers "
                            f"({u['eta_sp']:.4f} -> {u20['eta_sp']:.4f})"))
        return out


STUDY = Fig4()
