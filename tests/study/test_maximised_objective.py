"""A study with a maximised objective, without a simulation: hand-made outcomes stored through the
engine's own ``tell`` into a study whose second objective is maximised; the study's Pareto set,
its knee, the progress line and the report's Pareto set are the front known by hand (treating the
maximised objective as minimised would leave a single design)."""

import copy
import tomllib

import pytest

from offhighway.study import Study
from offhighway.study.engine import _Progress, feasible_pareto, open_study, suggest, tell, trial_rows
from offhighway.study.evaluate import Outcome
from offhighway.study.report import ReportData, knee_trial, pareto_trials
from offhighway.study.spec import spec_from_dict

from .conftest import small_study_text

pytestmark = pytest.mark.filterwarnings("ignore:Heartbeat of storage")

#: (comfort [minimised], front tyre load [maximised], wheel-lift constraint): by hand, with the
#: second objective maximised, A, B and D are non-dominated; C is dominated by A (worse in both),
#: E by B; F would dominate everything but is infeasible, G failed.  Minimising both, D alone
#: would dominate all the feasible rest.
ROWS = {
    "A": (1.0, 5.0, -0.1),
    "B": (2.0, 6.0, -0.2),
    "C": (2.0, 4.0, -0.1),
    "D": (0.5, 1.0, -0.3),
    "E": (3.0, 6.0, 0.0),
    "F": (0.1, 9.0, 0.2),
    "G": None,
}
FRONT = {"A", "B", "D"}
# the knee by hand: over the front the objectives normalise (best 0, worst 1) to D (0, 1),
# A (1/3, 1/5), B (1, 0); A is nearest the utopia point (0, 0)
KNEE = "A"


@pytest.fixture
def stored(tmp_path):
    raw = tomllib.loads(small_study_text(name="maximise"))
    raw = copy.deepcopy(raw)
    raw["objectives"][1]["direction"] = "maximize"
    spec = spec_from_dict(raw, source=str(tmp_path / "maximise.toml"))
    assert spec.directions() == ["minimize", "maximize"]
    url = f"sqlite:///{tmp_path / 'maximise.db'}"
    study = open_study(spec, url)
    numbers = {}
    for label, row in ROWS.items():
        trial = study.ask()
        suggest(trial, spec)
        if row is None:
            outcome = Outcome(ok=False, reason="diverged")
        else:
            outcome = Outcome(
                ok=True, values=[row[0], row[1]], constraints={"wheel lift": row[2], "runs to the end": 0.0}
            )
        assert tell(study, trial, outcome)
        numbers[trial.number] = label
    return spec, url, study, numbers


def test_the_optuna_study_maximises_the_second_objective(stored):
    from optuna.study import StudyDirection

    _spec, _url, study, _numbers = stored
    assert study.directions == [StudyDirection.MINIMIZE, StudyDirection.MAXIMIZE]


def test_the_studys_pareto_set_and_knee_with_a_maximised_objective(stored):
    spec, url, study, numbers = stored
    front = Study(spec, url).pareto()
    assert {numbers[r.number] for r in front} == FRONT
    assert numbers[front[0].number] == KNEE
    rows = trial_rows(study, spec)
    assert {numbers[r.number] for r in feasible_pareto(rows, spec)} == FRONT


def test_the_progress_line_counts_the_front_with_a_maximised_objective(stored):
    spec, _url, study, _numbers = stored
    assert _Progress(study, spec).best() == f"{len(FRONT)} Pareto designs of 5 feasible"


def test_the_reports_pareto_set_with_a_maximised_objective(stored):
    spec, _url, study, numbers = stored
    data = ReportData(
        title="t",
        study_name=spec.name,
        storage="sqlite:///x.db",
        variables=[],
        objectives=[{"name": o.name, "direction": o.direction, "unit": "", "doc": ""} for o in spec.objectives],
        constraints=[
            {"name": c, "unit": "", "doc": "", "bound": 0.0, "sense": "<="} for c in ("wheel lift", "runs to the end")
        ],
        trials=trial_rows(study, spec),
        baseline=None,
        importances={},
        histories={},
        history_channels=[],
        seat_values={},
        notes=[],
    )
    assert {numbers[r.number] for r in pareto_trials(data)} == FRONT
    assert numbers[knee_trial(data).number] == KNEE


def test_a_single_maximised_objective_picks_the_largest(tmp_path):
    raw = tomllib.loads(small_study_text(name="single"))
    raw["objectives"] = [dict(raw["objectives"][1], direction="maximize")]
    spec = spec_from_dict(raw, source=str(tmp_path / "single.toml"))
    study = open_study(spec, f"sqlite:///{tmp_path / 'single.db'}")
    for value in (3.0, 7.0, 5.0):
        trial = study.ask()
        suggest(trial, spec)
        tell(study, trial, Outcome(ok=True, values=[value], constraints={"wheel lift": -1.0, "runs to the end": 0.0}))
    assert _Progress(study, spec).best() == "best front tyre load = 7 (trial 1)"
    assert [r.values["front tyre load"] for r in feasible_pareto(trial_rows(study, spec), spec)] == [7.0]
