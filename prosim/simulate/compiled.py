"""The compiled engine: a whole step in compiled code, one integration call per domain.

One module on purpose (over 450 lines): the integrator, its event location and the kernels compiled beside it
share numba's cache and its no-runtime rules.

The same generated model terms and the same control law as the reference path (they are ``jitable``), an
explicit adaptive Runge-Kutta integrator that mirrors scipy's ``DOP853`` and ``RK45`` (the same tableaux, the
same error norms, the same step-size control and initial step), the guard with the scuffing rule and the fall
checks located on the step's dense output by Brent's method (scipy's ``brentq`` algorithm, to about machine
precision in time), then the impact and the relabeling (a second, small compiled call). Nothing raises
inside compiled code: the integration call returns a status code (``STATUS``).

The integration loop (``_integrate_core``) is compiled with numba's runtime off (``_nrt=False``): it allocates
nothing and, above all, does no reference counting. With the runtime on, every array view and every array
passed between the inlined helpers costs an atomic increment and decrement; profiled with ``perf``, those two
instructions took about two thirds of the loop's time. ``_integrate`` (Python) allocates the scratch once per
domain and applies the impact (compiled apart, with the runtime) after the loop. A compiled wrapper was tried:
it saved about 10 us a domain (0.5 ms a P1 design) but the first compile grew from 15 s to 23 s (numba
optimizes the loop again as part of its caller).

The decoupling matrix's condition number is checked at the walker's states (the start and every accepted
step), not at the Runge-Kutta stages, in both engines.

Every function is a module-level ``@njit(cache=True)``: the first process compiles (``benchmarks/run.py``'s
``first_compile_s``: 138 compilations of numba's, most of the time in LLVM) and writes numba's cache into
``prosim._jit.engine_cache_dir()`` (a folder keyed on the engine's sources); later processes load it. Every
compiled entry point runs without numba's runtime but the impact (``_reset``), so that the functions they share
are compiled once, not once per runtime setting.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from prosim._jit import JIT_OPTIONS, NO_RUNTIME, use_engine_cache
from prosim.control.law import (
    EPS,
    KD,
    KP,
    N_CTRL,
    N_STEP,
    U_MAX,
    V_HIP,
    V_TARGET,
    control_law_into,
    new_workspace,
    step_start_into,
)
from prosim.model._generated import N_PARAMS, swing_foot_x
from prosim.model.ground import N_CONTACT, contact_into, new_scratch
from prosim.simulate.events import collapse_height, monitor, reset_into, strike_armed
from prosim.simulate.limits import (
    DIVERGED,
    N_MONITORS,
    NO_STRIKE,
    SINGULAR,
    SINGULAR_CONDITION,
    STATUS,
    STRIKE,
)

# DOP853: 12 stages + 1 (FSAL), 3 extra stages for the dense output; Dormand-Prince 5(4) (RK45), as scipy's
from prosim.simulate.tableaux import DOP853_A as _DOP_A
from prosim.simulate.tableaux import DOP853_B as _DOP_B
from prosim.simulate.tableaux import DOP853_D as _DOP_D
from prosim.simulate.tableaux import DOP853_E3 as _DOP_E3
from prosim.simulate.tableaux import DOP853_E5 as _DOP_E5
from prosim.simulate.tableaux import DOP853_INTERPOLATOR_POWER as _DOP_POWER
from prosim.simulate.tableaux import DOP853_N_STAGES as _DOP_NS
from prosim.simulate.tableaux import DOP853_N_STAGES_EXTENDED as _DOP_NEXT
from prosim.simulate.tableaux import RK45_A as _RK_A
from prosim.simulate.tableaux import RK45_B as _RK_B
from prosim.simulate.tableaux import RK45_E as _RK_E
from prosim.simulate.tableaux import RK45_N_STAGES as _RK_NS
from prosim.simulate.tableaux import RK45_P as _RK_P

CACHE_DIR = use_engine_cache()  # before any @njit(cache=True, ...) below

_FULL = len(STATUS)
"""``_integrate_core``'s own status beyond the outcomes of prosim.simulate.limits: the recording ran out."""

DOP853, RK45 = 0, 1
METHODS = {"DOP853": DOP853, "RK45": RK45}

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0

_CHECK, _NO_CHECK = 1.0, 0.0
"""``_rhs``'s ``check`` flag, a float on purpose: numba specializes a compiled function called with a literal
``True`` and a literal ``False`` twice, and ``_rhs`` carries the whole closed loop."""


