"""The one interface of the readers: a :class:`Recording`, the file's own trajectories, axes and units.

A reader turns one file into labelled point trajectories in the file's own axes and units, plus the gait events
and the anthropometrics the file records. Choosing the sagittal axes, converting to metres and finding the
landmarks happen afterwards, once for every format (:mod:`prosim.analysis.fit.trial`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np

from prosim.errors import DesignError

__all__ = ["EVENT_FIX", "FileEvent", "Reader", "Recording", "bad_file", "check_time"]

SIDES = ("L", "R")
"""The two sides, as prosim names them everywhere."""

EVENT_FIX = "fix the events in the motion-capture software, or detect them with --events zeni or heel-height"
"""What to do about a file's events that cannot be used."""

UNIT_SCALE = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}
"""Metres per file unit, for the units a reader may declare."""


@dataclass(frozen=True)
class FileEvent:
    """A gait event as the file records it: ``kind`` is ``heel_strike`` or ``toe_off``; ``time`` in s."""

    time: float
    side: str
    kind: str


@dataclass(frozen=True, eq=False)
class Recording:
    """Labelled trajectories as one file holds them.

    Attributes
    ----------
    path
        The file read.
    format
        ``csv`` (prosim's sagittal CSV), ``c3d`` or ``trc``.
    time
        (n,) sample times (s), increasing.
    points
        Label -> (n, len(axes)) coordinates in the file's axes and units; NaN where the file has no value.
    axes
        The names of the file's coordinate axes, e.g. ``("x", "y")`` or ``("x", "y", "z")``.
    units
        The length unit the file declares (``m``, ``cm``, ``mm``), or None when it declares none.
    events
        Gait events the file records (possibly none; they are checked before use).
    events_read
        Whether the reader was asked for the file's events (``--events zeni`` and ``heel-height`` do not).
    event_problem
        Why the file's events cannot be used (labels, contexts and times that do not fit together), in words;
        None when they can or when there are none. Not an error here: ``--events file`` makes it one,
        ``auto`` takes the events from the markers and says why.
    mass, height
        Body mass (kg) and height (m) if the file records them.
    layout_axes
        For formats whose layout fixes the meaning of the axes (prosim's CSV: x forward, y up), the
        ``(forward, vertical)`` axes; None when they must be detected or given.
    """

    path: Path
    format: str
    time: np.ndarray
    points: Mapping[str, np.ndarray]
    axes: tuple[str, ...]
    units: str | None
    events: tuple[FileEvent, ...] = ()
    mass: float | None = None
    height: float | None = None
    layout_axes: tuple[str, str] | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)
    events_read: bool = True
    event_problem: str | None = None

    @property
    def rate(self) -> float:
        """Sampling rate (Hz) from the first and last sample times."""
        return (self.time.size - 1) / float(self.time[-1] - self.time[0])


def bad_file(path: Path, problem: str, fix: str) -> DesignError:
    """A :class:`DesignError` for a data file: ``<path>: <problem>; <fix>``."""
    return DesignError(f"{path}: {problem}; {fix}", [("data", problem)])


def check_time(path: Path, time: np.ndarray) -> np.ndarray:
    """The sample times as floats, checked: at least 10 samples, finite, increasing and evenly spaced."""
    time = np.asarray(time, dtype=float)
    if time.size < 10:
        raise bad_file(path, f"only {time.size} samples", "a trial needs at least one full step of samples")
    if not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0):
        raise bad_file(
            path,
            "the time column is not finite and increasing",
            "give one time per sample, in seconds, in increasing order",
        )
    rate = (time.size - 1) / (time[-1] - time[0])
    uniform = time[0] + np.arange(time.size) / rate
    if np.max(np.abs(time - uniform)) > 0.25 / rate:
        raise bad_file(
            path,
            "the samples are not evenly spaced in time",
            "resample the trial to a constant rate (the low-pass filter needs one)",
        )
    return time


class Reader(Protocol):
    """A reader: ``reader(path, events=...)`` -> :class:`Recording`; ``events=False`` leaves the file's events
    unread (formats without events ignore it)."""

    def __call__(self, path: Path, *, events: bool = True) -> Recording: ...
