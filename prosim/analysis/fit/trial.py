"""From a :class:`Recording` to a sagittal :class:`Trial`: landmarks found, axes chosen, metres, gaps handled.

- **Landmarks.** Five per side: ``hip``, ``knee``, ``ankle``, ``heel``, ``toe``. Common labels are recognised
  (:data:`DEFAULT_LABELS`, joint centres before skin markers: Plug-in Gait / CGM ``LFEP``, ``LFEO``, ``LTIO``,
  markers such as ``LGTR``, ``LKNE``, ``LANK``, ``LHEE``, ``LTOE``, prosim's ``L_hip``); case, separators and a
  ``Subject:`` prefix are ignored. A map such as ``hip={side}FEP,knee={side}FEO`` overrides them per landmark,
  ``{side}`` standing for ``L`` and ``R``.
- **Hips from the pelvis.** A 3-D file with no hip or trochanter landmark but with both ASIS and both PSIS (or
  the sacrum) gets hip joint centres predicted from the pelvis, in 3-D before the projection
  (:func:`hip_centres_from_pelvis`, :mod:`prosim.analysis.fit.pelvis`: Harrington et al. 2007 by default,
  Davis et al. 1991 as an option).
- **Axes.** ``forward`` and ``vertical`` name a file axis with an optional sign (``x``, ``-z``, ...). When not
  given: the layout's (prosim's CSV), else vertical is the axis along which the hips are highest above the
  ankles, forward the horizontal axis along which the toes are ahead of the heels (so treadmill data work too).
- **Units.** The file's declared unit, or ``units``; checked against the segment lengths, so a file in mm
  read as metres is an error that says so.
- **Gaps.** Leading and trailing frames where a landmark is missing are trimmed; interior gaps up to
  ``max_gap`` seconds are filled by a cubic spline through the samples around them and reported; longer gaps
  are errors.
- **Treadmill.** ``treadmill_speed`` (m/s) adds the belt's motion, ``x += v t``, so the hip moves forward.

One module on purpose (about 590 lines): these steps run in this order on the same arrays, and each one's error
message names what the one before it decided (the labels, the axes, the unit).
"""

from __future__ import annotations

import dataclasses
import re
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from prosim.analysis.fit.pelvis import (
    CITATIONS,
    DAVIS_MARKER_RADIUS,
    PELVIS_LABELS,
    PLAUSIBLE_PELVIS_WIDTH,
    SHORT_NAMES,
    HipCentreMethod,
    HipCentres,
    davis_hip_centres,
    harrington_hip_centres,
)
from prosim.analysis.fit.readers import SIDES, UNIT_SCALE, FileEvent, Recording, bad_file
from prosim.errors import DesignError

__all__ = ["DEFAULT_LABELS", "LANDMARKS", "Trial", "hip_centres_from_pelvis", "parse_marker_map", "sagittal_trial"]

LANDMARKS = ("hip", "knee", "ankle", "heel", "toe")
"""The landmarks of each leg the fit needs. The model's foot is a point at the ankle."""

DEFAULT_LABELS: Mapping[str, tuple[str, ...]] = {
    "hip": ("{side}FEP", "{side}HJC", "{side}HIP", "{side}GTR", "{side}TROC", "HIP{side}", "HJC{side}"),
    "knee": (
        "{side}FEO",
        "{side}KJC",
        "{side}KNEE",
        "{side}KNE",
        "{side}KNEELAT",
        "{side}LEP",
        "KNEE{side}",
        "KJC{side}",
    ),
    "ankle": (
        "{side}TIO",
        "{side}AJC",
        "{side}ANKLE",
        "{side}ANK",
        "{side}ANKLELAT",
        "{side}LMAL",
        "{side}MAL",
        "ANKLE{side}",
        "AJC{side}",
    ),
    "heel": ("{side}HEE", "{side}HEEL", "{side}CAL", "HEEL{side}"),
    "toe": ("{side}TOE", "{side}TOETIP", "{side}MT2", "{side}FM2", "TOE{side}"),
}
"""Labels recognised without help, per landmark, in order of preference (joint centres first)."""

