"""``prosim fit`` start to end: read, find the landmarks, filter, find the steps, average, fit, measure.

:func:`fit_data` returns a :class:`FitResult`; :mod:`prosim.analysis.fit.output` turns it into the subject file
and ``fit.json``, :mod:`prosim.render.fit_figure` into the table and the figure.
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import prosim
from prosim.analysis.fit.anthropometrics import SOURCES, TABLES, segment_inertias, segment_masses
from prosim.analysis.fit.events import Events, gait_events
from prosim.analysis.fit.fitting import CANDIDATES, FunctionFit, fit_function
from prosim.analysis.fit.kinematics import BEHAVIOURS, AveragedSteps, lowpass, segment_lengths, step_curves
from prosim.analysis.fit.options import FitOptions
from prosim.analysis.fit.plausibility import Problem, check_plausibility
from prosim.analysis.fit.readers import read_recording
from prosim.analysis.fit.trial import Trial, sagittal_trial
from prosim.control.forms import FORMS
from prosim.errors import DesignError

__all__ = ["FitOptions", "FitResult", "SourceFile", "fit_data", "parse_forms"]

_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


def parse_forms(text: str | None) -> dict[str, tuple[str, ...]]:
    """``"stance_knee=cwf|fourier3,swing_knee=gaussian"`` -> candidate forms per function, checked."""
    if not text:
        return {}
    out: dict[str, tuple[str, ...]] = {}
    for entry in text.split(","):
        name, sep, forms = (part.strip() for part in entry.partition("="))
        choice = tuple(f.strip() for f in forms.split("|") if f.strip())
        bad = [f for f in choice if f not in FORMS or f == "linear" and name != "hip_position"]
        if not sep or name not in BEHAVIOURS or not choice or bad or (name == "hip_position" and choice != ("linear",)):
            message = (
                f"--forms: {entry.strip()!r}: give function=form|form with a function among "
                f"{', '.join(BEHAVIOURS[1:])} and forms among "
                f"{', '.join(f for f in FORMS if f != 'linear')} (the hip position is always linear)"
            )
            raise DesignError(message, [("forms", message)])
        out[name] = choice
    return out


@dataclass(frozen=True)
class SourceFile:
    """The data file as read: its name, content hash, size and format, and its path relative to the subject's
    folder (None when there is no folder; never absolute, so the subject file does not depend on where
    ``prosim fit`` ran)."""

    name: str
    sha256: str
    bytes: int
    format: str
    relative_path: str | None = None

    def describe(self) -> str:
        """``sagittal.csv (csv, 55713 bytes, sha256 74ff...)`` and where it is from the subject's folder."""
        where = f", at {self.relative_path} from the subject's folder" if self.relative_path else ""
        return f"{self.name} ({self.format}, {self.bytes} bytes, sha256 {self.sha256}{where})"


def _relative(path: Path, out_dir: Path | None) -> str | None:
    if out_dir is None:
        return None
    try:
        return Path(os.path.relpath(path.resolve(), out_dir.resolve())).as_posix()
    except ValueError:  # pragma: no cover - another drive (Windows): no relative path exists
        return None


@dataclass(frozen=True, eq=False)
class FitResult:
    """A finished fit: the data as used, the steps, the fitted functions and the anthropometrics.

    ``masses`` (kg) has ``hip``, ``thigh`` and ``shank`` (each leg) and ``how`` (in words); ``lengths`` is
    :func:`prosim.analysis.fit.kinematics.segment_lengths`; ``segments`` has the thigh's and the shank's ``com``
    (fraction of the length from the proximal joint) and ``inertia`` about it (kg m^2,
    :func:`prosim.analysis.fit.anthropometrics.segment_inertias`).
    """

    subject_id: str
    source: SourceFile
    options: FitOptions
    trial: Trial
    events: Events
    averaged: AveragedSteps
    fits: Mapping[str, FunctionFit]
    lengths: Mapping[str, Mapping[str, float]]
    masses: Mapping[str, float | str]
    segments: Mapping[str, Mapping[str, float]]
    height: float | None
    notes: tuple[str, ...]
    implausible: tuple[Problem, ...]
    prosim_version: str
    created: str

    @property
    def step_summary(self) -> str:
        """How many steps were averaged, from how many strides, in words."""
        steps, hs = self.averaged.steps, self.events.heel_strikes

        def count(n: int, word: str) -> str:
            return f"{n} {word}{'' if n == 1 else 's'}"

        def strides(side: str) -> int:
            own = [e.time for e in hs if e.side == side and steps[0].start <= e.time <= steps[-1].end]
            return max(0, len(own) - 1)

        on = {side: sum(1 for s in steps if s.stance == side) for side in ("L", "R")}
        few = "; with so few steps the average, and so the fit, rests on these alone" if len(steps) < 6 else ""
        return (
            f"{count(len(steps), 'step')} averaged ({on['R']} standing on the right leg, {on['L']} on the "
            f"left), from {count(strides('L'), 'full stride')} of the left leg and {strides('R')} of the right; "
            f"mean step {self.averaged.duration:.3f} s. The paper averaged about three steps in each of eight "
            f"trials per subject{few}"
        )


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 16), b""):
            digest.update(block)
    return digest.hexdigest()


