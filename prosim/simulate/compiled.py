"""The compiled engine: a whole step in C, one call per domain (prosim/simulate/c/, built by
prosim.simulate.build with the machine's C compiler at first use and loaded with ctypes).

The same generated model terms (tools/generate_model.py writes them as Python and as C from one derivation) and
the same control law as the reference path (``closed_loop.c`` ports prosim/control/law.py statement by
statement), an explicit adaptive Runge-Kutta integrator that mirrors scipy's ``DOP853`` and ``RK45`` (the same
tableaux, the same error norms, the same step-size control and initial step), the guard with the scuffing rule
and the fall checks located on the step's dense output by Brent's method (scipy's ``brentq`` algorithm, to
about machine precision in time), then the impact and the relabeling (a second, small call). Nothing raises
inside the engine: the integration returns a status code (``STATUS``) and allocates nothing; this module
allocates the recording once per domain and grows it in the rare case that it runs out.

The decoupling matrix's condition number is checked at the walker's states (the start and every accepted
step), not at the Runge-Kutta stages, in both engines.

In 0.1 this engine was numba-compiled Python (the same code as the reference path's): 138 compilations and
about a minute on 2 cores at the first run of every new checkout. The C engine builds in a few seconds and
computes the same numbers: on the 30 shipped designs its orbits, radii and metrics equal the numba engine's.
"""

from __future__ import annotations

import contextlib
import ctypes
import weakref
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from prosim.control.forms import FORMS, N_COEFFS
from prosim.control.law import EPS, KD, KP, N_CTRL, N_ROW, N_STEP, U_MAX, V_HIP, V_TARGET
from prosim.model._generated import FOOT_ON, N_PARAMS, P_STANCE_FOOT, P_SWING_FOOT, swing_foot_x
from prosim.model.ground import N_CONTACT
from prosim.simulate import build
from prosim.simulate.build import DOP853, RK45
from prosim.simulate.limits import STATUS, STRIKE

_FULL = len(STATUS)
"""The engine's own status beyond the outcomes of prosim.simulate.limits: the recording ran out."""

METHODS = {"DOP853": DOP853, "RK45": RK45}

ENGINE_VERSION = 1
"""The interface of ``engine.c`` this module calls (``prosim_engine_version``)."""

_P = ctypes.c_void_p
_L = ctypes.c_long
_D = ctypes.c_double


def _load_library(path: Path) -> ctypes.CDLL:
    """Load the engine library at ``path`` and declare its entry points."""
    lib = ctypes.CDLL(str(path))
    lib.prosim_engine_version.restype = ctypes.c_int
    if lib.prosim_engine_version() != ENGINE_VERSION:  # pragma: no cover - a library from another interface
        raise build.EngineBuildError(
            "the built engine's interface does not match this prosim; remove " + str(build.engine_dir())
        )
    lib.prosim_integrate.restype = ctypes.c_int
    lib.prosim_integrate.argtypes = [_P, _P, _L, _P, _P, _P, _L, _D, _D, _D, _D, _L, _D, _L, _P, _P, _P, _P, _P]
    lib.prosim_step_start.restype = None
    lib.prosim_step_start.argtypes = [_P, _P, _P, _P, _P, _P]
    lib.prosim_reset.restype = None
    lib.prosim_reset.argtypes = [_P, _P, _P]
    lib.prosim_contact_many.restype = None
    lib.prosim_contact_many.argtypes = [_L, _P, _P, _L, _P, _P, _P, _P, _P, _P, _P]
    lib.prosim_control_law.restype = _D
    lib.prosim_control_law.argtypes = [_P, _P, _L, _P, _P, _P, _P, _P, _P]
    lib.prosim_condition.restype = _D
    lib.prosim_condition.argtypes = [_P, _P, _P, _P, _L]
    lib.prosim_monitor.restype = _D
    lib.prosim_monitor.argtypes = [_L, _P, _P, _D]
    lib.prosim_form_values.restype = None
    lib.prosim_form_values.argtypes = [_L, _P, _P, _L, _P]
    lib.prosim_brent.restype = _D
    lib.prosim_brent.argtypes = [_L, _D, _D, _L, _D, _D, _P, _P, _P, _D]
    return lib


_LIBS: dict[str, ctypes.CDLL] = {}


def library(variant: str = "full") -> ctypes.CDLL:
    """The loaded engine, ``full`` or ``point_feet`` (prosim.simulate.build.LIBRARIES), built at the first call
    of a process if this engine's builds are not in the cache."""
    if not _LIBS:
        _LIBS.update({v: _load_library(path) for v, path in build.build().items()})
    return _LIBS[variant]


_FORCED: list[str] = []
"""The build every domain runs while ``forced_build`` is active (for benchmarks and tests); empty otherwise."""