MAX_GAP = 0.1
"""Longest gap (s) filled by interpolation unless told otherwise."""

PLAUSIBLE_THIGH = (0.2, 0.7)
"""Range (m) of a plausible thigh (hip-to-knee) length, used to check the units."""

MIN_SPEED = 0.1
"""Slowest mean forward speed of the hip (m/s) taken for walking; below it the data are treadmill data without
the belt's speed, or the forward axis is wrong."""

MAX_LISTED = 200
"""Most labels an error message lists; beyond, it gives the count of the rest."""

_AXIS = re.compile(r"^([+-]?)([A-Za-z])$")


def listing(names: list[str], limit: int = MAX_LISTED) -> str:
    """``"a, b, c"``: every name up to ``limit``, then ``"(and N more)"``."""
    shown = ", ".join(names[:limit])
    return shown + (f" (and {len(names) - limit} more)" if len(names) > limit else "")


@dataclass(frozen=True, eq=False)
class Trial:
    """Sagittal landmark trajectories in metres, x forward and y up.

    Attributes
    ----------
    path, format
        The source file and its format.
    time
        (n,) sample times (s).
    landmarks
        ``(side, landmark)`` -> (n, 2) positions (m): x forward, y up; no gaps.
    labels
        ``(side, landmark)`` -> the file label it came from.
    events, mass, height
        What the file records (events on this trial's time base; kg; m).
    axes
        ``(forward, vertical)`` as used, e.g. ``("+x", "+y")``.
    units
        The length unit the coordinates were read in.
    notes
        What was detected, trimmed or filled, in words.
    event_problem
        Why the file's events cannot be used, or None (:attr:`Recording.event_problem`).
    """

    path: Path
    format: str
    time: np.ndarray
    landmarks: Mapping[tuple[str, str], np.ndarray]
    labels: Mapping[tuple[str, str], str]
    events: tuple[FileEvent, ...]
    mass: float | None
    height: float | None
    axes: tuple[str, str]
    units: str
    notes: tuple[str, ...]
    event_problem: str | None = None

    @property
    def rate(self) -> float:
        """Sampling rate (Hz)."""
        return (self.time.size - 1) / float(self.time[-1] - self.time[0])

    def point(self, side: str, landmark: str) -> np.ndarray:
        """(n, 2) trajectory of one landmark."""
        return self.landmarks[(side, landmark)]

    def pelvis(self) -> np.ndarray:
        """(n, 2) the midpoint of the two hip landmarks, the pelvis of the gait events (Zeni et al. 2008)."""
        return 0.5 * (self.point("L", "hip") + self.point("R", "hip"))

    def replace_landmarks(self, landmarks: Mapping[tuple[str, str], np.ndarray], note: str) -> Trial:
        """A copy with new landmark trajectories (same time base) and one more note."""
        return Trial(
            self.path,
            self.format,
            self.time,
            dict(landmarks),
            self.labels,
            self.events,
            self.mass,
            self.height,
            self.axes,
            self.units,
            (*self.notes, note),
            self.event_problem,
        )


def _normal(label: str) -> str:
    """A label reduced for matching: the part after a ``Subject:`` prefix, upper case, letters and digits."""
    return re.sub(r"[^A-Z0-9]", "", label.rsplit(":", 1)[-1].upper())