@njit(cache=True, **NO_RUNTIME)
def _rhs(x, p, mode, codes, coeffs, ctrl, step, ws, out, check):
    """dx/dt into ``out`` (``ws`` the closed loop's workspace); returns the decoupling matrix's condition number
    if ``check`` (at states of the walker), else 0 (at the Runge-Kutta stages)."""
    cond = control_law_into(x[:4], x[4:], p, mode, codes, coeffs, ctrl, step, ws, check != 0.0)
    for j in range(4):
        out[j] = x[4 + j]
        out[4 + j] = ws.ddq[j]
    return cond


@njit(cache=True, **NO_RUNTIME)
def _rms_scaled(v, scale):
    """rms(v / scale) (scipy's norm in select_initial_step)."""
    acc = 0.0
    for j in range(v.size):
        acc += (v[j] / scale[j]) ** 2
    return math.sqrt(acc / v.size)


@njit(cache=True, **NO_RUNTIME)
def _finite(v):
    for j in range(v.size):
        if not np.isfinite(v[j]):
            return False
    return True


@njit(cache=True, **NO_RUNTIME)
def _dense_eval(method, t, t_old, h, y_old, F, out):
    """The step's interpolant at t (scipy's Dop853DenseOutput / RkDenseOutput)."""
    x = (t - t_old) / h
    n = y_old.size
    if method == DOP853:
        for j in range(n):
            out[j] = 0.0
        m = F.shape[0]
        for i in range(m):
            f = F[m - 1 - i]
            for j in range(n):
                out[j] += f[j]
                out[j] *= x if i % 2 == 0 else 1.0 - x
        for j in range(n):
            out[j] += y_old[j]
    else:
        order = F.shape[1] - 1
        for j in range(n):
            acc = 0.0
            pw = 1.0
            for i in range(order + 1):
                pw *= x
                acc += F[j, i] * pw
            out[j] = h * acc + y_old[j]


@njit(cache=True, **NO_RUNTIME)
def _brent(k, t_a, t_b, method, t_old, h, y_old, F, p, collapse, drop, buf):
    """Zero of the k-th monitor on the interpolant in [t_a, t_b] (scipy's brentq, xtol 1e-15, rtol 8.9e-16)."""
    xtol, rtol = 1e-15, 8.9e-16
    xpre, xcur = t_a, t_b
    _dense_eval(method, xpre, t_old, h, y_old, F, buf)
    fpre = monitor(k, buf, p, collapse, drop)
    _dense_eval(method, xcur, t_old, h, y_old, F, buf)
    fcur = monitor(k, buf, p, collapse, drop)
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    for _ in range(200):
        if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2.0
        sbis = (xblk - xcur) / 2.0
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre, scur = sbis, sbis
        else:
            spre, scur = sbis, sbis
        xpre, fpre = xcur, fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0.0 else -delta
        _dense_eval(method, xcur, t_old, h, y_old, F, buf)
        fcur = monitor(k, buf, p, collapse, drop)
    return xcur


# rows of the core's vector scratch V (N_VECTORS, 8)
_Y, _F, _F1, _Y_NEW, _F_NEW, _STAGE, _BUF, _Y_OLD, _F_OLD, _X_END, _SCALE, _VALUES, _NEW_VALUES = range(13)
N_VECTORS = 13
_T_END, _NFEV, _COUNT, _COND = range(4)


