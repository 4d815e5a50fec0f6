# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 9: (a) dimensionless shear stress sigma_xz L^4/(E_Y I) against
1/S_eff at several volume fractions, fitted by a straight line (Bingham-like),
(b) the intercepts (dimensionless yield stress sigma_0*) against Phi, fitted
by sigma_0* ~ Phi^beta; (N_seg, r_p, theta_eq, phi_eq, mu_s) = (5, 75, 0.1,
0, 20). The stress is the particle stress: sigma_xz L^4/(E_Y I) = eta_sp /
S_eff (the solvent would add 1/S_eff, i.e. 1 to the slope, not to the
intercept; MODEL.md 5.3). The paper gives neither its volume fractions nor
its stiffnesses; the sets here span nL^3 = 14-72 and 1/S_eff = 20-400.

FIG9.csv: one row per volume fraction (the line's intercept and slope with
one-sigma errors, and beta, beta_err of the power law over all rows, the
same on every row); fig9_stress.csv: the points of panel (a)."""

import math

import numpy as np

from .. import analysis
from .base import Study, Table
from .report import finish_figure, setup_matplotlib
from .rows import COMMON_COLUMNS, combine

PHIS = [0.002, 0.003, 0.005, 0.007, 0.01]
INV_SEFF = [20.0, 50.0, 100.0, 200.0, 400.0]
PAPER_BETA = (2.75, 0.8)
# the paper's alpha ~ 6e6 N/m^2 (nylon: E_Y I = 3.5e-10 N m^2, L = 3.45 mm)
# in sigma_0 = alpha Phi^3 is sigma_0* = alpha L^4/(E_Y I) Phi^3 = 2.4e6 Phi^3 (MODEL.md V18)
PAPER_ALPHA_STAR = 6e6 * 3.45e-3 ** 4 / 3.5e-10


def _bingham_row(phi, rr):
    """The Bingham line of one volume fraction through its points rr."""
    rr = sorted(rr, key=lambda r: r["inv_seff"])
    row = {"phi_volume": phi, "nl3": rr[0]["nl3"], "n_points": len(rr), "strain": rr[0]["strain"]}
    if len(rr) >= 2:
        # the points' errors are 95 % half-widths: one sigma is /1.96
        err = [r["stress_err"] / 1.96 for r in rr]
        w = err if all(e > 0 and math.isfinite(e) for e in err) else None
        f = analysis.bingham_fit([r["inv_seff"] for r in rr], [r["stress"] for r in rr], w)
        chi2_dof = f.chi2 / f.dof if f.dof > 0 else float("nan")
        # a line that misses its points by more than their errors: its
        # parameters are no better known than that scatter (Birge ratio)
        k = math.sqrt(chi2_dof) if w is not None and chi2_dof > 1.0 else 1.0
        row.update(intercept=f.intercept, intercept_err=k * f.intercept_err, slope=f.slope,
                   slope_err=k * f.slope_err, chi2_dof=chi2_dof)
    return row


def _beta_fit(rows):
    """sigma_0* ~ Phi^beta through the rows' intercepts, or None."""
    good = [r for r in rows if "intercept" in r]
    if len(good) < 2:
        return None
    try:
        return analysis.power_law_fit([r["phi_volume"] for r in good], [r["intercept"] for r in good],
                                      [r["intercept_err"] for r in good])
    except ValueError:
        return None


def _common_range_fits(rows, stress):
    """The lines of the rows refitted on the 1/S_eff that every one of them
    has, and beta from them: (that range, its rows, the fit or None)."""
    if not rows:
        return [], [], None
    common = sorted(set.intersection(*[{r["inv_seff"] for r in stress if r["phi_volume"] == row["phi_volume"]}
                                       for row in rows]))
    if len(common) < 2:
        return common, [], None
    crows = [_bingham_row(row["phi_volume"], [r for r in stress if r["phi_volume"] == row["phi_volume"]
                                              and r["inv_seff"] in common]) for row in rows]
    return common, crows, _beta_fit(crows)


