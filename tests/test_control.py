"""Human-function forms, outputs and the controllers (docs/model.md sections 7-8)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from prosim.control import forms
from prosim.control.law import (
    ALL4,
    ALPHA,
    EPS,
    HEALTHY,
    HIP_STK_NSL,
    HU_LITERAL,
    HU_OVERRIDE,
    KD,
    KP,
    N_CTRL,
    N_STEP,
    NSL_NSK,
    PR,
    S_HIP_X0,
    U_MAX,
    V_HIP,
    V_TARGET,
    _condition,
    control_law,
    knee_pd,
    new_workspace,
    output_rows,
    outputs,
)
from prosim.model import _generated as gen
from prosim.simulate import compiled
from prosim.simulate.limits import SINGULAR_CONDITION
from tests import tolerances as tol
from tests.physics import ASYMMETRIC, SYMMETRIC, angles, params, rates

S1_CODES = np.array([0, 1, 1, 2])
S1_COEFFS = np.array(
    [
        [0.705, 1.177, 0.0, 0.0],
        [0.083, 13.326, math.pi / 2, -0.257],
        [-0.405, 7.461, -2.453, -0.119],
        [-1.015, 0.243, 0.119, -0.149],
    ]
)
CTRL = np.zeros(N_CTRL)
CTRL[[V_HIP, V_TARGET, EPS, KP, KD]] = 1.177, 1.177 * 2.5, 0.02, 1000.0, 50.0
CTRL[U_MAX : U_MAX + 4] = np.inf


def at(hip_x0):
    """A step without blending that started with the hip at ``hip_x0`` (m): prosim.control.law's ``step``."""
    step = np.zeros(N_STEP)
    step[S_HIP_X0] = hip_x0
    return step


@pytest.mark.parametrize(
    "form, coefficients",
    [
        ("linear", {"c0": 0.7, "c1": 1.2}),
        ("sinusoid", {"A": -0.405, "w": 7.461, "phi": -2.453, "c": -0.119}),
        ("gaussian", {"A": -1.015, "mu": 0.243, "sigma": 0.119, "c": -0.149}),
    ],
)
@given(t=st.floats(-0.5, 1.5))
def test_form_derivatives_match_finite_differences(form, coefficients, t):
    code, c = forms.pack(form, coefficients)
    h = 1e-5
    y, d1, d2 = forms.evaluate(code, c, t)
    yp, d1p, _ = forms.evaluate(code, c, t + h)
    ym, d1m, _ = forms.evaluate(code, c, t - h)
    assert_allclose(d1, (yp - ym) / (2 * h), rtol=tol.FD_FIRST, atol=tol.FD_FIRST)
    assert_allclose(d2, (d1p - d1m) / (2 * h), rtol=tol.FD_FIRST, atol=tol.FD_FIRST * 100)


def test_forms_evaluate_as_the_spec_writes_them():
    code, c = forms.pack("sinusoid", {"A": 0.083, "w": 13.326, "phi": math.pi / 2, "c": -0.257})
    assert_allclose(forms.evaluate(code, c, 0.1)[0], 0.083 * math.cos(1.3326) - 0.257, rtol=0, atol=tol.ALGEBRA)
    code, c = forms.pack("gaussian", {"A": -1.015, "mu": 0.243, "sigma": 0.119, "c": -0.149})
    assert_allclose(
        forms.evaluate(code, c, 0.3)[0],
        -1.015 * math.exp(-(((0.3 - 0.243) / 0.119) ** 2)) - 0.149,
        rtol=0,
        atol=tol.ALGEBRA,
    )


def test_pack_rejects_unknown_forms_and_coefficients():
    with pytest.raises(KeyError, match="known forms: linear, sinusoid, gaussian"):
        forms.pack("cubic", {})
    with pytest.raises(ValueError, match="takes coefficients A, w, phi, c"):
        forms.pack("sinusoid", {"A": 1.0})


def _psi(q, p, i, p0):
    """Output i's error h_a(q) - y_d(tau(q)) (the stance knee, slope or swing knee)."""
    tau = (gen.hip_x(q, p) - p0) / CTRL[0]
    actual = {1: q[1], 2: gen.slope(q, p), 3: q[3]}[i]
    return actual - forms.evaluate(S1_CODES[i], S1_COEFFS[i], tau)[0]