def parse_marker_map(text: str | None) -> dict[str, str]:
    """``"hip={side}FEP,knee={side}FEO"`` -> ``{"hip": "{side}FEP", "knee": "{side}FEO"}``, checked.

    Raises
    ------
    DesignError
        For an entry that is not ``landmark=label``, names an unknown landmark, or has no ``{side}`` (one marker
        for both legs).
    """
    if not text:
        return {}
    out: dict[str, str] = {}
    for entry in text.split(","):
        name, sep, label = (part.strip() for part in entry.partition("="))
        if not sep or not label or name not in LANDMARKS:
            message = (
                f"--markers: {entry.strip()!r} is not landmark=label with a landmark among "
                f"{', '.join(LANDMARKS)}; e.g. --markers hip={{side}}FEP,knee={{side}}FEO"
            )
            raise DesignError(message, [("markers", message)])
        if "{side}" not in label:  # one marker for both legs: every step of the other leg would be wrong
            message = (
                f"--markers: {name}={label} has no {{side}}, so it would name the same marker for the left and the "
                f"right leg; write the side as {{side}} (L or R in the label), e.g. {name}={{side}}"
                f"{label[1:] if label[:1] in 'LR' else label}"
            )
            raise DesignError(message, [("markers", message)])
        out[name] = label
    return out


def _by_normal(recording: Recording) -> dict[str, str]:
    """The file's labels by their reduced form (:func:`_normal`); the first of equal ones wins."""
    by_normal: dict[str, str] = {}
    for label in recording.points:
        by_normal.setdefault(_normal(label), label)
    return by_normal


def _lookup(by_normal: Mapping[str, str], templates: tuple[str, ...], side: str) -> str | None:
    """The file's label for the first template that names one (``{side}`` replaced), or None."""
    names = [t.replace("{side}", side) for t in templates]
    return next((by_normal[_normal(n)] for n in names if _normal(n) in by_normal), None)


def _find_labels(recording: Recording, markers: Mapping[str, str]) -> dict[tuple[str, str], str]:
    by_normal = _by_normal(recording)
    found, missing = {}, []
    for landmark in LANDMARKS:
        templates = (markers[landmark],) if landmark in markers else DEFAULT_LABELS[landmark]
        for side in SIDES:
            names = [t.replace("{side}", side) for t in templates]
            match = _lookup(by_normal, templates, side)
            if match is None:
                missing.append((side, landmark, names))
            else:
                found[(side, landmark)] = match
    if missing:
        lines = [f"{'left' if s == 'L' else 'right'} {lm} (tried {', '.join(names)})" for s, lm, names in missing]
        available = listing(list(recording.points)) or "none"
        pelvis = ""
        if any(lm == "hip" for _, lm, _ in missing) and "hip" not in markers:
            pelvis = (
                "; for hip joint centres from the pelvis (Harrington et al. 2007) the file needs both ASIS and both "
                f"PSIS (or the sacrum): {', '.join(t for ts in PELVIS_LABELS.values() for t in ts)}"
            )
        raise bad_file(
            recording.path,
            "missing landmark(s): " + "; ".join(lines) + f". Labels in the file: {available}",
            "map each landmark to a label with --markers, e.g. "
            "--markers hip={side}FEP,knee={side}FEO,ankle={side}TIO,heel={side}HEE,toe={side}TOE" + pelvis,
        )
    return found


def _pelvis_scale(recording: Recording, width: float, units: str | None) -> float:
    """Metres per file unit for the pelvis regression: the unit given or declared, else the one that makes the
    ASIS markers a plausible width apart (the units are checked again against the thigh afterwards)."""
    unit = (units or recording.units or "").strip().lower()
    if unit in UNIT_SCALE:
        return UNIT_SCALE[unit]
    for scale in UNIT_SCALE.values():
        if PLAUSIBLE_PELVIS_WIDTH[0] <= width * scale <= PLAUSIBLE_PELVIS_WIDTH[1]:
            return scale
    raise bad_file(
        recording.path,
        f"the file declares no unit and its ASIS markers are {width:.4g} units apart, a pelvis width in none of "
        f"{', '.join(UNIT_SCALE)} ({PLAUSIBLE_PELVIS_WIDTH[0]}-{PLAUSIBLE_PELVIS_WIDTH[1]} m)",
        "check the pelvis markers, or give --units",
    )


