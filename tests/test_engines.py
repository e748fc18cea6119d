"""The compiled engine against the reference path (the oracle): same method, same tolerances, same answers."""

from __future__ import annotations

import os
from dataclasses import replace
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from prosim.analysis.orbit import map_jacobian
from prosim.analysis.poincare import reduce_state
from prosim.analysis.run import simulate_design
from prosim.config import resolve_design
from prosim.control.law import PASSIVE
from prosim.model._generated import joint_points
from prosim.model.parameters import LINK_OFFSETS
from prosim.simulate import compiled, events, reference
from prosim.simulate.limits import DIVERGED, FELL_BACK, FOOT_AHEAD, HIP_TOO_LOW, STATUS, STRIKE
from prosim.simulate.system import Domain, build_system, solver_settings
from tests import tolerances as tol
from tests.physics import angles, params, rates

DESIGNS = Path(__file__).resolve().parents[1] / "designs"
PAPER = [f"{k}{i}" for k in "HP" for i in range(1, 5)]
SLOW_ORBITS = ("H2", "H3", "H4", "P2", "P3", "P4")
"""Orbits checked only in the slow tier: the reference path needs 1-3 s for a prosthetic period and 0.2-0.6 s for a
healthy one, so H1 and P1 stand for the others in the quick loop."""


@cache
def _orbit(name):
    """The design's system, settings and its fixed point (found with the compiled engine)."""
    resolved = resolve_design(DESIGNS / "paper" / f"{name}.yaml")
    run = simulate_design(resolved, "compiled")
    assert run.orbit.verdict == "stable", name
    return run.system, run.settings, run.orbit.x_star


def _compare(domain, x, settings, same_steps=True):
    a = compiled.integrate_domain(domain, x, settings)
    b = reference.integrate_domain(domain, x, settings)
    assert a.status == b.status, (a.status, b.status)
    assert_allclose(a.t[-1], b.t[-1], rtol=0, atol=tol.ENGINE_TIME, err_msg="event time")
    if same_steps:  # on the orbits; off them a 1-ulp difference at an accept/reject boundary may change a step
        assert a.rhs_evaluations == b.rhs_evaluations, "the engines took different steps"
    if a.struck:
        assert_allclose(a.x_plus, b.x_plus, rtol=0, atol=tol.ENGINE_STATE, err_msg="post-impact state")
    else:
        assert_allclose(a.fall.state, b.fall.state, rtol=0, atol=tol.ENGINE_STATE, err_msg="state at the fall")
    return a


@pytest.mark.parametrize("method", ["DOP853", "RK45"])
@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_ORBITS else n for n in PAPER])
def test_engines_agree_around_each_paper_orbit(name, method):
    system, settings, x = _orbit(name)
    settings = replace(settings, method=method)
    d = 0
    for _ in system.domains:  # one period: every domain once
        seg = _compare(system.domains[d], x, settings)
        x, d = seg.x_plus, system.next_domain(d)


perturbation = st.lists(st.floats(-0.03, 0.03), min_size=8, max_size=8).map(np.array)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(["H1", "P1"]), delta=perturbation, domain=st.integers(0, 1))
def test_engines_agree_near_the_orbits(name, delta, domain):
    """Perturbed states, falls included: same outcome, same time, same state."""
    system, settings, x = _orbit(name)
    d = domain % len(system.domains)
    if d == 1:  # the state entering PR on the orbit
        x = compiled.integrate_domain(system.domains[0], x, settings).x_plus
    x = x + delta * np.array([0.2, 0.2, 0.2, 0.2, 10, 10, 10, 10])
    _compare(system.domains[d], x, settings, same_steps=False)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["H1", "P1"])
def test_engines_give_the_same_eigenvalues(name):
    system, settings, x = _orbit(name)
    z = reduce_state(x)
    ev_c = np.linalg.eigvals(map_jacobian(system, z, settings, compiled.integrate_domain))
    ev_r = np.linalg.eigvals(map_jacobian(system, z, settings, reference.integrate_domain))
    dominant = lambda ev: ev[np.argmax(np.abs(ev))]  # noqa: E731
    assert_allclose(dominant(ev_c), dominant(ev_r), rtol=0, atol=tol.ENGINE_EIGENVALUE)


@pytest.mark.parametrize("name", ["H1", "P1"])
def test_engines_give_the_same_torques_along_a_step(name):
    """The metrics' and figures' closed loop along a trajectory: each engine's own (the reference path never
    runs the C engine), the same torques and accelerations."""
    system, settings, x = _orbit(name)
    for domain in system.domains:
        seg = compiled.integrate_domain(domain, x, settings)
        u_c, a_c = compiled.closed_loop_along(domain, seg.x, seg.step)
        u_r, a_r = reference.closed_loop_along(domain, seg.x, seg.step)
        assert_allclose(u_c, u_r, rtol=tol.ENGINE_CLOSED_LOOP, atol=1e-8, err_msg="torques (N m)")
        assert_allclose(a_c, a_r, rtol=tol.ENGINE_CLOSED_LOOP, atol=1e-8, err_msg="accelerations (rad/s^2)")
        x = seg.x_plus


