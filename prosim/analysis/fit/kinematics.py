"""The four behaviours of each step in the model's conventions (docs/model.md sections 3 and 7), and their average.

For a step from the heel strike of the stance leg S to the next heel strike of the other leg W, with
tau = t - t_start (s):

- ``hip_position``: the hip's forward position relative to the stance ankle, x_hip,S - x_ankle,S (m); section
  3's frame, in which the stance foot is at the origin (so its offset is about -0.3 m, docs/model.md section 7.2);
- ``swing_slope``: m_nsl = (x_hip,W - x_ankle,W) / (y_hip,W - y_ankle,W), positive when the swing foot is
  behind the hip (docs/model.md section 7.4);
- ``stance_knee``, ``swing_knee``: the knee angle of S and of W, thigh angle minus calf angle, each segment's
  angle from the vertical and positive when its upper end leans forward; negative when flexed (docs/model.md section 3).

The model's foot is a point at the ankle, so the ankle landmark is the foot. The model's two legs share one
hip; a person's do not (the hip landmarks differ by up to ~9 cm forward with pelvic rotation and drop). Each
behaviour is measured on the chain of the leg it describes, with that leg's own hip landmark: the hip position
and the stance knee on the stance leg (hip, knee, ankle of S), the slope and the swing knee on the swing leg.
That is how the model uses them (the hip position and the stance knee place the hip over the stance foot; the
slope and the swing knee place the swing foot from the hip). Measuring the hip position and the slope from the
midpoint of the two hips instead (``hip_point="midpoint"``) mixes the chains; on the Fukuchi trial it makes the
model's swing foot strike before the slope's most forward point and the walker's orbit is much less stable
(spectral radius 0.58 against 0.24) and infeasible (docs/fit.md).

The landmarks are low-pass filtered first (:func:`lowpass`: a second-order Butterworth run forward and backward,
so zero lag and a fourth-order roll-off; 6 Hz by default). Run twice, the filter's -3 dB point
falls to 0.802 of its design cutoff (Winter 2009, section 3.4.4.3: (2^(1/2) - 1)^(1/4) for two passes of a
second-order filter), so the filter is designed at cutoff / 0.802 and the combined -3 dB point is the cutoff
asked for; :func:`effective_cutoff` measures it from the digital filter's response. Each step's curves are
resampled on a common grid of the step's fraction s in [0, 1] and averaged; the average is a function of
tau = s T, T the mean step duration (the paper averages several steps and trials).
"""

from __future__ import annotations

import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq
from scipy.signal import butter, filtfilt, freqz

from prosim.analysis.fit.events import Events
from prosim.analysis.fit.readers import SIDES
from prosim.analysis.fit.trial import Trial
from prosim.errors import DesignError

__all__ = [
    "BEHAVIOURS",
    "CUTOFF_HZ",
    "HIP_POINTS",
    "HipPoint",
    "AveragedSteps",
    "DUAL_PASS_CORRECTION",
    "Step",
    "cmc",
    "effective_cutoff",
    "lowpass",
    "segment_lengths",
    "step_curves",
]

BEHAVIOURS = ("hip_position", "swing_slope", "stance_knee", "swing_knee")
"""The human functions, named as in the subject file."""

CUTOFF_HZ = 6.0
"""Default low-pass cutoff (Hz)."""

DUAL_PASS_CORRECTION = (np.sqrt(2.0) - 1.0) ** 0.25
"""-3 dB point of a second-order Butterworth run forward and backward, as a fraction of its design cutoff
(0.802; Winter 2009, section 3.4.4.3)."""

HipPoint = Literal["leg", "midpoint"]
"""Where the hip position and the slope are measured from: each leg's own hip landmark, or their midpoint."""

HIP_POINTS: tuple[str, ...] = typing.get_args(HipPoint)
"""The choices of :data:`HipPoint`, in order."""


