"""The reference path: scipy's explicit Runge-Kutta solvers (the ones ``solve_ivp`` drives) on the generated
model evaluated with numpy, with the guard and the fall checks located on each step's dense output.

This is the oracle the compiled engine is tested against. It steps scipy's ``DOP853``/``RK45`` classes
itself, as ``solve_ivp`` does internally, because the guard is conditional (a downward zero of the swing-foot
height is a strike only with the foot ahead; behind, it is scuffing and ignored, docs/model.md section 5), which
``solve_ivp``'s event contract cannot express without restarting the solver.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import DOP853, RK45
from scipy.optimize import brentq

from prosim.control.law import control_law_into, new_workspace, step_start
from prosim.model._generated import swing_foot_x
from prosim.model.ground import N_CONTACT, contact_into, new_scratch
from prosim.simulate.events import collapse_height, monitor, reset, strike_armed
from prosim.simulate.limits import (
    DIVERGED,
    FELL_BACK,
    HIP_TOO_LOW,
    N_MONITORS,
    NO_STRIKE,
    ROLLED_OFF,
    SINGULAR,
    SINGULAR_CONDITION,
    STRIKE,
)
from prosim.simulate.results import DomainSegment, engine_segment, fall_detail
from prosim.simulate.system import Domain, SolverSettings

SOLVERS = {"DOP853": DOP853, "RK45": RK45}


def closed_loop_along(domain: Domain, xs: np.ndarray, step: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Torques (N, 4) N m and accelerations (N, 4) rad/s^2 of the closed loop at the states ``xs`` (N, 8), with
    numpy: the reference path's counterpart of ``compiled.closed_loop_along``."""
    ws = new_workspace()
    u, ddq = np.empty((len(xs), 4)), np.empty((len(xs), 4))
    for i, x in enumerate(np.asarray(xs, dtype=float)):
        control_law_into(x[:4], x[4:], domain.p, domain.mode, domain.codes, domain.coeffs, domain.ctrl, step, ws, False)
        u[i], ddq[i] = ws.u, ws.ddq
    return u, ddq


