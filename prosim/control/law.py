"""Outputs, phase variable, feedback linearization and the prosthetic knee's PD (spec sections 7-8).

Everything here takes the domain as plain arrays (the architecture's "engine is data"), so the reference
path calls these functions with numpy and the compiled engine compiles the same code:

- ``p`` (18,): the parameter vector of prosim.model.parameters;
- ``mode``: which construction drives the joints (``HEALTHY``, ``HU_OVERRIDE``, ``HU_LITERAL``, ``PR``,
  ``PASSIVE``);
- ``codes`` (4,), ``coeffs`` (4, 4): the human functions in output order (hip position, stance knee, swing
  slope, swing knee), as packed by prosim.control.forms;
- ``ctrl`` (6,): ``v_hip`` (Table I hip speed, m/s, for tau), ``v_target`` (the hip-velocity output's target,
  ``hip_velocity_scale * v_hip`` in HU), ``eps`` (s), ``kp`` (N m/rad), ``kd`` (N m s/rad), ``alpha`` (powered
  ankle fraction);
- ``p0``: the hip position at the step's start (m), so tau = 0 there (spec 7.3).
"""

from __future__ import annotations

import numpy as np

from prosim.control.forms import evaluate
from prosim.model._generated import (
    bias,
    hip_x,
    hip_x_curvature,
    hip_x_jacobian,
    mass_matrix,
    slope,
    slope_curvature,
    slope_jacobian,
)

HEALTHY, HU_OVERRIDE, HU_LITERAL, PR, PASSIVE = 0, 1, 2, 3, 4
MODE_NAMES = ("healthy", "HU override", "HU literal", "PR", "passive")

# indices into ctrl
V_HIP, V_TARGET, EPS, KP, KD, ALPHA = 0, 1, 2, 3, 4, 5
N_CTRL = 6

# output order: hip velocity, stance knee, swing slope, swing knee
Y_HIP, Y_STK, Y_NSL, Y_NSK = 0, 1, 2, 3


def phase(q, dq, p, v_hip, p0):
    """tau(q) and dtau/dt (paper eq. 9): the hip's forward travel since the step's start over v_hip."""
    Jp = hip_x_jacobian(q, p)
    return (hip_x(q, p) - p0) / v_hip, (Jp @ dq) / v_hip


def output_rows(q, dq, p, codes, coeffs, ctrl, p0):
    """Rows of the output dynamics for all four outputs.

    Returns ``(J, extra, v, y, dy)``: the Jacobians ``J`` (4, 4) such that each output's highest derivative
    is ``J[i] @ ddq + extra[i]``; the feedback-linearizing target ``v`` (4,) (paper eq. 11:
    ``y1' = -y1/eps``, ``psi'' = -2/eps psi' - psi/eps^2``); the errors ``y`` and their rates ``dy``
    (``dy[0]`` is unused: the hip output has relative degree one).
    """
    v_hip, v_target, eps = ctrl[V_HIP], ctrl[V_TARGET], ctrl[EPS]
    Jp = hip_x_jacobian(q, p)
    cp = hip_x_curvature(q, dq, p)
    dp = Jp @ dq
    tau = (hip_x(q, p) - p0) / v_hip
    dtau = dp / v_hip

    J = np.zeros((4, 4))
    extra = np.zeros(4)
    v = np.zeros(4)
    y = np.zeros(4)
    dy = np.zeros(4)

    # y1 = dp_hip/dt - v_target (relative degree 1)
    J[0, :] = Jp
    extra[0] = cp
    y[0] = dp - v_target
    v[0] = -y[0] / eps

    for i in range(1, 4):
        if i == Y_NSL:
            h = slope(q, p)
            Jh = slope_jacobian(q, p)
            ch = slope_curvature(q, dq, p)
        else:
            k = 1 if i == Y_STK else 3
            h = q[k]
            Jh = np.zeros(4)
            Jh[k] = 1.0
            ch = 0.0
        yd, yd1, yd2 = evaluate(codes[i], coeffs[i], tau)
        Jpsi = Jh - (yd1 / v_hip) * Jp  # spec 7.4
        psi = h - yd
        dpsi = Jpsi @ dq
        J[i, :] = Jpsi
        extra[i] = ch - yd2 * dtau * dtau - yd1 * cp / v_hip
        y[i] = psi
        dy[i] = dpsi
        v[i] = -2.0 / eps * dpsi - psi / (eps * eps)
    return J, extra, v, y, dy


