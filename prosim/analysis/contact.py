"""The ground's force on the stance foot along a trajectory, and its impulse on the striking foot at impact.

The model's stance foot is pinned (docs/model.md section 3), so the ground supplies whatever force holds it: the pin's
constraint force, which is the rate of change of the walker's linear momentum plus its weight,

    F = m (a_com + g e_z),      a_com = J_com(q) q'' + d/dt(J_com) q'        (Newton for the whole walker)

with q'' the closed loop's accelerations. In single support only the stance foot touches the ground, so F is
the ground reaction force. At a foot strike (docs/model.md section 6) the striking foot receives the impulse
I = m (v_com+ - v_com-): in the extended model the old stance foot is free during the impact, so only the
striking foot's impulse changes the momentum.

A real foot needs Fz > 0 (the ground can push, not pull) and |Fx| <= mu Fz (it does not slip). An actuated
point-foot ankle also implies a centre of pressure: see ``center_of_pressure`` for its sign.

Axes are the world's: x forward, z up, the stance foot at the origin. The relabeling at an impact renames the
legs and moves the origin to the new stance foot but does not rotate the axes, so velocities before and after
an impact compare directly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from prosim.analysis.dense import DenseSegment
from prosim.model._generated import com_curvature, com_jacobian, stance_ankle_derivatives
from prosim.model.feet import stance_arc
from prosim.model.ground import CONTACT_X, FX, FZ, SWING_HEIGHT, SWING_SPEED
from prosim.model.parameters import gravitational_acceleration, total_mass
from prosim.simulate.results import DomainSegment, HybridTrajectory
from prosim.simulate.system import Domain, DomainName, HybridSystem

POST_IMPACT_WINDOW = 0.01
"""Time after each step's start (s) whose contact forces are reported but not judged (docs/model.md section 12): the
feedback-linearizing transient right after an impact."""


def ground_reaction(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ground's force on the stance foot, F = m (a_com + g e_z), at each sample (a rolling stance foot's
    ankle acceleration included in a_com, docs/model.md section 3a).

    Parameters
    ----------
    q, dq, ddq : (..., 4) arrays
        Shape coordinates (rad), their rates (rad/s) and accelerations (rad/s^2), one row a sample.
    p : (N_PARAMS,) array
        The domain's parameter vector (prosim.model.parameters); its mass and gravity are used.

    Returns
    -------
    fx, fz : (...) arrays
        Forward and vertical components (N), world axes; Fz > 0 pushes the walker up.
    """
    q, dq, ddq = (np.asarray(a, dtype=float) for a in (q, dq, ddq))
    shape = q.shape[:-1]
    rows = zip(q.reshape(-1, 4), dq.reshape(-1, 4), ddq.reshape(-1, 4), strict=True)
    a_com = np.array(
        [
            com_jacobian(qi, p) @ ai + com_curvature(qi, vi, p) + _ankle_acceleration(qi, vi, ai, p)
            for qi, vi, ai in rows
        ]
    ).reshape(-1, 2)
    m, g = total_mass(p), gravitational_acceleration(p)  # shorthand
    fx, fz = m * a_com[:, 0], m * (a_com[:, 1] + g)
    return fx.reshape(shape), fz.reshape(shape)