def contact_along(domain: Domain, xs: np.ndarray, step: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Torques (N, 4), accelerations (N, 4) and contact (N, N_CONTACT: ground force, swing foot's height and
    speed, prosim.model.ground) at the states ``xs`` (N, 8), with numpy: ``compiled.contact_along``'s oracle."""
    u, ddq = closed_loop_along(domain, xs, step)
    contact = np.empty((len(xs), N_CONTACT))
    J, c, Jh, dA = new_scratch()
    for i, x in enumerate(np.asarray(xs, dtype=float)):
        contact_into(x[:4], x[4:], ddq[i], domain.p, J, c, Jh, dA, contact[i])
    return u, ddq, contact


class _SingularControl(Exception):
    def __init__(self, t, x, cond):
        super().__init__(t, x, cond)
        self.t, self.x, self.cond = t, x, cond


def _closed_loop(domain: Domain, step: np.ndarray):
    p, mode, codes, coeffs, ctrl = domain.p, domain.mode, domain.codes, domain.coeffs, domain.ctrl
    counter = [0]  # evaluations
    ws = new_workspace()

    def rhs(t, x):
        counter[0] += 1
        control_law_into(x[:4], x[4:], p, mode, codes, coeffs, ctrl, step, ws, False)
        return np.concatenate((x[4:], ws.ddq))

    def check(t, x):
        """Raise _SingularControl if the decoupling matrix at the walker's state x is singular (the engines
        check every accepted step's state, not the Runge-Kutta stages)."""
        with np.errstate(divide="ignore", invalid="ignore"):  # a singular matrix's inf and NaN are the answer
            cond = control_law_into(x[:4], x[4:], p, mode, codes, coeffs, ctrl, step, ws, True)
        if not cond < SINGULAR_CONDITION:
            raise _SingularControl(t, x.copy(), cond)

    return rhs, check, counter


def _monitors(domain: Domain, drop: float):
    """The signed monitors of prosim.simulate.events by outcome code (a downward zero ends the step); the ground
    is ``drop`` below the stance foot."""
    p = domain.p
    collapse = collapse_height(p)
    return {k: (lambda x, k=k: monitor(k, x, p, collapse, drop)) for k in range(N_MONITORS)}


def _locate(f, sol, t0, t1):
    """The zero of f(sol(t)) in [t0, t1], to about machine precision in time."""
    return brentq(lambda t: f(sol(t)), t0, t1, xtol=1e-15, rtol=8.9e-16, maxiter=200)


def integrate_domain(domain: Domain, x0: np.ndarray, settings: SolverSettings, drop: float = 0.0) -> DomainSegment:
    """Integrate one domain from its post-impact state ``x0`` (8,) to its guard, or to a fall.

    ``drop`` puts the ground that far below the stance foot for this step (a step down; 0 on level ground).

    At the strike the impact map and the relabeling are applied: ``x_plus`` is the next domain's initial
    state in its own labels.
    """
    x0 = np.asarray(x0, dtype=float)
    p = domain.p
    step = step_start(x0, p, domain.codes, domain.coeffs, domain.ctrl)
    rhs, check, counter = _closed_loop(domain, step)
    monitors = _monitors(domain, drop)
    ts, xs = [0.0], [x0.copy()]

    def finish(status, t, x, detail=""):
        ts.append(t)
        xs.append(x)
        struck = status == STRIKE
        return engine_segment(
            domain.name,
            status,
            np.array(ts),
            np.array(xs),
            float(t),
            x,
            reset(x, p) if struck else None,
            step,
            float(swing_foot_x(x[:4], p)) if struck else float("nan"),
            counter[0],
            detail,
        )

    for outcome in (FELL_BACK, HIP_TOO_LOW, DIVERGED, ROLLED_OFF):
        if monitors[outcome](x0) < 0.0:
            ts.pop()
            xs.pop()
            return finish(outcome, 0.0, x0.copy(), fall_detail(outcome, 0.0, 0.0, settings.max_step_time))

    try:
        check(0.0, x0)
        solver = SOLVERS[settings.method](
            rhs, 0.0, x0, settings.max_step_time, rtol=settings.rtol, atol=settings.atol, max_step=settings.max_step
        )
    except _SingularControl as exc:
        return finish(SINGULAR, exc.t, exc.x, fall_detail(SINGULAR, exc.t, exc.cond, settings.max_step_time))
    values = {k: f(x0) for k, f in monitors.items()}
    while True:
        t_old = solver.t
        try:
            message = solver.step()
            if solver.status != "failed":
                check(solver.t, solver.y)
        except _SingularControl as exc:
            return finish(SINGULAR, exc.t, exc.x, fall_detail(SINGULAR, exc.t, exc.cond, settings.max_step_time))
        except (FloatingPointError, np.linalg.LinAlgError) as exc:
            return finish(DIVERGED, solver.t, solver.y.copy(), f"{type(exc).__name__}: {exc}")
        if solver.status == "failed":
            return finish(DIVERGED, solver.t, solver.y.copy(), f"the integrator failed: {message}")
        x_new = solver.y
        if not np.all(np.isfinite(x_new)):
            return finish(DIVERGED, solver.t, solver.y.copy(), "the state is no longer finite")
        new_values = {k: f(x_new) for k, f in monitors.items()}
        sol = None
        events = []
        for k in monitors:
            if values[k] > 0.0 and new_values[k] <= 0.0:
                if sol is None:
                    sol = solver.dense_output()
                try:
                    t_event = _locate(monitors[k], sol, t_old, solver.t)
                except ValueError:  # no sign change on the interpolant after all (rounding): not an event
                    continue
                x_event = sol(t_event)
                if k == STRIKE and not strike_armed(x_event, p):
                    continue  # scuffing: the foot dips while still behind, ignored (docs/model.md section 5)
                events.append((t_event, k, x_event))
        values = new_values
        if events:
            t_event, k, x_event = min(events, key=lambda e: e[0])
            return finish(k, t_event, x_event)
        ts.append(solver.t)
        xs.append(x_new.copy())
        if solver.status == "finished":
            ts.pop()
            xs.pop()
            return finish(
                NO_STRIKE, solver.t, x_new.copy(), fall_detail(NO_STRIKE, solver.t, 0.0, settings.max_step_time)
            )
