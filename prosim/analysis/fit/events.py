"""Gait events: heel strikes (and toe-offs) from the file, or from the markers, checked before use.

Methods:

- ``zeni``: Zeni, Richards and Higginson (2008), "Two simple methods for determining gait events during
  treadmill and overground walking using kinematic data", Gait & Posture 27:710-714. Heel strike at each
  maximum of the heel's forward position relative to the pelvis, toe-off at each minimum of the toe's. The
  pelvis here is the midpoint of the two hip landmarks (Zeni used the sacrum).
- ``heel-height``: heel strike where the heel, coming down from a swing, comes within 5 mm of its height in
  the stance that follows (the heel marker glides in over its last centimetre, so this is about 20 ms before
  Zeni's event on the shipped trial).
- ``file``: the events the file records; an error if it has none, or none that can be used.
- ``auto`` (the default): the file's events if it has plausible ones, else ``zeni``, with a note saying why
  (no events, events whose labels, sides and times do not fit together, or implausible ones).

``zeni`` and ``heel-height`` never read the file's events (:func:`~prosim.analysis.fit.readers.read_recording`
with ``events=False``), so a file with broken events can still be fitted.

A step runs from one leg's heel strike to the next heel strike of the other leg. The heel strikes are checked:
they alternate between the legs, and every step lasts between :data:`STEP_RANGE` and within
:data:`STEP_SPREAD` of the median step.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.signal import find_peaks

from prosim.analysis.fit.readers import EVENT_FIX, SIDES, FileEvent, bad_file
from prosim.analysis.fit.trial import Trial
from prosim.errors import DesignError

__all__ = [
    "EVENT_METHODS",
    "EventMethod",
    "Events",
    "check_heel_strikes",
    "gait_events",
    "heel_height_events",
    "zeni_events",
]

EventMethod = Literal["auto", "file", "zeni", "heel-height"]
"""Where the heel strikes come from (module docstring): the ``--events`` choices."""

EVENT_METHODS: tuple[str, ...] = typing.get_args(EventMethod)
"""The methods of :data:`EventMethod`, in order."""

STEP_RANGE = (0.25, 2.0)
"""Plausible step durations (s)."""

STEP_SPREAD = 0.35
"""Largest relative difference of a step's duration from the median step's."""

MIN_STRIDE = 0.5
"""Shortest time (s) between two heel strikes of the same leg."""

HEEL_MARGIN = 0.005
"""Height (m) above its stance level at which a descending heel counts as down (``heel-height``)."""


@dataclass(frozen=True)
class Events:
    """Gait events used by the fit: heel strikes and toe-offs sorted by time; ``method`` says where from."""

    heel_strikes: tuple[FileEvent, ...]
    toe_offs: tuple[FileEvent, ...]
    method: str
    notes: tuple[str, ...] = ()

    def steps(self) -> list[tuple[FileEvent, FileEvent]]:
        """(start, end) heel strikes of each step: consecutive heel strikes of alternating legs."""
        hs = self.heel_strikes
        return [(a, b) for a, b in zip(hs[:-1], hs[1:], strict=True) if a.side != b.side]


def _peaks(signal: np.ndarray, rate: float) -> np.ndarray:
    span = float(np.ptp(signal))
    peaks, _ = find_peaks(signal, distance=max(1, int(MIN_STRIDE * rate)), prominence=0.3 * span)
    return peaks


def zeni_events(trial: Trial) -> Events:
    """Heel strikes and toe-offs from the heel and toe relative to the pelvis (Zeni et al. 2008)."""
    pelvis = trial.pelvis()[:, 0]
    hs, to = [], []
    for side in SIDES:
        heel = trial.point(side, "heel")[:, 0] - pelvis
        toe = trial.point(side, "toe")[:, 0] - pelvis
        hs += [FileEvent(float(trial.time[i]), side, "heel_strike") for i in _peaks(heel, trial.rate)]
        to += [FileEvent(float(trial.time[i]), side, "toe_off") for i in _peaks(-toe, trial.rate)]
    return Events(tuple(sorted(hs, key=lambda e: e.time)), tuple(sorted(to, key=lambda e: e.time)), "zeni")


def heel_height_events(trial: Trial, margin: float = HEEL_MARGIN) -> Events:
    """Heel strikes where the heel, after each swing, comes within ``margin`` (m) of its height in the stance
    that follows (no toe-offs)."""
    hs = []
    window = int(0.6 * trial.rate)
    for side in SIDES:
        height = trial.point(side, "heel")[:, 1]
        for peak in _peaks(height, trial.rate):
            floor = float(np.min(height[peak : peak + window]))
            below = np.flatnonzero(height[peak : peak + window] <= floor + margin)
            if peak + window <= height.size and below.size:
                hs.append(FileEvent(float(trial.time[peak + below[0]]), side, "heel_strike"))
    return Events(tuple(sorted(hs, key=lambda e: e.time)), (), "heel-height")


def check_heel_strikes(heel_strikes: tuple[FileEvent, ...]) -> list[str]:
    """What is implausible about a sequence of heel strikes (empty when it is fine)."""
    problems = []
    hs = sorted(heel_strikes, key=lambda e: e.time)
    for a, b in zip(hs[:-1], hs[1:], strict=True):
        if a.side == b.side:
            problems.append(
                f"two {a.side} heel strikes in a row at {a.time:.3f} and {b.time:.3f} s "
                "(events must alternate between the legs)"
            )
    durations = [b.time - a.time for a, b in zip(hs[:-1], hs[1:], strict=True) if a.side != b.side]
    if durations:
        median = float(np.median(durations))
        for (a, _), d in zip(
            [(a, b) for a, b in zip(hs[:-1], hs[1:], strict=True) if a.side != b.side], durations, strict=True
        ):
            if not STEP_RANGE[0] <= d <= STEP_RANGE[1]:
                problems.append(
                    f"the step from {a.time:.3f} s lasts {d:.3f} s, outside {STEP_RANGE[0]}-{STEP_RANGE[1]} s"
                )
            elif abs(d - median) > STEP_SPREAD * median:
                problems.append(
                    f"the step from {a.time:.3f} s lasts {d:.3f} s, far from the median step ({median:.3f} s)"
                )
    return problems


def _describe(events: Events) -> str:
    hs = ", ".join(f"{e.side} {e.time:.3f}" for e in events.heel_strikes) or "none"
    return f"heel strikes (s): {hs}"


def gait_events(trial: Trial, method: str = "auto") -> Events:
    """The events the fit uses, by ``method`` (module docstring), checked.

    Raises
    ------
    DesignError
        For an unknown method, events that fail the checks, or fewer than one complete step.
    """
    if method not in EVENT_METHODS:
        message = f"--events {method!r}: choose one of {', '.join(EVENT_METHODS)}"
        raise DesignError(message, [("events", message)])
    notes = []
    file_hs = tuple(e for e in trial.events if e.kind == "heel_strike")
    file_to = tuple(e for e in trial.events if e.kind == "toe_off")
    chosen: Events | None = None
    if method in ("auto", "file"):
        if trial.event_problem is not None:
            if method == "file":
                raise bad_file(trial.path, trial.event_problem, EVENT_FIX)
            notes.append(f"{trial.event_problem}; events from the markers instead (Zeni et al. 2008)")
        elif file_hs:
            problems = check_heel_strikes(file_hs)
            if not problems and len(file_hs) >= 2:
                chosen = Events(file_hs, file_to, "file")
            elif method == "file":
                raise bad_file(
                    trial.path,
                    "the file's events are implausible: " + "; ".join(problems),
                    "use --events zeni (or heel-height) to take them from the markers",
                )
            else:
                notes.append(
                    "the file's events were not used ("
                    + "; ".join(problems or ["fewer than two"])
                    + "); events from the markers instead"
                )
        elif method == "file":
            raise bad_file(trial.path, "the file records no heel strikes", "use --events zeni or heel-height")
        else:
            notes.append("the file records no events; events from the markers (Zeni et al. 2008)")
    if chosen is None:
        chosen = heel_height_events(trial) if method == "heel-height" else zeni_events(trial)
        problems = check_heel_strikes(chosen.heel_strikes)
        if problems:
            raise bad_file(
                trial.path,
                f"the gait events found by {chosen.method} are implausible: "
                + "; ".join(problems)
                + f" ({_describe(chosen)})",
                "check the heel and toe markers, try --events heel-height, or cut the trial",
            )
    if not chosen.steps():
        raise bad_file(
            trial.path,
            f"no steps: a step runs from one leg's heel strike to the other's, and the "
            f"trial has {len(chosen.heel_strikes)} heel strike(s) ({_describe(chosen)})",
            "give a trial with at least two heel strikes of alternating legs (better: several steps)",
        )
    return Events(chosen.heel_strikes, chosen.toe_offs, chosen.method, tuple(notes))