def _check_pelvis_up(recording: Recording, by_normal, markers, centres: HipCentres, scale: float, used: str) -> None:
    """The pelvis frame's superior axis must point from the knees towards the hips: pointing down, it means the
    left and right pelvis markers are swapped (or the lab's axes are left-handed), and the hips would be
    predicted above the pelvis."""
    templates = (markers["knee"],) if "knee" in markers else DEFAULT_LABELS["knee"]
    knees = [_lookup(by_normal, templates, side) for side in SIDES]
    if None in knees:
        return  # the missing-landmark error follows
    knee_mid = 0.5 * (recording.points[typing.cast(str, knees[0])] + recording.points[typing.cast(str, knees[1])])
    hip_mid = 0.5 * (centres.left + centres.right)
    if _nanmean(np.sum(centres.superior * (hip_mid - knee_mid * scale), axis=-1)) < 0:
        raise bad_file(
            recording.path,
            f"the pelvis markers {used} put the pelvis upside down (its superior axis points to the knees)",
            "check that the left and right pelvis markers are not swapped (the lab's axes must be right-handed)",
        )


def hip_centres_from_pelvis(
    recording: Recording,
    markers: Mapping[str, str],
    method: HipCentreMethod = "harrington",
    units: str | None = None,
    notes: list[str] | None = None,
) -> tuple[Recording, dict[str, str]]:
    """The recording with predicted hip joint centres added, and the marker map that names them as the hip.

    Only for a 3-D recording with no hip or trochanter landmark (:data:`DEFAULT_LABELS` ``hip``, on either
    side) and no ``hip`` in ``markers``, whose pelvis markers (:data:`~prosim.analysis.fit.pelvis.PELVIS_LABELS`:
    both ASIS, both PSIS or the sacrum) are all there; otherwise the recording and ``markers`` unchanged. The
    centres are predicted in 3-D, in the file's axes (:mod:`prosim.analysis.fit.pelvis`), labelled e.g.
    ``LHJC (Harrington 2007)``; a note says so.
    """
    markers = dict(markers)
    if "hip" in markers or len(recording.axes) != 3:
        return recording, markers
    by_normal = _by_normal(recording)
    if any(_lookup(by_normal, DEFAULT_LABELS["hip"], side) for side in SIDES):
        return recording, markers
    asis = {side: _lookup(by_normal, PELVIS_LABELS["asis"], side) for side in SIDES}
    psis = {side: _lookup(by_normal, PELVIS_LABELS["psis"], side) for side in SIDES}
    sacrum = _lookup(by_normal, PELVIS_LABELS["sacrum"], "")
    if asis["L"] is None or asis["R"] is None or (None in psis.values() and sacrum is None):
        return recording, markers
    pts = recording.points
    left_asis, right_asis = pts[asis["L"]], pts[asis["R"]]
    if psis["L"] is not None and psis["R"] is not None:
        posterior, back = 0.5 * (pts[psis["L"]] + pts[psis["R"]]), f"{psis['L']}, {psis['R']}"
    else:
        posterior, back = pts[typing.cast(str, sacrum)], f"{sacrum}"
    width = np.linalg.norm(right_asis - left_asis, axis=-1)
    if not np.any(np.isfinite(width)):
        raise bad_file(
            recording.path,
            f"the pelvis markers {asis['L']} and {asis['R']} are never both present",
            "fill the pelvis markers' gaps, or give hip labels with --markers",
        )
    scale = _pelvis_scale(recording, float(np.nanmedian(width)), units)
    used = f"{asis['L']}, {asis['R']}, {back}"
    if method == "davis":
        legs = {}
        for side in SIDES:
            knee_label = _lookup(by_normal, (markers["knee"],) if "knee" in markers else DEFAULT_LABELS["knee"], side)
            ankle_label = _lookup(
                by_normal, (markers["ankle"],) if "ankle" in markers else DEFAULT_LABELS["ankle"], side
            )
            if knee_label is None or ankle_label is None:
                return recording, markers  # the missing-landmark error follows
            knee, ankle = pts[knee_label] * scale, pts[ankle_label] * scale
            thigh = np.linalg.norm(knee - pts[typing.cast(str, asis[side])] * scale, axis=-1)
            legs[side] = float(np.nanmedian(thigh + np.linalg.norm(ankle - knee, axis=-1)))
        centres = davis_hip_centres(left_asis * scale, right_asis * scale, posterior * scale, legs)
        how = (
            f"leg length {legs['L'] * 1e3:.1f} mm left, {legs['R'] * 1e3:.1f} mm right (ASIS to knee to ankle), "
            f"pelvis width {centres.dimensions['width'] * 1e3:.1f} mm, marker radius {DAVIS_MARKER_RADIUS * 1e3:g} mm"
        )
    else:
        centres = harrington_hip_centres(left_asis * scale, right_asis * scale, posterior * scale)
        how = (
            f"pelvis width {centres.dimensions['width'] * 1e3:.1f} mm, depth {centres.dimensions['depth'] * 1e3:.1f} mm"
        )
    _check_pelvis_up(recording, by_normal, markers, centres, scale, used)
    template = f"{{side}}HJC ({SHORT_NAMES[method]})"
    points = dict(pts)
    points[template.replace("{side}", "L")] = centres.left / scale
    points[template.replace("{side}", "R")] = centres.right / scale
    if notes is not None:
        notes.append(
            f"hip joint centres: the file has no hip or trochanter landmark; predicted in 3-D from the pelvis "
            f"markers {used} by {CITATIONS[method]} ({how})"
        )
    markers["hip"] = template
    return dataclasses.replace(recording, points=points), markers