class Fig9(Study):
    name = "fig9"
    title = "yield stress: sigma_xz L^4/(E_Y I) vs 1/S_eff (Bingham fits) and sigma_0 ~ Phi^beta"
    paper = ["Bingham-like sigma_xz vs 1/S_eff; yield stress sigma_0 ~ Phi^(2.75 +- 0.8)",
             "alpha ~ 6e6 N/m^2 in sigma_0 = alpha Phi^3 for nylon fibers (sigma_0* ~ 2.4e6 Phi^3)"]
    quick_strain = 5.0

    def points(self, opts):
        phis = [0.003, 0.006] if opts.quick else PHIS
        invs = [20.0, 200.0] if opts.quick else INV_SEFF
        pts = []
        for phi in phis:
            for inv in invs:
                for seed in self.seeds(opts):
                    pts.append(self.suspension(
                        opts, f"phi{phi:g}_inv{inv:g}_s{seed}",
                        {"phi_volume": phi, "inv_seff": inv, "seed": seed},
                        nseg=5, rp=75.0, theta=0.1, phi=0.0, phi_volume=phi,
                        zeta=1.5 if opts.quick else 2.0, seed=seed, seff=1.0 / inv, mu_s=20.0))
        return pts

    def reduce(self, opts, points, results):
        pts = combine(points, results, lambda p: (p["phi_volume"], p["inv_seff"]))
        stress = []
        for _, r in pts:
            r["nl3"] = 4.0 * r["phi_volume"] * 75.0 ** 2 / math.pi
            r["stress"] = float(analysis.stress_L4_over_EI(r["eta_sp"], 1.0 / r["inv_seff"]))
            r["stress_err"] = float(analysis.stress_L4_over_EI(r["eta_sp_err"], 1.0 / r["inv_seff"]))
            stress.append(r)
        rows = [_bingham_row(phi, [r for r in stress if r["phi_volume"] == phi])
                for phi in sorted({r["phi_volume"] for r in stress})]
        fit = _beta_fit(rows)
        # the same on the 1/S_eff present at every Phi: the intercepts
        # depend on the range fitted where the lines bend (a sensitivity)
        # over the Phi that have a line (a Phi not run at two 1/S_eff yet has none)
        lines = [r for r in rows if r["n_points"] >= 2]
        common, crows, cfit = _common_range_fits(lines, stress)
        for row, c in zip(lines, crows):
            row["intercept_common"] = c.get("intercept", float("nan"))
            row["intercept_common_err"] = c.get("intercept_err", float("nan"))
        for r in rows:
            r["common_inv_seff_max"] = common[-1] if len(common) >= 2 else float("nan")
            r["beta_common"] = cfit.beta if cfit else float("nan")
            r["beta_common_err"] = cfit.beta_err if cfit else float("nan")
            r["beta"] = fit.beta if fit else float("nan")
            r["beta_err"] = fit.beta_err if fit else float("nan")
            r["beta_points_dropped"] = fit.dropped if fit else float("nan")
            r["paper_beta"], r["paper_beta_err"] = PAPER_BETA
        cols = ["phi_volume", "nl3", "intercept", "intercept_err", "slope", "slope_err", "chi2_dof",
                "n_points", "beta", "beta_err", "beta_points_dropped", "paper_beta",
                "paper_beta_err", "strain", "common_inv_seff_max", "intercept_common",
                "intercept_common_err", "beta_common", "beta_common_err"]
        head = ["intercept, slope: weighted least-squares line stress = intercept + slope / S_eff "
                "(one-sigma errors, from the points' 95 % half-widths / 1.96, scaled by "
                "sqrt(chi2_dof) where chi2_dof > 1: the lines are not exact); "
                "beta, beta_err: ln(intercept) vs ln(Phi), weighted, rows with intercept <= 0 "
                "dropped (beta_points_dropped); *_common: the same fits on the 1/S_eff that every "
                "Phi with a line (>= 2 points) has (up to common_inv_seff_max), the sensitivity of "
                "beta to the range fitted"]
        scols = (["phi_volume", "nl3", "inv_seff", "stress", "stress_err", "eta_sp"]
                 + COMMON_COLUMNS)
        return [Table("", cols, rows, head), Table("stress", scols, stress)]

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        rows, stress = tables[0].rows, tables[1].rows
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.5, 4.3))
        for k, r in enumerate(rows):
            rr = sorted((s for s in stress if s["phi_volume"] == r["phi_volume"]),
                        key=lambda s: s["inv_seff"])
            x = np.array([s["inv_seff"] for s in rr])
            ax.errorbar(x, [s["stress"] for s in rr], yerr=[s["stress_err"] for s in rr],
                        marker="o", ls="none", color=f"C{k}", capsize=3,
                        label=rf"$\Phi$ = {r['phi_volume']:g}")
            if "intercept" in r:
                xx = np.linspace(0.0, x.max() * 1.05, 50)
                ax.plot(xx, r["intercept"] + r["slope"] * xx, color=f"C{k}", lw=0.9)
        ax.set_xlabel(r"$1/S_{eff}$")
        ax.set_ylabel(r"$\sigma_{xz}L^4/E_YI$ (particle stress)")
        ax.set_xlim(0.0, None)
        ax.legend(fontsize=8, frameon=False)
        good = [r for r in rows if "intercept" in r]
        if good:
            phi = np.array([r["phi_volume"] for r in good])
            s0 = np.array([r["intercept"] for r in good])
            e0 = np.array([r["intercept_err"] for r in good])
            pos = s0 > 0
            bx.errorbar(phi[pos], s0[pos], yerr=e0[pos], marker="o", ls="none", color="C0",
                        capsize=3, label=r"FIBER: intercepts $\sigma_0^*$")
            if np.any(~pos):
                bx.plot(phi[~pos], np.abs(s0[~pos]), "x", color="C3",
                        label=r"intercept $\leq$ 0 (|value| shown)")
            pp = np.geomspace(min(phi.min(), 0.002), max(phi.max(), 0.01), 50)
            if math.isfinite(rows[0]["beta"]) and np.any(pos):
                f = analysis.power_law_fit(phi[pos], s0[pos], e0[pos]) if pos.sum() >= 2 else None
                if f:
                    bx.plot(pp, f(pp), color="C0",
                            label=rf"fit: $\beta$ = {f.beta:.2f} $\pm$ {f.beta_err:.2f}")
            bx.plot(pp, PAPER_ALPHA_STAR * pp ** 3, color="gold", lw=2, ls="--",
                    label=r"paper: $\alpha$ = 6e6 N/m$^2$ (nylon), $\beta$ = 3")
            bx.fill_between(pp, PAPER_ALPHA_STAR * 0.01 ** 3 * (pp / 0.01) ** (2.75 - 0.8),
                            PAPER_ALPHA_STAR * 0.01 ** 3 * (pp / 0.01) ** (2.75 + 0.8),
                            color="gold", alpha=0.15,
                            label=r"paper: $\beta$ = 2.75 $\pm$ 0.8 (through the $\alpha$ line at 0.01)")
        bx.set_xscale("log")
        bx.set_yscale("log")
        bx.set_xlabel(r"$\Phi$")
        bx.set_ylabel(r"$\sigma_0 L^4/E_YI$")
        bx.legend(fontsize=7, frameon=False)
        finish_figure(fig, path, opts, rows, r"Fig. 9: U fibers $\theta_{eq}$ = 0.1, $r_p$ = 75, $\mu_s$ = 20")

    def checks(self, opts, tables, results):
        rows, stress = tables[0].rows, tables[1].rows
        out = []
        for r in rows:
            if "slope" in r:
                out.append((r["slope"] > 0.0, f"Phi {r['phi_volume']:g}: stress rises with 1/S_eff "
                                              f"(slope {r['slope']:.4g})"))
        good = [r for r in rows if "intercept" in r]
        if len(good) >= 2:
            lo, hi = good[0], good[-1]
            # the yield stress grows with Phi (paper: beta = 2.75); over seeds
            # 1-3 of the quick set the intercept grew 6-17 fold from Phi 0.003 to 0.006
            out.append((hi["intercept"] > lo["intercept"],
                        f"yield stress (intercept) rises with Phi: {lo['intercept']:.3g} at "
                        f"{lo['phi_volume']:g} -> {hi['intercept']:.3g} at {hi['phi_volume']:g} "
                        f"(beta {hi['beta']:.2f} +- {hi['beta_err']:.2f}; paper 2.75 +- 0.8)"))
        phis = sorted({s["phi_volume"] for s in stress})
        for inv in sorted({s["inv_seff"] for s in stress}):
            vals = [next((s["stress"] for s in stress if s["phi_volume"] == p and s["inv_seff"] == inv),
                         None) for p in phis]
            if None not in vals and len(vals) >= 2:
                out.append((all(b > a for a, b in zip(vals, vals[1:])),
                            f"1/S_eff {inv:g}: stress rises with Phi "
                            f"({' < '.join(f'{v:.4g}' for v in vals)})"))
        return out


STUDY = Fig9()