def _library_for(p: np.ndarray) -> ctypes.CDLL:
    """The build that runs a domain of parameters ``p``: without the roll-over feet's code when both feet are
    points (the same results, bit for bit, and none of that code's cost)."""
    if _FORCED:
        return library(_FORCED[-1])
    point = p[P_STANCE_FOOT + FOOT_ON] == 0.0 and p[P_SWING_FOOT + FOOT_ON] == 0.0
    return library("point_feet" if point else "full")


@contextlib.contextmanager
def forced_build(variant: str) -> Iterator[None]:
    """Run every domain on the build ``variant`` (prosim.simulate.build.LIBRARIES) inside the ``with`` block:
    how benchmarks/point_feet.py and the tests compare the two builds on the same designs. A point-foot
    domain computes the same on both; a roll-over foot needs ``full``."""
    library(variant)  # a KeyError for an unknown variant, before the block
    _FORCED.append(variant)
    try:
        yield
    finally:
        _FORCED.pop()


def _f64(a, shape: tuple[int, ...] | None = None, name: str = "array") -> np.ndarray:
    """``a`` as a C-contiguous float64 array, of ``shape`` if given: the C engine reads fixed sizes, so a wrong
    shape is a ``ValueError`` here, never a read past an array's end."""
    out = np.ascontiguousarray(a, dtype=np.float64)
    if shape is not None and out.shape != shape:
        raise ValueError(f"the compiled engine needs {name} of shape {shape}, got {out.shape}")
    return out


def _addr(*arrays: np.ndarray) -> tuple[int, ...]:
    """The arrays' data addresses, as the engine's entry points take them (the caller keeps the arrays alive)."""
    return tuple(a.ctypes.data for a in arrays)


def _domain(p, codes, coeffs, ctrl) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A domain's arrays (prosim.control.law) checked and laid out for the engine."""
    codes = np.ascontiguousarray(codes, dtype=np.int64)
    if codes.shape != (4,):
        raise ValueError(f"the compiled engine needs codes of shape (4,), got {codes.shape}")
    coeffs = np.asarray(coeffs, dtype=np.float64)
    if coeffs.ndim == 2 and coeffs.shape[0] == 4 and coeffs.shape[1] < N_COEFFS:  # packed forms are zero-padded
        coeffs = np.pad(coeffs, ((0, 0), (0, N_COEFFS - coeffs.shape[1])))
    return _f64(p, (N_PARAMS,), "p"), codes, _f64(coeffs, (4, N_COEFFS), "coeffs"), _f64(ctrl, (N_CTRL,), "ctrl")


_HEAD = N_STEP + 8 + 4
"""The head of a call's one buffer: what the step's start fixes (N_STEP,), the end state (8,), the info (4,);
the recorded times (capacity,) and states (capacity, 8) follow. One allocation and one address a call, not five:
an array's ctypes address costs about 1.4 us in Python, a map's own Python was 40-90 us."""


def _run(x0, lib, addresses, mode, method, rtol, atol, t_bound, max_step, record, drop, capacity):
    """The engine's call on a domain whose arrays' ``addresses`` (p, codes, coeffs, ctrl) are prepared (run again
    with room when the recording fills), then the impact: ``integrate``'s outcome."""
    x0 = _f64(x0, (8,), "x0")
    p_at, codes_at, coeffs_at, ctrl_at = addresses
    while True:
        buf = np.empty(_HEAD + 9 * capacity)
        info = buf[N_STEP + 8 : _HEAD]
        info[:] = 0.0
        at = buf.ctypes.data
        status = lib.prosim_integrate(
            x0.ctypes.data,
            p_at,
            int(mode),
            codes_at,
            coeffs_at,
            ctrl_at,
            int(method),
            float(rtol),
            float(atol),
            float(t_bound),
            float(max_step),
            int(bool(record)),
            float(drop),
            capacity,
            at,
            at + 8 * _HEAD,
            at + 8 * (_HEAD + capacity),
            at + 8 * N_STEP,
            at + 8 * (N_STEP + 8),
        )
        if status != _FULL:
            break
        capacity *= 2  # rare: more accepted steps than expected; run again with room (same result)
    step, x_end = buf[:N_STEP], buf[N_STEP : N_STEP + 8]
    ts, xs = buf[_HEAD : _HEAD + capacity], buf[_HEAD + capacity :].reshape(capacity, 8)
    count = int(info[2])
    if status == STRIKE:
        x_plus = np.empty(8)
        lib.prosim_reset(at + 8 * N_STEP, p_at, x_plus.ctypes.data)
    else:
        x_plus = np.full(8, np.nan)
    return status, info[0], x_end, x_plus, int(info[1]), ts[:count], xs[:count], step, info[3]