def _parse_axis(text: str, axes: tuple[str, ...], what: str) -> tuple[int, float, str]:
    match = _AXIS.match(text.strip())
    if not match or match.group(2).lower() not in axes:
        message = (
            f"--{what} {text!r}: not one of the file's axes {', '.join(axes)} (optionally signed, e.g. -{axes[0]})"
        )
        raise DesignError(message, [(what, message)])
    sign = -1.0 if match.group(1) == "-" else 1.0
    name = match.group(2).lower()
    return axes.index(name), sign, f"{'-' if sign < 0 else '+'}{name}"


def _nanmean(a: np.ndarray) -> float:
    return float(np.nanmean(a)) if np.any(np.isfinite(a)) else 0.0


def _choose_axes(recording: Recording, labels, forward: str | None, vertical: str | None, notes: list[str]):
    axes = recording.axes
    pts = {key: recording.points[label] for key, label in labels.items()}
    if vertical is None and recording.layout_axes is not None:
        vertical = recording.layout_axes[1]
    if forward is None and recording.layout_axes is not None and vertical == recording.layout_axes[1]:
        forward = recording.layout_axes[0]
    detected = []
    if vertical is None:
        lift = [
            np.mean([_nanmean(pts[(s, "hip")][:, k] - pts[(s, "ankle")][:, k]) for s in SIDES])
            for k in range(len(axes))
        ]
        k = int(np.argmax(np.abs(lift)))
        vertical = ("-" if lift[k] < 0 else "") + axes[k]
        detected.append("vertical")
    kv, sv, vname = _parse_axis(vertical, axes, "vertical")
    if forward is None:
        ahead = [
            float(np.mean([_nanmean(pts[(s, "toe")][:, k] - pts[(s, "heel")][:, k]) for s in SIDES]))
            if k != kv
            else 0.0
            for k in range(len(axes))
        ]
        order = np.argsort(np.abs(ahead))[::-1]
        k = int(order[0])
        second = abs(ahead[int(order[1])]) if len(axes) > 2 else 0.0
        if abs(ahead[k]) <= 2.0 * second:
            raise bad_file(
                recording.path,
                "cannot tell the walking direction from the feet (toe ahead of heel "
                f"by {ahead[k]:.3g} along {axes[k]} but {second:.3g} along another axis)",
                "give it with --forward, e.g. --forward x or --forward -x",
            )
        forward = ("-" if ahead[k] < 0 else "") + axes[k]
        detected.append("forward")
    kf, sf, fname = _parse_axis(forward, axes, "forward")
    if kf == kv:
        message = f"--forward {forward} and --vertical {vertical} name the same axis"
        raise DesignError(message, [("forward", message)])
    how = f" ({' and '.join(detected)} detected from the markers)" if detected else ""
    notes.append(f"axes: forward = {fname}, vertical = {vname}{how}")
    return (kf, sf, fname), (kv, sv, vname)