def test_engines_agree_on_the_literal_constructions_runaway():
    resolved = resolve_design(DESIGNS / "examples" / "literal_S1.yaml")
    system, settings = build_system(resolved), solver_settings(resolved)
    _, _, x = _orbit("P1")
    seg = _compare(system.domains[0], x, settings)
    assert seg.status == "diverged"


def _chain(q, p):
    """Stance knee, hip, swing knee, swing foot (4, 2) in m, from docs/model.md section 3 written out in numpy."""
    u = lambda a: np.array([np.sin(a), np.cos(a)])  # noqa: E731
    length = {link: p[i + 1] for link, i in LINK_OFFSETS.items()}
    phi = q[0] + q[1] + q[2]
    knee = length["stance_calf"] * u(q[0])
    hip = knee + length["stance_thigh"] * u(q[0] + q[1])
    nknee = hip + length["swing_thigh"] * u(phi)
    nfoot = nknee + length["swing_calf"] * u(phi - q[3])
    return np.array([knee, hip, nknee, nfoot])


@settings(max_examples=60, deadline=None)  # the first example loads (or builds) the C engine
@given(q=angles, dq=rates, p=params, drop=st.sampled_from([0.0, 0.05]))
def test_guard_and_fall_monitors_agree_with_independent_numpy(q, dq, p, drop):
    """The signed functions whose downward zeros end a step (docs/model.md section 5), in both engines: the
    swing-foot height (plus the step's drop), the hip's forward speed, the hip's height over half the stance leg
    and the joint-speed margin, against the kinematics in numpy and a central difference of the hip position."""
    x = np.concatenate((q, dq))
    points = _chain(q, p)
    assert_allclose(joint_points(q, p), points, rtol=0, atol=tol.ALGEBRA, err_msg="joint points")
    h = 1e-5 / max(1.0, np.abs(dq).max())
    hip_speed = (_chain(q + h * dq, p)[1, 0] - _chain(q - h * dq, p)[1, 0]) / (2 * h)
    half_leg = 0.5 * (p[LINK_OFFSETS["stance_calf"] + 1] + p[LINK_OFFSETS["stance_thigh"] + 1])
    expected = {
        STRIKE: points[3, 1] + drop,
        FELL_BACK: hip_speed,
        HIP_TOO_LOW: points[1, 1] - half_leg,
        DIVERGED: 100.0 - np.abs(dq).max(),
    }
    domain = Domain("H", p, PASSIVE, np.zeros(4, dtype=np.int64), np.zeros((4, 4)), np.zeros(6), "human", "human")
    numpy_monitors = reference._monitors(domain, drop)
    collapse = events.collapse_height(p)
    assert collapse == half_leg == compiled.collapse_height(p)
    for code, value in expected.items():
        atol = tol.FD_FIRST * (1 + np.abs(dq).max()) if code == FELL_BACK else tol.ALGEBRA
        got = compiled.monitor(code, x, p, drop)
        assert_allclose(got, value, rtol=0, atol=atol, err_msg=f"compiled monitor {STATUS[code]}")
        assert_allclose(numpy_monitors[code](x), value, rtol=0, atol=atol, err_msg=f"reference monitor {STATUS[code]}")
    assert events.strike_armed(x, p) == (points[3, 0] > FOOT_AHEAD)


def test_stale_engine_builds_are_pruned_and_the_current_one_marked_used(tmp_path):
    from prosim.simulate.build import STALE_DAYS, prune_engines

    now = 2_000_000_000.0
    names = ("c-engine-a", "c-engine-b", "c-engine-c", "engine-old-numba", "keep-me")
    current, recent, stale, numba_cache, other = (tmp_path / n for n in names)
    ages = ((current, 90), (recent, STALE_DAYS - 1), (stale, STALE_DAYS + 1), (numba_cache, 400), (other, 400))
    for folder, age_days in ages:
        folder.mkdir()
        (folder / "prosim_engine.so").write_bytes(b"x")
        t = now - age_days * 86400
        os.utime(folder, (t, t))
    removed = prune_engines(current, now=now)
    assert sorted(removed) == sorted([stale, numba_cache])  # 0.1's numba caches go too
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c-engine-a", "c-engine-b", "keep-me"]
    assert current.stat().st_mtime == now  # marked used: it is never the stale one


