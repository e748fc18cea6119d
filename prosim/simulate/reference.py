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

from prosim.control.law import control_law_into, new_workspace
from prosim.model._generated import hip_x, hip_x_jacobian, hip_z, swing_foot_height, swing_foot_x
from prosim.model.impact import impact_map
from prosim.model.parameters import stance_leg_length
from prosim.simulate.limits import FOOT_AHEAD, MAX_JOINT_SPEED, SINGULAR_CONDITION
from prosim.simulate.results import STRIKE, DomainSegment, Fall
from prosim.simulate.system import Domain, SolverSettings

SOLVERS = {"DOP853": DOP853, "RK45": RK45}


def closed_loop_along(domain: Domain, xs: np.ndarray, p0: float) -> tuple[np.ndarray, np.ndarray]:
    """Torques (N, 4) N m and accelerations (N, 4) rad/s^2 of the closed loop at the states ``xs`` (N, 8), with
    numpy: the reference path's counterpart of ``compiled.closed_loop_along``."""
    ws = new_workspace()
    u, ddq = np.empty((len(xs), 4)), np.empty((len(xs), 4))
    for i, x in enumerate(np.asarray(xs, dtype=float)):
        control_law_into(x[:4], x[4:], domain.p, domain.mode, domain.codes, domain.coeffs, domain.ctrl, p0, ws, False)
        u[i], ddq[i] = ws.u, ws.ddq
    return u, ddq


class _SingularControl(Exception):
    def __init__(self, t, x, cond):
        super().__init__(t, x, cond)
        self.t, self.x, self.cond = t, x, cond


def _closed_loop(domain: Domain, p0: float):
    p, mode, codes, coeffs, ctrl = domain.p, domain.mode, domain.codes, domain.coeffs, domain.ctrl
    counter = [0]  # evaluations
    ws = new_workspace()

    def rhs(t, x):
        counter[0] += 1
        control_law_into(x[:4], x[4:], p, mode, codes, coeffs, ctrl, p0, ws, False)
        return np.concatenate((x[4:], ws.ddq))

    def check(t, x):
        """Raise _SingularControl if the decoupling matrix at the walker's state x is singular (the engines
        check every accepted step's state, not the Runge-Kutta stages)."""
        with np.errstate(divide="ignore", invalid="ignore"):  # a singular matrix's inf and NaN are the answer
            cond = control_law_into(x[:4], x[4:], p, mode, codes, coeffs, ctrl, p0, ws, True)
        if not cond < SINGULAR_CONDITION:
            raise _SingularControl(t, x.copy(), cond)

    return rhs, check, counter


def _monitors(domain: Domain, drop: float):
    """Signed functions of the state whose downward zero ends the step, by outcome (docs/model.md section 5); the
    ground is ``drop`` below the stance foot."""
    p = domain.p
    half_leg = 0.5 * stance_leg_length(p)
    return {
        STRIKE: lambda x: swing_foot_height(x[:4], p) + drop,
        "fell_back": lambda x: hip_x_jacobian(x[:4], p) @ x[4:],
        "hip_too_low": lambda x: hip_z(x[:4], p) - half_leg,
        "diverged": lambda x: MAX_JOINT_SPEED - np.max(np.abs(x[4:])),
    }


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
    p0 = float(hip_x(x0[:4], p))
    rhs, check, counter = _closed_loop(domain, p0)
    monitors = _monitors(domain, drop)
    ts, xs = [0.0], [x0.copy()]

    def finish(status, t, x, detail=""):
        ts.append(t)
        xs.append(x)
        t_arr, x_arr = np.array(ts), np.array(xs)
        if status == STRIKE:
            q_plus, dq_plus = impact_map(x[:4], x[4:], p)
            x_plus = np.concatenate((q_plus, dq_plus))
            return DomainSegment(
                domain.name, t_arr, x_arr, STRIKE, None, x.copy(), x_plus, p0, float(swing_foot_x(x[:4], p)), counter[0]
            )
        fall = Fall(status, domain.name, float(t), x.copy(), detail)
        return DomainSegment(domain.name, t_arr, x_arr, status, fall, None, None, p0, float("nan"), counter[0])

    for reason in ("fell_back", "hip_too_low", "diverged"):
        if monitors[reason](x0) < 0.0:
            ts.pop()
            xs.pop()
            return finish(reason, 0.0, x0.copy(), "already at the step's start")

    try:
        check(0.0, x0)
        solver = SOLVERS[settings.method](
            rhs, 0.0, x0, settings.max_step_time, rtol=settings.rtol, atol=settings.atol, max_step=settings.max_step
        )
    except _SingularControl as exc:
        return finish("singular_control", exc.t, exc.x, f"condition number {exc.cond:.3g}")
    values = {k: f(x0) for k, f in monitors.items()}
    while True:
        t_old = solver.t
        try:
            message = solver.step()
            if solver.status != "failed":
                check(solver.t, solver.y)
        except _SingularControl as exc:
            return finish("singular_control", exc.t, exc.x, f"condition number {exc.cond:.3g}")
        except (FloatingPointError, np.linalg.LinAlgError) as exc:
            return finish("diverged", solver.t, solver.y.copy(), f"{type(exc).__name__}: {exc}")
        if solver.status == "failed":
            return finish("diverged", solver.t, solver.y.copy(), f"the integrator failed: {message}")
        x_new = solver.y
        if not np.all(np.isfinite(x_new)):
            return finish("diverged", solver.t, solver.y.copy(), "the state is no longer finite")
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
                if k == STRIKE and swing_foot_x(x_event[:4], p) <= FOOT_AHEAD:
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
            return finish("no_strike", solver.t, x_new.copy(), f"no strike within {settings.max_step_time:g} s")