def knee_pd(q, dq, p, codes, coeffs, ctrl, p0, joint, function):
    """PD torque toward a human knee function: u_p = -kp y_p - kd y_p' (spec 8.3), y_p' with the tau' term."""
    tau, dtau = phase(q, dq, p, ctrl[V_HIP], p0)
    yd, yd1, _ = evaluate(codes[function], coeffs[function], tau)
    return -ctrl[KP] * (q[joint] - yd) - ctrl[KD] * (dq[joint] - yd1 * dtau)


def _linearize(J, extra, v, Minv, F0, outputs, inputs):
    """u on ``inputs`` making ``outputs`` follow ``v`` (paper eq. 11); returns (u_s, cond(A))."""
    n = outputs.shape[0]
    A = np.empty((n, n))
    b = np.empty(n)
    a0 = Minv @ F0
    for r in range(n):
        o = outputs[r]
        b[r] = J[o] @ a0 + extra[o]
        for c in range(n):
            A[r, c] = J[o] @ Minv[:, inputs[c]]
    cond = np.linalg.cond(A)
    rhs = np.empty(n)
    for r in range(n):
        rhs[r] = v[outputs[r]] - b[r]
    return np.linalg.solve(A, rhs), cond


ALL4 = np.array([0, 1, 2, 3])
HIP_STK_NSL = np.array([0, 1, 2])
NSL_NSK = np.array([2, 3])
HIP_SWK = np.array([2, 3])


def control_law(q, dq, p, mode, codes, coeffs, ctrl, p0):
    """Joint torques and accelerations of one domain's closed loop.

    Returns ``(u, ddq, cond)``: torques (4,) in N m, accelerations (4,) in rad/s^2, and the condition number
    of the decoupling matrix (0 where none is inverted).
    """
    M = mass_matrix(q, p)
    F = -bias(q, dq, p)
    Minv = np.linalg.inv(M)
    u = np.zeros(4)
    cond = 0.0
    if mode == PASSIVE:
        pass
    elif mode == HEALTHY or mode == HU_OVERRIDE:
        J, extra, v, _, _ = output_rows(q, dq, p, codes, coeffs, ctrl, p0)
        us, cond = _linearize(J, extra, v, Minv, F, ALL4, ALL4)
        u[:] = us
        if mode == HU_OVERRIDE:  # the prosthetic swing knee's FL torque is replaced by its PD
            u[3] = knee_pd(q, dq, p, codes, coeffs, ctrl, p0, 3, Y_NSK)
    elif mode == HU_LITERAL:  # the paper's wording: u_p into the drift, FL of [y1, y_stk, y_nsl]
        u[3] = knee_pd(q, dq, p, codes, coeffs, ctrl, p0, 3, Y_NSK)
        J, extra, v, _, _ = output_rows(q, dq, p, codes, coeffs, ctrl, p0)
        us, cond = _linearize(J, extra, v, Minv, F + u, HIP_STK_NSL, HIP_STK_NSL)
        u[0:3] = us
    else:  # PR: prosthetic stance knee by PD, ankle passive or powered, FL of [y_nsl, y_nsk] by hip, swing knee
        u[1] = knee_pd(q, dq, p, codes, coeffs, ctrl, p0, 1, Y_STK)
        J, extra, v, _, _ = output_rows(q, dq, p, codes, coeffs, ctrl, p0)
        if ctrl[ALPHA] != 0.0:
            # the healthy 4-output FL torque at this state, with the Table I hip speed (spec 8.3)
            ctrl_h = ctrl.copy()
            ctrl_h[V_TARGET] = ctrl[V_HIP]
            Jh, extra_h, v_h, _, _ = output_rows(q, dq, p, codes, coeffs, ctrl_h, p0)
            uh, cond_h = _linearize(Jh, extra_h, v_h, Minv, F, ALL4, ALL4)
            u[0] = ctrl[ALPHA] * uh[0]
        us, cond = _linearize(J, extra, v, Minv, F + u, NSL_NSK, HIP_SWK)
        if ctrl[ALPHA] != 0.0:
            cond = max(cond, cond_h)
        u[2:4] = us
    ddq = Minv @ (F + u)
    return u, ddq, cond


def outputs(q, dq, p, codes, coeffs, ctrl, p0):
    """Actual and desired outputs and tau: ``(y_actual (4,), y_desired (4,), tau)``.

    The hip entry is the hip speed (m/s) against its target; the others are angles (rad) or the slope (-).
    """
    tau, dtau = phase(q, dq, p, ctrl[V_HIP], p0)
    ya = np.array([hip_x_jacobian(q, p) @ dq, q[1], slope(q, p), q[3]])
    yd = np.empty(4)
    yd[0] = ctrl[V_TARGET]
    for i in range(1, 4):
        yd[i] = evaluate(codes[i], coeffs[i], tau)[0]
    return ya, yd, tau