@given(q=angles, dq=rates, ddq=rates, p=params)
def test_output_rows_give_the_outputs_second_derivatives(q, dq, ddq, p):
    """psi'' = J ddq + extra (docs/model.md section 7.4), checked along q(s) = q + s dq + s^2/2 ddq by finite
    differences."""
    assume(gen.hip_z(q, p) - gen.joint_points(q, p)[3, 1] > 0.4)
    p0 = gen.hip_x(q, p) - 0.2
    J, extra, _, y, dy = output_rows(q, dq, p, S1_CODES, S1_COEFFS, CTRL, at(p0))
    h = 1e-4 / max(1.0, np.abs(dq).max(), np.abs(ddq).max() ** 0.5)

    def path(s):
        return q + s * dq + 0.5 * s * s * ddq

    for i in (1, 2, 3):
        f = [_psi(path(s), p, i, p0) for s in (-h, 0.0, h)]
        assert_allclose(y[i], f[1], rtol=0, atol=tol.ALGEBRA)
        assert_allclose(dy[i], (f[2] - f[0]) / (2 * h), rtol=tol.FD_FIRST, atol=tol.FD_FIRST)
        scale = 1 + abs(J[i] @ ddq + extra[i])
        assert_allclose(J[i] @ ddq + extra[i], (f[2] - 2 * f[1] + f[0]) / h**2, rtol=0, atol=1e-3 * scale)
    # the hip output: d/dt (dp_hip/dt) = J[0] ddq + extra[0]
    v = [gen.hip_x_jacobian(path(s), p) @ (dq + s * ddq) for s in (-h, h)]
    assert_allclose(J[0] @ ddq + extra[0], (v[1] - v[0]) / (2 * h), rtol=tol.FD_FIRST, atol=1e-4)


@given(q=angles, dq=rates, p=params)
def test_the_output_jacobian_is_block_triangular(q, dq, p):
    """The structure the closed loop's solve relies on: the hip speed and the stance knee involve only the stance
    leg's joints, the swing knee adds its own; exactly, for any legs."""
    p0 = gen.hip_x(q, p) - 0.1
    J = output_rows(q, dq, p, S1_CODES, S1_COEFFS, CTRL, at(p0))[0]
    assert J[0, 2] == J[0, 3] == J[1, 2] == J[1, 3] == J[3, 2] == 0.0
    assert J[3, 3] == 1.0


@given(q=angles, dq=rates, p=params)
def test_feedback_linearization_imposes_the_error_dynamics(q, dq, p):
    """With the healthy FL torque, y1' = -y1/eps and psi'' = -2/eps psi' - psi/eps^2 (paper eq. 11)."""
    assume(gen.hip_z(q, p) - gen.joint_points(q, p)[3, 1] > 0.4)
    p0 = gen.hip_x(q, p) - 0.1
    u, ddq, cond = control_law(q, dq, p, HEALTHY, S1_CODES, S1_COEFFS, CTRL, at(p0))
    assume(cond < 1e8)
    J, extra, v, _, _ = output_rows(q, dq, p, S1_CODES, S1_COEFFS, CTRL, at(p0))
    assert_allclose(J @ ddq + extra, v, rtol=1e-8, atol=1e-8 * (1 + np.abs(v).max()))
    # and the torques are what produces those accelerations
    assert_allclose(gen.mass_matrix(q, p) @ ddq + gen.bias(q, dq, p), u, rtol=1e-9, atol=1e-9)