def lowpass(trial: Trial, cutoff_hz: float | None = CUTOFF_HZ) -> Trial:
    """The trial with every landmark filtered by a zero-lag Butterworth (None or 0: unfiltered).

    Raises
    ------
    DesignError
        If the cutoff is not below the Nyquist frequency.
    """
    if not cutoff_hz:
        return trial.replace_landmarks(trial.landmarks, "not filtered")
    nyquist = 0.5 * trial.rate
    if not 0 < cutoff_hz < nyquist:
        message = f"--cutoff {cutoff_hz:g} Hz: must be between 0 and the Nyquist frequency {nyquist:g} Hz"
        raise DesignError(message, [("cutoff", message)])
    design = cutoff_hz / DUAL_PASS_CORRECTION
    if not design < nyquist:
        message = (
            f"--cutoff {cutoff_hz:g} Hz: the filter is designed at {design:.3g} Hz (the cutoff / "
            f"{DUAL_PASS_CORRECTION:.3f}, for the two passes), which must be below the Nyquist frequency "
            f"{nyquist:g} Hz; give a cutoff below {nyquist * DUAL_PASS_CORRECTION:.3g} Hz"
        )
        raise DesignError(message, [("cutoff", message)])
    b, a = butter(2, design / nyquist)
    filtered = {key: filtfilt(b, a, p, axis=0) for key, p in trial.landmarks.items()}
    real = effective_cutoff(design, trial.rate)
    return trial.replace_landmarks(
        filtered,
        f"low-pass: Butterworth, 2nd order forward and backward (zero lag), {cutoff_hz:g} Hz: designed at "
        f"{design:.3f} Hz (/ {DUAL_PASS_CORRECTION:.3f}, Winter's two-pass correction), -3 dB of the two passes "
        f"at {real:.3f} Hz",
    )


def effective_cutoff(design_hz: float, rate: float) -> float:
    """The -3 dB frequency (Hz) of a 2nd-order digital Butterworth designed at ``design_hz`` for samples at
    ``rate`` (Hz), run forward and backward (its gain squared), from the filter's frequency response."""
    b, a = butter(2, design_hz / (0.5 * rate))

    def excess(f: float) -> float:
        return float(np.abs(freqz(b, a, worN=[f], fs=rate)[1][0]) ** 2 - np.sqrt(0.5))

    return float(brentq(excess, 1e-6 * rate, 0.5 * rate * (1 - 1e-9)))


def cmc(curves: np.ndarray) -> float:
    """Coefficient of multiple correlation of G curves on a common grid of T points (Kadaba et al. 1989,
    "Repeatability of kinematic, kinetic, and electromyographic data in normal adult gait", J Orthop Res 7:849,
    the within-day form): 1 for identical curves, about 0 for unrelated ones.

    CMC = sqrt(1 - [sum (Y_gt - Ybar_t)^2 / (T (G - 1))] / [sum (Y_gt - Ybar)^2 / (T G - 1)]), Ybar_t the mean
    over the curves at t, Ybar the grand mean. When the spread between curves exceeds the total (the root's
    argument is negative) the CMC is not a real number; it is reported as 0. NaN for fewer than two curves
    or constant curves.

    Parameters
    ----------
    curves
        (G, T) the curves (any unit).
    """
    Y = np.asarray(curves, dtype=float)
    G, T = Y.shape
    total = np.sum((Y - Y.mean()) ** 2) / (T * G - 1)
    if G < 2 or total == 0:
        return float("nan")
    within = np.sum((Y - Y.mean(axis=0)) ** 2) / (T * (G - 1))
    return float(np.sqrt(max(0.0, 1.0 - within / total)))


def _angle(top: np.ndarray, bottom: np.ndarray) -> np.ndarray:
    """Absolute segment angle from the vertical, positive when the upper end leans forward (docs/model.md section 3)."""
    d = top - bottom
    return np.arctan2(d[:, 0], d[:, 1])


def knee_angle(trial: Trial, side: str) -> np.ndarray:
    """(n,) knee angle of one leg: thigh minus calf, negative when flexed (rad)."""
    thigh = _angle(trial.point(side, "hip"), trial.point(side, "knee"))
    calf = _angle(trial.point(side, "knee"), trial.point(side, "ankle"))
    return thigh - calf


def behaviour_signals(trial: Trial, stance: str, hip_point: str = "leg") -> dict[str, np.ndarray]:
    """(n,) signals of the four behaviours over the whole trial, with ``stance`` the stance leg.

    ``hip_point`` ``leg``: each behaviour on the chain of the leg it describes (module docstring); ``midpoint``:
    the hip position and the slope from the midpoint of the two hip landmarks (the knees still from each leg's
    own hip).
    """
    swing = SIDES[1 - SIDES.index(stance)]
    s_hip, s_ankle = trial.point(stance, "hip"), trial.point(stance, "ankle")
    w_hip, w_ankle = trial.point(swing, "hip"), trial.point(swing, "ankle")
    if hip_point == "midpoint":
        s_hip = w_hip = trial.pelvis()
    return {
        "hip_position": s_hip[:, 0] - s_ankle[:, 0],
        "swing_slope": (w_hip[:, 0] - w_ankle[:, 0]) / (w_hip[:, 1] - w_ankle[:, 1]),
        "stance_knee": knee_angle(trial, stance),
        "swing_knee": knee_angle(trial, swing),
    }


