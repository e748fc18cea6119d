"""Impact-smooth outputs and torque saturation (docs/model.md sections 8.4 and 8.5): the blending's weights, its
errors at the step's start, a Poincare map of the post-impact state alone, both engines agreeing, and the clipped
torques' accelerations."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from prosim.analysis.poincare import poincare_map, reduce_state
from prosim.analysis.run import simulate_design
from prosim.config import parse_design, resolve, resolve_design
from prosim.control.law import (
    BLEND,
    BLEND_RATES,
    HEALTHY,
    MIN_RATE_PHASE_SPEED,
    PR,
    S_E0,
    S_M0,
    S_TAU_B,
    SATURATE,
    U_MAX,
    V_HIP,
    blend_weights,
    control_law,
    output_rows,
    step_start,
)
from prosim.errors import DesignError
from prosim.model import _generated as gen
from prosim.simulate import compiled, reference
from prosim.simulate.system import build_system, solver_settings
from tests import tolerances as tol
from tests.physics import angles, params, rates
from tests.test_control import CTRL, S1_CODES, S1_COEFFS

DESIGNS = Path(__file__).resolve().parents[1] / "designs"


def _design(data: dict):
    return resolve(parse_design(data, "<test>"), DESIGNS / "paper" / "H1.yaml")


@cache
def _orbit(name: str, blend: tuple[float, bool] | None = None):
    """(system, settings, fixed point) of ``designs/<name>.yaml``, with ``blend`` (fraction, rates) if given."""
    path = DESIGNS / f"{name}.yaml"
    data = resolve_design(path).design.model_dump(mode="json")
    if blend is not None:
        data["controller"]["blend"] = {"fraction": blend[0], "rates": blend[1]}
    run = simulate_design(resolve(parse_design(data, str(path)), path), "compiled", metrics=False)
    assert run.orbit.verdict == "stable", (name, run.orbit.reason)
    return run.system, run.settings, run.orbit.x_star


H1_BLEND = (0.6, False)


# ----------------------------------------------------------------------------------------------------------
# The weights


def test_blend_weights_have_the_end_conditions_that_make_the_reference_smooth():
    b, db, ddb, r, dr, ddr = blend_weights(0.0)
    assert (b, db, ddb, r, dr, ddr) == (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    assert blend_weights(1.0) == (0.0,) * 6
    h = 1e-7
    for edge in (0.0, 1.0):  # value, slope and curvature continuous across both ends
        below, above = np.array(blend_weights(edge - h)), np.array(blend_weights(edge + h))
        assert_allclose(below, above, rtol=0, atol=1e-5)


@given(s=st.floats(0.001, 0.999))
def test_blend_weights_derivatives_match_finite_differences(s):
    h = 1e-6
    w, lo, hi = (np.array(blend_weights(x)) for x in (s, s - h, s + h))
    assert_allclose((hi[[0, 3]] - lo[[0, 3]]) / (2 * h), w[[1, 4]], rtol=0, atol=tol.FD_FIRST)
    assert_allclose((hi[[1, 4]] - lo[[1, 4]]) / (2 * h), w[[2, 5]], rtol=0, atol=tol.FD_FIRST * 10)


# ----------------------------------------------------------------------------------------------------------
# The step's start


@settings(max_examples=25, deadline=None)
@given(q=angles, dq=rates, p=params, rates_too=st.booleans())
def test_blended_outputs_start_on_their_reference(q, dq, p, rates_too):
    """At the post-impact state the blended errors vanish (positions; with ``rates`` their rates too); from
    s = 1 on the rows are the unblended ones."""
    assume(gen.hip_x(q, p) < -0.02)  # a post-impact hip is behind the stance foot (tau_b > 0)
    ctrl = CTRL.copy()
    ctrl[BLEND] = 0.6
    ctrl[BLEND_RATES] = float(rates_too)
    x0 = np.concatenate((q, dq))
    step = step_start(x0, p, S1_CODES, S1_COEFFS, ctrl)
    dtau = gen.hip_x_jacobian(q, p) @ dq / ctrl[V_HIP]
    assert step[S_TAU_B] == pytest.approx(0.6 * 2 * abs(gen.hip_x(q, p)) / ctrl[V_HIP], rel=1e-15)
    _, _, _, y, dy = output_rows(q, dq, p, S1_CODES, S1_COEFFS, ctrl, step)
    assert_allclose(y, 0.0, rtol=0, atol=tol.ALGEBRA)
    if rates_too and dtau > MIN_RATE_PHASE_SPEED:
        assert_allclose(dy[1:], 0.0, rtol=0, atol=1e-9)
    unblended = step.copy()
    unblended[S_TAU_B] = 0.0
    _, _, _, y0, _ = output_rows(q, dq, p, S1_CODES, S1_COEFFS, ctrl, unblended)
    assert_allclose(step[S_E0 : S_E0 + 4], y0, rtol=0, atol=0)
    assert (step[S_M0 : S_M0 + 4] == 0.0).all() or rates_too


def test_a_step_fixes_its_blending_from_its_own_post_impact_state_in_both_engines():
    system, settings, x = _orbit("paper/H1", H1_BLEND)
    dom = system.domains[0]
    for engine in (compiled, reference):
        seg = engine.integrate_domain(dom, x, settings)
        assert_allclose(seg.step, step_start(x, dom.p, dom.codes, dom.coeffs, dom.ctrl), rtol=0, atol=0)
        assert seg.step[S_TAU_B] > 0.0


def test_the_blended_poincare_map_depends_on_the_post_impact_state_alone():
    """P(z) is the same whatever the walker did before: evaluated fresh, after another map from a different
    state, and as the second step of a run that reached z from elsewhere."""
    system, settings, x = _orbit("walking/S1")
    z = reduce_state(x)
    step = compiled.integrate_domain
    fresh = poincare_map(system, z, settings, step).z_next
    other = z + np.array([0.01, -0.02, 0.01, 0.1, -0.1, 0.05, 0.0])
    first = poincare_map(system, other, settings, step)
    again = poincare_map(system, z, settings, step).z_next
    assert fresh is not None and first.z_next is not None
    assert_allclose(again, fresh, rtol=0, atol=0)
    # two maps from `other`: the second starts at first.z_next; the same state fresh gives the same next state
    second = poincare_map(system, first.z_next, settings, step).z_next
    assert_allclose(poincare_map(system, first.z_next.copy(), settings, step).z_next, second, rtol=0, atol=0)
    assert np.abs(fresh - z).max() < 1e-8, "x is the blended orbit's fixed point"


# ----------------------------------------------------------------------------------------------------------
# Both engines with blending and saturation on


@pytest.mark.parametrize("name, blend", [("paper/H1", H1_BLEND), ("paper/H1", (0.3, True)), ("walking/S1", None)])
def test_engines_agree_with_blending_on(name, blend):
    system, settings, x = _orbit(name, blend)
    d = 0
    for _ in system.domains:
        a = compiled.integrate_domain(system.domains[d], x, settings)
        b = reference.integrate_domain(system.domains[d], x, settings)
        assert a.status == b.status  # the step counts may differ: a 1-ulp difference of the closed loop (LAPACK
        # against compiled solves) at an accept/reject boundary changes a step; the states agree all the same
        assert abs(a.rhs_evaluations - b.rhs_evaluations) <= 0.02 * a.rhs_evaluations
        assert_allclose(a.t[-1], b.t[-1], rtol=0, atol=tol.ENGINE_TIME)
        assert_allclose(a.x_plus, b.x_plus, rtol=0, atol=tol.ENGINE_STATE)
        u_c, ddq_c = compiled.closed_loop_along(system.domains[d], a.x, a.step)
        u_r, ddq_r = reference.closed_loop_along(system.domains[d], a.x, a.step)
        assert_allclose(u_c, u_r, rtol=tol.ENGINE_CLOSED_LOOP, atol=1e-8)
        x, d = a.x_plus, system.next_domain(d)


def _limited(name: str, per_kg: float):
    path = DESIGNS / f"{name}.yaml"
    data = resolve_design(path).design.model_dump(mode="json")
    data["controller"].update(saturate=True, blend={"fraction": 0.6})
    data["limits"]["torque"] = {j: {"value": per_kg, "units": "N m/kg"} for j in ("ankle", "knee", "hip")}
    return resolve(parse_design(data, str(path)), path)


def test_engines_agree_with_saturation_on_and_the_torques_stay_within_the_limits():
    resolved = _limited("paper/H1", 4.0)
    system, settings = build_system(resolved), solver_settings(resolved)
    dom = system.domains[0]
    _, _, x = _orbit("paper/H1", H1_BLEND)  # the unsaturated orbit: its first milliseconds need more
    a = compiled.integrate_domain(dom, x, settings)
    b = reference.integrate_domain(dom, x, settings)
    # at the torque limit's kinks the step control's rejections are chaotic: starts 1e-12 apart moved either
    # engine's count by 3 % (2405-2477 compiled, 2369-2393 reference) while their end states agreed to 4e-10
    assert a.status == b.status and abs(a.rhs_evaluations - b.rhs_evaluations) <= 0.05 * a.rhs_evaluations
    assert_allclose(a.x_plus, b.x_plus, rtol=0, atol=tol.ENGINE_STATE)
    u, _ = compiled.closed_loop_along(dom, a.x, a.step)
    limits = dom.ctrl[U_MAX : U_MAX + 4]
    assert (np.abs(u) <= limits).all()
    assert (np.abs(u) == limits).any(), "the limit is low enough to clip"


@settings(max_examples=25, deadline=None)
@given(q=angles, dq=rates, p=params, limit=st.floats(5.0, 200.0), mode=st.sampled_from([HEALTHY, PR]))
def test_saturated_torques_drive_the_accelerations_newton_euler_would(q, dq, p, limit, mode):
    """Clipped torques, and accelerations that solve M ddq = u - bias for the torques applied (the generated
    mass matrix and bias, independent of the control law's solves)."""
    ctrl = CTRL.copy()
    ctrl[SATURATE] = 1.0
    ctrl[U_MAX : U_MAX + 4] = limit
    step = np.zeros(10)
    step[0] = gen.hip_x(q, p) - 0.1
    u, ddq, _ = control_law(q, dq, p, mode, S1_CODES, S1_COEFFS, ctrl, step)
    free, ddq_free, _ = control_law(q, dq, p, mode, S1_CODES, S1_COEFFS, CTRL, step)
    assert_allclose(u, np.clip(free, -limit, limit), rtol=0, atol=0)
    M, bias = gen.mass_matrix(q, p), gen.bias(q, dq, p)
    if (np.abs(free) > limit).any():
        assert_allclose(M @ ddq, u - bias, rtol=1e-9, atol=1e-9 * (1 + np.abs(bias).max()))
    else:
        assert_allclose(ddq, ddq_free, rtol=0, atol=0)


# ----------------------------------------------------------------------------------------------------------
# Configuration


def test_saturation_without_torque_limits_is_an_error_that_names_the_field():
    with pytest.raises(DesignError, match="controller.saturate"):
        _design({"subject": "S1", "model": "healthy", "controller": {"saturate": True}})


def test_blending_off_leaves_the_hash_of_a_design_alone():
    from prosim.config import design_hash

    plain = _design({"subject": "S1", "model": "healthy"})
    off = _design({"subject": "S1", "model": "healthy", "controller": {"blend": {"fraction": 0.0}}})
    on = _design({"subject": "S1", "model": "healthy", "controller": {"blend": {"fraction": 0.6}}})
    assert design_hash(plain) == design_hash(off) != design_hash(on)


def test_blending_changes_no_step_while_off():
    """The paper's controller: blend fraction 0 gives a step-start vector with no span and no errors."""
    system = build_system(resolve_design(DESIGNS / "paper" / "P1.yaml"))
    for dom in system.domains:
        assert dom.ctrl[BLEND] == 0.0
        x0 = np.array([-0.37, -0.15, -2.35, -0.31, 8.3, -15.4, 5.4, -5.4])
        step = step_start(x0, dom.p, dom.codes, dom.coeffs, dom.ctrl)
        assert (step[1:] == 0.0).all()


@pytest.mark.parametrize(
    "blend, verdict, reason",
    [
        (None, "infeasible", "foot_through_ground"),
        ({"fraction": 0.6}, "stable", None),
        ({"fraction": 0.6, "rates": True}, "falls", "hip_too_low"),
    ],
)
def test_position_blending_earns_h1_a_feasible_gait_and_rate_blending_does_not(blend, verdict, reason):
    """docs/model.md section 8.4: position-only blending at 0.6 keeps H1 stable and lifts its swing foot clear of
    the ground; matching the post-impact rates too makes it fall."""
    data = {"subject": "S1", "model": "healthy"}
    if blend is not None:
        data["controller"] = {"blend": blend}
    record = simulate_design(_design(data), "compiled", metrics=False).record
    assert (record.verdict, record.reason) == (verdict, reason)


@pytest.mark.parametrize("limit, verdict, reason", [(3.0, "stable", None), (2.5, "falls", "fell_back")])
def test_a_torque_limited_prosthetic_knee_walks_at_3_n_m_per_kg_and_falls_at_2_5(limit, verdict, reason):
    """designs/walking/S1_saturated.yaml and the same design with a lower limit (docs/walking.md): saturation
    earns a verdict with a limit the walker can live with, not below it; the clipped knee never exceeds it."""
    path = DESIGNS / "walking" / "S1_saturated.yaml"
    data = resolve_design(path).design.model_dump(mode="json")
    data["limits"]["torque"]["prosthetic_knee"]["value"] = limit
    run = simulate_design(resolve(parse_design(data, str(path)), path), "compiled")
    assert (run.record.verdict, run.record.reason) == (verdict, reason)
    if verdict == "stable":
        knee = run.record.metrics.joints.prosthetic_knee
        assert knee.peak_torque_Nm_per_kg == pytest.approx(limit, rel=1e-9)


def test_the_prosthetic_knee_rate_on_a_healthy_design_is_an_error_that_names_the_field():
    with pytest.raises(DesignError, match="controller.blend.prosthetic_knee_rate"):
        _design({"subject": "S1", "model": "healthy", "controller": {"blend": {"prosthetic_knee_rate": True}}})
