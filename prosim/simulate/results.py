"""Results of integrating the hybrid system, as frozen dataclasses (renderers read them; nothing here draws)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from prosim.control.law import S_HIP_X0
from prosim.simulate.limits import (
    FALL_REASONS,
    NO_STRIKE,
    SINGULAR,
    STATUS,
    STRIKE,
    FallReason,
    Status,
)
from prosim.simulate.system import DomainName

STRIKE_STATUS: Status = STATUS[STRIKE]
"""The status of a segment that ends in a strike (every other status is a fall reason)."""


@dataclass(frozen=True)
class Fall:
    """Why, where and when a step failed: a result, not an exception."""

    reason: FallReason
    domain: DomainName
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
    None after a fall); ``step`` (N_STEP,) what its post-impact state fixed for the step
    (prosim.control.law.step_start: the hip's forward position the phase variable starts from, the blending's
    span and errors); ``length`` the step
    length (m, forward position of the striking foot relative to the stance foot).
    """

    domain: DomainName
    t: np.ndarray
    x: np.ndarray
    status: Status
    fall: Fall | None
    x_minus: np.ndarray | None
    x_plus: np.ndarray | None
    step: np.ndarray
    length: float
    rhs_evaluations: int

    @property
    def hip_x0(self) -> float:
        """The hip's forward position at the step's start (m), where the phase variable tau is 0."""
        return float(self.step[S_HIP_X0])

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def struck(self) -> bool:
        return self.status == STRIKE_STATUS


def fall_detail(status: int, t_end: float, condition: float, max_step_time: float) -> str:
    """The detail an engine adds to a fall's reason (prosim.simulate.limits' outcome codes): the condition number
    of a singular decoupling matrix, the step's time limit, or that the walker fell already at the step's start."""
    if status == SINGULAR:
        return f"condition number {condition:.3g}"
    if status == NO_STRIKE:
        return f"no strike within {max_step_time:g} s"
    return "already at the step's start" if t_end == 0.0 else ""


def engine_segment(
    domain: DomainName,
    status: int,
    t: np.ndarray,
    x: np.ndarray,
    t_end: float,
    x_end: np.ndarray,
    x_plus: np.ndarray | None,
    step: np.ndarray,
    length: float,
    rhs_evaluations: int,
    detail: str = "",
) -> DomainSegment:
    """The ``DomainSegment`` of an engine's outcome code ``status``: a strike (with its pre- and post-impact
    states and its length) or a fall (with its reason, time, state and ``detail``)."""
    if status == STRIKE:
        return DomainSegment(domain, t, x, STRIKE_STATUS, None, x_end.copy(), x_plus, step, length, rhs_evaluations)
    reason = STATUS[status]
    assert reason != STRIKE_STATUS
    fall = Fall(reason, domain, float(t_end), x_end.copy(), detail)  # type: ignore[arg-type]  # a fall's status
    return DomainSegment(domain, t, x, reason, fall, None, None, step, float("nan"), rhs_evaluations)


@dataclass(frozen=True)
class HybridTrajectory:
    """Consecutive domain segments linked by impacts; ends at the last strike or at a fall."""

    segments: tuple[DomainSegment, ...]

    @property
    def fall(self) -> Fall | None:
        last = self.segments[-1] if self.segments else None
        return last.fall if last is not None else None
