"""Is a periodic gait physically possible? The converged orbit judged against the design's limits (docs/limits.md).

The ground can push but not pull (Fz > 0), and holds a foot only within its friction cone (|Fx| <= mu Fz), for
the stance foot along the step and for the striking foot's impulse at impact; the swing foot may not pass
through the ground; on request the centre of pressure an actuated ankle implies must lie under the foot, and
the joints' torques within their limits. Each check is judged from ``post_impact_window`` after every impact to
the step's end: a rigid impact is instantaneous where a real one lasts tens of milliseconds, so what happens
inside the window is reported (prosim.analysis.contact's summaries), not judged. Limits never end a step nor
change the orbit search: they judge the orbit it found.
"""

from __future__ import annotations

import numpy as np

from prosim.analysis.contact import PeriodContact, StanceContact
from prosim.analysis.dense import DenseSegment
from prosim.analysis.joints import joint_name
from prosim.analysis.record import VIOLATION_CODES, Violation, ViolationCode
from prosim.config.design import Joint, Limits
from prosim.config.subject import Foot
from prosim.model.feet import stance_arc, swing_arc
from prosim.model.parameters import (
    FOOT_FORWARD,
    FOOT_RADIUS,
    FOOT_UP,
    LINK_LENGTH,
    P_STANCE_CALF,
    P_STANCE_FOOT,
    P_STANCE_THIGH,
    P_SWING_CALF,
    P_SWING_THIGH,
)
from prosim.simulate.system import Domain, DomainName, HybridSystem, Leg

CHECKS_VERSION = 2
"""The version of the judged checks (2: ``ankle_through_ground``): part of a sweep store's key
(prosim.analysis.sweep.plan.store_key), so a stored design is not reused with an earlier set of checks."""
CHECKS_ALWAYS: tuple[ViolationCode, ...] = ("ground_pull", "slips", "foot_through_ground")
"""The checks judged with every design's limits (and ``ankle_through_ground`` where a foot is a roll-over arc);
the others only when the design switches them on."""


ANKLE_TOLERANCE = 1e-9
"""How far (m) below the ground an ankle above a roll-over arc may be computed before it is a violation: rounding
only (the default arc, its centre R straight above the ankle, puts the ankle exactly on the ground with the
shank vertical)."""


def judged_checks(limits: Limits, *, rolling: bool) -> tuple[ViolationCode, ...]:
    """The checks these limits judge (the rest are reported only); ``rolling``: whether some foot of the walker
    is a roll-over arc (with point feet only, the ankles are the feet and ``ankle_through_ground`` has nothing to
    judge)."""
    always: tuple[ViolationCode, ...] = (*CHECKS_ALWAYS, "ankle_through_ground") if rolling else CHECKS_ALWAYS
    extra: list[ViolationCode] = []
    if limits.cop == "on":
        extra.append("cop_outside_foot")
    if limits.torque:
        extra.append("torque_limit")
    return (*always, *extra)


def _worst(values: np.ndarray, where: np.ndarray, t: np.ndarray, pick) -> tuple[float, float] | None:
    """(value, time) of the extreme of ``values`` where ``where`` holds, None if it holds nowhere."""
    if not where.any():
        return None
    index = np.flatnonzero(where)[int(pick(values[where]))]
    return float(values[index]), float(t[index])


def _broken(
    code: ViolationCode,
    domain: DomainName,
    worst: tuple[float, float] | None,
    limit: float,
    units: str,
    joint: Joint | None = None,
) -> list[Violation]:
    """The violation of ``code`` at ``worst`` (``_worst``'s (value, time)), or none where ``worst`` is None."""
    if worst is None:
        return []
    return [Violation(code=code, domain=domain, time=worst[1], value=worst[0], limit=limit, units=units, joint=joint)]


def _contact_broken(c: StanceContact, limits: Limits) -> dict[ViolationCode, np.ndarray]:
    """Where in the step each always-judged contact limit breaks (M,), whatever the post-impact window: the ground
    pulls, the foot needs more friction than ``limits.friction``, the swing foot is deeper than
    ``swing_penetration``. The one statement of these rules (``_stance_violations``, ``limits_broken_until``)."""
    return {
        "ground_pull": c.fz <= 0.0,
        "slips": (c.fz > 0.0) & (c.friction > limits.friction),
        "foot_through_ground": -c.swing_height > limits.swing_penetration,
    }


def _stance_violations(c: StanceContact, limits: Limits, foot: Foot | None) -> list[Violation]:
    outside = c.t >= limits.post_impact_window
    broken = _contact_broken(c, limits)
    depth = -c.swing_height
    found = [
        *_broken("ground_pull", c.domain, _worst(c.fz, outside & broken["ground_pull"], c.t, np.argmin), 0.0, "N"),
        *_broken("slips", c.domain, _worst(c.friction, outside & broken["slips"], c.t, np.argmax), limits.friction, ""),
        *_broken(
            "foot_through_ground",
            c.domain,
            _worst(depth, outside & broken["foot_through_ground"], c.t, np.argmax),
            limits.swing_penetration,
            "m",
        ),
    ]
    if limits.cop == "on" and foot is not None:
        pushed = outside & (c.fz > 0.0)
        ahead = _worst(c.cop, pushed & (c.cop > foot.toe), c.t, np.argmax)
        behind = _worst(c.cop, pushed & (c.cop < -foot.heel), c.t, np.argmin)
        for worst, limit in ((ahead, foot.toe), (behind, -foot.heel)):
            found += _broken("cop_outside_foot", c.domain, worst, limit, "m")
    return found