def _subject_id(options: FitOptions, path: Path, out_dir: Path | None) -> str:
    if options.subject_id is not None:
        if not _ID.match(options.subject_id):
            message = (
                f"--subject-id {options.subject_id!r}: use letters, digits, '_', '.' and '-', starting with "
                "a letter or digit (it names the subject's folder)"
            )
            raise DesignError(message, [("subject_id", message)])
        return options.subject_id
    where, candidate = ("the --out folder", out_dir.resolve().name) if out_dir is not None else ("the file", path.stem)
    if not _ID.match(candidate):
        message = (
            f"{where}'s name {candidate!r} is not a subject id (letters, digits, '_', '.' and '-', starting with a "
            "letter or digit); pass --subject-id ID, or choose a folder named as the subject"
        )
        raise DesignError(message, [("subject_id", message)])
    return candidate


def _masses(options: FitOptions, trial: Trial) -> dict[str, float | str]:
    if options.segment_masses:
        m = dict(options.segment_masses)
        return {**m, "how": "given explicitly (--segment-masses)"}
    mass, where = (options.mass, "--mass") if options.mass is not None else (trial.mass, f"{trial.path}: the body mass")
    if mass is None:
        raise DesignError(
            f"{trial.path}: no body mass: the data do not record one; pass --mass KG (segment "
            "masses then follow Winter's fractions) or --segment-masses hip=..,thigh=..,shank=..",
            [("mass", "no body mass")],
        )
    t = TABLES[options.anthropometrics]
    return {
        **segment_masses(mass, where, options.anthropometrics),
        "how": f"body mass {mass:g} kg from {'--mass' if where == '--mass' else 'the file'}, distributed by "
        f"{SOURCES[options.anthropometrics]}: thigh {100 * t['thigh']['mass']:.2f} %, shank and foot "
        f"{100 * (t['leg']['mass'] + t['foot']['mass']):.2f} % of body mass per leg, the rest at the hip",
    }


def fit_data(path: str | Path, options: FitOptions | None = None, out_dir: str | Path | None = None) -> FitResult:
    """Fit the four human functions of a subject to one walking trial (the paper's eq. 8 and Table I).

    Parameters
    ----------
    path
        The data file (prosim's sagittal CSV, C3D or OpenSim TRC).
    options
        See :class:`FitOptions`.
    out_dir
        The folder the subject will be written to; names the subject when ``options.subject_id`` is None.

    Raises
    ------
    DesignError
        For bad data or options, with the problem and the fix (``prosim fit`` exits 2).
    """
    options = options or FitOptions()
    path = Path(path)
    for name in options.forms:
        if name not in CANDIDATES:
            message = f"--forms: unknown function {name!r}; the functions are {', '.join(CANDIDATES)}"
            raise DesignError(message, [("forms", name)])
    if options.mass is not None and options.segment_masses:
        message = (
            "--mass and --segment-masses: give one (--segment-masses sets every segment; --mass splits a body mass)"
        )
        raise DesignError(message, [("mass", message)])
    subject_id = _subject_id(options, path, Path(out_dir) if out_dir is not None else None)
    recording = read_recording(path, events=options.events in ("auto", "file"))
    raw = sagittal_trial(
        recording,
        markers=options.markers,
        forward=options.forward,
        vertical=options.vertical,
        units=options.units,
        treadmill_speed=options.treadmill_speed,
        max_gap=options.max_gap,
        hip_centre=options.hip_centre,
    )
    masses = _masses(options, raw)
    trial = lowpass(raw, options.cutoff_hz)
    events = gait_events(trial, options.events)
    stance = {"left": ("L",), "right": ("R",), "both": ("L", "R")}[options.side]
    averaged = step_curves(trial, events, options.hip_point, stance)
    height = options.height if options.height is not None else trial.height
    prosthetic = {"left": "L", "right": "R", None: None}[options.prosthetic_side]
    implausible = tuple(check_plausibility(trial, events, height, prosthetic))
    if implausible and not options.allow_implausible:
        message = (
            f"{path}: implausible walking data: "
            + "; ".join(p.message for p in implausible)
            + ". If the data are right (an unusual gait), pass --allow-implausible to fit anyway"
        )
        raise DesignError(message, [(f"data.{p.side}.{p.check}", p.message) for p in implausible])
    fits = {}
    for name in BEHAVIOURS:
        try:
            fits[name] = fit_function(name, averaged.tau, averaged.mean[name], options.forms.get(name))
        except DesignError as exc:
            raise DesignError(f"{path}: {exc}", exc.problems) from exc
    if fits["hip_position"].best.coefficients["c1"] <= 0:
        raise DesignError(
            f"{path}: the hip does not move forward over the stance foot (fitted v_hip "
            f"{fits['hip_position'].best.coefficients['c1']:.3f} m/s)",
            [("data", "hip speed <= 0")],
        )
    lengths = segment_lengths(trial)
    source = SourceFile(
        path.name,
        _sha256(path),
        path.stat().st_size,
        recording.format,
        _relative(path, Path(out_dir) if out_dir is not None else None),
    )
    warnings = tuple(f"IMPLAUSIBLE (--allow-implausible): {p.message}" for p in implausible)
    notes = (
        *trial.notes,
        f"events: {events.method}" + (f" ({'; '.join(events.notes)})" if events.notes else ""),
        *warnings,
    )
    return FitResult(
        subject_id,
        source,
        options,
        trial,
        events,
        averaged,
        fits,
        lengths,
        masses,
        segment_inertias(
            {k: float(masses[k]) for k in ("thigh", "shank")},
            {k: lengths[k]["mean"] for k in ("thigh", "shank")},
            options.anthropometrics,
        ),
        height,
        notes,
        implausible,
        prosim.__version__,
        datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    )
