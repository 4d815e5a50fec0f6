# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 5: specific viscosity (and contacts per fiber) of U-shaped fibers
against their equilibrium bend theta_eq, (N_seg, r_p, nL^3, S_eff, phi_eq,
mu_s) = (5, 75, 20, 0.05, 0, 20), after strain 1500."""

from .base import Study, Table
from .report import finish_figure, paper_marker, setup_matplotlib, sub_step_variants
from .rows import columns, combine

THETAS = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
PAPER_NC = {0.0: 0.03, 0.3: 1.12}       # <n_c>_ss quoted in the text
PAPER_JUMP = 0.5                         # floc onset: eta_sp jumps at theta_eq = 0.5


class Fig5(Study):
    name = "fig5"
    title = "eta_sp and <n_c> of U-shaped fibers vs theta_eq (nL^3 20, S_eff 0.05, mu_s 20)"
    paper = ["eta_sp rises with theta_eq and jumps at theta_eq = 0.5 (flocs)",
             "<n_c>_ss = 0.03 (theta_eq 0) -> 1.12 (theta_eq 0.3)"]
    quick_strain = 10.0

    def points(self, opts):
        thetas = [0.0, 0.3] if opts.quick else THETAS
        zeta = 1.5 if opts.quick else 2.0
        pts = []
        for th in thetas:
            for seed in self.seeds(opts):
                pts.append(self.suspension(
                    opts, f"theta{th:g}_s{seed}", {"theta_eq": th, "seed": seed},
                    nseg=5, rp=75.0, theta=th, phi=0.0, nl3=20.0, zeta=zeta, seed=seed,
                    seff=0.05, mu_s=20.0))
        return pts

    def reduce(self, opts, points, results):
        rows = [r for _, r in combine(points, results, lambda p: p["theta_eq"])]
        for r in rows:
            r["paper_n_c"] = PAPER_NC.get(r["theta_eq"], float("nan"))
        cols = columns(["theta_eq", "eta_sp"], {"n_c": ["paper_n_c"]})
        return [Table("", cols, rows)]

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        rows = tables[0].rows
        th = [r["theta_eq"] for r in rows]
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2))
        own = (f"substep {opts.substep:g}" + (f" drift {opts.drift:g}" if opts.drift else "")) if opts.substep else "whole steps"
        ax.errorbar(th, [r["eta_sp"] for r in rows], yerr=[r["eta_sp_err"] for r in rows],
                    marker="o", capsize=3, color="C0", label=f"FIBER, {own}")
        def mark_flocs(table):
            for r in table:
                if r["floc"] == 1:
                    ax.plot([r["theta_eq"]], [r["eta_sp"]], "s", mfc="none", mec="C3", ms=11)

        mark_flocs(rows)
        # the other sub-step setting, where its CSV lies beside this figure
        # (whole steps up to theta_eq 0.4, sub-steps in the flocs above)
        for k, (label, other) in enumerate(sub_step_variants(path, self.name)):
            m = "^v<>"[k % 4]
            ax.errorbar([r["theta_eq"] for r in other], [r["eta_sp"] for r in other],
                        yerr=[r["eta_sp_err"] for r in other], marker=m, ls=":", capsize=3, color="0.45",
                        mfc="none", label=f"FIBER, {label}")
            mark_flocs(other)
            bx.plot([r["theta_eq"] for r in other], [r["n_c"] for r in other], m, ls=":", color="0.45",
                    mfc="none", label=rf"FIBER, $h < b$, {label}")
        ax.axvline(PAPER_JUMP, color="0.6", ls="--", lw=1, label=r"paper: jump (flocs) at $\theta_{eq}$ = 0.5")
        ax.plot([], [], "s", mfc="none", mec="C3", label=r"floc: $g(0.01L) \geq 3$")
        ax.set_xlabel(r"$\theta_{eq}$")
        ax.set_ylabel(r"$\eta_{sp}$")
        ax.set_yscale("log")
        ax.legend(fontsize=8, frameon=False)
        bx.plot(th, [r["n_c"] for r in rows], "o-", color="C1", label=rf"FIBER, $h < b$, {own}")
        bx.plot(th, [r["n_c_loaded"] for r in rows], "v--", color="C2", mfc="none",
                label=r"FIBER, friction rows ($h < b/4$)" if opts.friction == "loaded" else "FIBER, friction rows")
        paper_marker(bx, list(PAPER_NC), list(PAPER_NC.values()), label="paper, $\\gamma$ = 1500")
        bx.set_xlabel(r"$\theta_{eq}$")
        bx.set_ylabel(r"$\langle n_c\rangle$ (contacts per fiber)")
        bx.legend(fontsize=8, frameon=False)
        finish_figure(fig, path, opts, rows, r"Fig. 5: U-shaped fibers, $N_{seg}$ = 5, $r_p$ = 75, "
                      r"$nL^3$ = 20, $S_{eff}$ = 0.05, $\mu_s$ = 20")

    def checks(self, opts, tables, results):
        rows = {r["theta_eq"]: r for r in tables[0].rows}
        out = []
        if 0.0 in rows and 0.3 in rows:
            a, b = rows[0.0]["n_c"], rows[0.3]["n_c"]
            # bent fibers sweep more volume and turn over sooner (paper Sec.
            # III A): contacts rise from the first strain units on (quick
            # set, seeds 1-3: 4.4-6.9x)
            out.append((b > 2.0 * a, f"<n_c> rises from theta_eq 0 to 0.3 more than twofold "
                                     f"({a:.3f} -> {b:.3f}; paper at steady state 0.03 -> 1.12)"))
        return out


STUDY = Fig5()
