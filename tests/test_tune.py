"""``prosim tune``: the scaling and the distance against hand computations, the walking constraints against the
run's own contact record and verdict, the fall penalty, and the whole search on the shipped trial's
``--hip-point midpoint`` subject (tests/data/tune/README.md): it walks stably and feasibly after tuning, within
the issue's distance and CMC bounds, a rerun resumes bit for bit, an interrupted run keeps its evaluations.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from prosim.analysis.run import simulate_design
from prosim.analysis.tune import TuneOptions, TuneProblem, evaluate, load_fit_data, run_search, tune_design
from prosim.analysis.tune.problem import MARGINS, bounded, healthy_design, walking_margins
from prosim.cli import app
from prosim.config import resolve_design
from prosim.errors import DesignError
from prosim.model.parameters import GRAVITY

ROOT = Path(__file__).resolve().parents[1]
TUNE = ROOT / "tests" / "data" / "tune"
runner = CliRunner()


@pytest.fixture(scope="module")
def problem() -> TuneProblem:
    resolved = resolve_design(TUNE / "healthy.yaml")
    return TuneProblem.build(resolved, load_fit_data(resolved.subject_path, resolved.subject), 0.8, False, False)


@pytest.fixture(scope="module")
def tuned(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, object]:
    """The whole tuning of the healthy design, once for the module (about 10-20 s)."""
    work = tmp_path_factory.mktemp("tune")
    for name in ("healthy.yaml",):
        shutil.copy(TUNE / name, work / name)
    shutil.copytree(TUNE / "fukuchi2018-midpoint", work / "fukuchi2018-midpoint")
    result = tune_design(work / "healthy.yaml", work / "out", TuneOptions())
    return work, result


def test_scaling_moves_each_function_by_one_weight(problem: TuneProblem) -> None:
    """One unit of a scaled variable moves its curve by one weight, RMS over the step (an offset exactly: its
    effect is 1 everywhere), so the trust region means the same for every coefficient."""
    base = problem.coefficients(np.zeros(problem.size))
    for i, p in enumerate(problem.parameters):
        x = np.zeros(problem.size)
        x[i] = 1e-4
        moved = problem.coefficients(x)
        change = problem.curve(p.function, moved[p.function]) - problem.curve(p.function, base[p.function])
        rms = float(np.sqrt(np.mean(change**2))) / 1e-4
        assert rms == pytest.approx(problem.data.weight(p.function), rel=1e-3), p.label
    offset = next(p for p in problem.parameters if p.function == "stance_knee" and p.name == "a0")
    assert offset.scale == pytest.approx(problem.data.weight("stance_knee"), rel=1e-9)


def test_distance_at_the_start_is_the_fit_residual(problem: TuneProblem) -> None:
    """At x = 0 a function's distance is its fit's rms residual (fit.json) over the weight; the weight is the
    data's spread floored at 2 % of the mean curve's range."""
    fit = json.loads((TUNE / "fukuchi2018-midpoint" / "fit.json").read_text())
    distances = problem.distances(np.zeros(problem.size))
    for name, d in distances.items():
        mean = np.array(fit["curves"]["mean"][name])
        weight = max(fit["curves"]["spread"][name], 0.02 * float(np.ptp(mean)))
        assert problem.data.weight(name) == weight
        assert d == pytest.approx(fit["functions"][name]["rms"] / weight, rel=1e-4), name


def test_constraints_agree_with_the_run(problem: TuneProblem) -> None:
    """The ground-force margin is the record's least Fz over body weight (minus the aim's margin, bounded); the
    friction margin is negative exactly where the verdict says the foot slips; every margin lies in (-1, 1)."""
    run = simulate_design(problem.resolved, metrics=False)
    margins = walking_margins(problem, run)
    weight = run.record.body_weight_N
    least = min(c.min_fz_outside_N for c in run.record.contact)
    assert margins["ground_pull"] == pytest.approx(bounded(least / weight - MARGINS["ground_pull"]), rel=1e-12)
    assert run.record.verdict == "infeasible" and run.record.reason == "slips"
    assert margins["slips"] < bounded(-MARGINS["slips"])
    assert margins["walks"] == 0.0
    assert margins["radius"] == pytest.approx(bounded(0.8 - 0.005 - run.record.spectral_radius))
    assert all(-1.0 < v < 1.0 for v in margins.values())  # any orbit above any fall's penalty
    assert weight == pytest.approx(problem.resolved.subject.total_mass * GRAVITY, rel=1e-12)


def test_a_fall_is_penalized_by_how_early_it_falls(problem: TuneProblem) -> None:
    """Knees told to flex far more: the walker falls; every walking constraint is the same penalty in (-2, -1),
    any orbit beats it; the extrapolation constraints are still measured."""
    x = np.zeros(problem.size)
    a0 = next(i for i, p in enumerate(problem.parameters) if p.label == "stance_knee.a0")
    x[a0] = -25.0  # 25 weights = 0.5 rad more stance-knee flexion
    e = evaluate(problem, x, 0)
    assert e.verdict in ("falls", "no_orbit")
    walking = {k: v for k, v in e.constraints.items() if not k.startswith("extrapolation_")}
    assert len(set(walking.values())) == 1
    assert -2.0 < next(iter(walking.values())) < -1.0
    assert e.constraints["extrapolation_stance_knee"] < 0.0  # 0.5 rad beyond the data's range
    assert not e.accepted


@pytest.mark.slow
def test_tune_makes_the_midpoint_subject_walk(tuned) -> None:
    """The issue's bar: stable and contact-feasible, every tuned function within 2 between-step spreads of the
    data (RMS over [0, T], the data's own spread, not floored) and a CMC of the steps plus the tuned curve at
    least the steps' CMC - 0.02; checked again by simulating the written design."""
    work, result = tuned
    assert result.found and result.best.accepted
    assert result.start.verdict == "infeasible"
    problem = result.problem
    coefficients = result.curves("tuned")
    for name in problem.functions:
        curve = problem.curve(name, coefficients[name])
        rms = float(np.sqrt(np.mean((curve - problem.data.mean[name]) ** 2)))
        assert rms <= 2.0 * problem.data.spread[name], name
        assert problem.data.cmc_with(name, curve) >= problem.data.steps_cmc(name) - 0.02, name
    again = simulate_design(resolve_design(work / "out" / "design.yaml"), metrics=False).record
    assert again.verdict == "stable" and again.feasible
    assert again.spectral_radius == pytest.approx(result.best.spectral_radius, abs=1e-7)
    subject = yaml.safe_load((work / "out" / "subject.yaml").read_text())
    assert subject["id"] == "fukuchi2018-midpoint-tuned"
    assert subject["tuned_from"]["subject"] == "fukuchi2018-midpoint"
    assert subject["tuned_from"]["evaluations"] == len(result.outcome.evaluations)
    doc = json.loads((work / "out" / "tune.json").read_text())
    assert len(doc["evaluations"]) == len(result.outcome.evaluations)
    assert doc["best_index"] == result.best.index


@pytest.mark.slow
def test_a_rerun_resumes_bit_for_bit(tuned) -> None:
    """The same command again replays tune.json: no new evaluation, the same best, the same coefficients."""
    work, first = tuned
    again = tune_design(work / "healthy.yaml", work / "out", TuneOptions())
    assert again.resumed == len(first.outcome.evaluations)
    assert len(again.outcome.evaluations) == len(first.outcome.evaluations)
    assert again.best.x == first.best.x and again.best.objective == first.best.objective


@pytest.mark.slow
def test_an_interrupted_search_keeps_its_evaluations_and_resumes(tuned, tmp_path: Path) -> None:
    """Ctrl-C after 30 evaluations: the search ends with them (interrupted); a rerun replays them and then goes
    the uninterrupted run's way to the same best."""
    work, first = tuned
    problem = first.problem
    seen = []

    def stop(e, outcome) -> None:
        seen.append(e)
        if len(seen) == 30:
            raise KeyboardInterrupt

    cut = run_search(problem, 600, on_evaluation=stop)
    assert cut.interrupted and len(cut.evaluations) == 30
    resumed = run_search(problem, 600, remembered=cut.evaluations)
    assert [e.x for e in resumed.evaluations] == [e.x for e in first.outcome.evaluations]
    assert resumed.best.x == first.best.x


@pytest.mark.slow
def test_a_falling_start_is_tuned_back_to_walking(tmp_path: Path) -> None:
    """The continuation from a fall: the subject's stance knee flexed 0.12 rad more than its data (like the
    fallers of issue 16, 25-31 deg against 17-20) falls (hip_too_low); tuning walks first, then stably and
    feasibly, back within 2 spreads of the data."""
    work = tmp_path / "w"
    shutil.copytree(TUNE, work)
    path = work / "fukuchi2018-midpoint" / "subject.yaml"
    doc = yaml.safe_load(path.read_text())
    doc["human_functions"]["stance_knee"]["coefficients"]["a0"] -= 0.12
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    result = tune_design(work / "healthy.yaml", work / "out", TuneOptions())
    assert result.start.verdict == "falls" and result.start.reason == "hip_too_low"
    assert result.found and result.best.verdict == "stable"
    problem = result.problem
    tuned = result.curves("tuned")
    for name in problem.functions:
        rms = float(np.sqrt(np.mean((problem.curve(name, tuned[name]) - problem.data.mean[name]) ** 2)))
        assert rms <= 2.0 * problem.data.spread[name], name


def test_a_prosthetic_design_is_also_judged_in_its_healthy_design() -> None:
    """A prosthetic design's evaluation runs its subject's healthy design too, with constraints of its own
    (prefixed healthy_); at the fitted functions that design is tests/data/tune/healthy.yaml's (same subject,
    defaults), so its verdict and radius are that design's."""
    resolved = resolve_design(TUNE / "prosthetic.yaml")
    problem = TuneProblem.build(resolved, load_fit_data(resolved.subject_path, resolved.subject), 0.8, False, False)
    assert problem.healthy is not None and problem.healthy.design.model == "healthy"
    e = evaluate(problem, np.zeros(problem.size), 0)
    alone = simulate_design(resolve_design(TUNE / "healthy.yaml"), metrics=False).record
    assert (e.healthy_verdict, e.healthy_reason) == (alone.verdict, alone.reason) == ("infeasible", "slips")
    assert e.healthy_radius == alone.spectral_radius
    healthy = {k for k in e.constraints if k.startswith("healthy_")}
    assert healthy == {"healthy_" + n for n in ("walks", "radius", "ground_pull", "slips", "strike_slips",
                                                 "foot_through_ground")}  # fmt: skip
    assert e.constraints["healthy_slips"] < 0 and e.verdict == "infeasible" and not e.accepted


@pytest.mark.slow
def test_a_prosthetic_tuning_walks_with_and_without_the_prosthesis(tmp_path: Path) -> None:
    """tests/data/tune/powered.yaml (powered prosthetic ankle, c = 1) slips with the fitted functions; tuned, the
    prosthetic walker and the same subject's healthy walker are both stable and feasible (each re-simulated)."""
    work = tmp_path / "w"
    shutil.copytree(TUNE, work)
    result = tune_design(work / "powered.yaml", work / "out", TuneOptions())
    assert result.start.verdict == "infeasible" and result.found
    assert result.best.verdict == "stable" and result.best.healthy_verdict == "stable"
    tuned = resolve_design(work / "out" / "design.yaml")
    assert simulate_design(tuned, metrics=False).record.verdict == "stable"
    assert simulate_design(healthy_design(tuned), metrics=False).record.verdict == "stable"


def test_no_fit_json_is_a_clear_error(tmp_path: Path) -> None:
    """A subject that was not fitted (S1, from the paper's tables) has no data to be near: exit 2, naming fit.json."""
    result = runner.invoke(app, ["tune", str(ROOT / "designs" / "walking" / "S1.yaml"), "--out", str(tmp_path / "t")])
    assert result.exit_code == 2
    assert "fit.json" in result.output and "prosim fit" in result.output


def test_another_tuning_in_the_folder_is_refused(tuned) -> None:
    """tune.json from other options is not silently mixed in: exit 2 naming what differs and the fix."""
    work, _ = tuned
    with pytest.raises(DesignError, match="max_radius"):
        tune_design(work / "healthy.yaml", work / "out", TuneOptions(max_radius=0.5, max_evaluations=1))


def test_the_fitted_subject_is_never_overwritten() -> None:
    """--out the subject's own folder would replace the fitted subject.yaml with the tuned one: refused."""
    result = runner.invoke(app, ["tune", str(TUNE / "healthy.yaml"), "--out", str(TUNE / "fukuchi2018-midpoint")])
    assert result.exit_code == 2 and "overwritten" in result.output
    assert not (TUNE / "fukuchi2018-midpoint" / "tune.json").exists()


def test_a_spent_budget_writes_the_best_attempt(tmp_path: Path) -> None:
    """One evaluation (the fitted functions, which slip): exit 1, the best attempt written as such."""
    work = tmp_path / "w"
    shutil.copytree(TUNE, work)
    result = runner.invoke(
        app, ["tune", str(work / "healthy.yaml"), "--out", str(work / "o"), "--max-evaluations", "1"]
    )
    assert result.exit_code == 1, result.output
    assert (work / "o" / "best_attempt_subject.yaml").is_file() and not (work / "o" / "subject.yaml").exists()
    assert "best attempt" in result.output


def test_options_are_checked_and_the_cli_defaults_are_the_options() -> None:
    with pytest.raises(DesignError, match="max-radius"):
        TuneOptions(max_radius=0.0)
    import inspect

    from prosim import cli

    signature = inspect.signature(cli.tune)
    defaults = TuneOptions()
    assert signature.parameters["max_radius"].default == defaults.max_radius
    assert signature.parameters["max_evaluations"].default == defaults.max_evaluations


def test_an_interrupted_tuning_writes_its_best_point_as_a_best_attempt(tmp_path: Path) -> None:
    """Ctrl-C ends the search with what it has: that is not the nearest walker, so nothing is written as the
    tuned subject; the best point so far is a best attempt that says it was interrupted (the CLI exits 1)."""
    work = tmp_path / "w"
    shutil.copytree(TUNE, work)
    count = []

    def stop(e, outcome) -> None:
        count.append(e)
        if len(count) == 3:
            raise KeyboardInterrupt

    result = tune_design(work / "healthy.yaml", work / "out", TuneOptions(), stop)
    assert result.outcome.interrupted and not result.found and len(result.outcome.evaluations) == 3
    assert not (work / "out" / "subject.yaml").exists() and not (work / "out" / "design.yaml").exists()
    attempt = (work / "out" / "best_attempt_subject.yaml").read_text()
    assert "The search was interrupted: its best point so far" in attempt
    notes = " ".join(yaml.safe_load(attempt)["notes"])
    assert "the interrupted search's best point so far" in notes
    assert (work / "out" / "best_attempt_design.yaml").exists()
