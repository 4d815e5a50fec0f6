# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 12 (Appendix): orbit period of a straight stiff fiber of N_seg
segments against N_seg for r_p = 75, 100, 150, against Cox (1971); the
scene of examples/orbit_nseg (S_eff 0.2, euler, dt gdot 0.01). Each point
runs two closed-form periods (its strain follows from the period; --strain
does not apply). The paper: 0.5 % from Cox at (75, 5), 11 % at (150, 5)."""

import math

from .. import analysis
from .base import Study, Table
from .point import Point
from .report import paper_marker, setup_matplotlib
from .scene import OrbitScene

RPS = [75.0, 100.0, 150.0]
NSEGS = [1, 2, 3, 5, 7, 10]
RE_FACTOR = 0.7
PAPER = {(75, 5): 0.5, (150, 5): 11.0}        # % from Cox
PAPER_TOL = {(75, 5): 0.1, (150, 5): 0.5}     # percentage points (the paper's rounding)
PERIODS = 2.0


def closed_form(rp, nseg):
    """(r_e, r_eff, T gdot) of a rigid straight chain (MODEL.md 3.4)."""
    return analysis.chain_period(rp, nseg, RE_FACTOR)


cox_period = analysis.cox_period


class Fig12(Study):
    name = "fig12"
    title = "orbit period of a straight stiff fiber vs N_seg (r_p 75, 100, 150) against Cox"
    paper = ["model period 0.5 % above Cox at (r_p, N_seg) = (75, 5) and 11 % at (150, 5)"]

    def dt(self, opts):
        return opts.dt if opts.dt is not None else 0.01

    def points(self, opts):
        grid = [(75.0, 5), (150.0, 5)] if opts.quick else [
            (rp, n) for rp in RPS for n in NSEGS if RE_FACTOR * rp / n >= 1.0]
        pts = []
        for rp, n in grid:
            tc = closed_form(rp, n)[2]
            strain = round(PERIODS * tc + 2.0, 2)
            pts.append(Point(f"rp{rp:g}_n{n}", OrbitScene(nseg=n, rp=rp), strain, self.dt(opts),
                             sample=5 * self.dt(opts), checkpoint=strain,
                             params={"r_p": rp, "n_seg": n}, exe=opts.exe))
        return pts

    def reduce(self, opts, points, results):
        rows = []
        for p in points:
            res = results[p.name]
            rp, n = p.params["r_p"], p.params["n_seg"]
            r_e, r_eff, tc = closed_form(rp, n)
            T, cross = analysis.period_from_crossings(res.strain, res.series["ex"])
            tcox = cox_period(rp)
            key = (int(round(rp)), n)
            rows.append({"r_p": rp, "n_seg": n, "r_e_segment": r_e, "r_eff": r_eff, "T_model": T,
                         "T_closed": tc, "rel_err": T / tc - 1.0, "T_cox": tcox,
                         "dev_cox_percent": 100.0 * (T / tcox - 1.0),
                         "paper_percent": PAPER.get(key, float("nan")), "zero_crossings": len(cross),
                         "max_joint_gap": float(res.series["max_joint_gap"].max()),
                         "max_psi": float(res.series["max_psi"].max()), "strain": res.strain[-1],
                         "dt": p.dt, "cost_s_per_strain": res.wall_per_strain})
        cols = ["r_p", "n_seg", "r_e_segment", "r_eff", "T_model", "T_closed", "rel_err", "T_cox",
                "dev_cox_percent", "paper_percent", "zero_crossings", "max_joint_gap", "max_psi",
                "strain", "dt", "cost_s_per_strain"]
        head = ["T_model: period from the zero crossings of the x component of the sum of the "
                "segment axes (least squares); T_closed: rigid straight chain without "
                "interactions, MODEL.md 3.4; T_cox: 2 pi (r_e + 1/r_e), r_e = 1.24 r_p/sqrt(ln r_p)"]
        return [Table("", cols, rows, head)]

    def plot(self, opts, tables, results, path):
        import numpy as np
        plt = setup_matplotlib()
        rows = tables[0].rows
        fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 7), sharex=True,
                                     gridspec_kw={"height_ratios": [3, 2]})
        for k, rp in enumerate(RPS):
            rr = sorted((r for r in rows if r["r_p"] == rp), key=lambda r: r["n_seg"])
            if not rr:
                continue
            nn = np.linspace(1.0, 10.0, 200)
            nn = nn[RE_FACTOR * rp / nn >= 1.0]
            tc = np.array([closed_form(rp, x)[2] for x in nn])
            tcox = cox_period(rp)
            ax.plot(nn, tc, color=f"C{k}", lw=1, label=rf"closed form, $r_p$ = {rp:g}")
            ax.axhline(tcox, color=f"C{k}", ls="--", lw=1.2, label=rf"Cox, $r_p$ = {rp:g}")
            ax.plot([r["n_seg"] for r in rr], [r["T_model"] for r in rr], "o", mfc="none",
                    color=f"C{k}", mew=1.5, label=rf"FIBER, $r_p$ = {rp:g}")
            bx.plot(nn, 100 * (tc / tcox - 1), color=f"C{k}", lw=1)
            bx.plot([r["n_seg"] for r in rr], [r["dev_cox_percent"] for r in rr], "o", mfc="none",
                    color=f"C{k}", mew=1.5)
        paper_marker(bx, [5, 5], [0.5, 11.0], label="paper: 0.5 %, 11 %")
        bx.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylabel(r"$T\dot\gamma$")
        ax.legend(fontsize=7, ncol=3, frameon=False)
        bx.set_ylabel(r"$T/T_{Cox} - 1$ (%)")
        bx.set_xlabel(r"$N_{seg}$")
        bx.legend(fontsize=8, frameon=False)
        ax.set_title("Fig. 12: straight stiff fiber ($S_{eff}$ = 0.2) in shear", fontsize=10)
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        plt.close(fig)

    def checks(self, opts, tables, results):
        out = []
        for r in tables[0].rows:
            out.append((math.isfinite(r["rel_err"]) and abs(r["rel_err"]) < 1e-3,
                        f"r_p {r['r_p']:g}, N_seg {r['n_seg']}: period {r['T_model']:.3f} within 1e-3 "
                        f"of the closed form ({r['rel_err']:+.1e})"))
            key = (int(round(r["r_p"])), r["n_seg"])
            if key in PAPER:
                out.append((abs(r["dev_cox_percent"] - PAPER[key]) <= PAPER_TOL[key],
                            f"r_p {r['r_p']:g}, N_seg {r['n_seg']}: {r['dev_cox_percent']:+.2f} % from "
                            f"Cox (paper {PAPER[key]:g} %, +- {PAPER_TOL[key]:g})"))
        return out


STUDY = Fig12()