def _capacity(t_bound: float, max_step: float, record: bool) -> int:
    """The recording's first capacity: room for every step at a quarter of ``max_step``, or for the ends only."""
    return int(4 * t_bound / max_step) + 64 if record else 2


def _integrate(x0, p, mode, codes, coeffs, ctrl, method, rtol, atol, t_bound, max_step, record, drop, capacity):
    """``integrate`` with the recording's first capacity."""
    arrays = _domain(p, codes, coeffs, ctrl)
    lib = _library_for(arrays[0])
    return _run(x0, lib, _addr(*arrays), mode, method, rtol, atol, t_bound, max_step, record, drop, capacity)


_PREPARED: dict[int, tuple[weakref.ref, tuple[np.ndarray, ...], tuple[int, ...]]] = {}
"""Each live ``Domain``'s arrays laid out for the engine and their addresses, by ``id`` (the entry leaves with the
domain). A domain is frozen and its arrays are never written after it is built, so they are laid out once."""


def _prepared(domain) -> tuple[tuple[np.ndarray, ...], tuple[int, ...]]:
    """``domain``'s arrays (p, codes, coeffs, ctrl) as ``_domain`` lays them out, and their addresses."""
    key = id(domain)
    hit = _PREPARED.get(key)
    if hit is not None and hit[0]() is domain:
        return hit[1], hit[2]
    arrays = _domain(domain.p, domain.codes, domain.coeffs, domain.ctrl)

    def forget(ref: weakref.ref) -> None:
        if _PREPARED.get(key, (None,))[0] is ref:
            del _PREPARED[key]

    _PREPARED[key] = (weakref.ref(domain, forget), arrays, _addr(*arrays))
    return arrays, _PREPARED[key][2]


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
    capacity = _capacity(t_bound, max_step, record)
    return _integrate(x0, p, mode, codes, coeffs, ctrl, method, rtol, atol, t_bound, max_step, record, drop, capacity)