def _check_units(recording: Recording, pts, declared: str | None, given: str | None, notes: list[str]) -> str:
    raw = [np.nanmedian(np.hypot(*(pts[(s, "hip")] - pts[(s, "knee")]).T)) for s in SIDES]
    thigh = float(np.nanmean(raw))
    if given is not None:
        given = given.strip().lower()
        if given not in UNIT_SCALE:
            message = f"--units {given!r}: choose one of {', '.join(UNIT_SCALE)}"
            raise DesignError(message, [("units", message)])
    unit = given or declared
    plausible = [u for u, scale in UNIT_SCALE.items() if PLAUSIBLE_THIGH[0] <= thigh * scale <= PLAUSIBLE_THIGH[1]]
    if unit is None:
        if not plausible:
            raise bad_file(
                recording.path,
                f"the file declares no unit and a thigh of {thigh:.4g} units fits none of m, cm, mm",
                "check the data, or give --units",
            )
        unit = plausible[0]
        notes.append(f"units: the file declares none; {unit} from the thigh length ({thigh:.4g} {unit})")
        return unit
    if unit not in UNIT_SCALE:
        raise bad_file(
            recording.path, f"unknown length unit {unit!r} in the file", f"give --units, one of {', '.join(UNIT_SCALE)}"
        )
    if unit not in plausible:
        source = "given with --units" if given else "declared by the file"
        length = f"the thigh (hip to knee, in the sagittal plane) is {thigh * UNIT_SCALE[unit]:.4g} m"
        range_m = f"{PLAUSIBLE_THIGH[0]}-{PLAUSIBLE_THIGH[1]} m"
        others = "the axes (--forward, --vertical: the plane must hold the walking direction and up) and the hip and "
        others += "knee markers (--markers hip=...,knee=...)"
        if plausible:
            fix = f"the numbers look like {plausible[0]}: pass --units {plausible[0]}"
            fix += "" if given else " (or convert the file to the unit it says)"
            raise bad_file(recording.path, f"wrong unit: with {unit} ({source}) {length}, outside {range_m}",
                           f"{fix}; if the unit is right, check {others}")  # fmt: skip
        raise bad_file(
            recording.path,
            f"implausible thigh: with {unit} ({source}) {length}, outside {range_m}, and no unit brings it inside",
            f"check {others}" + ("" if given else ", and the file's unit"),
        )
    return unit


def _runs(missing: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) index ranges of the True runs of a boolean array."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], missing.astype(np.int8), [0]))))
    return list(zip(edges[::2], edges[1::2], strict=True))