@njit(cache=True, **NO_RUNTIME)
def _integrate_core(x0, p, mode, codes, coeffs, ctrl, method, rtol, atol, t_bound, max_step, record, drop, step, bufs):
    """The integration loop of ``integrate``, compiled without numba's reference counting (no allocation, no
    array reference counts in the hot path: about 3x faster than the same code with them).

    ``bufs`` holds every array it writes: (ws, K, F, V, ts, xs, info), allocated by ``_integrate``. Returns the
    status (``STATUS``, or ``_FULL`` when the recording buffers ``ts``/``xs`` ran out: the caller grows them and
    runs again); ``info`` receives (t_end, nfev, count, cond) and ``V[_X_END]`` the state at the end.
    """
    ws, K, F, V, ts, xs, info = bufs
    n = 8
    collapse = collapse_height(p)
    cap = ts.size
    ts[0] = 0.0
    for j in range(n):
        xs[0, j] = x0[j]
        V[_X_END, j] = x0[j]
    count = 1
    nfev = 0
    info[_T_END], info[_NFEV], info[_COUNT], info[_COND] = 0.0, 0.0, 1.0, 0.0

    for k in range(1, N_MONITORS):  # a fall already at the start
        if monitor(k, x0, p, collapse, drop) < 0.0:
            return k

    if method == DOP853:
        ns, A, B = _DOP_NS, _DOP_A, _DOP_B
        err_exp = -1.0 / 8.0
        order = 7
    else:
        ns, A, B = _RK_NS, _RK_A, _RK_B
        err_exp = -1.0 / 5.0
        order = 4

    y, f, f1, y_new, f_new = V[_Y], V[_F], V[_F1], V[_Y_NEW], V[_F_NEW]
    stage, buf, y_old, f_old, scale = V[_STAGE], V[_BUF], V[_Y_OLD], V[_F_OLD], V[_SCALE]
    values, new_values = V[_VALUES], V[_NEW_VALUES]
    for j in range(n):
        y[j] = x0[j]
    cond = _rhs(y, p, mode, codes, coeffs, ctrl, step, ws, f, _CHECK)
    nfev += 1
    info[_NFEV] = nfev
    if not cond < SINGULAR_CONDITION:
        info[_COND] = cond
        return SINGULAR

    # scipy's select_initial_step
    t = 0.0
    for j in range(n):
        scale[j] = atol + abs(y[j]) * rtol
    d0 = _rms_scaled(y, scale)
    d1 = _rms_scaled(f, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_bound)
    for j in range(n):
        stage[j] = y[j] + h0 * f[j]
    _rhs(stage, p, mode, codes, coeffs, ctrl, step, ws, f1, _NO_CHECK)
    nfev += 1
    for j in range(n):
        buf[j] = f1[j] - f[j]
    d2 = _rms_scaled(buf, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (order + 1))
    h_abs = min(100.0 * h0, h1, t_bound, max_step)

    for k in range(N_MONITORS):
        values[k] = monitor(k, y, p, collapse, drop)

    while True:
        # one accepted step of scipy's RungeKutta._step_impl
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        accepted = False
        rejected = False
        h = 0.0
        t_new = t
        while not accepted:
            if h_abs < min_step:
                info[_T_END], info[_NFEV], info[_COUNT] = t, nfev, count
                for j in range(n):
                    V[_X_END, j] = y[j]
                return DIVERGED
            t_new = t + h_abs
            if t_new - t_bound > 0.0:
                t_new = t_bound
            h = t_new - t
            h_abs = abs(h)
            for j in range(n):
                K[0, j] = f[j]
            for s in range(1, ns):  # stage s: y + h sum_r A[s, r] K[r] (state-wise inner loops vectorize)
                for j in range(n):
                    buf[j] = 0.0
                for r in range(s):
                    a = A[s, r]
                    if a != 0.0:  # about a quarter of DOP853's coefficients are zero
                        for j in range(n):
                            buf[j] += a * K[r, j]
                for j in range(n):
                    stage[j] = y[j] + buf[j] * h
                _rhs(stage, p, mode, codes, coeffs, ctrl, step, ws, K[s], _NO_CHECK)
                nfev += 1
            for j in range(n):
                buf[j] = 0.0
            for r in range(ns):
                b = B[r]
                if b != 0.0:
                    for j in range(n):
                        buf[j] += b * K[r, j]
            for j in range(n):
                y_new[j] = y[j] + h * buf[j]
            cond = _rhs(y_new, p, mode, codes, coeffs, ctrl, step, ws, f_new, _CHECK)  # checked if accepted
            nfev += 1
            for j in range(n):
                K[ns, j] = f_new[j]
            # scipy's error norms
            if method == DOP853:
                e5 = 0.0
                e3 = 0.0
                for j in range(n):
                    per_sc = 1.0 / (atol + max(abs(y[j]), abs(y_new[j])) * rtol)
                    a5 = 0.0
                    a3 = 0.0
                    for r in range(ns + 1):
                        a5 += K[r, j] * _DOP_E5[r]
                        a3 += K[r, j] * _DOP_E3[r]
                    e5 += (a5 * per_sc) ** 2
                    e3 += (a3 * per_sc) ** 2
                if e5 == 0.0 and e3 == 0.0:
                    error_norm = 0.0
                else:
                    error_norm = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            else:
                acc2 = 0.0
                for j in range(n):
                    sc = atol + max(abs(y[j]), abs(y_new[j])) * rtol
                    a = 0.0
                    for r in range(ns + 1):
                        a += K[r, j] * _RK_E[r]
                    acc2 += (a * h / sc) ** 2
                error_norm = math.sqrt(acc2 / n)
            if not np.isfinite(error_norm):  # as scipy: a NaN or inf stage rejects the step, which shrinks by
                h_abs *= MIN_FACTOR  # MIN_FACTOR (max(0.2, nan) is 0.2 in Python) until min_step ends it
                rejected = True
            elif error_norm < 1.0:
                if error_norm == 0.0:
                    factor = MAX_FACTOR
                else:
                    factor = min(MAX_FACTOR, SAFETY * error_norm**err_exp)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                accepted = True
            else:
                h_abs *= max(MIN_FACTOR, SAFETY * error_norm**err_exp)
                rejected = True

        info[_NFEV] = nfev
        if not cond < SINGULAR_CONDITION:
            info[_T_END], info[_COUNT], info[_COND] = t_new, count, cond
            for j in range(n):
                V[_X_END, j] = y_new[j]
            return SINGULAR
        t_old = t
        for j in range(n):
            y_old[j] = y[j]
            f_old[j] = f[j]
            y[j] = y_new[j]
            f[j] = f_new[j]
        t = t_new
        if not _finite(y):
            info[_T_END], info[_COUNT] = t, count
            for j in range(n):
                V[_X_END, j] = y[j]
            return DIVERGED

        for k in range(N_MONITORS):
            new_values[k] = monitor(k, y, p, collapse, drop)
        have_dense = False
        best_k = -1
        best_t = np.inf
        for k in range(N_MONITORS):
            if values[k] > 0.0 and new_values[k] <= 0.0:
                if not have_dense:
                    if method == DOP853:
                        for s in range(ns + 1, _DOP_NEXT):
                            for j in range(n):
                                acc = 0.0
                                for r in range(s):
                                    acc += K[r, j] * A[s, r]
                                stage[j] = y_old[j] + acc * h
                            _rhs(stage, p, mode, codes, coeffs, ctrl, step, ws, K[s], _NO_CHECK)
                            nfev += 1
                        for j in range(n):
                            dy = y[j] - y_old[j]
                            F[0, j] = dy
                            F[1, j] = h * f_old[j] - dy
                            F[2, j] = 2.0 * dy - h * (f[j] + f_old[j])
                        for i in range(F.shape[0] - 3):
                            for j in range(n):
                                acc = 0.0
                                for r in range(_DOP_NEXT):
                                    acc += _DOP_D[i, r] * K[r, j]
                                F[3 + i, j] = h * acc
                    else:
                        for j in range(n):
                            for i in range(_RK_P.shape[1]):
                                acc = 0.0
                                for r in range(ns + 1):
                                    acc += K[r, j] * _RK_P[r, i]
                                F[j, i] = acc
                    have_dense = True
                t_ev = _brent(k, t_old, t, method, t_old, h, y_old, F, p, collapse, drop, buf)
                if k == STRIKE:
                    _dense_eval(method, t_ev, t_old, h, y_old, F, buf)
                    if not strike_armed(buf, p):
                        continue  # scuffing: the foot dips while still behind (docs/model.md section 5)
                if t_ev < best_t:
                    best_t, best_k = t_ev, k
        for k in range(N_MONITORS):
            values[k] = new_values[k]
        info[_NFEV] = nfev
        end = -1
        if best_k >= 0:
            _dense_eval(method, best_t, t_old, h, y_old, F, V[_X_END])
            end = best_k
        elif t == t_bound:
            best_t = t
            for j in range(n):
                V[_X_END, j] = y[j]
            end = NO_STRIKE
        if end >= 0 or record:
            if not record:
                count = 1  # keep only the ends
            if count >= cap:
                return _FULL
            ts[count] = best_t if end >= 0 else t
            for j in range(n):
                xs[count, j] = V[_X_END, j] if end >= 0 else y[j]
            count += 1
            info[_COUNT] = count
        if end >= 0:
            info[_T_END] = best_t
            return end


