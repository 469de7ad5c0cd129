"""The study report: one self-contained HTML page (figures embedded as base64 PNG) and ``trials.csv``.

Sections: summary (trials by state, feasible count, Pareto set size, failure reasons, and a
significance note where the Pareto front moves an objective by less than :data:`SIGNIFICANCE`);
the design space (variables with their units, objectives, constraints); the Pareto front (a scatter
per objective pair, or the objective against the trial number with the best-so-far line for a
single objective) and the table of the Pareto designs with the baseline first; any extra sections
(:attr:`ReportData.sections`); parallel coordinates of variables and objectives; parameter
importances; the constraint boundaries; time histories of the best designs with the baseline's on
top, and their spectra (PSDs of the seat and the front tyre loads, and each design's
transmissibility relative to the baseline's); the ISO 2631 seat values against the baseline; every
trial (folded); notes; definitions.

A constraint is shown as the physical value of its quantity (a pressure in bar, a load ratio, a
travel in mm) beside its bound, with the margin to the bound in a column of its own (positive:
satisfied); the design variables with their units.  The page converts to engineering units
(``display_units``, :data:`DISPLAY_UNITS` by default: bar, l, mm^2, mm, deg); ``trials.csv`` keeps
the stored units (SI, or the vehicle file's for its keys).  Every figure's text is at least
:data:`FS_SMALL` pt at 80 dpi (10 px) and no figure is wider than the page (1200 px), so its
ticks read at >= 10 px in a 1400 px window; each ``<img>`` carries ``data-min-tick-px`` and
``data-min-text-px``, the smallest tick-label and text size drawn in it (px of the PNG).

No external resource is referenced; a small inline script marks
``<body data-images-total=N data-images-decoded=M>`` once the page has loaded (the browser test
reads it), as every report built from :mod:`offhighway.htmlpage`.

The data comes in as :class:`ReportData` (filled by the study runner; it and the row model live in
:mod:`offhighway.study.rows`); :func:`render_html` makes the page, :func:`write_report` writes
``report.html`` and ``trials.csv`` atomically.  The modules: ``display`` (units and variables as
shown), ``figures``, ``page`` (the sections and the page), ``files`` (CSV, frames, writing).
"""

from __future__ import annotations

from ..rows import (
    BASELINE_LABEL,
    SIGNIFICANCE,
    STATES,
    ReportData,
    TrialRow,
    bounds,
    distinct_designs,
    is_feasible,
    knee_trial,
    margin,
    pareto_trials,
    quantity,
    requirement,
)
from ...htmlpage import DPI, FS_SMALL, FS_TICK, FS_TITLE, MAX_FIGURE_WIDTH
from .display import DISPLAY_UNITS, SPECTRUM_CHANNELS, displayed
from .figures import (
    MIN_SPECTRUM_SAMPLES,
    PALETTE,
    SPECTRUM_BAND,
    constraint_figure,
    history_figure,
    importance_figure,
    parallel_figure,
    pareto_pairs_figure,
    psd,
    single_objective_figure,
    spectrum_figure,
)
from .files import trials_csv, trials_frame, trials_table, write_report
from .page import CSS, render_html, significance_notes

__all__ = [
    "TrialRow",
    "ReportData",
    "render_html",
    "write_report",
    "trials_csv",
    "trials_table",
    "trials_frame",
    "is_feasible",
    "pareto_trials",
    "knee_trial",
    "quantity",
    "margin",
    "significance_notes",
    "BASELINE_LABEL",
    "STATES",
    "DISPLAY_UNITS",
    "SIGNIFICANCE",
    "bounds",
    "requirement",
    "distinct_designs",
    "displayed",
    "psd",
    "CSS",
    "DPI",
    "FS_SMALL",
    "FS_TICK",
    "FS_TITLE",
    "MAX_FIGURE_WIDTH",
    "SPECTRUM_CHANNELS",
    "MIN_SPECTRUM_SAMPLES",
    "PALETTE",
    "SPECTRUM_BAND",
    "constraint_figure",
    "history_figure",
    "importance_figure",
    "parallel_figure",
    "pareto_pairs_figure",
    "single_objective_figure",
    "spectrum_figure",
]
