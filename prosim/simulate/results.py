"""Results of integrating the hybrid system, as frozen dataclasses (renderers read them; nothing here draws)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FALL_REASONS = {
    "hip_too_low": "the hip dropped below half the stance leg's length: the walker collapsed",
    "fell_back": (
        "the hip's forward speed became negative: the walker could not get over its stance foot and fell back"
    ),
    "no_strike": "the swing foot did not strike the ground in front within the step's time limit",
    "singular_control": "the controller's decoupling matrix became singular (condition number above 1e12)",
    "diverged": "the integration failed or a joint speed exceeded 100 rad/s: the closed loop ran away",
}
"""The fall reasons of docs/model.md section 5, with a sentence a designer can read."""

STRIKE = "strike"


@dataclass(frozen=True)
class Fall:
    """Why, where and when a step failed: a result, not an exception."""

    reason: str
    domain: str
    time: float
    state: np.ndarray
    detail: str = ""

    @property
    def explanation(self) -> str:
        text = FALL_REASONS[self.reason]
        return f"{text} ({self.detail})" if self.detail else text


@dataclass(frozen=True)
class DomainSegment:
    """One continuous phase: a step in one domain, from its post-impact state to its guard (or its fall).

    ``t`` (N,) s since the step's start and ``x`` (N, 8) the state at the integrator's accepted steps, the
    event included; ``x_minus`` is the pre-impact state, ``x_plus`` the post-impact, relabeled state (both
    None after a fall); ``p0`` the hip position the phase variable starts from (m); ``length`` the step
    length (m, forward position of the striking foot relative to the stance foot).
    """

    domain: str
    t: np.ndarray
    x: np.ndarray
    status: str
    fall: Fall | None
    x_minus: np.ndarray | None
    x_plus: np.ndarray | None
    p0: float
    length: float
    rhs_evaluations: int

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def struck(self) -> bool:
        return self.status == STRIKE


@dataclass(frozen=True)
class HybridTrajectory:
    """Consecutive domain segments linked by impacts; ends at the last strike or at a fall."""

    segments: tuple[DomainSegment, ...]

    @property
    def fall(self) -> Fall | None:
        last = self.segments[-1] if self.segments else None
        return last.fall if last is not None else None