def _buffers(method, capacity):
    """Fresh scratch for ``_integrate_core``: (ws, K, F, V, ts, xs, info)."""
    n = 8
    if method == DOP853:
        K = np.empty((_DOP_NEXT, n))
        F = np.empty((_DOP_POWER, n))
    else:
        K = np.empty((_RK_NS + 1, n))
        F = np.empty((n, _RK_P.shape[1]))
    return (new_workspace(), K, F, np.zeros((N_VECTORS, n)), np.empty(capacity), np.empty((capacity, n)), np.zeros(4))


@njit(cache=True, **NO_RUNTIME)
def _step_start_into(x0, p, codes, coeffs, ctrl, ws, step):
    """prosim.control.law.step_start, compiled: what the post-impact state ``x0`` fixes for the step, into
    ``step`` (``ws`` its scratch)."""
    step_start_into(x0, p, codes, coeffs, ctrl, ws, step)


@njit(cache=True, **JIT_OPTIONS)
def _reset(x_end, p):
    """The edge's reset (``prosim.simulate.events.reset_into``): the post-impact, relabeled state (8,) from the
    state at the strike."""
    x_plus = np.empty(8)
    reset_into(x_end, p, x_plus)
    return x_plus


def _integrate(x0, p, mode, codes, coeffs, ctrl, method, rtol, atol, t_bound, max_step, record, drop, capacity):
    """``integrate`` with the recording's first capacity: the scratch, the loop (rerun with room when the
    recording fills), the impact (see the module's docstring for why this is Python)."""
    bufs = _buffers(method, capacity)
    step = np.empty(N_STEP)
    _step_start_into(x0, p, codes, coeffs, ctrl, bufs[0], step)
    while True:
        status = _integrate_core(
            x0, p, mode, codes, coeffs, ctrl, method, rtol, atol, t_bound, max_step, record, drop, step, bufs
        )
        if status != _FULL:
            break
        capacity *= 2  # rare: more accepted steps than expected; run again with room (same result)
        bufs = _buffers(method, capacity)
    V, ts, xs, info = bufs[3], bufs[4], bufs[5], bufs[6]
    count = int(info[_COUNT])
    x_end = V[_X_END].copy()
    x_plus = _reset(x_end, p) if status == STRIKE else np.full(8, np.nan)
    return status, info[_T_END], x_end, x_plus, int(info[_NFEV]), ts[:count], xs[:count], step, info[_COND]


