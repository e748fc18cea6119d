"""What a designer sizes a prosthesis by: device requirements, effort and symmetry over one period.

Definitions, units and sign conventions: ``docs/metrics.md``. Every key ends in its unit (``_Nm``, ``_W``,
``_J``, ``_s``, ``_m``, ``_rad``, ``_pct``); dimensionless ratios have none.

Joint work and power need the torques between the integrator's steps (the feedback-linearizing torques change
within a step far faster than the state does), so each step is subdivided: the state is interpolated by a
cubic Hermite spline through the steps' states and rates (fourth-order accurate), the control law is
evaluated there, and the powers are integrated by the trapezoidal rule, segment by segment (never across an
impact, where the velocities jump).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from prosim.analysis.record import Actuator, Effort, GaitMetrics, PeakTorques, Symmetry
from prosim.control.law import ALPHA
from prosim.model._generated import kinetic_energy
from prosim.model.parameters import GRAVITY, swap_legs
from prosim.simulate.engines import ClosedLoop
from prosim.simulate.results import DomainSegment, HybridTrajectory
from prosim.simulate.system import Domain, HybridSystem

JOINTS = ("ankle", "stance_knee", "hip", "swing_knee")
SUBDIVISIONS = 8
"""Interpolated sub-steps per integrator step for the work integrals."""


@dataclass(frozen=True)
class _Dense:
    """One segment on a fine grid: time (M,) s, torques (M, 4) N m, joint rates (M, 4) rad/s, angles (M, 4)."""

    t: np.ndarray
    u: np.ndarray
    dq: np.ndarray
    q: np.ndarray


def _dense(domain: Domain, seg: DomainSegment, closed_loop_along: ClosedLoop) -> _Dense:
    x, t = seg.x, seg.t
    keep = np.flatnonzero(np.diff(t) > 0.0)  # intervals of positive length
    _, ddq = closed_loop_along(domain, x, seg.hip_x0)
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
    u, _ = closed_loop_along(domain, xs, seg.hip_x0)
    return _Dense(ts, u, xs[:, 4:], xs[:, :4])


def _actuator(torque: list[np.ndarray], rate: list[np.ndarray], t: list[np.ndarray], period: float) -> Actuator:
    """Requirements of one actuated joint over a period (pieces of (torque, rate, time) per segment; the
    joint's torque is zero outside them, e.g. a prosthetic ankle while the prosthesis swings)."""
    power = [u * w for u, w in zip(torque, rate, strict=True)]
    integral = lambda f: float(sum(np.trapezoid(f(p), tt) for p, tt in zip(power, t, strict=True)))  # noqa: E731
    u_all, w_all, p_all = np.concatenate(torque), np.concatenate(rate), np.concatenate(power)
    mean_square = sum(np.trapezoid(u * u, tt) for u, tt in zip(torque, t, strict=True)) / period
    positive, negative = integral(lambda p: np.maximum(p, 0.0)), integral(lambda p: np.minimum(p, 0.0))
    return Actuator(
        peak_torque_Nm=float(np.abs(u_all).max()),
        rms_torque_Nm=float(np.sqrt(mean_square)),
        peak_speed_rad_per_s=float(np.abs(w_all).max()),
        peak_positive_power_W=float(max(p_all.max(), 0.0)),
        peak_negative_power_W=float(min(p_all.min(), 0.0)),
        positive_work_J=positive,
        negative_work_J=negative,
        net_work_J=positive + negative,
        energy_without_regeneration_J=positive,
        energy_with_ideal_regeneration_J=max(positive + negative, 0.0),
    )


def _index(a: float, b: float) -> float:
    """The symmetry index (a - b) / mean(a, b), in percent."""
    return 100.0 * (a - b) / (0.5 * (a + b))


def impact_energy_loss(system: HybridSystem, traj: HybridTrajectory) -> float:
    """Kinetic energy the period's plastic impacts remove (J): before minus after each impact."""
    lost = 0.0
    for seg in traj.segments:
        p = next(d for d in system.domains if d.name == seg.domain).p
        x_m, x_p = seg.x_minus, seg.x_plus
        assert x_m is not None and x_p is not None  # a period's steps all end in a strike
        lost += kinetic_energy(x_m[:4], x_m[4:], p) - kinetic_energy(x_p[:4], x_p[4:], swap_legs(p))
    return float(lost)


def gait_metrics(
    system: HybridSystem, traj: HybridTrajectory, total_mass: float, closed_loop: ClosedLoop
) -> GaitMetrics:
    """The metrics of one period of a periodic orbit (``docs/metrics.md``)."""
    names = [d.name for d in system.domains]
    segments = [(system.domains[names.index(s.domain)], s) for s in traj.segments]
    dense = [(dom, seg, _dense(dom, seg, closed_loop)) for dom, seg in segments]
    period = sum(seg.duration for _, seg in segments)
    distance = sum(seg.length for _, seg in segments)
    weight_distance = total_mass * GRAVITY * distance

    # who owns each joint in each domain: the prosthesis or the human
    human_abs = prosthesis_abs = 0.0
    net = 0.0
    knee: dict[str, list[np.ndarray]] = {"torque": [], "rate": [], "t": []}
    ankle: dict[str, list[np.ndarray]] = {"torque": [], "rate": [], "t": []}
    for dom, _, d in dense:
        power = d.u * d.dq
        net += float(np.trapezoid(power.sum(axis=1), d.t))
        for j in range(4):
            owner = _owner(system, dom, j)
            a = float(np.trapezoid(np.abs(power[:, j]), d.t))
            if owner == "prosthesis":
                prosthesis_abs += a
            else:
                human_abs += a
            if owner == "prosthesis" and j in (1, 3):
                knee["torque"].append(d.u[:, j])
                knee["rate"].append(d.dq[:, j])
                knee["t"].append(d.t)
            if owner == "prosthesis" and j == 0:
                ankle["torque"].append(d.u[:, j])
                ankle["rate"].append(d.dq[:, j])
                ankle["t"].append(d.t)

    knee_needs = ankle_needs = None
    if system.kind == "prosthetic":
        knee_needs = _actuator(knee["torque"], knee["rate"], knee["t"], period)
        if any(dom.ctrl[ALPHA] != 0.0 for dom in system.domains):
            ankle_needs = _actuator(ankle["torque"], ankle["rate"], ankle["t"], period)
    peaks = [float(max(np.abs(d.u[:, i]).max() for _, _, d in dense)) for i in range(len(JOINTS))]
    return GaitMetrics(
        period_s=period,
        distance_m=distance,
        speed_m_per_s=distance / period,
        peak_torque_Nm=PeakTorques(**dict(zip(JOINTS, peaks, strict=True))),
        effort=Effort(
            net_joint_work_J=net,
            impact_energy_loss_J=impact_energy_loss(system, traj),
            human_absolute_work_J=human_abs,
            prosthesis_absolute_work_J=prosthesis_abs,
            total_absolute_work_J=human_abs + prosthesis_abs,
            human_cost_of_transport=human_abs / weight_distance,
            prosthesis_cost_of_transport=prosthesis_abs / weight_distance,
            total_cost_of_transport=(human_abs + prosthesis_abs) / weight_distance,
        ),
        prosthetic_knee=knee_needs,
        prosthetic_ankle=ankle_needs,
        symmetry=_symmetry(system, dense),
    )


def _owner(system: HybridSystem, dom: Domain, joint: int) -> str:
    """``prosthesis`` for a joint of the prosthetic leg in this domain (its ankle when standing on it, its
    knee always), else ``human`` (the hip torque acts between the thighs: it counts as human)."""
    if system.kind != "prosthetic" or joint == 2:
        return "human"
    on_prosthesis = dom.stance_leg == "prosthesis"
    if joint in (0, 1):
        return "prosthesis" if on_prosthesis else "human"
    return "human" if on_prosthesis else "prosthesis"


def _symmetry(system: HybridSystem, dense) -> Symmetry:
    """Per side (human, prosthesis): the step standing on it (duration, length), its knee's peak flexion in
    swing, and the symmetry indices (human - prosthesis) / mean in percent. Healthy walkers have one domain:
    both legs take the same step, so every index is zero."""
    by_stance = {}
    for dom, seg, d in dense:
        side = dom.stance_leg if system.kind == "prosthetic" else "human"
        swing_flexion = float(-d.q[:, 3].min())  # the swing knee, positive when flexed
        by_stance[side] = (seg.duration, seg.length, swing_flexion)
    a = by_stance["human"]
    b = by_stance.get("prosthesis", a)
    # the swing knee's flexion is measured while the other leg stands: the prosthetic knee swings in HU
    return Symmetry(
        sides=("human", "prosthesis") if system.kind == "prosthetic" else ("left", "right"),
        step_duration_s=(a[0], b[0]),
        step_length_m=(a[1], b[1]),
        peak_swing_knee_flexion_rad=(b[2], a[2]),
        step_duration_pct=_index(a[0], b[0]),
        step_length_pct=_index(a[1], b[1]),
        swing_knee_flexion_pct=_index(b[2], a[2]),
    )
