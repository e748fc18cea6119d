"""The search of ``prosim tune``: COBYQA over the scaled coefficients, every evaluation one compiled design,
remembered in ``tune.json`` so that an interrupted tuning resumes where it stopped (docs/fit.md).

Why COBYQA (Ragonneau and Zhang's derivative-free trust-region SQP, scipy.optimize): each evaluation is one orbit
search, whose constraints (minimum ground force, friction margin, spectral radius) are continuous in the
coefficients but not smooth (a minimum over time moves from one sample to another), and cost as much as the
objective. Finite-difference gradients for SLSQP would cost n + 1 such evaluations an iteration and stumble on
the kinks; COBYQA models objective and constraints by quadratic interpolation, one new evaluation an iteration,
starts from an infeasible point, and keeps to the bounds.

Each evaluation is a function of its coefficients alone (the orbit search starts from the design's own initial
guess, never from the previous evaluation), so the search is deterministic: a rerun replays the remembered
evaluations bit for bit (JSON keeps a float's every bit) and COBYQA takes the same path up to where the first run
stopped.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import Bounds, NonlinearConstraint, minimize

from prosim.analysis.run import simulate_design
from prosim.analysis.tune.problem import HEALTHY, TuneProblem, walking_margins
from prosim.errors import ProsimError

__all__ = ["Evaluation", "TuneOutcome", "evaluate", "run_search"]

INITIAL_RADIUS = 2.0
"""COBYQA's first trust region, in the scaled variables: about two between-step spreads of each function (its
first 2n + 1 evaluations step each coefficient by this much either way). On the shipped midpoint subject 1 and
0.5 ended without a walking point, 2 and 3 found one in the first 15 evaluations (tests/test_tune.py's case)."""
RESTARTS = 3
"""Rounds of COBYQA at most: a round that ends with no accepted point is followed by one from its best attempt
with twice the trust region, while the budget lasts."""
FINAL_RADIUS = 1e-3
"""Its last: a thousandth of a spread, far below what the data can tell apart."""


@dataclass(frozen=True)
class Evaluation:
    """One evaluated point: the scaled variables ``x``, the objective and each function's distance, the
    constraints by name (>= 0 feasible), and the run's verdict, reason, spectral radius and least vertical
    ground force (N, outside the post-impact window; None without an orbit); for a prosthetic design also its
    companion healthy design's verdict, reason and radius. ``accepted``: a stable, feasible orbit (the run's own
    verdict) with every constraint of the tuning met (radius, extrapolation, PHZD), in the companion too."""

    index: int
    x: tuple[float, ...]
    objective: float
    distances: dict[str, float]
    constraints: dict[str, float]
    verdict: str
    reason: str | None
    spectral_radius: float | None
    min_fz_N: float | None
    accepted: bool
    seconds: float
    healthy_verdict: str | None = None
    healthy_reason: str | None = None
    healthy_radius: float | None = None

    @property
    def violation(self) -> float:
        """The sum of the constraints' shortfalls (0 when every one is met)."""
        return float(sum(max(0.0, -v) for v in self.constraints.values()))

    def to_json(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "x": list(self.x),
            "objective": self.objective,
            "distances": self.distances,
            "constraints": self.constraints,
            "verdict": self.verdict,
            "reason": self.reason,
            "spectral_radius": self.spectral_radius,
            "min_fz_N": self.min_fz_N,
            "accepted": self.accepted,
            "seconds": self.seconds,
            "healthy": None
            if self.healthy_verdict is None
            else {
                "verdict": self.healthy_verdict,
                "reason": self.healthy_reason,
                "spectral_radius": self.healthy_radius,
            },
        }

    @classmethod
    def from_json(cls, doc: dict[str, Any]) -> Evaluation:
        return cls(
            index=int(doc["index"]),
            x=tuple(float(v) for v in doc["x"]),
            objective=float(doc["objective"]),
            distances={k: float(v) for k, v in doc["distances"].items()},
            constraints={k: float(v) for k, v in doc["constraints"].items()},
            verdict=str(doc["verdict"]),
            reason=doc["reason"],
            spectral_radius=None if doc["spectral_radius"] is None else float(doc["spectral_radius"]),
            min_fz_N=None if doc["min_fz_N"] is None else float(doc["min_fz_N"]),
            accepted=bool(doc["accepted"]),
            seconds=float(doc["seconds"]),
            healthy_verdict=None if doc["healthy"] is None else str(doc["healthy"]["verdict"]),
            healthy_reason=None if doc["healthy"] is None else doc["healthy"]["reason"],
            healthy_radius=None if doc["healthy"] is None else doc["healthy"]["spectral_radius"],
        )


@dataclass(frozen=True)
class _Measured:
    """One design's run at a point: its margins (prefixed), verdict, reason, radius, least Fz, and whether it
    walks as the tuning asks (stable by its own verdict, radius below the limit, PHZD met if asked)."""

    margins: dict[str, float]
    verdict: str
    reason: str | None
    spectral_radius: float | None
    min_fz_N: float | None
    walks: bool


def _measure(problem: TuneProblem, x: np.ndarray, healthy: bool, engine: str) -> _Measured:
    prefix = HEALTHY if healthy else ""
    try:
        run = simulate_design(problem.resolved_at(x, healthy), engine, metrics=False)
    except ProsimError as exc:  # e.g. functions for which the controller is singular at the start
        margins = {prefix + n: -2.0 for n in problem.walking_names(prefix)}
        return _Measured(margins, "error", str(exc), None, None, False)
    except SystemError as exc:  # Ctrl-C inside compiled code
        if isinstance(exc.__cause__ or exc.__context__, KeyboardInterrupt):
            raise KeyboardInterrupt from exc
        raise
    margins = walking_margins(problem, run, prefix)
    record = run.record
    min_fz = None
    if run.contact is not None and record.verdict not in ("falls", "no_orbit"):
        min_fz = float(min(s.min_fz_outside for s in run.contact.summaries))
    rho = record.spectral_radius
    phzd = all(v >= 0 for k, v in margins.items() if k.startswith(prefix + "phzd_"))
    walks = record.verdict == "stable" and rho is not None and rho < problem.max_radius and phzd
    return _Measured(margins, record.verdict, record.reason, rho, min_fz, walks)


def evaluate(problem: TuneProblem, x: np.ndarray, index: int, engine: str = "compiled") -> Evaluation:
    """Run the design (and a prosthetic design's companion healthy design) with the functions at ``x`` and
    measure it (never raises for the design's own failure)."""
    start = time.perf_counter()
    distances = problem.distances(x)
    objective = float(sum(d * d for d in distances.values()))
    extrapolation = {f"extrapolation_{k}": v for k, v in problem.extrapolation(x).items()}
    main = _measure(problem, x, False, engine)
    healthy = _measure(problem, x, True, engine) if problem.healthy is not None else None
    constraints = {**main.margins, **(healthy.margins if healthy else {}), **extrapolation}
    accepted = main.walks and (healthy is None or healthy.walks) and all(v >= 0 for v in extrapolation.values())
    return Evaluation(
        index, tuple(float(v) for v in x), objective, distances, constraints, main.verdict, main.reason,
        main.spectral_radius, main.min_fz_N, accepted, time.perf_counter() - start,
        None if healthy is None else healthy.verdict, None if healthy is None else healthy.reason,
        None if healthy is None else healthy.spectral_radius,
    )  # fmt: skip


@dataclass
class TuneOutcome:
    """Every evaluation in order, the best accepted one (None if none), and why the search ended."""

    evaluations: list[Evaluation] = field(default_factory=list)
    stopped: str = ""
    interrupted: bool = False

    @property
    def best(self) -> Evaluation | None:
        """The accepted evaluation nearest the data (ties: the earlier)."""
        accepted = [e for e in self.evaluations if e.accepted]
        return min(accepted, key=lambda e: (e.objective, e.index)) if accepted else None

    @property
    def best_attempt(self) -> Evaluation | None:
        """The best evaluation: the best accepted one, else, preferring an orbit to none, the least violation
        (ties: nearest the data)."""
        if self.best is not None:
            return self.best
        if not self.evaluations:
            return None
        return min(self.evaluations, key=lambda e: (e.spectral_radius is None, e.violation, e.objective, e.index))


class _Budget(Exception):
    """The evaluation budget is spent (raised out of COBYQA's callbacks)."""


def run_search(
    problem: TuneProblem,
    max_evaluations: int,
    remembered: list[Evaluation] | None = None,
    engine: str = "compiled",
    on_evaluation: Callable[[Evaluation, TuneOutcome], None] | None = None,
) -> TuneOutcome:
    """Search from the fitted functions (x = 0) with at most ``max_evaluations`` evaluations, replaying
    ``remembered`` ones (a previous run's, by their exact ``x``). ``on_evaluation`` is called after each new or
    replayed evaluation (progress, saving). Ctrl-C ends the search with what it has (``interrupted``)."""
    outcome = TuneOutcome()
    memo = {e.x: e for e in remembered or ()}
    seen: set[tuple[float, ...]] = set()

    def measured(x: np.ndarray) -> Evaluation:
        key = tuple(float(v) for v in x)
        known = memo.get(key)
        if known is None:
            if len(outcome.evaluations) >= max_evaluations:
                raise _Budget
            known = evaluate(problem, np.asarray(x, dtype=float), len(outcome.evaluations), engine)
            memo[key] = known
        if key not in seen:
            seen.add(key)
            outcome.evaluations.append(known)
            if on_evaluation is not None:
                on_evaluation(known, outcome)
        return known

    names = problem.constraint_names
    lo, hi = problem.bounds()
    x0 = np.clip(np.zeros(problem.size), lo, hi)
    radius = INITIAL_RADIUS
    rounds = []
    try:
        for _ in range(RESTARTS):
            result = minimize(
                lambda x: measured(x).objective,
                x0,
                method="COBYQA",
                bounds=Bounds(lo, hi),
                constraints=[
                    NonlinearConstraint(lambda x: np.array([measured(x).constraints[n] for n in names]), 0.0, np.inf)
                ],
                options={
                    "maxfev": max_evaluations + 1,
                    "initial_tr_radius": radius,
                    "final_tr_radius": FINAL_RADIUS,
                    "disp": False,
                },
            )
            rounds.append(f"COBYQA from a trust region of {radius:g}: {result.message}")
            attempt = outcome.best_attempt
            if outcome.best is not None or attempt is None:
                break
            x0, radius = np.clip(np.array(attempt.x), lo, hi), 2.0 * radius
        outcome.stopped = "; ".join(rounds)
    except _Budget:
        outcome.stopped = "; ".join([*rounds, f"the evaluation budget ({max_evaluations}) is spent"])
    except KeyboardInterrupt:
        outcome.stopped = "; ".join([*rounds, "interrupted (Ctrl-C)"])
        outcome.interrupted = True
    return outcome