def _ankle_acceleration(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The stance ankle's acceleration over the ground (2,) m/s^2: 0 pinned, dA/dq0 ddq0 + d^2A/dq0^2 dq0^2
    rolling."""
    if not stance_arc(p):
        return np.zeros(2)
    d = stance_ankle_derivatives(q, p)
    return d[:2] * ddq[0] + d[2:] * dq[0] ** 2


def com_velocity(q: np.ndarray, dq: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The centre of mass's velocity over the ground (2,) m/s, a rolling stance foot's ankle velocity included."""
    v = com_jacobian(q, p) @ dq
    if stance_arc(p):
        v = v + stance_ankle_derivatives(q, p)[:2] * dq[0]
    return v


def center_of_pressure(ankle_torque: np.ndarray, fz: np.ndarray) -> np.ndarray:
    """Where a flat foot's ground force must act to exert the ankle torque: x_cop = -u0 / Fz (m).

    u0 is the generalized force on q0, the stance calf's angle (positive leaning forward, i.e. clockwise with
    x forward and z up), so the ground (the foot) exerts on the calf the clockwise torque u0, and the calf on
    the foot the counter-clockwise torque u0. A massless foot in equilibrium needs the ground force's moment
    about the ankle, x_cop Fz (counter-clockwise), to balance it: x_cop Fz + u0 = 0. Positive x_cop is ahead
    of the ankle: a plantarflexing torque (u0 < 0, the calf pulled back) moves the pressure to the toes. For a
    walker held still the torque is u0 = dV/dq0 = -m g x_com, and x_cop = x_com.

    Parameters
    ----------
    ankle_torque : (M,) array
        u0 (N m).
    fz : (M,) array
        The vertical ground force (N).

    Returns
    -------
    (M,) array
        x_cop relative to the ankle (m), NaN where Fz <= 0 (no foot can exert a torque there).
    """
    ankle_torque, fz = np.asarray(ankle_torque, dtype=float), np.asarray(fz, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(fz > 0.0, -ankle_torque / fz, np.nan)


def required_friction(fx: np.ndarray, fz: np.ndarray) -> np.ndarray:
    """The friction coefficient the foot needs not to slip, |Fx| / Fz; +inf where Fz <= 0 (no finite
    coefficient holds a foot the ground would have to pull), so ``required_friction(...) > mu`` flags it too."""
    fx, fz = np.asarray(fx, dtype=float), np.asarray(fz, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(fz > 0.0, np.abs(fx) / fz, np.inf)


@dataclass(frozen=True)
class StanceContact:
    """The contact along one domain segment, on the metrics' grid (``prosim.analysis.dense``: the integrator's
    steps, each cut into Hermite sub-steps, the closed loop re-evaluated there), M points.

    ``t`` (M,) s since the step's start; ``fx``, ``fz`` (M,) N the ground force on the stance foot;
    ``friction`` (M,) |Fx|/Fz, +inf where Fz <= 0; ``cop`` (M,) m the centre of pressure the ankle torque
    implies (``center_of_pressure``: ahead of the ankle positive), NaN where Fz <= 0; ``ankle_torque`` (M,)
    N m; ``swing_height`` (M,) m the swing foot's height (negative: below the ground); ``swing_speed`` (M,)
    m/s its vertical velocity (positive: rising).
    """

    domain: DomainName
    t: np.ndarray
    fx: np.ndarray
    fz: np.ndarray
    friction: np.ndarray
    cop: np.ndarray
    ankle_torque: np.ndarray
    swing_height: np.ndarray
    swing_speed: np.ndarray


def stance_contact(seg: DomainSegment, dense: DenseSegment, rolling: bool = False) -> StanceContact:
    """The ground force along ``seg`` from its fine grid ``dense`` (prosim.analysis.dense, where the engine's
    contact kernel evaluated the ground force, prosim.model.ground). ``rolling``: the stance foot is a roll-over
    arc, whose centre of pressure is its contact point (docs/model.md section 3a), not an ankle torque's."""
    fx, fz = dense.contact[:, FX], dense.contact[:, FZ]
    u0 = dense.u[:, 0]
    if rolling:
        cop = np.where(fz > 0.0, dense.contact[:, CONTACT_X], np.nan)
    else:
        cop = center_of_pressure(u0, fz)
    return StanceContact(
        seg.domain,
        dense.t,
        fx,
        fz,
        required_friction(fx, fz),
        cop,
        u0,
        dense.contact[:, SWING_HEIGHT],
        dense.contact[:, SWING_SPEED],
    )


@dataclass(frozen=True)
class StrikeImpulse:
    """The ground's impulse on the striking foot at the impact that ends a ``source`` step.

    ``impulse`` (2,) N s, (Ix, Iz) in world axes, = m (v_com+ - v_com-); ``v_minus``, ``v_plus`` (2,) m/s the
    centre of mass's velocity before (from x_minus in the source domain) and after (from x_plus, relabeled, in
    the target domain); ``ratio`` |Ix| / Iz, the friction the strike needs (+inf where Iz <= 0).
    """

    source: str
    target: str
    impulse: np.ndarray
    v_minus: np.ndarray
    v_plus: np.ndarray
    ratio: float


def strike_impulse(source: Domain, target: Domain, seg: DomainSegment) -> StrikeImpulse:
    """The impulse of the strike that ends ``seg`` (a step of ``source``; ``target`` the domain it enters)."""
    x_minus, x_plus = seg.x_minus, seg.x_plus
    if x_minus is None or x_plus is None:
        raise ValueError(f"the {seg.domain} segment ends in {seg.status}, not in a strike: it has no impulse")
    v_minus = com_velocity(x_minus[:4], x_minus[4:], source.p)
    # after: on the new stance foot (the old swing foot), whose contact point the plastic impact has stopped
    v_plus = com_velocity(x_plus[:4], x_plus[4:], target.p)
    impulse = total_mass(source.p) * (v_plus - v_minus)
    ratio = float(abs(impulse[0]) / impulse[1]) if impulse[1] > 0.0 else np.inf
    return StrikeImpulse(source.name, target.name, impulse, v_minus, v_plus, ratio)


@dataclass(frozen=True)
class ContactSummary:
    """One step's contact in numbers (SI).

    Over the whole step and over the time from ``window`` (s after the step's start, the post-impact window)
    to its end ("outside"): ``min_fz`` (N); ``nonpositive_fraction``, the fraction of that time with Fz <= 0
    (Fz linear between grid points); ``max_friction``, the largest |Fx|/Fz where Fz > 0 (NaN if there is
    none); ``cop_range`` (min, max) of the centre of pressure where Fz > 0 (m, ahead of the ankle positive).
    ``max_penetration`` (m, >= 0) how far the swing foot dips below the ground; ``liftoff_speed`` (m/s) the
    swing foot's vertical velocity at the step's start (the trailing foot leaving the ground: positive, as the
    impact model assumes); ``strike`` the impulse of the impact ending the step (None after a fall).
    """

    domain: DomainName
    duration: float
    window: float
    min_fz: float
    min_fz_outside: float
    nonpositive_fraction: float
    nonpositive_fraction_outside: float
    max_friction: float
    max_friction_outside: float
    cop_range: tuple[float, float]
    cop_range_outside: tuple[float, float]
    max_penetration: float
    liftoff_speed: float
    strike: StrikeImpulse | None


def _nonpositive_time(t: np.ndarray, f: np.ndarray) -> float:
    """The time (s) in which f, linear between the samples, is <= 0."""
    a, b, dt = f[:-1], f[1:], np.diff(t)
    low_a, low_b = a <= 0.0, b <= 0.0
    with np.errstate(divide="ignore", invalid="ignore"):  # a == b only where no crossing is taken
        part = np.where(low_a, a / (a - b), b / (b - a))  # the crossing's share of the interval below zero
    share = np.where(low_a & low_b, 1.0, np.where(low_a != low_b, part, 0.0))
    return float(np.sum(share * dt))


def _after(t: np.ndarray, f: np.ndarray, start: float) -> tuple[np.ndarray, np.ndarray]:
    """t and f from ``start`` on, with f interpolated at ``start`` (empty if the samples end before)."""
    later = t > start
    if not later.any():
        return t[:0], f[:0]
    head = [start] if start > t[0] else []
    return np.concatenate((head, t[later])), np.concatenate((np.interp(head, t, f), f[later]))


def _extreme(values: np.ndarray, where: np.ndarray, pick) -> float:
    return float(pick(values[where])) if where.any() else np.nan


def contact_summary(
    contact: StanceContact, strike: StrikeImpulse | None = None, window: float = POST_IMPACT_WINDOW
) -> ContactSummary:
    """Summarize ``contact`` (and the ``strike`` ending its step), judging from ``window`` s after its start."""
    t, fz = contact.t, contact.fz
    pushed = fz > 0.0
    outside = t >= window
    duration = float(t[-1] - t[0])
    t_out, fz_out = _after(t, fz, window)
    span_out = float(t_out[-1] - t_out[0]) if t_out.size > 1 else 0.0

    def cop(where):
        return (_extreme(contact.cop, where, np.min), _extreme(contact.cop, where, np.max))

    return ContactSummary(
        domain=contact.domain,
        duration=duration,
        window=window,
        min_fz=float(fz.min()),
        min_fz_outside=_extreme(fz, outside, np.min),
        nonpositive_fraction=_nonpositive_time(t, fz) / duration,
        nonpositive_fraction_outside=_nonpositive_time(t_out, fz_out) / span_out if span_out > 0.0 else np.nan,
        max_friction=_extreme(contact.friction, pushed, np.max),
        max_friction_outside=_extreme(contact.friction, pushed & outside, np.max),
        cop_range=cop(pushed),
        cop_range_outside=cop(pushed & outside),
        max_penetration=max(0.0, -float(contact.swing_height.min())),
        liftoff_speed=float(contact.swing_speed[0]),
        strike=strike,
    )


@dataclass(frozen=True)
class PeriodContact:
    """The contact over a trajectory (one period of an orbit, or the run up to a fall), step by step:
    ``stance`` the dense forces, ``strikes`` the impulse ending each step (None after a fall), ``summaries``
    the numbers, all of one length."""

    stance: tuple[StanceContact, ...]
    strikes: tuple[StrikeImpulse | None, ...]
    summaries: tuple[ContactSummary, ...]


def period_contact(
    system: HybridSystem, traj: HybridTrajectory, dense: tuple[DenseSegment, ...], window: float = POST_IMPACT_WINDOW
) -> PeriodContact:
    """The contact along every segment of ``traj`` (from its fine grids ``dense``, prosim.analysis.dense
    .period_dense) and at every strike; ``window`` (s) as in ``contact_summary``."""
    names = [d.name for d in system.domains]
    stance, strikes = [], []
    for seg, fine in zip(traj.segments, dense, strict=True):
        index = names.index(seg.domain)
        source = system.domains[index]
        stance.append(stance_contact(seg, fine, stance_arc(source.p)))
        target = system.domains[system.next_domain(index)]
        strikes.append(strike_impulse(source, target, seg) if seg.struck else None)
    summaries = tuple(contact_summary(c, s, window) for c, s in zip(stance, strikes, strict=True))
    return PeriodContact(tuple(stance), tuple(strikes), summaries)


__all__ = [
    "POST_IMPACT_WINDOW",
    "ContactSummary",
    "PeriodContact",
    "StanceContact",
    "StrikeImpulse",
    "center_of_pressure",
    "contact_summary",
    "ground_reaction",
    "period_contact",
    "required_friction",
    "stance_contact",
    "strike_impulse",
]