def integrate(x0, p, mode, codes, coeffs, ctrl, method, rtol, atol, t_bound, max_step, record, drop):
    """Integrate one domain from its post-impact state to its guard or a fall, and apply the impact.

    Parameters
    ----------
    x0 : (8,) post-impact state; p, mode, codes, coeffs, ctrl : the domain's arrays (prosim.control.law)
    method : DOP853 or RK45; rtol, atol : tolerances; t_bound : the step's time limit (s)
    max_step : the largest integrator step (s); record : keep the accepted steps (else only the ends)
    drop : how far below the stance foot the ground is for this step (m; 0 on level ground)

    Returns
    -------
    status : int (STATUS); t_end : float; x_end : (8,) state at the event; x_plus : (8,) post-impact,
    relabeled state (strike only); nfev : int; ts : (N,), xs : (N, 8) the accepted steps, event included;
    step : (N_STEP,) what the step's start fixes (prosim.control.law.step_start)
    info : float (the condition number for ``singular_control``, else 0)
    """
    x0 = np.ascontiguousarray(x0, dtype=np.float64)
    capacity = int(4 * t_bound / max_step) + 64 if record else 2
    return _integrate(x0, p, mode, codes, coeffs, ctrl, method, rtol, atol, t_bound, max_step, record, drop, capacity)


def integrate_domain(domain, x0, settings, record: bool = True, drop: float = 0.0):
    """The compiled engine behind the reference path's interface: a ``DomainSegment`` for one domain."""
    from prosim.simulate.results import engine_segment, fall_detail

    x0 = np.ascontiguousarray(x0, dtype=np.float64)
    status, t_end, x_end, x_plus, nfev, ts, xs, step, info = integrate(
        x0,
        domain.p,
        domain.mode,
        domain.codes,
        domain.coeffs,
        domain.ctrl,
        METHODS[settings.method],
        settings.rtol,
        settings.atol,
        settings.max_step_time,
        settings.max_step,
        record,
        drop,
    )
    struck = status == STRIKE
    return engine_segment(
        domain.name,
        status,
        ts,
        xs,
        float(t_end),
        x_end,
        x_plus if struck else None,
        step,
        float(swing_foot_x(x_end[:4], domain.p)) if struck else float("nan"),
        int(nfev),
        "" if struck else fall_detail(status, float(t_end), float(info), settings.max_step_time),
    )


