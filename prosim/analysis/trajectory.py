"""One period of a run (or the run up to its fall) as the arrays of ``trajectory.npz``."""

from __future__ import annotations

import numpy as np

from prosim.control.law import outputs
from prosim.model._generated import joint_points
from prosim.simulate.engines import get_engine
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import HybridSystem


def trajectory_arrays(system: HybridSystem, traj: HybridTrajectory, engine: str) -> dict[str, np.ndarray]:
    """One period (or the run up to the fall) as arrays, N samples at the integrator's steps.

    ``time`` (N,) s from the period's start (an impact repeats its instant: the last sample of a segment is
    pre-impact, the next segment's first is post-impact); ``segment`` (N,) and ``domain`` (N,) indices
    (``domain_names`` (D,)); ``state`` (N, 8) rad, rad/s; ``torque`` (N, 4) N m (ankle, stance knee, hip,
    swing knee); ``prosthetic_knee_torque`` (N,) N m (NaN for a healthy walker); ``y_actual``, ``y_desired``
    (N, 4) (hip speed m/s, stance knee rad, swing slope, swing knee rad) and ``tau`` (N,) s; ``points``
    (N, 5, 2) the stance foot, stance knee, hip, swing knee and swing foot in the world (m), each step's stance
    foot where the previous step put it; ``stance_is_prosthesis`` (N,) bool. The torques come from
    ``engine``'s own closed loop.
    """
    closed_loop_along = get_engine(engine).closed_loop_along
    names = [d.name for d in system.domains]
    cols: dict[str, list] = {
        k: [] for k in ("time", "segment", "domain", "state", "torque", "pk", "ya", "yd", "tau", "points", "pros")
    }
    t_offset, foot_x = 0.0, 0.0
    for k, seg in enumerate(traj.segments):
        d = names.index(seg.domain)
        dom = system.domains[d]
        pros_knee = {"human": 3, "prosthesis": 1}.get(dom.stance_leg) if system.kind == "prosthetic" else None
        torques, _ = closed_loop_along(dom, seg.x, seg.hip_x0)
        for t, x, u in zip(seg.t, seg.x, torques, strict=True):
            q, dq = x[:4], x[4:]
            ya, yd, tau = outputs(q, dq, dom.p, dom.codes, dom.coeffs, dom.ctrl, seg.hip_x0)
            pts = np.vstack(([0.0, 0.0], joint_points(q, dom.p)))
            pts[:, 0] += foot_x
            for key, value in (
                ("time", t_offset + t),
                ("segment", k),
                ("domain", d),
                ("state", x),
                ("torque", u),
                ("pk", u[pros_knee] if pros_knee is not None else np.nan),
                ("ya", ya),
                ("yd", yd),
                ("tau", tau),
                ("points", pts),
                ("pros", dom.stance_leg == "prosthesis"),
            ):
                cols[key].append(value)
        t_offset += seg.duration
        if seg.struck:
            foot_x += seg.length
    return {
        "time": np.array(cols["time"]),
        "segment": np.array(cols["segment"], dtype=np.int64),
        "domain": np.array(cols["domain"], dtype=np.int64),
        "domain_names": np.array(names),
        "state": np.array(cols["state"]),
        "torque": np.array(cols["torque"]),
        "prosthetic_knee_torque": np.array(cols["pk"], dtype=float),
        "y_actual": np.array(cols["ya"]),
        "y_desired": np.array(cols["yd"]),
        "tau": np.array(cols["tau"]),
        "points": np.array(cols["points"]),
        "stance_is_prosthesis": np.array(cols["pros"], dtype=bool),
        "kind": np.array(system.kind),
    }
