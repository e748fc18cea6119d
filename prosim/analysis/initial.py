"""Initial guesses for the fixed-point search (docs/model.md section 9, with prosim's choice of surface point).

The obvious start is the state at tau = 0 on the zero-dynamics surface. For S1 that state is a 0.23 m step, and
forward iteration from it settles on a second, shuffling orbit (0.39 m steps of 0.34 s, the swing foot
striking behind the hip), not the human-like gait of the reference (docs/model.md section 10.2: 0.71 m,
0.61 s). prosim instead
starts where a human step ends: the configuration on the zero-dynamics surface at the human's foot strike
(the instant the swing-slope function is most forward), with the hip at v_hip, carried through the impact
and the relabeling. From there forward iteration reaches the reference orbit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np
from scipy.optimize import fsolve, minimize_scalar

from prosim.analysis.orbit import settle
from prosim.analysis.poincare import expand_state, reduce_state
from prosim.analysis.record import GuessSource
from prosim.config import ResolvedDesign
from prosim.control.forms import evaluate
from prosim.control.law import V_HIP, Y_NSK, Y_NSL, Y_STK
from prosim.errors import DesignError
from prosim.model._generated import hip_x_jacobian, slope, slope_jacobian, swing_foot_height, swing_foot_x
from prosim.model.impact import impact_map
from prosim.simulate.engines import StepFunction
from prosim.simulate.limits import MAX_JOINT_SPEED
from prosim.simulate.system import Domain, HybridSystem, SolverSettings, build_system

STRIKE_SEARCH = (0.05, 1.5, 291)
"""Where the human's foot strike is looked for: (first, last, samples) in tau (s); a local minimum found on
this 5 ms grid is then refined by scipy's bounded minimizer (to about 1e-8 s)."""

_SEEDS = ((0.3, -3.5), (0.2, -3.3), (0.4, -3.8), (0.1, -3.1), (0.5, -4.0))

MEMO_SIZE = 64
"""Seeds kept per process (a few hundred bytes each). The human strike and the healthy seed depend only on the
domain's arrays (and the solver settings and engine), which a sweep over a prosthesis' parameters shares across
its designs: each is computed once per subject and process, not once per design."""
_memo: dict[tuple, np.ndarray | None] = {}


def _domain_key(domain: Domain) -> tuple:
    return (
        domain.name,
        domain.mode,
        domain.p.tobytes(),
        domain.codes.tobytes(),
        domain.coeffs.tobytes(),
        domain.ctrl.tobytes(),
    )


def _remembered(key: tuple, compute: Callable[[], np.ndarray | None]) -> np.ndarray | None:
    """``compute()`` once per ``key`` (a pure function of it), a copy each call; if it raises, nothing is kept
    and the next call computes (and raises) again."""
    if key not in _memo:
        value = compute()
        if len(_memo) >= MEMO_SIZE:
            _memo.pop(next(iter(_memo)))
        _memo[key] = value
    value = _memo[key]
    return None if value is None else value.copy()


def human_strike_time(domain: Domain) -> float:
    """The human's foot strike: the first instant in ``STRIKE_SEARCH`` at which the swing-slope function is
    most forward, i.e. its first local minimum (a periodic fit has equal minima one period apart; the global
    minimum on the grid would pick between them by rounding), refined between its grid neighbours; the grid's
    minimum if it has no interior one."""
    code, c = domain.codes[Y_NSL], domain.coeffs[Y_NSL]
    ts = np.linspace(*STRIKE_SEARCH)
    values = np.array([evaluate(code, c, t)[0] for t in ts])
    interior = np.flatnonzero((values[1:-1] < values[:-2]) & (values[1:-1] <= values[2:])) + 1
    if not interior.size:
        return float(ts[int(np.argmin(values))])
    i = interior[0]
    found = minimize_scalar(
        lambda t: evaluate(code, c, t)[0], bounds=(ts[i - 1], ts[i + 1]), method="bounded", options={"xatol": 1e-9}
    )
    return float(found.x) if found.fun <= values[i] else float(ts[i])


def zero_dynamics_strike_state(domain: Domain, tau: float) -> np.ndarray:
    """The state (8,) on the zero-dynamics surface at phase ``tau`` with the swing foot on the ground ahead.

    Knees from their human functions at ``tau``; the stance angle and the hip from h(q) = 0 and the
    swing-slope function; velocities from the functions' derivatives with the hip at v_hip (dtau/dt = 1).
    """
    p, codes, coeffs = domain.p, domain.codes, domain.coeffs
    stk, dstk, _ = evaluate(codes[Y_STK], coeffs[Y_STK], tau)
    nsl, dnsl, _ = evaluate(codes[Y_NSL], coeffs[Y_NSL], tau)
    nsk, dnsk, _ = evaluate(codes[Y_NSK], coeffs[Y_NSK], tau)

    def residual(u):
        q = np.array([u[0], stk, u[1], nsk])
        return [swing_foot_height(q, p), slope(q, p) - nsl]

    for seed in _SEEDS:
        sol, _, ok, _ = fsolve(residual, seed, full_output=True, xtol=1e-13)
        q = np.array([sol[0], stk, sol[1], nsk])
        if ok == 1 and abs(sol[0]) < math.pi / 2 and swing_foot_x(q, p) > 0.0:
            break
    else:
        raise ValueError(
            f"no configuration on the zero-dynamics surface at tau = {tau:.3f} s puts the swing "
            "foot on the ground ahead of the stance foot"
        )
    rows = np.array([hip_x_jacobian(q, p), [0.0, 1.0, 0.0, 0.0], slope_jacobian(q, p), [0.0, 0.0, 0.0, 1.0]])
    dq = np.linalg.solve(rows, [domain.ctrl[V_HIP], dstk, dnsl, dnsk])
    return np.concatenate((q, dq))