@given(q=angles, dq=rates)
def test_prosthetic_constructions_put_the_pd_torque_on_the_prosthetic_knee(q, dq):
    p = ASYMMETRIC
    assume(gen.hip_z(q, p) - gen.joint_points(q, p)[3, 1] > 0.4)
    p0 = gen.hip_x(q, p) - 0.1
    for mode, joint, function in ((HU_OVERRIDE, 3, 3), (HU_LITERAL, 3, 3), (PR, 1, 1)):
        u, ddq, cond = control_law(q, dq, p, mode, S1_CODES, S1_COEFFS, CTRL, at(p0))
        assume(cond < 1e8)
        u_p = knee_pd(q, dq, p, S1_CODES, S1_COEFFS, CTRL, at(p0), function)
        assert_allclose(u[joint], u_p, rtol=tol.ALGEBRA, atol=tol.ALGEBRA)
        # the accelerations are the ones these torques produce (the override corrects the FL ones by M^-1 e3)
        scale = 1 + np.abs(u).max()
        assert_allclose(gen.mass_matrix(q, p) @ ddq + gen.bias(q, dq, p), u, rtol=0, atol=1e-9 * scale)
        J, extra, v, _, _ = output_rows(q, dq, p, S1_CODES, S1_COEFFS, CTRL, at(p0))
        held = {HU_OVERRIDE: [0, 1, 2], HU_LITERAL: [0, 1, 2], PR: [2, 3]}[mode]
        if mode == HU_OVERRIDE:
            held = []  # the override replaces one FL torque: no output is held exactly
        for i in held:
            assert_allclose(J[i] @ ddq + extra[i], v[i], rtol=1e-7, atol=1e-7 * (1 + abs(v[i])))
    # PR with a passive ankle applies no ankle torque
    u, _, _ = control_law(q, dq, p, PR, S1_CODES, S1_COEFFS, CTRL, at(p0))
    assert u[0] == 0.0


def _expected_condition(q, dq, p, mode, rows, ctrl, p0):
    """numpy's 1-norm condition number of the decoupling matrix A = (J M^-1)[outputs, inputs] (docs/model.md
    section 8.1); PR with a powered ankle also inverts the healthy 4x4 one."""
    J = output_rows(q, dq, p, S1_CODES, S1_COEFFS, ctrl, at(p0))[0]
    JMinv = J @ np.linalg.inv(gen.mass_matrix(q, p))
    expected = np.linalg.cond(JMinv[np.ix_(rows, rows)], 1)
    if mode == PR and ctrl[ALPHA] != 0.0:
        expected = max(expected, np.linalg.cond(JMinv, 1))
    return expected


CONSTRUCTIONS = ((HEALTHY, [0, 1, 2, 3]), (HU_OVERRIDE, [0, 1, 2, 3]), (HU_LITERAL, [0, 1, 2]), (PR, [2, 3]))
"""Each construction with the outputs (and inputs) its decoupling matrix holds."""


@settings(max_examples=60, deadline=None)  # the first example loads (or builds) the C engine
@given(q=angles, dq=rates, p=params, alpha=st.sampled_from([0.0, 0.6]))
def test_compiled_closed_loop_and_condition_number_match_numpy(q, dq, p, alpha):
    """The engine's compiled closed loop (``compiled.closed_loop_many``: scalar LDL^T solves, J^-1 by its block
    form) against the same law run with numpy (LAPACK solves); the law's condition number against numpy's."""
    assume(gen.hip_z(q, p) - gen.joint_points(q, p)[3, 1] > 0.4)
    p0 = gen.hip_x(q, p) - 0.1
    ctrl = CTRL.copy()
    ctrl[ALPHA] = alpha
    x = np.concatenate((q, dq))[None]
    for mode, rows in CONSTRUCTIONS:
        u, ddq, cond = control_law(q, dq, p, mode, S1_CODES, S1_COEFFS, ctrl, at(p0))
        expected = _expected_condition(q, dq, p, mode, rows, ctrl, p0)
        assume(expected < 1e8)
        assert_allclose(cond, expected, rtol=1e-7, atol=0, err_msg=f"mode {mode}: Python")
        u_c, ddq_c = (a[0] for a in compiled.closed_loop_many(x, p, mode, S1_CODES, S1_COEFFS, ctrl, at(p0)))
        scale = 1 + np.abs(u).max()
        assert_allclose(u_c, u, rtol=0, atol=1e-10 * scale, err_msg=f"mode {mode}: torques")
        assert_allclose(ddq_c, ddq, rtol=0, atol=1e-10 * (1 + np.abs(ddq).max()), err_msg=f"mode {mode}: ddq")