def warm_up() -> None:
    """Compile (or load from the cache) every function of the engine (what
    ``prosim.simulate.engines.compile_forecast`` checks) by integrating a short stretch of a toy domain, applying
    the impact and evaluating the contact kernel along it."""
    p = np.zeros(N_PARAMS)  # point feet: the arc feet's code is compiled all the same (it is in the same functions)
    p[:18] = [60.0, 5.0, 0.4, 0.5, 0.0, 9.0, 0.4, 0.5, 0.0, 9.0, 0.4, 0.5, 0.0, 5.0, 0.4, 0.5, 0.0, 9.81]
    codes = np.array([0, 1, 1, 2], dtype=np.int64)
    coeffs = np.array(
        [[0.0, 1.0, 0.0, 0.0], [0.1, 13.0, 1.57, -0.25], [-0.4, 7.5, -2.45, -0.12], [-1.0, 0.24, 0.12, -0.15]]
    )
    ctrl = np.zeros(N_CTRL)
    ctrl[[V_HIP, V_TARGET, EPS, KP, KD]] = 1.0, 1.0, 0.02, 1000.0, 50.0
    ctrl[U_MAX : U_MAX + 4] = np.inf
    x0 = np.array([-0.37, -0.15, -2.33, -0.27, 6.0, -11.0, 3.9, -4.4])
    integrate(x0, p, 0, codes, coeffs, ctrl, DOP853, 1e-6, 1e-8, 0.01, 0.02, True, 0.0)
    _reset(x0.copy(), p)  # the impact: the stretch above ends before the strike, and every function is compiled
    closed_loop_many(x0.reshape(1, 8), p, 0, codes, coeffs, ctrl, np.zeros(N_STEP))  # the contact kernel


def closed_loop_many(xs, p, mode, codes, coeffs, ctrl, step):
    """Torques (N, 4) and accelerations (N, 4) of the closed loop at the states ``xs`` (N, 8): the contact
    kernel's, its ground forces dropped (one compiled kernel, not two: 3 s less of the first compile for a few
    operations a state)."""
    n = xs.shape[0]
    u, ddq, contact = np.empty((n, 4)), np.empty((n, 4)), np.empty((n, N_CONTACT))
    _contact_many_into(xs, p, mode, codes, coeffs, ctrl, step, new_workspace(), new_scratch(), u, ddq, contact)
    return u, ddq


def closed_loop_along(domain, xs, step):
    """``closed_loop_many`` for a ``Domain``: (torques (N, 4) N m, accelerations (N, 4) rad/s^2)."""
    xs = np.ascontiguousarray(xs, dtype=np.float64)
    step = np.ascontiguousarray(step, dtype=np.float64)
    return closed_loop_many(xs, domain.p, domain.mode, domain.codes, domain.coeffs, domain.ctrl, step)


@njit(cache=True, **NO_RUNTIME)
def _contact_many_into(xs, p, mode, codes, coeffs, ctrl, step, ws, scratch, u, ddq, contact):
    """The closed loop's torques ``u`` (N, 4) and accelerations ``ddq`` (N, 4) at the states ``xs`` (N, 8) and, at
    each, the ground force and the swing foot's height and speed (prosim.model.ground.contact_into, ``scratch``
    its ``new_scratch``) into ``contact`` (N, N_CONTACT); compiled like the integration loop (no reference
    counting)."""
    J, c, Jh, dA = scratch
    for i in range(xs.shape[0]):
        control_law_into(xs[i, :4], xs[i, 4:], p, mode, codes, coeffs, ctrl, step, ws, False)
        for j in range(4):
            u[i, j] = ws.u[j]
            ddq[i, j] = ws.ddq[j]
        contact_into(xs[i, :4], xs[i, 4:], ws.ddq, p, J, c, Jh, dA, contact[i])


def contact_along(domain, xs, step):
    """Torques (N, 4), accelerations (N, 4) and contact (N, N_CONTACT) of a ``Domain``'s closed loop at the
    states ``xs`` (N, 8)."""
    xs = np.ascontiguousarray(xs, dtype=np.float64)
    n = xs.shape[0]
    u, ddq, contact = np.empty((n, 4)), np.empty((n, 4)), np.empty((n, N_CONTACT))
    d = domain
    ws, scratch = new_workspace(), new_scratch()
    step = np.ascontiguousarray(step, dtype=np.float64)
    _contact_many_into(xs, d.p, d.mode, d.codes, d.coeffs, d.ctrl, step, ws, scratch, u, ddq, contact)
    return u, ddq, contact
