"""``prosim tune DESIGN --out DIR``, start to files: check the input, resume from ``DIR/tune.json``, search, and
write ``DIR/subject.yaml``, ``DIR/design.yaml`` and ``DIR/tune.json`` (the figure ``tune.png`` is the render
layer's). docs/fit.md, "Tuning a subject that falls"."""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import yaml

import prosim
from prosim.analysis.tune.problem import PHZD_TOLERANCE, SPREAD_FLOOR, TuneProblem, load_fit_data
from prosim.analysis.tune.search import Evaluation, TuneOutcome, run_search
from prosim.config import ResolvedDesign, design_hash, dump_yaml, resolve_design
from prosim.config.design import Blend
from prosim.config.subject import Subject, TunedFrom
from prosim.errors import DesignError

__all__ = ["BLEND_FRACTION", "TUNE_FILE", "TuneOptions", "TuneResult", "tune_design"]

TUNE_FILE = "tune.json"
TUNE_SCHEMA = 1
BLEND_FRACTION = 0.6
"""``--blend``: position-only impact blending over this fraction of the step (docs/model.md section 8.4, where
0.6 was measured to remove H1's post-impact torque peaks)."""
SAVE_EVERY = 10
"""tune.json is rewritten after this many new evaluations (and at the end)."""


@dataclass(frozen=True)
class TuneOptions:
    """The options of one tuning (the CLI's flags)."""

    max_radius: float = 0.8
    max_evaluations: int = 600
    free_hip_speed: bool = False
    blend: bool = False
    phzd: bool = False
    engine: str = "compiled"

    def __post_init__(self) -> None:
        if not 0.0 < self.max_radius <= 1.0:
            raise DesignError(f"--max-radius {self.max_radius}: must be in (0, 1]; 0.8 is the default")
        if self.max_evaluations < 1:
            raise DesignError(f"--max-evaluations {self.max_evaluations}: must be at least 1")


@dataclass(frozen=True)
class TuneResult:
    """What a tuning found: the problem, every evaluation, the chosen one (``best``: accepted, else the best
    attempt), whether it walks (``found``), the start, and the files written. For a prosthetic design every
    evaluation also holds its subject's healthy design's verdict (``Evaluation.healthy_verdict``)."""

    problem: TuneProblem
    outcome: TuneOutcome
    best: Evaluation | None
    found: bool
    start: Evaluation | None
    paths: dict[str, Path]
    resumed: int

    def curves(self, which: str) -> dict[str, dict[str, float]]:
        """The coefficients of every function, ``fitted`` (x = 0) or ``tuned`` (the chosen evaluation)."""
        x = np.zeros(self.problem.size) if which == "fitted" or self.best is None else np.array(self.best.x)
        return self.problem.coefficients(x)


def _text(x: float | None) -> str:
    return "none" if x is None else f"{x:.4f}"


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _with_blend(resolved: ResolvedDesign) -> ResolvedDesign:
    design = resolved.design
    if design.controller.blend.fraction > 0.0:
        return resolved
    controller = design.controller.model_copy(update={"blend": Blend(fraction=BLEND_FRACTION)})
    return ResolvedDesign(
        design.model_copy(update={"controller": controller}), resolved.subject, resolved.design_path,
        resolved.subject_path,
    )  # fmt: skip


def _settings(problem: TuneProblem, options: TuneOptions, subject_sha: str) -> dict[str, Any]:
    """What must match for a rerun to resume from tune.json (not the budget: a rerun may give more)."""
    return {
        "design_hash": design_hash(problem.resolved),
        "subject_sha256": subject_sha,
        "fit_sha256": problem.data.sha256,
        "max_radius": options.max_radius,
        "free_hip_speed": options.free_hip_speed,
        "blend": options.blend,
        "phzd": options.phzd,
        "engine": options.engine,
        "parameters": [p.label for p in problem.parameters],
        "prosim_version": prosim.__version__,
    }


def _remembered(path: Path, settings: dict[str, Any]) -> list[Evaluation]:
    """The evaluations of a previous run with the same settings (none if there is no file)."""
    if not path.is_file():
        return []
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        old = doc["settings"]
        evaluations = [Evaluation.from_json(e) for e in doc["evaluations"]]
    except (ValueError, KeyError, TypeError) as exc:
        message = (
            f"{path}: not a tune.json of prosim tune ({type(exc).__name__}: {exc}); delete it or use another --out"
        )
        raise DesignError(message) from exc
    differs = [k for k in settings if old.get(k) != settings[k]]
    if differs:
        message = (
            f"{path} is from another tuning ({', '.join(differs)} differ); to resume it run the same design and "
            "options, else delete it or use another --out"
        )
        raise DesignError(message)
    return evaluations


def _write_json(path: Path, doc: dict[str, Any]) -> None:
    """Write atomically (a Ctrl-C or a crash never leaves half a file)."""
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def _document(problem: TuneProblem, settings: dict[str, Any], outcome: TuneOutcome) -> dict[str, Any]:
    best = outcome.best
    return {
        "schema": TUNE_SCHEMA,
        "settings": settings,
        "design": str(problem.resolved.design_path),
        "subject": problem.resolved.subject.id,
        "method": (
            "COBYQA (scipy.optimize) over the scaled coefficients; constraints >= 0: see docs/fit.md; falls "
            "penalized by how early they fall"
        ),
        "distance": (
            "per function RMS over [0, T] of (function - data mean) / max(between-step spread, "
            f"{SPREAD_FLOOR} x range of the mean)"
        ),
        "phzd_tolerance": list(PHZD_TOLERANCE) if problem.phzd else None,
        "parameters": [
            {"label": p.label, "start": p.start, "scale": p.scale, "lower": p.lower, "upper": p.upper}
            for p in problem.parameters
        ],
        "constraints": list(problem.constraint_names),
        "weights": {name: problem.data.weight(name) for name in problem.functions},
        "stopped": outcome.stopped,
        "best_index": None if best is None else best.index,
        "evaluations": [e.to_json() for e in outcome.evaluations],
    }


