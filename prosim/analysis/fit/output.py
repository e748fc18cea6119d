"""The files of a fit: ``subject.yaml`` (prosim's subject schema, with provenance) and ``fit.json``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from prosim.analysis.fit.anthropometrics import TABLES
from prosim.analysis.fit.fitting import EXTRAPOLATION, PARAMETER_PENALTY
from prosim.analysis.fit.kinematics import BEHAVIOURS
from prosim.analysis.fit.pipeline import FitResult
from prosim.config import parse_subject
from prosim.control import forms
from prosim.errors import DesignError

__all__ = ["FIT_SCHEMA", "finite_text", "fit_document", "subject_document", "write_fit"]

FIT_SCHEMA = 1

_UNITS = {"hip_position": "m", "swing_slope": "", "stance_knee": "rad", "swing_knee": "rad"}


def _finite(x: float) -> float | None:
    """``x``, or None when it is NaN or infinite (JSON has no NaN)."""
    return float(x) if np.isfinite(x) else None


def finite_text(x: float, digits: int = 3) -> str:
    """``x`` to ``digits`` decimals, or ``-`` when undefined (a CMC of one step)."""
    return f"{x:.{digits}f}" if np.isfinite(x) else "-"


def _round(x: float, digits: int = 6) -> float:
    return float(round(x, digits))


def _function(result: FitResult, name: str) -> dict:
    fit = result.fits[name]
    best = fit.best
    others = ", ".join(
        f"{f.form} {f.cor:.4f}" + (f" (rejected: {f.rejected})" if f.rejected else "")
        for f in fit.tried
        if f is not best
    )
    chosen = f"chosen by COR - {PARAMETER_PENALTY:g} x coefficients over: {others}" if others else "the only form tried"
    frame = (
        " Section 3's frame: the hip's forward position relative to the stance ankle, so c0 differs from "
        "Table I's offset (docs/model.md section 7.2); c1 is v_hip."
        if name == "hip_position"
        else ""
    )
    unit = _UNITS[name]
    formula = forms.FORMS[best.form].formula
    note = (
        f"Fitted by prosim fit (least squares, the paper's eq. 8) to the average of {len(result.averaged.steps)} "
        f"step{'s' * (len(result.averaged.steps) != 1)} over tau in [0, {result.averaged.duration:.3f}] s: "
        f"form {best.form} ({formula}),"
        f" COR {best.cor:.4f}, rms residual {best.rms:.3g}{' ' + unit if unit else ''}, "
        f"NRMSE {finite_text(best.nrmse)}; CMC between the steps {finite_text(result.averaged.cmc[name])}; "
        f"{chosen}.{frame}"
    )
    return {
        "form": best.form,
        "coefficients": {k: _round(v) for k, v in best.coefficients.items()},
        "cor": _round(best.cor, 4),
        "table_row": None,
        "note": note,
    }


def subject_document(result: FitResult) -> dict:
    """The subject file's content, validated against prosim's subject schema."""
    src, opts = result.source, result.options
    lengths, masses = result.lengths, result.masses
    table = TABLES[opts.anthropometrics]
    quality = ", ".join(
        f"{name} {result.fits[name].best.form} COR {result.fits[name].best.cor:.4f} NRMSE "
        f"{finite_text(result.fits[name].best.nrmse)} (steps' CMC {finite_text(result.averaged.cmc[name])})"
        for name in BEHAVIOURS
    )
    given = {k: v for k, v in opts.as_dict().items() if v not in (None, {}, 0.0, "") and k != "source"}
    notes = [
        f"Provenance: prosim {result.prosim_version} `prosim fit` on {result.created}; source file {src.describe()}; "
        f"options {json.dumps(given, sort_keys=True)}.",
        f"Fit quality: {quality}; every candidate form, the steps and the curves are in fit.json beside this file.",
        f"Steps: {result.step_summary}.",
        f"Segment lengths measured from the markers in the sagittal plane, averaged over frames and legs: thigh "
        f"(hip to knee) {lengths['thigh']['mean']:.4f} m (L {lengths['thigh']['L']:.4f}, R "
        f"{lengths['thigh']['R']:.4f}, sd {lengths['thigh']['std']:.4f}), shank (knee to ankle) "
        f"{lengths['shank']['mean']:.4f} m (L {lengths['shank']['L']:.4f}, R {lengths['shank']['R']:.4f}, sd "
        f"{lengths['shank']['std']:.4f}).",
        f"Segment masses: {masses['how']}. Centres of mass and inertias from the same table (thigh: centre "
        f"{table['thigh']['com']:g} of the length from the hip, radius of gyration {table['thigh']['gyration']:g}; "
        f"shank: the table's leg, {table['leg']['com']:g} and {table['leg']['gyration']:g}, plus the foot's mass "
        "as a point at the ankle), not the paper's midpoint point masses (docs/model.md sections 4 and 11.5).",
        "Conventions (docs/model.md sections 3, 7): the model's foot is a point at the ankle, so the ankle landmark is "
        "the foot; each function is measured on the chain of the leg it describes, from that leg's own hip landmark "
        "(hip position and stance knee: the stance leg; slope and swing knee: the swing leg). tau = 0 at the heel "
        "strike that starts a step.",
        *[f"Data: {note}" for note in result.notes],
    ]
    inertias = result.segments
    doc = {
        "id": result.subject_id,
        "description": f"Fitted by prosim fit from {src.name} ({len(result.averaged.steps)} "
        f"step{'s' * (len(result.averaged.steps) != 1)})",
        "source": opts.source or f"{src.name} ({src.bytes} bytes, sha256 {src.sha256})",
        "sex": None,
        "age": None,
        "height": _round(result.height, 4) if result.height is not None else None,
        "weight_printed": None,
        "notes": notes,
        "segments": {
            "hip_mass": _round(float(masses["hip"]), 4),
            "thigh": {
                "mass": _round(float(masses["thigh"]), 4),
                "length": _round(lengths["thigh"]["mean"], 4),
                "com": _round(inertias["thigh"]["com"], 4),
                "inertia": _round(inertias["thigh"]["inertia"], 5),
            },
            "shank": {
                "mass": _round(float(masses["shank"]), 4),
                "length": _round(lengths["shank"]["mean"], 4),
                "com": _round(inertias["shank"]["com"], 4),
                "inertia": _round(inertias["shank"]["inertia"], 5),
            },
        },
        "human_functions": {name: _function(result, name) for name in BEHAVIOURS},
    }
    subject = parse_subject(doc, f"<subject fitted from {src.name}>")
    for name in BEHAVIOURS:
        fn = getattr(subject.human_functions, name)
        try:
            forms.pack(fn.form, dict(fn.coefficients))
        except (KeyError, ValueError) as exc:  # pragma: no cover - the fitter only produces registered forms
            raise DesignError(f"fitted {name}: {exc.args[0]}", [(name, exc.args[0])]) from exc
    return doc


def fit_document(result: FitResult) -> dict:
    """``fit.json``: every function's chosen form (coefficients as a list in the form's order) and COR, all the
    candidates, the steps and their curves, the source, the options and the anthropometrics."""
    av = result.averaged
    functions = {}
    for name in BEHAVIOURS:
        fit = result.fits[name]
        functions[name] = {
            "form": fit.best.form,
            "coefficients": list(fit.best.coefficients.values()),
            "coefficient_names": list(fit.best.coefficients),
            "formula": forms.FORMS[fit.best.form].formula,
            "cor": fit.best.cor,
            "rms": fit.best.rms,
            "nrmse": _finite(fit.best.nrmse),
            "cmc_between_steps": _finite(result.averaged.cmc[name]),
            "candidates": [
                {
                    "form": f.form,
                    "coefficients": dict(f.coefficients),
                    "cor": f.cor,
                    "rms": f.rms,
                    "nrmse": _finite(f.nrmse),
                    "score": f.score,
                    "at_bound": list(f.at_bound),
                    "extrapolation_overshoot": f.overshoot,
                    "rejected": f.rejected,
                }
                for f in fit.tried
            ],
        }
    return {
        "schema": FIT_SCHEMA,
        "subject_id": result.subject_id,
        "functions": functions,
        "selection": f"per function, the highest COR - {PARAMETER_PENALTY:g} x (number of coefficients) among the "
        f"forms with no coefficient at a bound and within the data's range over [T, {EXTRAPOLATION:g} T] (knees "
        "+-0.1 rad, slope +-10 % of its range)",
        "cmc": "Kadaba et al. 1989 coefficient of multiple correlation between the steps (within-day form)",
        "nrmse": "rms residual of the fit over the averaged curve's range (peak to peak)",
        "steps": {
            "count": len(av.steps),
            "summary": result.step_summary,
            "mean_duration": av.duration,
            "durations": [s.duration for s in av.steps],
            "stance_legs": [s.stance for s in av.steps],
            "starts": [s.start for s in av.steps],
            "event_method": result.events.method,
            "heel_strikes": [{"time": e.time, "side": e.side} for e in result.events.heel_strikes],
            "toe_offs": [{"time": e.time, "side": e.side} for e in result.events.toe_offs],
        },
        "curves": {
            "tau": av.tau.tolist(),
            "mean": {name: av.mean[name].tolist() for name in BEHAVIOURS},
            "steps": [{name: s.curves[name].tolist() for name in BEHAVIOURS} for s in av.steps],
            "spread": av.spread,
        },
        "source": {
            "name": result.source.name,
            "sha256": result.source.sha256,
            "bytes": result.source.bytes,
            "format": result.source.format,
            "relative_path": result.source.relative_path,
        },
        "plausibility": {
            "allowed": result.options.allow_implausible,
            "problems": [{"side": p.side, "check": p.check, "message": p.message} for p in result.implausible],
        },
        "options": result.options.as_dict(),
        "trial": {
            "rate_hz": result.trial.rate,
            "axes": list(result.trial.axes),
            "units": result.trial.units,
            "labels": {f"{side}_{lm}": label for (side, lm), label in result.trial.labels.items()},
            "notes": list(result.notes),
        },
        "anthropometrics": {
            "lengths": result.lengths,
            "masses": dict(result.masses),
            "segments": {k: dict(v) for k, v in result.segments.items()},
            "table": result.options.anthropometrics,
            "height": result.height,
        },
        "prosim_version": result.prosim_version,
        "created": result.created,
    }


def write_fit(result: FitResult, out_dir: str | Path) -> dict[str, Path]:
    """Write ``subject.yaml`` and ``fit.json`` into ``out_dir`` (created if needed); returns their paths."""
    out = Path(out_dir)
    subject = subject_document(result)
    out.mkdir(parents=True, exist_ok=True)
    header = (
        f"# Subject {result.subject_id}, fitted by `prosim fit` (prosim {result.prosim_version}) from "
        f"{result.source.name}\n# on {result.created}. SI units and radians. The human functions are "
        "functions of the phase variable tau (s).\n# fit.json beside this file has every candidate form, "
        "the steps and the curves; fit.png shows them (the paper's Fig. 3).\n"
    )
    paths = {"subject": out / "subject.yaml", "fit": out / "fit.json"}
    paths["subject"].write_text(
        header + yaml.safe_dump(subject, sort_keys=False, allow_unicode=True, width=110), encoding="utf-8"
    )
    paths["fit"].write_text(json.dumps(fit_document(result), indent=1) + "\n", encoding="utf-8")
    return paths
