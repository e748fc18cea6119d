"""Gait and device metrics of one period of a periodic orbit.

Joint work and power need the torques between the integrator's steps (the feedback-linearizing torques
change within a step far faster than the state does), so each step is subdivided: the state is interpolated
by a cubic Hermite spline through the steps' states and rates (fourth-order accurate), the control law is
evaluated there, and the powers are integrated by the trapezoidal rule, segment by segment (never across an
impact, where the velocities jump).
"""

from __future__ import annotations

import numpy as np

from prosim.control.law import control_law
from prosim.model.parameters import GRAVITY
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import HybridSystem

JOINTS = ("ankle", "stance_knee", "hip", "swing_knee")
SUBDIVISIONS = 8
"""Interpolated sub-steps per integrator step for the work integrals."""

UNITS = {"period": "s", "distance": "m", "speed": "m/s", "peak_torque": "N m", "joint_work": "J", "net_work": "J",
         "absolute_work": "J", "mechanical_cost_of_transport": "-", "step_time_asymmetry": "-",
         "step_length_asymmetry": "-", "prosthetic_knee": {"peak_torque": "N m", "work": "J", "positive_work": "J",
                                                            "negative_work": "J", "peak_power": "W"}}
"""Units of each metric (SI)."""


def _segment_powers(domain, seg):
    """Fine time (M,), joint torques (M, 4) and joint powers (M, 4) over one domain segment."""
    def evaluate(x):
        u, ddq, _ = control_law(x[:4], x[4:], domain.p, domain.mode, domain.codes, domain.coeffs, domain.ctrl,
                                seg.p0)
        return u, np.concatenate((x[4:], ddq))

    ts, us, ps = [], [], []
    ends = [evaluate(x) for x in seg.x]
    s = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    for i in range(len(seg.t) - 1):
        t0, t1 = seg.t[i], seg.t[i + 1]
        h = t1 - t0
        if h <= 0.0:
            continue
        (_, f0), (_, f1) = ends[i], ends[i + 1]
        for k in range(0 if i == 0 else 1, SUBDIVISIONS + 1):
            x = h00[k] * seg.x[i] + h10[k] * h * f0 + h01[k] * seg.x[i + 1] + h11[k] * h * f1
            u, _ = evaluate(x)
            ts.append(t0 + s[k] * h)
            us.append(u)
            ps.append(u * x[4:])
    return np.array(ts), np.array(us), np.array(ps)


def gait_metrics(system: HybridSystem, traj: HybridTrajectory, steps: list[dict], total_mass: float) -> dict:
    """Walking speed, asymmetry, peak torques, joint work and mechanical cost of transport of one period.

    ``steps`` are the result document's steps (domain, duration, length); ``total_mass`` the body's mass (kg).
    For a prosthetic walker also the prosthetic knee's peak torque, work (net, positive, negative) and peak
    power.
    """
    names = [d.name for d in system.domains]
    work = np.zeros(4)
    absolute = 0.0
    peak = np.zeros(4)
    knee = {"peak_torque": 0.0, "work": 0.0, "positive_work": 0.0, "negative_work": 0.0, "peak_power": 0.0}
    for seg in traj.segments:
        domain = system.domains[names.index(seg.domain)]
        t, u, p = _segment_powers(domain, seg)
        work += np.trapezoid(p, t, axis=0)
        absolute += float(np.trapezoid(np.abs(p).sum(axis=1), t))
        peak = np.maximum(peak, np.abs(u).max(axis=0))
        if system.kind == "prosthetic":
            j = 1 if domain.stance_leg == "prosthesis" else 3
            pk = p[:, j]
            knee["peak_torque"] = max(knee["peak_torque"], float(np.abs(u[:, j]).max()))
            knee["work"] += float(np.trapezoid(pk, t))
            knee["positive_work"] += float(np.trapezoid(np.maximum(pk, 0.0), t))
            knee["negative_work"] += float(np.trapezoid(np.minimum(pk, 0.0), t))
            knee["peak_power"] = max(knee["peak_power"], float(np.abs(pk).max()))
    period = sum(s["duration"] for s in steps)
    distance = sum(s["length"] for s in steps)
    out = {
        "period": period,
        "distance": distance,
        "speed": distance / period,
        "peak_torque": {name: float(peak[i]) for i, name in enumerate(JOINTS)},
        "joint_work": {name: float(work[i]) for i, name in enumerate(JOINTS)},
        "net_work": float(work.sum()),
        "absolute_work": absolute,
        "mechanical_cost_of_transport": absolute / (total_mass * GRAVITY * distance),
    }
    if len(steps) == 2:
        a, b = steps
        out["step_time_asymmetry"] = (a["duration"] - b["duration"]) / (0.5 * (a["duration"] + b["duration"]))
        out["step_length_asymmetry"] = (a["length"] - b["length"]) / (0.5 * (a["length"] + b["length"]))
    if system.kind == "prosthetic":
        out["prosthetic_knee"] = knee
    return out
