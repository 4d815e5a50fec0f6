# SPDX-License-Identifier: GPL-2.0-only
"""The paper's figures as runnable studies (Switzer & Klingenberg 2003, Figs.
4-12):

    python3 -m lammps_fiber.study FIG [--strain S] [--quick] [--jobs J] [--out DIR] [--resume]

One module per figure (fig4 ... fig12) defines the points (scenes and their
parameters), how they reduce to the rows of FIG.csv, the figure FIG.png with
the paper's quoted numbers, and the checks of the trends a run can show.
Common parts: scene (data file and LAMMPS input of a point), point (one
point's run in parts with checkpoints; the worker), results (joined samples,
steady-state averages, g(r)), report (CSV, replicate statistics), driver
(jobs, progress, resume), base (options and the Study interface).
"""

import importlib

__all__ = ["STUDIES", "get_study"]

STUDIES = ["fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig11", "fig12"]


def get_study(name):
    """The Study object of a figure ('fig4' ... 'fig12')."""
    if name not in STUDIES:
        raise KeyError(f"unknown study {name!r}; the studies are {', '.join(STUDIES)}")
    return importlib.import_module(f"{__name__}.{name}").STUDY
