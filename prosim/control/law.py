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

from prosim._jit import jitable
from prosim._linalg import dot, inv, matvec, norm1, rows_times
from prosim.control.forms import evaluate
from prosim.model._generated import closed_loop_terms, hip_x, hip_x_jacobian, slope

HEALTHY, HU_OVERRIDE, HU_LITERAL, PR, PASSIVE = 0, 1, 2, 3, 4
MODE_NAMES = ("healthy", "HU override", "HU literal", "PR", "passive")

# indices into ctrl
V_HIP, V_TARGET, EPS, KP, KD, ALPHA = 0, 1, 2, 3, 4, 5
N_CTRL = 6

# output order: hip velocity, stance knee, swing slope, swing knee
Y_HIP, Y_STK, Y_NSL, Y_NSK = 0, 1, 2, 3


@jitable
def phase(q, dq, p, v_hip, p0):
    """tau(q) and dtau/dt (paper eq. 9): the hip's forward travel since the step's start over v_hip."""
    Jp = hip_x_jacobian(q, p)
    return (hip_x(q, p) - p0) / v_hip, dot(Jp, dq) / v_hip


@jitable
def _rows(T, q, dq, codes, coeffs, ctrl, p0):
    """The output rows from the closed-loop terms ``T`` (see ``output_rows``), packed as (4, 8):
    columns 0-3 J, then extra, v, y, dy."""
    v_hip, v_target, eps = ctrl[V_HIP], ctrl[V_TARGET], ctrl[EPS]
    Jp = T[21:25]
    cp = T[25]
    dp = dot(Jp, dq)
    tau = (T[20] - p0) / v_hip
    dtau = dp / v_hip
    R = np.zeros((4, 8))

    # y1 = dp_hip/dt - v_target (relative degree 1)
    for j in range(4):
        R[0, j] = Jp[j]
    R[0, 4] = cp
    R[0, 6] = dp - v_target
    R[0, 5] = -R[0, 6] / eps

    for i in range(1, 4):
        yd, yd1, yd2 = evaluate(codes[i], coeffs[i], tau)
        g = yd1 / v_hip
        for j in range(4):  # spec 7.4: J_psi = dh_a/dq - y_d'(tau) dp_hip/dq / v_hip
            R[i, j] = -g * Jp[j]
        if i == Y_NSL:
            h = T[26]
            for j in range(4):
                R[i, j] += T[27 + j]
            ch = T[31]
        else:
            k = 1 if i == Y_STK else 3
            h = q[k]
            R[i, k] += 1.0
            ch = 0.0
        psi = h - yd
        dpsi = 0.0
        for j in range(4):
            dpsi += R[i, j] * dq[j]
        R[i, 4] = ch - yd2 * dtau * dtau - yd1 * cp / v_hip
        R[i, 5] = -2.0 / eps * dpsi - psi / (eps * eps)
        R[i, 6] = psi
        R[i, 7] = dpsi
    return R


@jitable
def output_rows(q, dq, p, codes, coeffs, ctrl, p0):
    """Rows of the output dynamics for all four outputs.

    Returns ``(J, extra, v, y, dy)``: the Jacobians ``J`` (4, 4) such that each output's highest derivative
    is ``J[i] @ ddq + extra[i]``; the feedback-linearizing target ``v`` (4,) (paper eq. 11:
    ``y1' = -y1/eps``, ``psi'' = -2/eps psi' - psi/eps^2``); the errors ``y`` and their rates ``dy``
    (``dy[0]`` is unused: the hip output has relative degree one).
    """
    R = _rows(closed_loop_terms(q, dq, p), q, dq, codes, coeffs, ctrl, p0)
    return R[:, :4], R[:, 4], R[:, 5], R[:, 6], R[:, 7]


@jitable
def _knee_pd(T, q, dq, codes, coeffs, ctrl, p0, joint, function):
    tau = (T[20] - p0) / ctrl[V_HIP]
    dtau = dot(T[21:25], dq) / ctrl[V_HIP]
    yd, yd1, _ = evaluate(codes[function], coeffs[function], tau)
    return -ctrl[KP] * (q[joint] - yd) - ctrl[KD] * (dq[joint] - yd1 * dtau)


@jitable
def knee_pd(q, dq, p, codes, coeffs, ctrl, p0, joint, function):
    """PD torque toward a human knee function: u_p = -kp y_p - kd y_p' (spec 8.3), y_p' with the tau' term."""
    return _knee_pd(closed_loop_terms(q, dq, p), q, dq, codes, coeffs, ctrl, p0, joint, function)