def test_a_recording_that_outgrows_its_buffers_is_run_again_with_the_same_result():
    """The compiled loop cannot allocate: when the recorded steps overflow, the engine doubles and reruns."""
    system, settings, x = _orbit("H1")
    d = system.domains[0]
    args = (x, d.p, d.mode, d.codes, d.coeffs, d.ctrl, compiled.DOP853, settings.rtol, settings.atol)
    args += (settings.max_step_time, settings.max_step, True, 0.0)
    full = compiled.integrate(*args)
    grown = compiled._integrate(*args, 4)  # room for 4 steps at first
    assert full[5].size > 4
    for a, b in zip(full, grown, strict=True):
        assert np.array_equal(a, b)


def test_a_domains_arrays_are_laid_out_once_and_forgotten_with_it():
    """integrate_domain lays a domain's arrays out for the engine once (their addresses reused by every later
    call) and forgets them with the domain; its segment is the one ``integrate`` gives from the same arrays, bit
    for bit, on the prosthetic walker's two domains (HU with the prosthesis swinging, PR standing on it)."""
    import gc

    _, settings, x = _orbit("P1")
    system = build_system(resolve_design(DESIGNS / "paper" / "P1.yaml"))  # its own, not the cached one's
    for d in system.domains:
        seg = compiled.integrate_domain(d, x, settings)
        arrays, addresses = compiled._prepared(d)
        assert addresses == tuple(a.ctypes.data for a in arrays) and arrays[0] is d.p
        assert compiled._prepared(d)[1] is addresses, "laid out once"
        out = compiled.integrate(
            x, d.p, d.mode, d.codes, d.coeffs, d.ctrl, compiled.DOP853, settings.rtol, settings.atol,
            settings.max_step_time, settings.max_step, True, 0.0,
        )  # fmt: skip
        assert np.array_equal(seg.t, out[5]) and np.array_equal(seg.x, out[6]) and np.array_equal(seg.step, out[7])
        assert np.array_equal(seg.x_plus, out[3]) and seg.rhs_evaluations == out[4]
        x = seg.x_plus
    keys = [id(d) for d in system.domains]
    assert all(k in compiled._PREPARED for k in keys)
    del system, d
    gc.collect()
    assert not any(k in compiled._PREPARED for k in keys), "forgotten with the domains"


def test_a_fresh_cache_is_predicted_to_build_and_a_built_one_to_load(tmp_path, monkeypatch):
    """The forecast is the build's presence in the cache folder keyed on the engine's sources: an empty cache
    builds (and then holds the library), the current one loads."""
    from prosim.simulate import build
    from prosim.simulate.engines import compile_forecast

    compiled.warm_up()
    assert compile_forecast() == "loads" and all(build.library_path(v).is_file() for v in build.LIBRARIES)
    monkeypatch.setenv("PROSIM_CACHE_DIR", str(tmp_path))
    assert compile_forecast() == "compiles"
    built = build.build()
    assert built == {v: build.library_path(v) for v in build.LIBRARIES}
    assert all(path.parent == tmp_path / build.engine_dir().name for path in built.values())
    assert compile_forecast() == "loads"


@pytest.mark.parametrize("name", ["H1", "P1"])
def test_the_point_foot_build_computes_what_the_full_build_does(name):
    """Point-foot domains run the build without the roll-over feet's code (prosim.simulate.build.LIBRARIES):
    the same period, bit for bit, as the full build."""
    system, settings, x = _orbit(name)
    assert compiled._library_for(system.domains[0].p) is compiled.library("point_feet")
    ends = {}
    for variant in ("point_feet", "full"):
        with compiled.forced_build(variant):
            assert compiled._library_for(system.domains[0].p) is compiled.library(variant)
            xs, d = x, 0
            for _ in system.domains:
                seg = compiled.integrate_domain(system.domains[d], xs, settings)
                xs, d = seg.x_plus, system.next_domain(d)
        ends[variant] = xs
    assert np.array_equal(ends["point_feet"], ends["full"])


def test_the_build_is_keyed_on_every_source_the_constants_and_the_flags(monkeypatch):
    """A change of any C file, of a constant the header carries from Python, or of the flags gives another
    build folder, so a stale library is never loaded; every C file of prosim/simulate/c is a source."""
    from prosim.simulate import build, limits

    assert set(build.SOURCES) == {f.name for f in build.C_DIR.glob("*.c")}
    key = build.engine_key()
    monkeypatch.setattr(limits, "MAX_JOINT_SPEED", limits.MAX_JOINT_SPEED + 1.0)
    assert f"#define MAX_JOINT_SPEED {limits.MAX_JOINT_SPEED!r}" in build.constants_header()
    assert build.engine_key() != key
    monkeypatch.undo()
    monkeypatch.setattr(build, "FLAGS", (*build.FLAGS, "-g"))
    assert build.engine_key() != key
    monkeypatch.undo()
    assert build.engine_key() == key