def integrate_domain(domain, x0, settings, record: bool = True, drop: float = 0.0):
    """The compiled engine behind the reference path's interface: a ``DomainSegment`` for one domain."""
    from prosim.simulate.results import engine_segment, fall_detail

    arrays, addresses = _prepared(domain)
    capacity = _capacity(settings.max_step_time, settings.max_step, record)
    status, t_end, x_end, x_plus, nfev, ts, xs, step, info = _run(
        x0,
        _library_for(arrays[0]),
        addresses,
        domain.mode,
        METHODS[settings.method],
        settings.rtol,
        settings.atol,
        settings.max_step_time,
        settings.max_step,
        record,
        drop,
        capacity,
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
    """Build (or load from the cache) the engine and exercise every entry point on a toy domain: a short
    stretch of integration, the impact and the contact kernel."""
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
    reset(x0, p)  # the impact: the stretch above ends before the strike
    closed_loop_many(x0.reshape(1, 8), p, 0, codes, coeffs, ctrl, np.zeros(N_STEP))  # the contact kernel


def reset(x_minus, p):
    """The edge's reset (prosim.simulate.events.reset): the post-impact, relabeled state (8,) from the state at
    the strike."""
    x_minus, p, x_plus = _f64(x_minus, (8,), "x_minus"), _f64(p, (N_PARAMS,), "p"), np.empty(8)
    _library_for(p).prosim_reset(*_addr(x_minus, p, x_plus))
    return x_plus


def step_start(x0, p, codes, coeffs, ctrl):
    """prosim.control.law.step_start in the engine: what the post-impact state ``x0`` fixes for its step."""
    x0, (p, codes, coeffs, ctrl), step = _f64(x0, (8,), "x0"), _domain(p, codes, coeffs, ctrl), np.empty(N_STEP)
    _library_for(p).prosim_step_start(*_addr(x0, p, codes, coeffs, ctrl, step))
    return step


def _contact_many(xs, p, mode, codes, coeffs, ctrl, step):
    """The closed loop's torques (N, 4) and accelerations (N, 4) at the states ``xs`` (N, 8) and, at each, the
    ground force, the swing foot's height and speed and the contact point (prosim.model.ground.contact_into),
    (N, N_CONTACT)."""
    xs, (p, codes, coeffs, ctrl), step = _f64(xs), _domain(p, codes, coeffs, ctrl), _f64(step, (N_STEP,), "step")
    n = xs.shape[0]
    if xs.shape != (n, 8):
        raise ValueError(f"the compiled engine needs states of shape (N, 8), got {xs.shape}")
    u, ddq, contact = np.empty((n, 4)), np.empty((n, 4)), np.empty((n, N_CONTACT))
    _library_for(p).prosim_contact_many(n, *_addr(xs, p), int(mode), *_addr(codes, coeffs, ctrl, step, u, ddq, contact))
    return u, ddq, contact


def closed_loop_many(xs, p, mode, codes, coeffs, ctrl, step):
    """Torques (N, 4) and accelerations (N, 4) of the closed loop at the states ``xs`` (N, 8)."""
    u, ddq, _ = _contact_many(xs, p, mode, codes, coeffs, ctrl, step)
    return u, ddq


def closed_loop_along(domain, xs, step):
    """``closed_loop_many`` for a ``Domain``: (torques (N, 4) N m, accelerations (N, 4) rad/s^2)."""
    return closed_loop_many(xs, domain.p, domain.mode, domain.codes, domain.coeffs, domain.ctrl, step)


def contact_along(domain, xs, step):
    """Torques (N, 4), accelerations (N, 4) and contact (N, N_CONTACT) of a ``Domain``'s closed loop at the
    states ``xs`` (N, 8)."""
    d = domain
    return _contact_many(xs, d.p, d.mode, d.codes, d.coeffs, d.ctrl, step)


def control_law(q, dq, p, mode, codes, coeffs, ctrl, step):
    """prosim.control.law.control_law in the engine: ``(u (4,), ddq (4,), cond)``."""
    x, step = _f64(np.concatenate((q, dq)), (8,), "(q, dq)"), _f64(step, (N_STEP,), "step")
    p, codes, coeffs, ctrl = _domain(p, codes, coeffs, ctrl)
    u, ddq = np.empty(4), np.empty(4)
    cond = _library_for(p).prosim_control_law(*_addr(x, p), int(mode), *_addr(codes, coeffs, ctrl, step, u, ddq))
    return u, ddq, cond


def condition(R, M, outputs, inputs):
    """prosim.control.law._condition in the engine: the decoupling matrix's 1-norm condition number for the
    output rows ``R`` (4, N_ROW), the mass matrix ``M`` (4, 4), ``outputs`` by ``inputs``."""
    R, M = _f64(R, (4, N_ROW), "R"), _f64(M, (4, 4), "M")
    outputs, inputs = np.ascontiguousarray(outputs, dtype=np.int64), np.ascontiguousarray(inputs, dtype=np.int64)
    if not (outputs.shape == inputs.shape and 1 <= outputs.size <= 4):
        raise ValueError(f"outputs and inputs must be of one size, 1 to 4; got {outputs.shape} and {inputs.shape}")
    if not (np.all((outputs >= 0) & (outputs < 4)) and np.all((inputs >= 0) & (inputs < 4))):
        raise ValueError(f"outputs and inputs are indices 0 to 3; got {outputs.tolist()} and {inputs.tolist()}")
    return library().prosim_condition(*_addr(R, M, outputs, inputs), outputs.size)


def monitor(k, x, p, drop=0.0):
    """prosim.simulate.events.monitor in the engine (its collapse height from ``p``)."""
    x, p = _f64(x, (8,), "x"), _f64(p, (N_PARAMS,), "p")
    return _library_for(p).prosim_monitor(int(k), *_addr(x, p), float(drop))


def collapse_height(p):
    """prosim.simulate.events.collapse_height in the engine."""
    p, x = _f64(p, (N_PARAMS,), "p"), np.zeros(8)  # x held here: the library reads it during the call
    return library().prosim_monitor(-1, *_addr(x, p), 0.0)


def form_values(code, c, t):
    """y(t) of the human-function form ``code`` with packed coefficients ``c`` at the instants ``t`` (any shape):
    the engine's prosim.control.forms.evaluate."""
    c, t = _f64(c), _f64(t)
    sizes = {f.code: len(f.coefficients) for f in FORMS.values()}
    if int(code) not in sizes or c.ndim != 1 or c.size < sizes[int(code)]:
        raise ValueError(f"form code {code} takes {sizes.get(int(code), '?')} coefficients; got shape {c.shape}")
    flat = np.ascontiguousarray(t.ravel())
    out = np.empty(flat.size)
    library().prosim_form_values(int(code), *_addr(c, flat), flat.size, out.ctypes.data)
    return out.reshape(t.shape)


def brent(k, t_a, t_b, method, t_old, h, y_old, F, p, drop=0.0):
    """The engine's event location (Brent's method on a step's dense output, for tests): the zero of monitor
    ``k`` in [t_a, t_b] on the interpolant of the step (t_old, h) from ``y_old`` (8,) with the dense-output array
    ``F`` (DOP853: (7, 8); RK45: (8, 4)), or NaN when the monitor does not change sign there."""
    shape = (7, 8) if method == DOP853 else (8, 4)
    y_old, F, p = _f64(y_old, (8,), "y_old"), _f64(F, shape, "F"), _f64(p, (N_PARAMS,), "p")
    args = (int(k), float(t_a), float(t_b), int(method), float(t_old), float(h))
    return _library_for(p).prosim_brent(*args, *_addr(y_old, F, p), float(drop))