def ankle_heights(domain: Domain, dense: DenseSegment) -> tuple[np.ndarray, np.ndarray]:
    """The stance and the swing ankle's heights over the ground (M,) m along ``dense``: for a point foot the
    ankle is the foot (the stance one at 0); above a roll-over arc the stance ankle is at
    A_z = R + forward sin q0 - up cos q0 (docs/model.md section 3a, ``stance_ankle`` in prosim.model._generated)
    and the swing ankle the chain's end above it (``joint_points``' last row)."""
    p, q = domain.p, dense.q
    radius, forward, up = (p[P_STANCE_FOOT + k] for k in (FOOT_RADIUS, FOOT_FORWARD, FOOT_UP))
    stance = radius + forward * np.sin(q[:, 0]) - up * np.cos(q[:, 0])
    a1, a2 = q[:, 0] + q[:, 1], q[:, 0] + q[:, 1] + q[:, 2]
    calf, thigh = p[P_STANCE_CALF + LINK_LENGTH], p[P_STANCE_THIGH + LINK_LENGTH]
    swing_thigh, swing_calf = p[P_SWING_THIGH + LINK_LENGTH], p[P_SWING_CALF + LINK_LENGTH]
    chain = calf * np.cos(q[:, 0]) + thigh * np.cos(a1) + swing_thigh * np.cos(a2) + swing_calf * np.cos(a2 - q[:, 3])
    return stance, stance + chain


def _ankle_violations(domain: Domain, dense: DenseSegment) -> list[Violation]:
    """An ankle above a roll-over arc below the ground (judged over the whole step: geometry, not dynamics)."""
    found = []
    stance, swing = ankle_heights(domain, dense)
    for arc, height in ((stance_arc(domain.p), stance), (swing_arc(domain.p), swing)):
        if not arc:  # a point foot: its ankle is the foot, judged as the foot
            continue
        worst = _worst(-height, height < -ANKLE_TOLERANCE, dense.t, np.argmax)
        # only the prosthesis has a roll-over foot
        found += _broken("ankle_through_ground", domain.name, worst, 0.0, "m", joint="prosthetic_ankle")
    return found


def limits_broken_until(contact: PeriodContact, limits: Limits) -> float:
    """The latest time (s) into any step of the period where an always-judged contact limit breaks: the ground
    would pull, the foot would need more friction than ``limits.friction``, or the swing foot is deeper than
    ``swing_penetration`` (0 when they hold throughout). A post-impact window longer than it judges them all
    held, one of it or shorter does not: for an orbit judged feasible it is below ``post_impact_window``, and
    near it the verdict hangs on the window's length (docs/limits.md)."""
    latest = 0.0
    for c in contact.stance:
        broken = np.logical_or.reduce(list(_contact_broken(c, limits).values()))
        if broken.any():
            latest = max(latest, float(c.t[np.flatnonzero(broken)[-1]]))
    return latest


def _torque_violations(
    system: HybridSystem, domain: Domain, dense: DenseSegment, limits: Limits, body_mass: float
) -> list[Violation]:
    outside = dense.t >= limits.post_impact_window
    found = []
    for coordinate in range(4):
        joint = joint_name(system, domain, coordinate)
        limit = limits.torque.get(joint)
        if limit is None:
            continue
        cap = limit.newton_metres(body_mass)
        torque = np.abs(dense.u[:, coordinate])
        found += _broken(
            "torque_limit",
            domain.name,
            _worst(torque, outside & (torque > cap), dense.t, np.argmax),
            cap,
            "N m",
            joint=joint,
        )
    return found


def violations(
    system: HybridSystem,
    contact: PeriodContact,
    dense: tuple[DenseSegment, ...],
    limits: Limits,
    feet: dict[Leg, Foot | None],
    body_mass: float,
) -> tuple[Violation, ...]:
    """Every limit the period breaks, step by step, in the order of the steps and of ``VIOLATION_CODES``.

    ``contact`` and ``dense`` are the period's steps (prosim.analysis.contact, prosim.analysis.dense); ``feet``
    the heel and toe of each leg's foot (for ``cop: on``); ``body_mass`` (kg) turns per-kilogram torque limits
    into N m. The impulse of the impact that ends a step counts at that step's end: it slips when |Ix|/Iz
    exceeds the friction coefficient or Iz <= 0 (the ground would pull the striking foot down).
    """
    names = [d.name for d in system.domains]
    found: list[Violation] = []
    for stance, strike, steps in zip(contact.stance, contact.strikes, dense, strict=True):
        domain = system.domains[names.index(stance.domain)]
        found.extend(_stance_violations(stance, limits, feet.get(domain.stance_leg)))
        if strike is not None and not strike.ratio <= limits.friction:
            found += _broken("slips", domain.name, (float(strike.ratio), float(stance.t[-1])), limits.friction, "")
        found.extend(_ankle_violations(domain, steps))
        if limits.torque:
            found.extend(_torque_violations(system, domain, steps, limits, body_mass))
    order = {code: i for i, code in enumerate(VIOLATION_CODES)}
    by_step = {name: i for i, name in enumerate(s.domain for s in contact.stance)}
    return tuple(sorted(found, key=lambda v: (by_step[v.domain], order[v.code], v.time)))