def test_without_a_c_compiler_the_error_names_the_fix(tmp_path, monkeypatch):
    from prosim.simulate import build

    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    with pytest.raises(build.EngineBuildError, match="could not run the C compiler"):
        build.build(tmp_path / "engine")
    monkeypatch.delenv("CC")
    monkeypatch.setattr(build.shutil, "which", lambda name: None)
    with pytest.raises(build.EngineBuildError, match="apt install gcc.*--engine reference"):
        build.build(tmp_path / "engine")
    assert not any((tmp_path / "engine" / name).exists() for name, _ in build.LIBRARIES.values())


@pytest.mark.slow
def test_another_checkout_loads_the_same_build(tmp_path):
    """In fresh processes on an empty cache: the first builds the engine (forecast ``compiles``); a copy of the
    package at another path (another checkout or install) is forecast to ``load`` and builds nothing."""
    import json
    import shutil
    import subprocess
    import sys

    probe = (
        "import json, prosim; from prosim.simulate import build; from prosim.simulate.engines import "
        "compile_forecast, warm_compiled\nbefore = compile_forecast(); warm_compiled()\n"
        "print(json.dumps({'before': before, 'file': prosim.__file__, 'library': str(build.library_path()), "
        "'built': build.library_path().stat().st_mtime_ns}))"
    )
    env = dict(os.environ, PROSIM_CACHE_DIR=str(tmp_path / "cache"))

    def run(cwd: Path) -> dict:
        done = subprocess.run(
            [sys.executable, "-c", probe], cwd=cwd, env=env, capture_output=True, text=True, check=True, timeout=300
        )
        return json.loads(done.stdout.strip().splitlines()[-1])

    package = Path(__file__).resolve().parents[1] / "prosim"
    cold = run(package.parent)
    assert cold["before"] == "compiles", cold
    other = tmp_path / "other-checkout"
    shutil.copytree(package, other / "prosim", ignore=shutil.ignore_patterns("__pycache__"), copy_function=shutil.copy)
    warm = run(other)
    assert Path(warm["file"]).resolve().parent == (other / "prosim").resolve(), warm
    assert warm["before"] == "loads" and warm["library"] == cold["library"] and warm["built"] == cold["built"], warm


@pytest.mark.parametrize("method", ["DOP853", "RK45"])
def test_event_location_finds_a_bracketed_zero_and_no_event_without_a_sign_change(method):
    """Brent's method on a step's dense output (the engine's event location): a joint speed rising linearly
    through the 100 rad/s limit crosses it half-way; an interpolant whose monitor keeps its sign has no event
    (NaN, as scipy's brentq raises and the reference path skips it; in 0.1 it returned t = 0, the step's
    start)."""
    from prosim.simulate.limits import DIVERGED

    p = build_system(resolve_design(DESIGNS / "paper" / "H1.yaml")).domains[0].p
    code = compiled.METHODS[method]
    t_old, h = 0.3, 0.01
    y_old = np.zeros(8)
    y_old[4] = 99.5
    F = np.zeros((7, 8)) if method == "DOP853" else np.zeros((8, 4))
    if method == "DOP853":
        F[0, 4] = 1.0  # the interpolant is y_old + F[0] x + (terms of the zero rows), x = (t - t_old) / h
    else:
        F[4, 0] = 1.0 / h  # y_old + h F[:, 0] x
    t = compiled.brent(DIVERGED, t_old, t_old + h, code, t_old, h, y_old, F, p)
    assert_allclose(t, t_old + 0.5 * h, rtol=0, atol=1e-15)
    y_old[4] = 50.0  # 50.5 rad/s at most: the monitor stays positive over the step
    assert np.isnan(compiled.brent(DIVERGED, t_old, t_old + h, code, t_old, h, y_old, F, p))


def test_the_engines_small_entry_points_refuse_indices_and_coefficients_out_of_range():
    """What the C code would read past an array's end is a ValueError here."""
    R, M = np.zeros((4, 8)), np.eye(4)
    with pytest.raises(ValueError, match="indices 0 to 3"):
        compiled.condition(R, M, np.array([-1]), np.array([0]))
    with pytest.raises(ValueError, match="takes 8 coefficients"):
        compiled.form_values(5, np.zeros(6), np.array([0.3]))
    with pytest.raises(ValueError, match="form code 9"):
        compiled.form_values(9, np.zeros(8), np.array([0.3]))


@pytest.mark.parametrize("name, kind", [("H1", "healthy"), ("P1", "prosthetic")])
def test_each_system_has_the_domains_its_kind_names_in_order(name, kind):
    """prosim.simulate.system.DOMAINS (what a sweep's step columns come from) is what build_system builds."""
    from prosim.simulate.system import DOMAINS

    system = build_system(resolve_design(DESIGNS / "paper" / f"{name}.yaml"))
    assert system.kind == kind and tuple(d.name for d in system.domains) == DOMAINS[kind]
