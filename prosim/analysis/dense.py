"""A domain segment on a fine grid: the closed loop between the integrator's steps.

The feedback-linearizing torques and the accelerations change within an integrator step far faster than the
state does, so quantities that depend on them (joint work and power, ground reaction forces) are evaluated on
sub-steps: the state is interpolated by a cubic Hermite spline through the steps' states and rates
(fourth-order accurate), and the engine's closed loop is evaluated at the interpolated states. One segment at a
time, never across an impact, where the velocities jump.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from prosim.simulate.engines import ContactAlong
from prosim.simulate.results import DomainSegment, HybridTrajectory
from prosim.simulate.system import Domain, HybridSystem

SUBDIVISIONS = 8
"""Interpolated sub-steps per integrator step."""


@dataclass(frozen=True)
class DenseSegment:
    """One segment on a fine grid of M points (``SUBDIVISIONS`` per integrator step, and the segment's end).

    ``t`` (M,) s since the step's start; ``q`` (M, 4) rad and ``dq`` (M, 4) rad/s the interpolated state;
    ``u`` (M, 4) N m the closed loop's torques and ``ddq`` (M, 4) rad/s^2 its accelerations at those states;
    ``contact`` (M, N_CONTACT) the stance foot's ground force (N) and the swing foot's height (m) and vertical
    speed (m/s) there (columns ``FX``, ``FZ``, ``SWING_HEIGHT``, ``SWING_SPEED`` of prosim.model.ground).
    """

    t: np.ndarray
    u: np.ndarray
    dq: np.ndarray
    q: np.ndarray
    ddq: np.ndarray
    contact: np.ndarray


def dense_segment(domain: Domain, seg: DomainSegment, contact_along: ContactAlong) -> DenseSegment:
    """``seg`` of ``domain`` on the Hermite sub-steps, with an engine's ``contact_along`` evaluated there."""
    x, t = seg.x, seg.t
    keep = np.flatnonzero(np.diff(t) > 0.0)  # intervals of positive length
    _, ddq, _ = contact_along(domain, x, seg.step)
    f = np.concatenate((x[:, 4:], ddq), axis=1)  # dx/dt at the steps
    # The Hermite basis by hand, not scipy's CubicHermiteSpline: that one (power basis, Horner) gives other last
    # bits (metrics up to 7e-15 relative apart on H1, 6e-15 on P1), and the published metrics would change.
    s = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)[:-1]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    h = (t[keep + 1] - t[keep])[:, None, None]
    xs = (
        h00[None, :, None] * x[keep][:, None]
        + h10[None, :, None] * h * f[keep][:, None]
        + h01[None, :, None] * x[keep + 1][:, None]
        + h11[None, :, None] * h * f[keep + 1][:, None]
    )
    ts = t[keep][:, None] + s[None, :] * h[:, :, 0]
    xs = np.concatenate((xs.reshape(-1, 8), x[keep[-1] + 1][None]))
    ts = np.concatenate((ts.ravel(), [t[keep[-1] + 1]]))
    u, ddq_dense, contact = contact_along(domain, xs, seg.step)
    return DenseSegment(ts, u, xs[:, 4:], xs[:, :4], ddq_dense, contact)


def period_dense(system: HybridSystem, traj: HybridTrajectory, contact_along: ContactAlong) -> tuple[DenseSegment, ...]:
    """Every segment of ``traj`` on its fine grid (``dense_segment``), in order."""
    names = [d.name for d in system.domains]
    return tuple(dense_segment(system.domains[names.index(s.domain)], s, contact_along) for s in traj.segments)


__all__ = ["SUBDIVISIONS", "DenseSegment", "dense_segment", "period_dense"]