def _status(found: bool, interrupted: bool) -> str:
    """The tuned subject's note on what it is."""
    if found:
        return "a stable, contact-feasible orbit"
    return "the interrupted search's best point so far" if interrupted else "NOT walking: the best attempt"


def _tuned_subject(
    problem: TuneProblem, best: Evaluation, subject_sha: str, count: int, found: bool, interrupted: bool = False
) -> Subject:
    base = problem.resolved.subject
    design_name = Path(str(problem.resolved.design_path)).name
    distances = ", ".join(f"{k} {v:.3f}" for k, v in best.distances.items())
    note = (
        f"Tuned by prosim {prosim.__version__} `prosim tune` from subject {base.id} to walk in {design_name}: "
        f"{_status(found, interrupted)} (verdict "
        f"{best.verdict}, spectral radius {_text(best.spectral_radius)}) after {count} evaluations; the tuned "
        f"functions moved from the fit by RMS distances of {distances} (in the distance's weights, about the "
        f"between-step spreads of the data; fit.json {problem.data.sha256[:12]}...). Their COR fields are "
        "cleared: they are no longer fits. tune.json beside this file has every evaluation."
    )
    tuned = problem.subject(np.array(best.x), f"{base.id}-tuned")
    return tuned.model_copy(
        update={
            "description": f"{base.description}; tuned by prosim tune to walk in {design_name}",
            "notes": [*base.notes, note],
            "tuned_from": TunedFrom(
                subject=base.id,
                sha256=subject_sha,
                design=design_name,
                fit_sha256=problem.data.sha256,
                distance=best.distances,
                evaluations=count,
            ),
        }
    )


def tune_design(
    design_path: Path,
    out: Path,
    options: TuneOptions,
    progress: Callable[[Evaluation, TuneOutcome], None] | None = None,
) -> TuneResult:
    """Tune the human functions of ``design_path``'s subject so that the design walks (module docstring)."""
    resolved = resolve_design(design_path)
    if options.blend:
        resolved = _with_blend(resolved)
    data = load_fit_data(resolved.subject_path, resolved.subject)
    problem = TuneProblem.build(resolved, data, options.max_radius, options.free_hip_speed, options.phzd)
    subject_sha = _sha256(resolved.subject_path)
    settings = _settings(problem, options, subject_sha)
    if (out / "subject.yaml").resolve() == resolved.subject_path.resolve():
        message = f"--out {out} is the fitted subject's own folder: its subject.yaml would be overwritten; use another"
        raise DesignError(message)
    out.mkdir(parents=True, exist_ok=True)
    json_path = out / TUNE_FILE
    remembered = _remembered(json_path, settings)
    unsaved = [0]

    def on_evaluation(e: Evaluation, outcome: TuneOutcome) -> None:
        unsaved[0] += 1
        if unsaved[0] >= SAVE_EVERY:
            _write_json(json_path, _document(problem, settings, outcome))
            unsaved[0] = 0
        if progress is not None:
            progress(e, outcome)

    outcome = run_search(problem, options.max_evaluations, remembered, options.engine, on_evaluation)
    _write_json(json_path, _document(problem, settings, outcome))
    paths = {"tune": json_path}
    # an interrupted search has not found the nearest walker: its best point is written as a best attempt
    best, found = outcome.best_attempt, outcome.best is not None and not outcome.interrupted
    if best is not None:
        tuned = _tuned_subject(problem, best, subject_sha, len(outcome.evaluations), found, outcome.interrupted)
        stem = "subject.yaml" if found else "best_attempt_subject.yaml"
        if found:
            caveat = ""
        elif outcome.interrupted:
            caveat = "# The search was interrupted: its best point so far; rerun the command to finish (tune.json).\n"
        else:
            caveat = "# NOT a walking subject: the search's best attempt (tune.json has every evaluation).\n"
        header = (
            f"# Subject {tuned.id}, written by `prosim tune` (prosim {prosim.__version__}) on "
            f"{datetime.now(UTC).strftime('%Y-%m-%dT%H:%M:%SZ')}. SI units and radians.\n" + caveat
        )
        paths["subject"] = out / stem
        paths["subject"].write_text(header + dump_yaml(tuned), encoding="utf-8")
        design = problem.resolved.design.model_copy(update={"subject": stem})
        paths["design"] = out / ("design.yaml" if found else "best_attempt_design.yaml")
        paths["design"].write_text(
            f"# {design_path.name} with the subject tuned by `prosim tune` ({stem} beside this file)\n"
            + yaml.safe_dump(design.model_dump(mode="json", exclude_defaults=True), sort_keys=False, width=110),
            encoding="utf-8",
        )
    start = outcome.evaluations[0] if outcome.evaluations else None
    return TuneResult(problem, outcome, best, found, start, paths, len(remembered))