def human_strike_guess(domain: Domain) -> np.ndarray:
    """A post-impact state (8,): the zero-dynamics state at the human's foot strike, through the impact
    (remembered per domain: ``MEMO_SIZE``; raises as ``zero_dynamics_strike_state`` does, every time)."""
    found = _remembered(("strike", *_domain_key(domain)), lambda: _human_strike_guess(domain))
    assert found is not None  # the strike is a state or an error, never None
    return found


def _human_strike_guess(domain: Domain) -> np.ndarray:
    x_minus = zero_dynamics_strike_state(domain, human_strike_time(domain))
    q_plus, dq_plus = impact_map(x_minus[:4], x_minus[4:], domain.p)
    return np.concatenate((q_plus, dq_plus))


# ----------------------------------------------------------------------------------------------------
# The policy: where a design's orbit search starts

GUESS_Q0_TOL = 0.01
"""How far a design's initial_guess q0 may be from the section's (rad): it is recomputed from h(q) = 0."""


def _healthy_counterpart(resolved: ResolvedDesign) -> ResolvedDesign:
    design = resolved.design.model_copy(
        update={
            "model": "healthy",
            "prosthesis": None,
            "initial_guess": None,
            "controller": resolved.design.controller.model_copy(
                update={"construction": "override", "hip_velocity_scale": 1.0}
            ),
        }
    )
    return replace(resolved, design=design)


def design_guess(resolved: ResolvedDesign, system: HybridSystem) -> np.ndarray | None:
    """z0 (7,) of the design's own ``initial_guess`` (None without one), checked to lie on the section: q0 must
    put the swing foot on the ground (``prosim validate`` checks it as ``prosim simulate`` does).

    Raises
    ------
    DesignError
        When q0 is off the section (naming the q0 that is on it), or no q0 puts the swing foot on the ground.
    """
    guess = resolved.design.initial_guess
    if guess is None:
        return None
    x = np.concatenate((np.asarray(guess.q, float), np.asarray(guess.dq, float)))
    where = resolved.design_path or "the design"
    if np.max(np.abs(x[:4])) > math.pi:
        raise DesignError(
            f"{where}: initial_guess.q = {list(guess.q)}: an angle beyond pi rad (180 degrees); the angles are in "
            "rad (degrees? multiply by pi / 180), e.g. a run's fixed_point from result.json",
            [("initial_guess.q", "beyond pi rad")],
        )
    if np.max(np.abs(x[4:])) >= MAX_JOINT_SPEED:
        raise DesignError(
            f"{where}: initial_guess.dq = {list(guess.dq)}: a rate of {MAX_JOINT_SPEED:g} rad/s or more, where the "
            "walker counts as fallen (diverged); the rates are in rad/s (deg/s? multiply by pi / 180)",
            [("initial_guess.dq", f">= {MAX_JOINT_SPEED:g} rad/s")],
        )
    z = reduce_state(x)
    q0 = expand_state(z, system)[0]
    if not np.isfinite(q0):
        raise DesignError(
            f"{where}: initial_guess.q = {list(guess.q)}: no stance angle q0 in (-pi/2, pi/2) puts the swing foot "
            "on the ground with these q1..q3 (rad); give a post-impact state on the section (docs/model.md "
            "section 9), e.g. a run's fixed_point from result.json",
            [("initial_guess.q", "no q0 on the section")],
        )
    if not abs(q0 - x[0]) < GUESS_Q0_TOL:
        raise DesignError(
            f"{where}: initial_guess.q[0] = {x[0]:.6f} rad does not put the swing foot on the ground: the "
            f"section (docs/model.md section 9) needs q0 = {q0:.6f} rad for these q1..q3; give that value "
            "(q0 follows from h(q) = 0)",
            [("initial_guess.q", "q0 off the section")],
        )
    return z


def initial_guess(
    resolved: ResolvedDesign,
    system: HybridSystem,
    settings: SolverSettings,
    step: StepFunction,
    say: Callable[[str], None],
) -> tuple[np.ndarray, GuessSource]:
    """z0 (7,) and where it came from: the design's guess; for a prosthetic design the same subject's
    healthy gait (forward-iterated to ``SETTLE_TOL`` from the human strike); else the human-strike state
    (``human_strike_guess``)."""
    z = design_guess(resolved, system)
    if z is not None:
        return z, "design"
    if system.kind == "prosthetic":
        healthy = build_system(_healthy_counterpart(resolved))
        say("initial guess: the healthy gait of the same subject")
        try:
            z_h = reduce_state(human_strike_guess(healthy.domains[0]))
        except (ValueError, np.linalg.LinAlgError):
            z_h = None
        if z_h is not None:
            key = ("settle", *(_domain_key(d) for d in healthy.domains), z_h.tobytes(), settings, step)
            z_settled = _remembered(key, lambda: settle(healthy, z_h, settings, step))
            if z_settled is not None:
                return z_settled, "healthy gait"
    try:
        return reduce_state(human_strike_guess(system.domains[0])), "human strike"
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise DesignError(
            f"{resolved.subject_path}: no initial guess from the human functions ({exc}); give the design an "
            "initial_guess (a post-impact state on the section, docs/model.md section 9)",
            [("initial_guess", str(exc))],
        ) from exc
