"""One period of a run (or the run up to its fall) as the arrays of ``trajectory.npz``."""

from __future__ import annotations

import numpy as np

from prosim.analysis.contact import PeriodContact
from prosim.analysis.joints import joint_name
from prosim.control.law import outputs
from prosim.model._generated import joint_points, stance_ankle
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
        pros_knee = next((j for j in range(4) if joint_name(system, dom, j) == "prosthetic_knee"), None)
        torques, _ = closed_loop_along(dom, seg.x, seg.step)
        for t, x, u in zip(seg.t, seg.x, torques, strict=True):
            q, dq = x[:4], x[4:]
            ya, yd, tau = outputs(q, dq, dom.p, dom.codes, dom.coeffs, dom.ctrl, seg.step)
            pts = np.vstack(([0.0, 0.0], joint_points(q, dom.p))) + stance_ankle(q, dom.p)  # 0 for a point foot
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
        if seg.struck and seg.x_minus is not None and seg.x_plus is not None:
            # the new stance ankle is the old swing ankle (seg.length ahead of the old stance ankle); a rolling
            # foot's ankle is off its ground frame's origin (docs/model.md section 3a)
            after = system.domains[system.next_domain(d)].p
            foot_x += stance_ankle(seg.x_minus[:4], dom.p)[0] + seg.length - stance_ankle(seg.x_plus[:4], after)[0]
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


def contact_arrays(contact: PeriodContact) -> dict[str, np.ndarray]:
    """The period's contact on the fine grid (prosim.analysis.contact), M samples over its steps, for
    ``trajectory.npz``: ``contact_time`` (M,) s from the period's start; ``contact_segment`` (M,) the step's
    index; ``contact_fx``, ``contact_fz`` (M,) N the ground's force on the stance foot (world axes, Fz > 0
    pushes up); ``contact_friction`` (M,) |Fx|/Fz (inf where Fz <= 0); ``contact_cop`` (M,) m the centre of
    pressure an actuated ankle implies, ahead of the ankle positive (NaN where Fz <= 0); ``contact_swing_height``
    (M,) m the swing foot's height; ``strike_impulse`` (S, 2) N s the impulse on the striking foot at the end of
    each step (NaN after a fall) and ``strike_time`` (S,) s when it acts."""
    cols: dict[str, list[np.ndarray]] = {k: [] for k in ("t", "k", "fx", "fz", "mu", "cop", "h")}
    impulses, times = [], []
    offset = 0.0
    for k, (c, strike) in enumerate(zip(contact.stance, contact.strikes, strict=True)):
        for key, value in (
            ("t", offset + c.t),
            ("k", np.full(c.t.size, k, dtype=np.int64)),
            ("fx", c.fx),
            ("fz", c.fz),
            ("mu", c.friction),
            ("cop", c.cop),
            ("h", c.swing_height),
        ):
            cols[key].append(value)
        offset += float(c.t[-1])
        impulses.append(strike.impulse if strike is not None else np.full(2, np.nan))
        times.append(offset)
    return {
        "contact_time": np.concatenate(cols["t"]),
        "contact_segment": np.concatenate(cols["k"]),
        "contact_fx": np.concatenate(cols["fx"]),
        "contact_fz": np.concatenate(cols["fz"]),
        "contact_friction": np.concatenate(cols["mu"]),
        "contact_cop": np.concatenate(cols["cop"]),
        "contact_swing_height": np.concatenate(cols["h"]),
        "strike_impulse": np.array(impulses, dtype=float).reshape(-1, 2),
        "strike_time": np.array(times, dtype=float),
    }
