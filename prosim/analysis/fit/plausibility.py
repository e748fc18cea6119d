"""Physiological checks of each leg before a subject is written: is this walking data read the right way?

A wrong marker map or a pelvis marker taken for the hip still gives smooth curves and a high COR, so the fit
alone cannot see it. Per leg (``L``, ``R``), on the filtered landmarks:

- **hyperextension at heel strike**: the knee angle (thigh minus calf, negative when flexed) at that leg's heel
  strikes, averaged, must not exceed :data:`RANGES` ``knee_at_heel_strike`` (+0.1 rad for a human knee; a
  prosthetic knee may hyperextend against its stop, so its limit is wider);
- **the knee flexes**: the most flexed knee angle over the trial must be below ``-min_flexion`` (5 deg): a
  walking knee flexes about 60 deg in swing;
- **segment lengths**: thigh (hip to knee) and shank (knee to ankle) within 0.8-1.3 of Winter's expectation for
  the body height (thigh 0.245 H, shank 0.246 H: Winter 2009, Fig. 4.1); without a height, their ratio within
  0.8/1.3-1.3/0.8 of Winter's ratio;
- **step length**: the forward distance from the trailing to the leading ankle at each heel strike of the
  leading leg, averaged, within 0.5-1.2 leg lengths (thigh + shank).

:func:`check_plausibility` returns one :class:`Problem` per failed check, each naming the likely wrong marker
and the fix; :mod:`prosim.analysis.fit.pipeline` makes them an error unless ``allow_implausible``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from prosim.analysis.fit.events import Events
from prosim.analysis.fit.kinematics import knee_angle
from prosim.analysis.fit.readers import SIDES
from prosim.analysis.fit.trial import Trial

__all__ = ["HEIGHT_FRACTIONS", "RANGES", "Problem", "check_plausibility"]

HEIGHT_FRACTIONS: Mapping[str, float] = {"thigh": 0.245, "shank": 0.246}
"""Segment length / body height (Winter 2009, Fig. 4.1: hip 0.530 H, knee 0.285 H, ankle 0.039 H)."""

RANGES: Mapping[str, Mapping[str, float | tuple[float, float]]] = {
    "human": {
        "knee_at_heel_strike": 0.1,
        "min_flexion": np.deg2rad(5.0),
        "length_ratio": (0.8, 1.3),
        "step_length": (0.5, 1.2),
    },
    "prosthetic": {
        "knee_at_heel_strike": 0.3,
        "min_flexion": np.deg2rad(5.0),
        "length_ratio": (0.8, 1.3),
        "step_length": (0.5, 1.2),
    },
}
"""Limits per kind of leg: knee angle at heel strike (rad, upper), least flexion (rad), segment length over its
expectation, step length over the leg length."""

_WORD = {"L": "left", "R": "right"}


@dataclass(frozen=True)
class Problem:
    """One failed check of one leg: which, what was measured, the likely cause and the fix."""

    side: str
    check: str
    message: str


def _lengths(trial: Trial, side: str) -> dict[str, float]:
    pairs = {"thigh": ("hip", "knee"), "shank": ("knee", "ankle")}
    return {
        seg: float(np.mean(np.hypot(*(trial.point(side, a) - trial.point(side, b)).T))) for seg, (a, b) in pairs.items()
    }


def check_plausibility(
    trial: Trial, events: Events, height: float | None, prosthetic_side: str | None = None
) -> list[Problem]:
    """Every failed physiological check, per leg (module docstring); empty when both legs are plausible.

    Parameters
    ----------
    trial
        The filtered trial (m, rad).
    events
        Its heel strikes.
    height
        Body height (m), or None (then the segment lengths are checked by their ratio).
    prosthetic_side
        ``"L"`` or ``"R"``: that leg is checked against :data:`RANGES` ``prosthetic``.
    """
    problems = []
    hs = [e for e in events.heel_strikes if trial.time[0] <= e.time <= trial.time[-1]]
    for side in SIDES:
        kind = "prosthetic" if side == prosthetic_side else "human"
        limits, leg = RANGES[kind], f"{_WORD[side]} leg" + (" (prosthetic)" if kind == "prosthetic" else "")
        knee = knee_angle(trial, side)
        own = [e.time for e in hs if e.side == side]
        at_hs = float(np.mean(np.interp(own, trial.time, knee))) if own else float("nan")
        hyper = float(limits["knee_at_heel_strike"])  # type: ignore[arg-type]
        if at_hs > hyper:
            problems.append(
                Problem(
                    side,
                    "hyperextension",
                    f"{leg}: the knee is hyperextended {np.rad2deg(at_hs):.0f} deg at heel strike (knee angle "
                    f"{at_hs:+.3f} rad, beyond +{hyper:g} rad): the hip landmark is likely not at the hip (a "
                    f"pelvis marker such as the ASIS?) or the knee landmark is off the knee; map them to the hip "
                    f"joint centre or trochanter and the lateral knee, e.g. --markers hip={{side}}GTR,knee={{side}}KNE",
                )
            )
        flexion = float(limits["min_flexion"])  # type: ignore[arg-type]
        if float(np.min(knee)) > -flexion:
            problems.append(
                Problem(
                    side,
                    "no_flexion",
                    f"{leg}: the knee never flexes more than {np.rad2deg(flexion):.0f} deg (most flexed "
                    f"{np.rad2deg(-np.min(knee)):.1f} deg; walking flexes it about 60 deg in swing): the knee "
                    f"landmark is likely another marker (thigh or shank wand, or the hip or ankle); map it, e.g. "
                    f"--markers knee={{side}}KNE",
                )
            )
        lengths = _lengths(trial, side)
        lo, hi = limits["length_ratio"]  # type: ignore[misc]
        if height is not None:
            for seg, ends in {"thigh": "hip or knee", "shank": "knee or ankle"}.items():
                ratio = lengths[seg] / (HEIGHT_FRACTIONS[seg] * height)
                if not lo <= ratio <= hi:
                    problems.append(
                        Problem(
                            side,
                            f"{seg}_length",
                            f"{leg}: the {seg} is {lengths[seg]:.3f} m, {ratio:.2f} times Winter's "
                            f"{HEIGHT_FRACTIONS[seg]:g} x height ({HEIGHT_FRACTIONS[seg] * height:.3f} m for "
                            f"{height:g} m; plausible {lo:g}-{hi:g}): the {ends} landmark is likely the wrong "
                            f"marker; check --markers (or --height)",
                        )
                    )
        else:
            expected = HEIGHT_FRACTIONS["thigh"] / HEIGHT_FRACTIONS["shank"]
            ratio = lengths["thigh"] / lengths["shank"] / expected
            if not lo / hi <= ratio <= hi / lo:
                problems.append(
                    Problem(
                        side,
                        "length_ratio",
                        f"{leg}: thigh {lengths['thigh']:.3f} m against shank {lengths['shank']:.3f} m, a ratio "
                        f"{ratio:.2f} times Winter's (plausible {lo / hi:.2f}-{hi / lo:.2f}): the hip, knee or "
                        "ankle landmark is likely the wrong marker; check --markers",
                    )
                )
        other = SIDES[1 - SIDES.index(side)]
        lead, trail = trial.point(side, "ankle")[:, 0], trial.point(other, "ankle")[:, 0]
        steps = [float(np.interp(t, trial.time, lead - trail)) for t in own]
        if steps:
            step = float(np.mean(steps)) / (lengths["thigh"] + lengths["shank"])
            lo, hi = limits["step_length"]  # type: ignore[misc]
            if not lo <= step <= hi:
                problems.append(
                    Problem(
                        side,
                        "step_length",
                        f"{leg}: steps onto it are {step:.2f} leg lengths long (ankle to ankle at its heel "
                        f"strikes; plausible {lo:g}-{hi:g}): the ankle landmarks or the forward axis (--forward) are "
                        "likely wrong; check --markers ankle=... and --forward",
                    )
                )
    return problems
