"""What a designer sizes a prosthesis by: device requirements, effort and symmetry over one period.

Definitions, units and sign conventions: ``docs/metrics.md``. Every key ends in its unit (``_Nm``, ``_W``,
``_J``, ``_s``, ``_m``, ``_rad``, ``_pct``, ``_kg``; per kilogram of the walker's mass ``_Nm_per_kg``,
``_W_per_kg``, ``_J_per_kg``); dimensionless ratios have none. Joints are the walker's physical ones
(prosim.analysis.joints), each collected from the coordinates that drive it step by step.

Joint work and power need the torques between the integrator's steps (the feedback-linearizing torques change
within a step far faster than the state does), so each step is subdivided (``prosim.analysis.dense``): the
state is interpolated by a cubic Hermite spline through the steps' states and rates (fourth-order accurate),
the control law is evaluated there, and the powers are integrated by the trapezoidal rule, segment by segment
(never across an impact, where the velocities jump).
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from typing import Any, TypeVar

import numpy as np

from prosim.analysis.dense import DenseSegment
from prosim.analysis.joints import joint_name, joint_owner, joints_of
from prosim.analysis.record import Effort, GaitMetrics, JointMetrics, Joints, Symmetry
from prosim.config.design import Joint
from prosim.control.law import ALPHA
from prosim.model.feet import total_kinetic_energy
from prosim.model.parameters import GRAVITY, swap_legs
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import Domain, HybridSystem

R = TypeVar("R")


def with_per_kg(cls: type[R], mass: float, **values: float) -> R:
    """The record ``cls`` from its values; each of its fields ``NAME_per_kg`` is ``values[NAME] / mass``."""
    per_kg = {
        f.name: values[f.name.removesuffix("_per_kg")] / mass
        for f in dataclasses.fields(cls)  # type: ignore[arg-type]
        if f.name.endswith("_per_kg")
    }
    return cls(**values, **per_kg)


@dataclasses.dataclass(frozen=True)
class _Piece:
    """One coordinate's time series in one step, for the joint it drives there: torque u (N m), rate dq
    (rad/s), time t (s since the step's start)."""

    u: np.ndarray
    dq: np.ndarray
    t: np.ndarray


def _peak(values: list[np.ndarray]) -> float:
    return float(max((np.abs(v).max(initial=0.0) for v in values), default=0.0))


def joint_metrics(pieces: list[_Piece], period: float, window: float, mass: float, overlap: int = 1) -> JointMetrics:
    """What one joint does over a period from its pieces (each coordinate that drives it in a step; zero torque
    outside them, e.g. a prosthetic ankle while the prosthesis swings). ``window`` (s after each impact) is left
    out of the ``*_outside`` peaks; ``overlap`` is how many of the pieces run at the same time (2 for a healthy
    walker's knees), so that the rms is one such joint's."""
    power = [pc.u * pc.dq for pc in pieces]
    outside = [pc.t >= window for pc in pieces]

    def integral(f) -> float:
        return float(sum(np.trapezoid(f(p), pc.t) for p, pc in zip(power, pieces, strict=True)))

    positive, negative = integral(lambda p: np.maximum(p, 0.0)), integral(lambda p: np.minimum(p, 0.0))
    mean_square = sum(np.trapezoid(pc.u * pc.u, pc.t) for pc in pieces) / (overlap * period)
    p_all = np.concatenate(power)
    p_out = np.concatenate([p[o] for p, o in zip(power, outside, strict=True)])
    return with_per_kg(
        JointMetrics,
        mass,
        peak_torque_Nm=_peak([pc.u for pc in pieces]),
        peak_torque_outside_Nm=_peak([pc.u[o] for pc, o in zip(pieces, outside, strict=True)]),
        rms_torque_Nm=float(np.sqrt(mean_square)),
        peak_speed_rad_per_s=_peak([pc.dq for pc in pieces]),
        peak_positive_power_W=float(max(p_all.max(initial=0.0), 0.0)),
        peak_negative_power_W=float(min(p_all.min(initial=0.0), 0.0)),
        peak_positive_power_outside_W=float(max(p_out.max(initial=0.0), 0.0)),
        peak_negative_power_outside_W=float(min(p_out.min(initial=0.0), 0.0)),
        positive_work_J=positive,
        negative_work_J=negative,
        net_work_J=positive + negative,
        absolute_work_J=positive - negative,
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
        lost += total_kinetic_energy(x_m[:4], x_m[4:], p) - total_kinetic_energy(x_p[:4], x_p[4:], swap_legs(p))
    return float(lost)


def joint_pieces(
    system: HybridSystem, fine: tuple[DenseSegment, ...], traj: HybridTrajectory
) -> dict[Joint, tuple[list[_Piece], int]]:
    """Each physical joint's pieces over the period (prosim.analysis.joints.joint_name), and per joint how many of
    them run at once (``{joint: (pieces, overlap)}``)."""
    names = [d.name for d in system.domains]
    pieces: dict[Joint, list[_Piece]] = defaultdict(list)
    overlap: dict[Joint, int] = defaultdict(int)
    for seg, d in zip(traj.segments, fine, strict=True):
        domain = system.domains[names.index(seg.domain)]
        here: dict[Joint, int] = defaultdict(int)
        for j in range(4):
            joint = joint_name(system, domain, j)
            pieces[joint].append(_Piece(d.u[:, j], d.dq[:, j], d.t))
            here[joint] += 1
        for joint, n in here.items():
            overlap[joint] = max(overlap[joint], n)
    return {joint: (pieces[joint], overlap[joint]) for joint in joints_of(system)}


def _powered_ankle(system: HybridSystem) -> bool:
    return any(dom.ctrl[ALPHA] != 0.0 for dom in system.domains)


def gait_metrics(
    system: HybridSystem,
    traj: HybridTrajectory,
    total_mass: float,
    fine: tuple[DenseSegment, ...],
    window: float,
) -> GaitMetrics:
    """The metrics of one period of a periodic orbit (``docs/metrics.md``), from its steps on their fine grids
    (``fine``, prosim.analysis.dense.period_dense); ``total_mass`` (kg) the walker's, ``window`` (s) the
    post-impact window the ``*_outside`` peaks leave out."""
    names = [d.name for d in system.domains]
    segments = [(system.domains[names.index(s.domain)], s) for s in traj.segments]
    period = sum(seg.duration for _, seg in segments)
    distance = sum(seg.length for _, seg in segments)
    weight_distance = total_mass * GRAVITY * distance

    measured = {
        joint: joint_metrics(pieces, period, window, total_mass, overlap)
        for joint, (pieces, overlap) in joint_pieces(system, fine, traj).items()
    }
    if "prosthetic_ankle" in measured and not _powered_ankle(system):
        del measured["prosthetic_ankle"]  # a passive ankle is no actuator: its torque is zero
    net = float(sum(np.trapezoid((d.u * d.dq).sum(axis=1), d.t) for d in fine))
    work = {
        (owner, kind): float(
            sum(getattr(jm, f"{kind}_work_J") for joint, jm in measured.items() if joint_owner(joint) == owner)
        )
        for owner in ("human", "prosthesis")
        for kind in ("positive", "negative", "absolute")
    }
    positive = work["human", "positive"] + work["prosthesis", "positive"]
    absolute = work["human", "absolute"] + work["prosthesis", "absolute"]
    effort = with_per_kg(
        Effort,
        total_mass,
        net_joint_work_J=net,
        impact_energy_loss_J=impact_energy_loss(system, traj),
        total_positive_work_J=positive,
        total_negative_work_J=work["human", "negative"] + work["prosthesis", "negative"],
        total_absolute_work_J=absolute,
        human_positive_work_J=work["human", "positive"],
        prosthesis_positive_work_J=work["prosthesis", "positive"],
        human_absolute_work_J=work["human", "absolute"],
        prosthesis_absolute_work_J=work["prosthesis", "absolute"],
        cost_of_transport=positive / weight_distance,
        human_cost_of_transport=work["human", "positive"] / weight_distance,
        prosthesis_cost_of_transport=work["prosthesis", "positive"] / weight_distance,
        absolute_work_cost_of_transport=absolute / weight_distance,
        human_absolute_work_cost_of_transport=work["human", "absolute"] / weight_distance,
        prosthesis_absolute_work_cost_of_transport=work["prosthesis", "absolute"] / weight_distance,
    )
    return GaitMetrics(
        period_s=period,
        distance_m=distance,
        speed_m_per_s=distance / period,
        body_mass_kg=total_mass,
        window_s=window,
        joints=Joints(**measured),
        effort=effort,
        symmetry=_symmetry(system, segments, fine),
    )


def _symmetry(system: HybridSystem, segments: list[tuple[Domain, Any]], fine: tuple[DenseSegment, ...]) -> Symmetry:
    """Per leg (human, prosthesis; a healthy walker's left, right), its step in the clinical convention (the step
    ending at its heel strike: the one in which it swings), that step's domain, duration and length, its knee's
    peak flexion in that swing, and the indices (legs[0] - legs[1]) / mean in percent. A healthy walker has one
    domain: both legs take the same step, so every index is zero."""
    prosthetic = system.kind == "prosthetic"
    by_swing = {}
    for (dom, seg), d in zip(segments, fine, strict=True):
        swing_flexion = float(-d.q[:, 3].min())  # the swing knee, positive when flexed
        by_swing[dom.swing_leg if prosthetic else "human"] = (dom.name, seg.duration, seg.length, swing_flexion)
    a = by_swing["human"]
    b = by_swing.get("prosthesis", a)
    return Symmetry(
        legs=("human", "prosthesis") if prosthetic else ("left", "right"),
        heel_strike_step_domain=(a[0], b[0]),
        heel_strike_step_duration_s=(a[1], b[1]),
        heel_strike_step_length_m=(a[2], b[2]),
        peak_swing_knee_flexion_rad=(a[3], b[3]),
        heel_strike_step_duration_pct=_index(a[1], b[1]),
        heel_strike_step_length_pct=_index(a[2], b[2]),
        swing_knee_flexion_pct=_index(a[3], b[3]),
    )