@settings(max_examples=30, deadline=None)
@given(q=angles, dq=rates, p=params, alpha=st.sampled_from([0.0, 0.6]))
def test_compiled_condition_number_matches_numpy(q, dq, p, alpha):
    """The condition number the compiled law returns (what ``singular_control`` is judged by) against numpy's."""
    assume(gen.hip_z(q, p) - gen.joint_points(q, p)[3, 1] > 0.4)
    p0 = gen.hip_x(q, p) - 0.1
    ctrl = CTRL.copy()
    ctrl[ALPHA] = alpha
    for mode, rows in CONSTRUCTIONS:
        expected = _expected_condition(q, dq, p, mode, rows, ctrl, p0)
        assume(expected < 1e8)
        cond_c = compiled.control_law(q, dq, p, mode, S1_CODES, S1_COEFFS, ctrl, at(p0))[2]
        assert_allclose(cond_c, expected, rtol=1e-7, atol=0, err_msg=f"mode {mode}: compiled")


@pytest.mark.parametrize(
    "defect, outputs",
    [
        ("hip speed and stance knee rows dependent", ALL4),
        ("swing slope independent of the swing hip", ALL4),
        ("swing knee row zero", ALL4),
        ("swing slope and swing knee rows equal", NSL_NSK),
        ("hip, stance knee, swing slope: stance knee row zero", HIP_STK_NSL),
    ],
)
def test_a_singular_decoupling_matrix_is_never_a_finite_condition(defect, outputs):
    """Exactly singular output Jacobians give NaN or inf (so ``singular_control``) in both paths, never a finite
    number below the threshold; an M that is not positive definite gives NaN compiled."""
    q = np.array([-0.37, -0.15, -2.33, -0.27])
    dq = np.array([6.2, -11.4, 3.9, -4.4])
    p = SYMMETRIC
    R = np.zeros((4, 8))
    R[:, :4] = output_rows(q, dq, p, S1_CODES, S1_COEFFS, CTRL, at(gen.hip_x(q, p) - 0.05))[0]
    if defect.startswith("hip speed"):
        R[1, :2] = 2.0 * R[0, :2]
    elif defect.startswith("swing slope independent"):
        R[2, 2] = 0.0
    elif defect.startswith("swing knee"):
        R[3, :] = 0.0
    elif defect.startswith("swing slope and"):
        R[3, :4] = R[2, :4]
    else:
        R[1, :] = 0.0
    M = gen.mass_matrix(q, p)
    with np.errstate(divide="ignore", invalid="ignore"):  # as the reference engine's check
        python = _condition(R, M, outputs, outputs, new_workspace())
    for cond in (python, compiled.condition(R, M, outputs, outputs)):
        assert not cond < SINGULAR_CONDITION, f"{defect}: condition {cond}"
    assert np.isnan(compiled.condition(R, -M, outputs, outputs)), "an indefinite M must give NaN"


def test_knee_pd_rate_includes_the_phase_rate():
    q = np.array([-0.37, -0.15, -2.33, -0.27])
    dq = np.array([6.2, -11.4, 3.9, -4.4])
    p, p0 = SYMMETRIC, gen.hip_x(q, SYMMETRIC) - 0.05
    tau = (gen.hip_x(q, p) - p0) / CTRL[0]
    dtau = gen.hip_x_jacobian(q, p) @ dq / CTRL[0]
    yd, yd1, _ = forms.evaluate(S1_CODES[3], S1_COEFFS[3], tau)
    expected = -1000.0 * (q[3] - yd) - 50.0 * (dq[3] - yd1 * dtau)
    assert_allclose(knee_pd(q, dq, p, S1_CODES, S1_COEFFS, CTRL, at(p0), 3), expected, rtol=1e-13, atol=1e-10)


def test_outputs_report_the_hip_target_of_the_domain():
    q = np.array([-0.37, -0.15, -2.33, -0.27])
    ya, yd, tau = outputs(q, np.zeros(4), SYMMETRIC, S1_CODES, S1_COEFFS, CTRL, at(gen.hip_x(q, SYMMETRIC)))
    assert yd[0] == CTRL[V_TARGET] and tau == 0.0 and ya[1] == q[1]
