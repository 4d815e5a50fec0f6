# SPDX-License-Identifier: GPL-2.0-only
"""What every study shares: its options, the Study interface the figures
implement, and helpers to make the suspension points of a figure."""

from dataclasses import dataclass, field, replace

from .point import Point
from .scene import FRICTION_RANGES, SuspensionScene

__all__ = ["Options", "Study", "Table", "PAPER_STRAIN", "DEFAULT_DT", "CONTACTS", "ERRORS"]

PAPER_STRAIN = 1500.0     # "after shearing for gamma = 1500" (Figs. 5-7, 10)
DEFAULT_DT = 0.004        # dt gdot: eta_sp within 3e-4 of converged on the base scene (bench/README.md)

CONTACTS = ("contacts: n_c = 2 N_c / N_fib, N_c = pairs with surface gap h < h_c = b (the gap "
            "cutoff of the paper's law); n_c_loaded = 2 (sticking + sliding) / N_fib, the "
            "contacts with friction rows (h < b/4 with the default friction range, h < b with "
            "friction out to the gap cutoff; only mu_s > 0)")
ERRORS = ("errors: 95 % confidence half-width over seeds (Student t) where a point has several "
          "seeds, as the paper's error bars; else 1.96 x the blocking standard error of the time "
          "mean (Flyvbjerg-Petersen, optimal block of Lee et al. 2011)")


@dataclass
class Options:
    """Options of a study run (the command line's)."""
    quick: bool = False
    strain: float = None          # None: the study's (paper's or quick) strain
    seeds: int = None             # None: the study's default
    dt: float = None              # None: DEFAULT_DT (suspensions)
    friction: str = "loaded"      # friction range, scene.FRICTION_RANGES
    substep: float = None         # fix fiber/inertialess substep; None: whole steps
    drift: float = None           # fix fiber/inertialess drift (with substep); None: no bound
    scheme: str = None            # fix fiber/inertialess scheme; None: its default (heun)
    reuse_factor: float = None    # fix fiber/inertialess reuse_factor; None: its default (1e-12)
    jobs: int = 1
    nice: int = None              # niceness of the workers (and their autogroups); None: unchanged
    out: str = None
    resume: bool = False
    overwrite: bool = False
    exe: str = None
    only: list = None             # point names (or prefixes) to run
    window_from: float = None     # None: 1/3 (1/2 with --quick)
    checkpoint: float = None      # strain between restart files
    plot: bool = True
    argv: list = field(default_factory=list)

    def __post_init__(self):
        if self.friction not in FRICTION_RANGES:
            raise ValueError(f"friction range {self.friction!r} is unknown; allowed: "
                             f"{', '.join(FRICTION_RANGES)}")

    @property
    def avg_from(self):
        if self.window_from is not None:
            return self.window_from
        return 0.5 if self.quick else 1.0 / 3.0


@dataclass
class Table:
    """One output table: file suffix ('' for FIG.csv), columns, rows, and
    extra header lines."""
    suffix: str
    columns: list
    rows: list
    header: list = field(default_factory=list)


class Study:
    """A figure of the paper as a runnable study. Subclasses set name, title,
    paper (the paper's result, one string per statement), quick_strain,
    default_seeds, and implement points(), reduce(), plot() and checks()."""
    name = ""
    title = ""
    paper = []
    quick_strain = 5.0
    paper_strain = PAPER_STRAIN
    default_seeds = 1
    uses_friction_range = False     # Figs. 4 and 6 are also run with friction out to h_c

    def strain(self, opts, cost_limit=None):
        """The strain of a point: --strain, else the quick or the paper's
        strain; cost_limit: a shorter strain for a point whose paper strain
        costs more than a study can spend (the study says what it costs),
        the default only: --strain and --quick decide for it as for any."""
        if opts.strain is not None:
            return opts.strain
        if opts.quick:
            return self.quick_strain
        return min(self.paper_strain, cost_limit) if cost_limit else self.paper_strain

    def seeds(self, opts):
        if opts.quick:
            return [1]
        n = opts.seeds if opts.seeds is not None else self.default_seeds
        return list(range(1, n + 1))

    def dt(self, opts):
        return opts.dt if opts.dt is not None else DEFAULT_DT

    def tag(self, opts):
        """Output name: FIG, with _friction_gap for friction out to the gap
        cutoff, _substep<E> for sub-steps (--substep E), _drift<D> for
        their joint-drift bound (--drift D), _euler for scheme euler
        (--scheme euler), _reuse<TOL> for the tolerance of the solves on kept
        factorisations (--reuse-factor TOL) and _dt<DT> for a time step
        other than the study's default (--dt DT): each variant has its own
        points, CSV and figure beside the others."""
        default_dt = self.dt(replace(opts, dt=None))
        return (self.name + ("" if opts.friction == "loaded" else f"_friction_{opts.friction}")
                + (f"_substep{opts.substep:g}" if opts.substep else "")
                + (f"_drift{opts.drift:g}" if opts.drift else "")
                + (f"_{opts.scheme}" if opts.scheme and opts.scheme != "heun" else "")
                + (f"_reuse{opts.reuse_factor:g}" if opts.reuse_factor is not None else "")
                + (f"_dt{opts.dt:g}" if opts.dt is not None and opts.dt != default_dt else ""))

    def checkpoint(self, opts, strain=None):
        if opts.checkpoint is not None:
            return opts.checkpoint
        s = self.strain(opts) if strain is None else strain
        return s / 2.0 if opts.quick else min(50.0, s)

    def suspension(self, opts, name, params, com=None, cost_limit=None, **scene):
        """A suspension point with this study's strain, dt and friction range.
        com: strain between samples of the fiber centres (default 1, quick 0.5);
        cost_limit: see strain()."""
        sc = SuspensionScene(friction=opts.friction, substep=opts.substep, drift=opts.drift,
                             scheme=opts.scheme, reuse_factor=opts.reuse_factor, **scene)
        if com is None:
            com = 0.5 if opts.quick else 1.0
        params = dict(params)
        params.setdefault("zeta", sc.zeta)
        strain = self.strain(opts, cost_limit)
        return Point(name, sc, strain, self.dt(opts), sample=0.1, com=com,
                     checkpoint=self.checkpoint(opts, strain), params=params, exe=opts.exe)

    # --- to implement -------------------------------------------------------
    def points(self, opts):
        raise NotImplementedError

    def reduce(self, opts, points, results):
        """Tables (list of Table) from the finished points' results
        (dict name -> PointResult)."""
        raise NotImplementedError

    def plot(self, opts, tables, results, path):
        raise NotImplementedError

    def checks(self, opts, tables, results):
        """[(ok, text)]: the trends a run of this length can show."""
        return []
