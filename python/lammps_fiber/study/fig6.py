# SPDX-License-Identifier: GPL-2.0-only
"""Fig. 6: specific viscosity against the static friction coefficient for
U-shaped (theta_eq, phi_eq) = (0.1, 0) and helical (0.8, 0.7) fibers,
(N_seg, nL^3, r_p, S_eff) = (5, 20, 75, 0.05), after strain 1500. Run also
with --friction-range gap (friction out to the gap cutoff)."""

from .base import Study, Table
from .report import default_range_rows, finish_figure, paper_marker, setup_matplotlib
from .rows import columns, combine

SHAPES = {"u": ("U", 0.1, 0.0), "helix": ("helix", 0.8, 0.7)}
MUS = [0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0]
PAPER_NC = {("u", 5.0): 0.08, ("helix", 5.0): 2.3}     # <n_c>_ss at mu_s = 5
PAPER_FLOC_MU = 5.0                                     # helices floc for mu_s >= 5


class Fig6(Study):
    name = "fig6"
    title = "eta_sp vs mu_s for U (0.1, 0) and helical (0.8, 0.7) fibers (nL^3 20, S_eff 0.05)"
    paper = ["U: eta_sp rises with mu_s, then levels off; helix: much larger rise",
             "<n_c>_ss at mu_s 5: 0.08 (U), 2.3 (helix); helices floc for mu_s >= 5"]
    quick_strain = 5.0
    uses_friction_range = True

    def points(self, opts):
        mus = [0.0, 5.0] if opts.quick else MUS
        zeta = 1.5 if opts.quick else 2.0
        pts = []
        for shape, (label, theta, phi) in SHAPES.items():
            for mu in mus:
                for seed in self.seeds(opts):
                    pts.append(self.suspension(
                        opts, f"{shape}_mu{mu:g}_s{seed}",
                        {"shape": shape, "theta_eq": theta, "phi_eq": phi, "mu_s": mu, "seed": seed},
                        nseg=5, rp=75.0, theta=theta, phi=phi, nl3=20.0, zeta=zeta, seed=seed,
                        seff=0.05, mu_s=mu))
        return pts

    def reduce(self, opts, points, results):
        rows = [r for _, r in combine(points, results, lambda p: (p["shape"], p["mu_s"]))]
        for r in rows:
            r["paper_n_c"] = PAPER_NC.get((r["shape"], r["mu_s"]), float("nan"))
        cols = columns(["shape", "theta_eq", "phi_eq", "mu_s", "eta_sp"], {"n_c": ["paper_n_c"]})
        return [Table("", cols, rows)]

    def plot(self, opts, tables, results, path):
        plt = setup_matplotlib()
        own = tables[0].rows
        # with --friction-range gap: the default range's table beside this one,
        # drawn dotted; its mu_s = 0 points stand for the missing ones here
        ref = default_range_rows(path, self, opts)
        have = {(r["shape"], r["mu_s"]) for r in own}
        rows = own + [r for r in ref if r["mu_s"] == 0.0 and (r["shape"], 0.0) not in have]
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.5, 4.3))
        for k, (shape, (label, theta, phi)) in enumerate(SHAPES.items()):
            rr = sorted((r for r in rows if r["shape"] == shape), key=lambda r: r["mu_s"])
            if not rr:
                continue
            mu = [r["mu_s"] for r in rr]
            lab = rf"{label} ($\theta_{{eq}}$ {theta:g}, $\phi_{{eq}}$ {phi:g})"
            dr = sorted((r for r in ref if r["shape"] == shape), key=lambda r: r["mu_s"])
            if dr:
                ax.errorbar([r["mu_s"] for r in dr], [r["eta_sp"] for r in dr],
                            yerr=[r["eta_sp_err"] for r in dr], marker="os"[k], color=f"C{k}", mfc="w",
                            ls=":", capsize=3, alpha=0.7)
            ax.errorbar(mu, [r["eta_sp"] for r in rr], yerr=[r["eta_sp_err"] for r in rr],
                        marker="os"[k], color=f"C{k}", capsize=3, label=lab)
            for r in rr:
                if r["floc"] == 1:
                    ax.plot([r["mu_s"]], [r["eta_sp"]], "s", ms=12, mfc="none", mec="C3")
            bx.plot(mu, [r["n_c"] for r in rr], marker="os"[k], color=f"C{k}", label=lab + r", $h < b$")
            bx.plot(mu, [r["n_c_loaded"] for r in rr], marker="os"[k], color=f"C{k}", ls="--",
                    mfc="none", label=lab + ", friction rows")
        ax.plot([], [], "s", ms=10, mfc="none", mec="C3", label=r"floc: $g(0.01L) \geq 3$")
        if ref:
            ax.plot([], [], "o:", color="0.4", mfc="w", label="dotted: default friction range")
        ax.axvline(PAPER_FLOC_MU, color="0.6", ls=":", lw=1, label=r"paper: helices floc for $\mu_s \geq 5$")
        paper_marker(bx, [5.0, 5.0], [0.08, 2.3], label=r"paper: $\langle n_c\rangle_{ss}$ at $\mu_s$ = 5")
        for x in (ax, bx):
            x.set_xscale("symlog", linthresh=1.0)
            x.set_xlabel(r"$\mu_s$ ($\mu_k$ = 0)")
            x.legend(fontsize=7, frameon=False)
        ax.set_ylabel(r"$\eta_{sp}$")
        ax.set_yscale("log")    # U's rise of tens of per cent beside the helices' flocs (an order of magnitude)
        bx.set_ylabel(r"$\langle n_c\rangle$")
        fr = "" if opts.friction == "loaded" else "; friction out to the gap cutoff (dotted: default range)"
        finish_figure(fig, path, opts, own,
                      rf"Fig. 6: $N_{{seg}}$ = 5, $r_p$ = 75, $nL^3$ = 20, $S_{{eff}}$ = 0.05{fr}")

    def checks(self, opts, tables, results):
        rows = {(r["shape"], r["mu_s"]): r for r in tables[0].rows}
        out = []
        for (shape, mu), r in sorted(rows.items()):
            if mu == 0.0:
                # mu_s = 0 gives no friction rows at all (bitwise the frictionless run)
                out.append((r["sticking_per_fiber"] == 0.0,
                            f"{shape}, mu_s 0: no sticking contact ({r['sticking_per_fiber']:g} per fiber)"))
            else:
                out.append((r["sticking_per_fiber"] > 0.0,
                            f"{shape}, mu_s {mu:g}: contacts stick ({r['sticking_per_fiber']:.3f} per fiber)"))
        for mu in sorted({m for _, m in rows}):
            u, h = rows.get(("u", mu)), rows.get(("helix", mu))
            if u and h:
                # compact helices turn over within ~10 strain units, the nearly
                # straight U aligns with the flow (examples/friction); seeds
                # 1-3 of the quick set: 4.1-8.8x
                out.append((h["n_c"] > 2.0 * u["n_c"],
                            f"mu_s {mu:g}: helices have more than twice the contacts of U fibers "
                            f"({h['n_c']:.3f} vs {u['n_c']:.3f})"))
        top = max(m for _, m in rows)
        h0, ht = rows.get(("helix", 0.0)), rows.get(("helix", top))
        if h0 and ht and top >= 5.0:
            # sticking contacts lock helices into clusters (quick set, seeds 1-3: 2.6-3.8x)
            out.append((ht["eta_sp"] > 2.0 * h0["eta_sp"],
                        f"helix: mu_s {top:g} raises eta_sp more than twofold over mu_s 0 "
                        f"({h0['eta_sp']:.3f} -> {ht['eta_sp']:.3f}; the paper's much larger rise)"))
        return out


STUDY = Fig6()