@dataclass(frozen=True, eq=False)
class Step:
    """One step: the stance leg, its start and end (s), and each behaviour on the common grid of s in [0, 1]."""

    stance: str
    start: float
    end: float
    curves: Mapping[str, np.ndarray]

    @property
    def duration(self) -> float:
        return self.end - self.start


@dataclass(frozen=True, eq=False)
class AveragedSteps:
    """The steps and their average: ``tau`` (n,) = s T on the common grid, ``mean`` behaviour -> (n,)."""

    steps: tuple[Step, ...]
    tau: np.ndarray
    mean: Mapping[str, np.ndarray]

    @property
    def duration(self) -> float:
        """The mean step duration T (s)."""
        return float(self.tau[-1])

    @property
    def cmc(self) -> dict[str, float]:
        """Per behaviour, the CMC between the steps (:func:`cmc`, Kadaba et al. 1989)."""
        return {name: cmc(np.array([s.curves[name] for s in self.steps])) for name in BEHAVIOURS}

    @property
    def spread(self) -> dict[str, float]:
        """Per behaviour, the rms over the grid of the steps' standard deviation about the average."""
        return {
            name: float(np.sqrt(np.mean(np.var([s.curves[name] for s in self.steps], axis=0)))) for name in BEHAVIOURS
        }


def step_curves(trial: Trial, events: Events, hip_point: str = "leg", stance: tuple[str, ...] = SIDES) -> AveragedSteps:
    """Every complete step standing on a leg of ``stance``, its behaviours resampled to the mean step duration,
    and their average.

    The grid has as many points as a mean step has samples, so the average is as dense as the data. Each step
    is interpolated by a cubic spline through its own samples only (heel strike to heel strike), so nothing
    leaks across a heel strike.
    """
    pairs = [(a, b) for a, b in events.steps() if trial.time[0] <= a.time and b.time <= trial.time[-1]]
    if not pairs:
        raise DesignError(f"{trial.path}: no complete step inside the data", [("data", "no complete step")])
    pairs = [(a, b) for a, b in pairs if a.side in stance]
    if not pairs:
        legs = " or ".join({"L": "left", "R": "right"}[s] for s in stance)
        message = (
            f"{trial.path}: no complete step standing on the {legs} leg; use --side both (or the other leg), "
            "or a trial with more steps"
        )
        raise DesignError(message, [("side", message)])
    duration = float(np.mean([b.time - a.time for a, b in pairs]))
    n = max(21, int(round(duration * trial.rate)) + 1)
    s = np.linspace(0.0, 1.0, n)
    signals = {side: behaviour_signals(trial, side, hip_point) for side in SIDES}
    tol = 1e-6 / trial.rate
    steps = []
    for a, b in pairs:
        inside = (trial.time >= a.time - tol) & (trial.time <= b.time + tol)
        if inside.sum() < 4:
            raise DesignError(
                f"{trial.path}: the step from {a.time:.3f} s has fewer than 4 samples", [("data", "step too short")]
            )
        t = a.time + s * (b.time - a.time)
        curves = {name: CubicSpline(trial.time[inside], signals[a.side][name][inside])(t) for name in BEHAVIOURS}
        steps.append(Step(a.side, a.time, b.time, curves))
    mean = {name: np.mean([st.curves[name] for st in steps], axis=0) for name in BEHAVIOURS}
    return AveragedSteps(tuple(steps), s * duration, mean)


def segment_lengths(trial: Trial) -> dict[str, dict[str, float]]:
    """Thigh (hip to knee) and shank (knee to ankle) lengths in the sagittal plane (m), per leg and averaged.

    Returns ``{"thigh": {"L": ..., "R": ..., "mean": ..., "std": ...}, "shank": {...}}``; ``std`` is over
    the frames and both legs (how much the marker distance varies: skin motion, out-of-plane motion).
    """
    out = {}
    for segment, (top, bottom) in {"thigh": ("hip", "knee"), "shank": ("knee", "ankle")}.items():
        per_side = {side: np.hypot(*(trial.point(side, top) - trial.point(side, bottom)).T) for side in SIDES}
        every = np.concatenate(list(per_side.values()))
        out[segment] = {
            **{side: float(np.mean(v)) for side, v in per_side.items()},
            "mean": float(np.mean([np.mean(v) for v in per_side.values()])),
            "std": float(np.std(every)),
        }
    return out
