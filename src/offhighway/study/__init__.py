"""Suspension design studies: design variables of the vehicle file, load cases, scenarios,
objectives and constraints from a metric library; Optuna drives (SQLite or PostgreSQL storage),
Dask distributed evaluates the real-time model.

    import offhighway as oh
    st = oh.study.load("examples/front_axle_comfort.toml")
    st.run(trials=200, workers=2)                 # resumes the stored study if there is one
    st.report("out/study")                        # report.html + trials.csv
    st.best("best.toml")                          # the knee design as a vehicle file
    df = st.trials_frame()                        # pandas: every trial, constraints as quantities

The study file's reference: ``docs/studies.md``.
"""

from __future__ import annotations

from pathlib import Path

from .spec import StudySpec, load_spec, spec_from_dict

__all__ = ["Study", "load", "from_storage", "StudySpec", "load_spec", "spec_from_dict"]


class Study:
    """A study definition with the storage it lives in."""

    def __init__(self, spec: StudySpec, storage: str | None = None):
        self.spec = spec
        self.storage = storage or spec.default_storage()

    def run(
        self, trials: int | None = None, workers: int | None = None, scheduler: str | None = None, progress: bool = True
    ) -> dict:
        """Run or resume until ``trials`` trials are finished (see :func:`.engine.run_study`)."""
        from .engine import run_study

        return run_study(
            self.spec, storage=self.storage, trials=trials, workers=workers, scheduler=scheduler, progress=progress
        )

    def optuna_study(self):
        """The underlying :class:`optuna.Study` (for ``optuna-dashboard`` users and scripts)."""
        from .engine import open_study

        return open_study(self.spec, self.storage, create=False)

    def trials(self) -> list:
        """Every trial as a :class:`~offhighway.study.rows.TrialRow`."""
        from .engine import trial_rows

        return trial_rows(self.optuna_study(), self.spec)

    def pareto(self) -> list:
        """The feasible Pareto designs (rows), the knee point first."""
        from .engine import feasible_pareto

        return feasible_pareto(self.trials(), self.spec)

    def trials_frame(self):
        """Every trial as a :class:`pandas.DataFrame` indexed by its number, the columns of
        ``trials.csv``: state, the variables ``name [unit]``, the objectives ``name [unit]``, each
        constraint's physical quantity ``name [unit]`` and its margin (positive: met), feasible,
        failure, duration [s] (stored units: SI, or the vehicle file's for its keys)."""
        from .outputs import trials_frame

        return trials_frame(self.spec, self.storage)

    def pareto_frame(self):
        """:meth:`pareto` as a :class:`pandas.DataFrame` (the columns of :meth:`trials_frame`
        and ``knee``), the knee point first."""
        from .outputs import pareto_frame

        return pareto_frame(self.spec, self.storage)

    def report(self, out: str | Path, display_units=None) -> Path:
        """Write ``report.html`` and ``trials.csv`` into ``out``.  ``display_units``: the page's
        units by dimension (default :data:`~offhighway.study.report.DISPLAY_UNITS`: bar, l, mm^2,
        mm, deg; ``{}``: as stored); ``trials.csv`` keeps the stored units."""
        from .outputs import write_report

        return write_report(self.spec, out, self.storage, display_units=display_units)

    def best(self, out: str | Path, trial: int | None = None) -> Path:
        """Write the chosen design (``trial``, else the knee point) as a vehicle file."""
        from .outputs import write_best

        return write_best(self.spec, out, self.storage, trial)


def load(path: str | Path, storage: str | None = None) -> Study:
    """The study of a study file (validated; the base vehicle and maneuvers are checked when it runs)."""
    return Study(load_spec(path), storage)


def from_storage(storage: str, study_name: str | None = None) -> Study:
    """A study from its storage alone (the study file's data is stored with it)."""
    from .engine import spec_from_storage

    return Study(spec_from_storage(storage, study_name), storage)