@jitable
def _linearize(R, Minv, F0, outputs, inputs):
    """u on ``inputs`` making ``outputs`` follow their targets (paper eq. 11); returns (u_s, cond(A)).

    ``R`` are the packed output rows of ``_rows``. The condition number is the 1-norm one,
    ||A||_1 ||A^-1||_1 (NaN for a singular A).
    """
    n = outputs.shape[0]
    JM = rows_times(R, outputs, Minv)  # (n, 4): the held outputs' rows of J M^-1
    A = np.empty((n, n))
    rhs = np.empty(n)
    for r in range(n):
        o = outputs[r]
        for c in range(n):
            A[r, c] = JM[r, inputs[c]]
        rhs[r] = R[o, 5] - (dot(JM[r], F0) + R[o, 4])
    Ainv = inv(A)
    return matvec(Ainv, rhs), norm1(A) * norm1(Ainv)


ALL4 = np.array([0, 1, 2, 3])
HIP_STK_NSL = np.array([0, 1, 2])
NSL_NSK = np.array([2, 3])
HIP_SWK = np.array([2, 3])


@jitable
def control_law(q, dq, p, mode, codes, coeffs, ctrl, p0):
    """Joint torques and accelerations of one domain's closed loop.

    Returns ``(u, ddq, cond)``: torques (4,) in N m, accelerations (4,) in rad/s^2, and the condition number
    of the decoupling matrix (0 where none is inverted).
    """
    T = closed_loop_terms(q, dq, p)
    M = T[0:16].reshape((4, 4))
    F = T[16:20]
    F *= -1.0  # in place: F = -bias
    Minv = inv(M)
    u = np.zeros(4)
    cond = 0.0
    if mode == PASSIVE:
        pass
    elif mode == HEALTHY or mode == HU_OVERRIDE:
        R = _rows(T, q, dq, codes, coeffs, ctrl, p0)
        us, cond = _linearize(R, Minv, F, ALL4, ALL4)
        u[:] = us
        if mode == HU_OVERRIDE:  # the prosthetic swing knee's FL torque is replaced by its PD
            u[3] = _knee_pd(T, q, dq, codes, coeffs, ctrl, p0, 3, Y_NSK)
    elif mode == HU_LITERAL:  # the paper's wording: u_p into the drift, FL of [y1, y_stk, y_nsl]
        u[3] = _knee_pd(T, q, dq, codes, coeffs, ctrl, p0, 3, Y_NSK)
        R = _rows(T, q, dq, codes, coeffs, ctrl, p0)
        us, cond = _linearize(R, Minv, F + u, HIP_STK_NSL, HIP_STK_NSL)
        u[0:3] = us
    else:  # PR: prosthetic stance knee by PD; ankle passive or powered; FL of [y_nsl, y_nsk] by hip, swing knee
        u[1] = _knee_pd(T, q, dq, codes, coeffs, ctrl, p0, 1, Y_STK)
        R = _rows(T, q, dq, codes, coeffs, ctrl, p0)
        cond_h = 0.0
        if ctrl[ALPHA] != 0.0:
            # the healthy 4-output FL torque at this state, with the Table I hip speed (spec 8.3)
            R_h = R.copy()
            R_h[0, 6] = dot(T[21:25], dq) - ctrl[V_HIP]
            R_h[0, 5] = -R_h[0, 6] / ctrl[EPS]
            uh, cond_h = _linearize(R_h, Minv, F, ALL4, ALL4)
            u[0] = ctrl[ALPHA] * uh[0]
        us, cond = _linearize(R, Minv, F + u, NSL_NSK, HIP_SWK)
        if ctrl[ALPHA] != 0.0:
            cond = max(cond, cond_h)
        u[2:4] = us
    F += u  # in place: the generalized forces -bias + u
    ddq = matvec(Minv, F)
    return u, ddq, cond


@jitable
def outputs(q, dq, p, codes, coeffs, ctrl, p0):
    """Actual and desired outputs and tau: ``(y_actual (4,), y_desired (4,), tau)``.

    The hip entry is the hip speed (m/s) against its target; the others are angles (rad) or the slope (-).
    """
    tau, dtau = phase(q, dq, p, ctrl[V_HIP], p0)
    ya = np.array([dot(hip_x_jacobian(q, p), dq), q[1], slope(q, p), q[3]])
    yd = np.empty(4)
    yd[0] = ctrl[V_TARGET]
    for i in range(1, 4):
        yd[i] = evaluate(codes[i], coeffs[i], tau)[0]
    return ya, yd, tau
