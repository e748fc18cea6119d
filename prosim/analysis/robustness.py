"""Robustness margins of a periodic orbit (opt-in: each margin costs a bisection of many steps).

A perturbation is survived when, starting from it, the walker does not fall and returns to the orbit:
after ``steps`` applications of the Poincare map it is within ``return_tol`` (max-norm on z) of the fixed
point; and, given ``within`` (for an orbit that keeps the design's judged limits), when every step of the way back
keeps them too: a recovery the ground could not give (it would have to pull on the foot, or hold it against
slipping) is not survived. Each margin is the largest magnitude survived, found by bisection on [0, limit]
assuming that the survived set along a direction is an interval from zero; it is known to within
``limit / 2**bisections``.

- along the least stable eigenvector of dP/dz (unit max-norm, both signs, in the section's coordinates);
- along each velocity coordinate dq0..dq3 of z (both signs, rad/s), with q0 kept on the guard;
- a step down: the ground at the next strike lies ``drop`` below the stance foot (m), then level again;
- a push at the hip (m/s, both signs): a horizontal impulse at the hip right after the impact, the stance foot
  held, sized to change the hip's forward speed by the margin's value (``hip_push_direction``).

The margins re-simulate the design's own closed loop, so whatever the control law does (torque saturation
included, when the design's controller clips its torques) they include: with saturation on, they are the
margins under the torque limits.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from prosim.analysis.orbit import PeriodicOrbit
from prosim.analysis.poincare import expand_state, reduce_state
from prosim.analysis.record import Margin, Robustness
from prosim.model._generated import hip_x_jacobian, mass_matrix
from prosim.simulate.engines import StepFunction
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import HybridSystem, SolverSettings

STEPS = 15
"""Map applications allowed for the return (for a prosthetic walker each is two steps)."""
RETURN_TOL = 1e-3
BISECTIONS = 7
LIMITS = {"eigenvector": 0.5, "velocity": 5.0, "step_down": 0.2, "hip_push": 1.0}
"""Upper ends of the bisections: max-norm on z for the eigenvector (rad, rad/s), rad/s, m, m/s."""


def hip_push_direction(x: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The change of the joint rates dq (4,) per m/s of hip forward speed that a horizontal impulse at the hip
    makes in state ``x`` (8,), the stance foot held (the model's pinned coordinates): an impulse I gives
    M ddq = J^T I with J = dp_hip/dq, so dq changes by M^-1 J^T / (J M^-1 J^T) per unit change of J dq."""
    q = np.asarray(x[:4], dtype=float)
    J = np.asarray(hip_x_jacobian(q, p), dtype=float)  # shorthand: J = dp_hip/dq
    w = np.linalg.solve(np.asarray(mass_matrix(q, p), dtype=float), J)
    return w / float(J @ w)


Within = Callable[[HybridTrajectory], bool]
"""Whether the steps of a recovery keep the design's judged limits (prosim.analysis.run builds it)."""


def _returns(system, z_star, x0, settings, step, first_drop=0.0, within: Within | None = None) -> bool:
    """Whether the walker started at the post-impact state x0 returns to z* within STEPS maps (and, given
    ``within``, keeps the limits on the way: from the step after a step down, whose swing foot lands below the
    ground's level by design)."""
    x, d = x0, 0
    n_domains = len(system.domains)
    segments = []
    for k in range(STEPS * n_domains):
        seg = step(system.domains[d], x, settings, drop=first_drop if k == 0 else 0.0)
        if not seg.struck:
            return False
        segments.append(seg)
        x, d = seg.x_plus, system.next_domain(d)
        if d == 0 and np.max(np.abs(reduce_state(x) - z_star)) < RETURN_TOL:
            judged = segments[1:] if first_drop > 0.0 else segments
            return within is None or not judged or within(HybridTrajectory(tuple(judged)))
    return False


def _bisect(survives: Callable[[float], bool], limit: float) -> Margin:
    lo, hi = 0.0, limit
    if survives(hi):
        return Margin(value=hi, resolution=0.0, at_least=True)
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        if survives(mid):
            lo = mid
        else:
            hi = mid
    return Margin(value=lo, resolution=hi - lo, at_least=False)


def robustness_margins(
    system: HybridSystem,
    orbit: PeriodicOrbit,
    settings: SolverSettings,
    step: StepFunction,
    within: Within | None = None,
) -> Robustness:
    """The margins of ``orbit`` (stable or not), a recovery counted only where ``within`` says its steps keep the
    limits (if given); see the module's docstring."""
    assert orbit.x_star is not None and orbit.jacobian is not None  # called for an orbit that exists
    z_star = reduce_state(orbit.x_star)

    def perturbed(delta):
        return expand_state(z_star + delta, system)

    out: dict[str, Margin] = {}
    ev, vecs = np.linalg.eig(orbit.jacobian)
    v = np.real(vecs[:, np.argmax(np.abs(ev))])
    v = v / np.max(np.abs(v))
    for sign, name in ((1.0, "plus"), (-1.0, "minus")):

        def along(a: float, s: float = sign) -> bool:
            return _returns(system, z_star, perturbed(s * a * v), settings, step, within=within)

        m = _bisect(along, LIMITS["eigenvector"])
        out[f"eigenvector_{name}"] = m  # max-norm on z (rad and rad/s)
    for j in range(4):
        for sign, name in ((1.0, "plus"), (-1.0, "minus")):
            e = np.zeros(7)
            e[3 + j] = sign

            def survives(a, e=e):
                return _returns(system, z_star, perturbed(a * e), settings, step, within=within)

            m = _bisect(survives, LIMITS["velocity"])
            out[f"dq{j}_{name}_rad_per_s"] = m

    def dropped(d: float) -> bool:
        return _returns(system, z_star, orbit.x_star, settings, step, first_drop=d, within=within)

    m = _bisect(dropped, LIMITS["step_down"])
    out["step_down_m"] = m
    p = system.domains[0].p
    push = np.concatenate((np.zeros(3), hip_push_direction(orbit.x_star, p)))  # on z: velocities only
    for sign, name in ((1.0, "plus"), (-1.0, "minus")):

        def pushed(a: float, s: float = sign) -> bool:
            return _returns(system, z_star, perturbed(s * a * push), settings, step, within=within)

        out[f"hip_push_{name}_m_per_s"] = _bisect(pushed, LIMITS["hip_push"])
    smallest = float(min(out[f"dq{j}_{s}_rad_per_s"].value for j in range(4) for s in ("plus", "minus")))
    hip_speed = float(hip_x_jacobian(orbit.x_star[:4], p) @ orbit.x_star[4:])
    return Robustness(
        steps=STEPS,
        return_tol=RETURN_TOL,
        bisections=BISECTIONS,
        smallest_velocity_margin_rad_per_s=smallest,
        hip_speed_m_per_s=hip_speed,
        limits_judged=within is not None,
        **out,
    )