def _fill_gaps(path: Path, time: np.ndarray, pts, labels, max_gap: float, notes: list[str]):
    """Trim leading/trailing frames with gaps, fill interior gaps <= max_gap (cubic spline), else fail."""
    missing = {key: ~np.all(np.isfinite(p), axis=1) for key, p in pts.items()}
    for key, m in missing.items():
        if m.all():
            raise bad_file(
                path,
                f"missing marker: {labels[key]} ({key[0]} {key[1]}) has no valid sample",
                "give a label with data via --markers, or fix the file",
            )
    # The interior: from the first frame at which every landmark has started to exist to the last one.
    starts = [int(np.argmax(~m)) for m in missing.values()]
    stops = [int(m.size - 1 - np.argmax(~m[::-1])) for m in missing.values()]
    first, last = max(starts), min(stops)
    if last - first < 10:
        raise bad_file(
            path,
            "fewer than 10 frames in which all landmarks are present",
            "check the landmark labels (--markers) and the gaps",
        )
    if first > 0 or last < time.size - 1:
        notes.append(f"trimmed to {time[first]:.3f}-{time[last]:.3f} s, where every landmark has data")
    rate = (time.size - 1) / (time[-1] - time[0])
    long_gaps: list[str] = []
    filled: list[str] = []
    out = {}
    for key, p in pts.items():
        p = p[first : last + 1].copy()
        t = time[first : last + 1]
        m = missing[key][first : last + 1]
        for start, stop in _runs(m):
            duration = (stop - start) / rate
            what = f"{labels[key]} {t[start]:.3f}-{t[stop - 1]:.3f} s ({stop - start} frames, {duration:.3f} s)"
            (long_gaps if duration > max_gap + 1e-9 else filled).append(what)
        if m.any():
            good = ~m
            for k in range(p.shape[1]):
                p[m, k] = CubicSpline(t[good], p[good, k])(t[m])
        out[key] = p
    if long_gaps:
        raise bad_file(
            path,
            f"NaN gap(s) longer than the longest gap filled (--max-gap {max_gap:g} s): " + "; ".join(long_gaps),
            "fill them in the motion-capture software, cut the trial, or raise --max-gap",
        )
    if filled:
        notes.append("gaps filled by cubic-spline interpolation: " + "; ".join(filled))
    return time[first : last + 1], out


def sagittal_trial(
    recording: Recording,
    *,
    markers: Mapping[str, str] | None = None,
    forward: str | None = None,
    vertical: str | None = None,
    units: str | None = None,
    treadmill_speed: float = 0.0,
    max_gap: float = MAX_GAP,
    hip_centre: HipCentreMethod = "harrington",
) -> Trial:
    """The recording's landmarks in the sagittal plane, in metres, x forward and y up (module docstring).

    Raises
    ------
    DesignError
        For a missing landmark, an axis or unit that does not fit the data, or a gap longer than ``max_gap``.
    """
    notes: list[str] = list(recording.notes)
    recording, markers = hip_centres_from_pelvis(recording, markers or {}, hip_centre, units, notes)
    labels = _find_labels(recording, markers)
    (kf, sf, fname), (kv, sv, vname) = _choose_axes(recording, labels, forward, vertical, notes)
    raw = {key: recording.points[label] for key, label in labels.items()}
    sagittal = {key: np.column_stack((sf * p[:, kf], sv * p[:, kv])) for key, p in raw.items()}
    unit = _check_units(recording, sagittal, recording.units, units, notes)
    scale = UNIT_SCALE[unit]
    sagittal = {key: p * scale for key, p in sagittal.items()}
    time, sagittal = _fill_gaps(recording.path, recording.time, sagittal, labels, max_gap, notes)
    if treadmill_speed:
        for key in sagittal:
            sagittal[key][:, 0] += treadmill_speed * (time - time[0])
        notes.append(f"treadmill: the belt's {treadmill_speed:g} m/s added to the forward positions")
    hip = 0.5 * (sagittal[("L", "hip")] + sagittal[("R", "hip")])
    speed = (hip[-1, 0] - hip[0, 0]) / (time[-1] - time[0])
    if speed < MIN_SPEED:
        raise bad_file(
            recording.path,
            f"the hip does not move forward along {fname} (mean speed {speed:+.3f} m/s)",
            "for treadmill data give the belt speed with --treadmill-speed; otherwise give --forward "
            "with the walking direction",
        )
    if np.any(hip[:, 1] <= np.maximum(sagittal[("L", "ankle")][:, 1], sagittal[("R", "ankle")][:, 1])):
        raise bad_file(
            recording.path,
            f"the hip is not above the ankles along {vname}",
            "give --vertical with the upward axis (e.g. --vertical z)",
        )
    events = tuple(e for e in recording.events if time[0] <= e.time <= time[-1])
    return Trial(
        recording.path,
        recording.format,
        time,
        sagittal,
        labels,
        events,
        recording.mass,
        recording.height,
        (fname, vname),
        unit,
        tuple(notes),
        recording.event_problem,
    )
