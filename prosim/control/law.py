"""Outputs, phase variable, impact-smooth blending, feedback linearization, the prosthetic knee's PD and torque
saturation (docs/model.md sections 7-8).

One module on purpose (about 570 lines): the closed loop, one small function per construction, ported as one
unit into the C engine; the blending's step start and the constructions all work on the same packed output rows.

Everything here takes the domain as plain arrays (the architecture's "engine is data"), so the reference
path calls these functions with numpy and the compiled engine runs their C port (``prosim/simulate/c/closed_loop.c``,
statement by statement, with the same workspace):

- ``p`` (N_PARAMS,): the parameter vector of prosim.model.parameters (a roll-over stance foot adds its terms to
  M and bias, prosim.model.feet);
- ``mode``: which construction drives the joints (``HEALTHY``, ``HU_OVERRIDE``, ``HU_LITERAL``, ``PR``,
  ``PASSIVE``);
- ``codes`` (4,), ``coeffs`` (4, N_COEFFS): the human functions in output order (hip position, stance knee, swing
  slope, swing knee), as packed by prosim.control.forms;
- ``ctrl`` (N_CTRL,): ``v_hip`` (Table I hip speed, m/s, for tau), ``v_target`` (the hip-velocity output's target,
  ``hip_velocity_scale * v_hip`` in HU), ``eps`` (s), ``kp`` (N m/rad), ``kd`` (N m s/rad), ``alpha`` (powered
  ankle fraction), ``blend`` (the blending fraction, 0 off), ``blend_rates`` (1: blend the rates too),
  ``blend_knee_rate`` (1: blend the prosthetic knee's rate), ``knee_output`` (the output the prosthetic knee's
  PD tracks, ``Y_STK`` or ``Y_NSK``; 0 where no PD), ``saturate`` (1: clip the torques), ``u_max`` (4,) each
  coordinate's torque limit (N m, inf for none);
- ``step`` (N_STEP,): what the step's start fixes, from its post-impact state alone (``step_start``): the hip's
  forward position (m), so tau = 0 there (docs/model.md section 7.3), and the impact-smooth blending's phase
  span and post-impact output errors (docs/model.md section 8.4).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from prosim._linalg import dot, inv_into, matvec_into, norm1, solve_into, spd_solve_into
from prosim.control.forms import evaluate
from prosim.model._generated import (
    N_TERMS,
    T_BIAS,
    T_HIP_X,
    T_HIP_X_CURVATURE,
    T_HIP_X_JACOBIAN,
    T_M,
    T_SLOPE,
    T_SLOPE_CURVATURE,
    T_SLOPE_JACOBIAN,
    closed_loop_terms,
    closed_loop_terms_into,
    hip_x,
    hip_x_jacobian,
    slope,
)
from prosim.model.feet import add_arc_terms, stance_arc

HEALTHY, HU_OVERRIDE, HU_LITERAL, PR, PASSIVE = 0, 1, 2, 3, 4
MODE_NAMES = ("healthy", "HU override", "HU literal", "PR", "passive")

# indices into ctrl
V_HIP, V_TARGET, EPS, KP, KD, ALPHA, BLEND, BLEND_RATES, BLEND_KNEE_RATE, KNEE_OUTPUT, SATURATE, U_MAX = range(12)
N_CTRL = U_MAX + 4

# indices into step: the hip's forward position at the step's start (m); the blending's phase span tau_b (s, 0:
# no blending); the post-impact errors e0 of the four outputs (the hip speed's in m/s, then rad, -, rad); the
# post-impact error rates m0 per unit of tau of the three position outputs (rates blending; 0 otherwise)
S_HIP_X0, S_TAU_B, S_E0, S_M0 = 0, 1, 2, 6
N_STEP = 10

MIN_RATE_PHASE_SPEED = 0.05
"""The rates are blended only when the post-impact hip moves forward at more than this fraction of the nominal
speed (dtau/dt, dimensionless): the error rate per unit of tau divides by dtau/dt."""

# output order: hip velocity, stance knee, swing slope, swing knee
Y_HIP, Y_STK, Y_NSL, Y_NSK = 0, 1, 2, 3

# columns of the output rows R (4, N_ROW): the output's Jacobian J (R_J .. R_J + 3), then the rest of its
# highest derivative (J ddq + R_EXTRA), the feedback-linearizing target R_V, the error R_Y and its rate R_DY
R_J, R_EXTRA, R_V, R_Y, R_DY = 0, 4, 5, 6, 7
N_ROW = 8

Workspace = namedtuple(
    "Workspace", ("T", "M", "R", "R_h", "Minv", "A", "Ainv", "gj", "rhs", "u", "F", "F_h", "ddq", "X", "B")
)
"""Scratch arrays of one closed-loop evaluation (``new_workspace``; the C engine's ``Workspace`` struct has the
same fields, on the stack). ``u`` and ``ddq`` hold the result."""


def new_workspace():
    """A fresh ``Workspace``."""
    return Workspace(
        np.empty(N_TERMS),
        np.empty((4, 4)),
        np.zeros((4, N_ROW)),
        np.zeros((4, N_ROW)),
        np.empty((4, 4)),
        np.empty((4, 4)),
        np.empty((4, 4)),
        np.empty((4, 8)),
        np.empty(4),
        np.zeros(4),
        np.empty(4),
        np.empty(4),
        np.empty(4),
        np.empty((4, 4)),
        np.empty((4, 4)),
    )


def phase(q, dq, p, v_hip, hip_x0):
    """tau(q) and dtau/dt (paper eq. 9): the hip's forward travel since the step's start over v_hip."""
    Jp = hip_x_jacobian(q, p)
    return (hip_x(q, p) - hip_x0) / v_hip, dot(Jp, dq) / v_hip


def _rows(T, q, dq, codes, coeffs, ctrl, step):
    """The output rows from the closed-loop terms ``T`` (see ``output_rows``), packed as (4, 8):
    columns 0-3 J, then extra, v, y, dy."""
    R = np.zeros((4, 8))
    _rows_into(T, q, dq, codes, coeffs, ctrl, step, R)
    return R


def _rows_into(T, q, dq, codes, coeffs, ctrl, step, R):
    """``_rows`` into the (4, 8) array ``R``."""
    v_target = ctrl[V_TARGET]
    per_v = 1.0 / ctrl[V_HIP]  # reciprocals once: divisions are the closed loop's slowest instructions
    per_eps = 1.0 / ctrl[EPS]
    Jp = T[T_HIP_X_JACOBIAN : T_HIP_X_JACOBIAN + 4]
    cp = T[T_HIP_X_CURVATURE]
    dp = dot(Jp, dq)
    tau = (T[T_HIP_X] - step[S_HIP_X0]) * per_v
    dtau = dp * per_v
    blending = step[S_TAU_B] > 0.0
    b = db = ddb = r = dr = ddr = per_b = 0.0
    if blending:
        per_b = 1.0 / step[S_TAU_B]
        b, db, ddb, r, dr, ddr = blend_weights(tau * per_b)
    # every entry is written below, none accumulated: no zeroing
    # y1 = dp_hip/dt - v_target (relative degree 1), blended: - e0 b(s)
    for j in range(4):
        R[Y_HIP, R_J + j] = Jp[j]
    R[Y_HIP, R_EXTRA] = cp
    R[Y_HIP, R_Y] = dp - v_target
    if blending:
        e0 = step[S_E0 + Y_HIP]
        R[Y_HIP, R_Y] -= e0 * b
        R[Y_HIP, R_EXTRA] -= e0 * db * per_b * dtau
    R[Y_HIP, R_V] = -R[Y_HIP, R_Y] * per_eps
    R[Y_HIP, R_DY] = 0.0  # unused: the hip output has relative degree one

    for i in range(1, 4):
        yd, yd1, yd2 = evaluate(codes[i], coeffs[i], tau)
        if blending:  # y_d(tau) + e0 b(s) + m0 tau_b r(s), differentiated in tau (s = tau / tau_b)
            e0, m0 = step[S_E0 + i], step[S_M0 + i]
            yd += e0 * b + m0 * step[S_TAU_B] * r
            yd1 += e0 * db * per_b + m0 * dr
            yd2 += (e0 * ddb * per_b + m0 * ddr) * per_b
        g = yd1 * per_v
        for j in range(4):  # docs/model.md section 7.4: J_psi = dh_a/dq - y_d'(tau) dp_hip/dq / v_hip
            R[i, R_J + j] = -g * Jp[j]
        if i == Y_NSL:
            h = T[T_SLOPE]
            for j in range(4):
                R[i, R_J + j] += T[T_SLOPE_JACOBIAN + j]
            ch = T[T_SLOPE_CURVATURE]
        else:
            k = 1 if i == Y_STK else 3
            h = q[k]
            R[i, R_J + k] += 1.0
            ch = 0.0
        psi = h - yd
        dpsi = 0.0
        for j in range(4):
            dpsi += R[i, R_J + j] * dq[j]
        R[i, R_EXTRA] = ch - yd2 * dtau * dtau - g * cp
        R[i, R_V] = -2.0 * per_eps * dpsi - psi * per_eps * per_eps
        R[i, R_Y] = psi
        R[i, R_DY] = dpsi


def blend_weights(s):
    """The blending's weights at s = (tau - tau+) / tau_b and their first two derivatives in s:
    ``(b, b', b'', r, r', r'')``.

    b(s) = 1 - 10 s^3 + 15 s^4 - 6 s^5 carries the post-impact error away (b(0) = 1, b(1) = 0, zero slope and
    curvature at both ends); r(s) = s - 6 s^3 + 8 s^4 - 3 s^5 the post-impact error rate (r(0) = 0, r'(0) = 1,
    r''(0) = 0, zero value, slope and curvature at 1). Both are 0 from s = 1 on; before s = 0 (the hip moving
    back after the impact) b stays 1 and r continues as s, which keeps both twice differentiable there.
    """
    if s >= 1.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if s <= 0.0:
        return 1.0, 0.0, 0.0, s, 1.0, 0.0
    s2 = s * s
    s3 = s2 * s
    b = 1.0 + s3 * (-10.0 + s * (15.0 - 6.0 * s))
    db = s2 * (-30.0 + s * (60.0 - 30.0 * s))
    ddb = s * (-60.0 + s * (180.0 - 120.0 * s))
    r = s + s3 * (-6.0 + s * (8.0 - 3.0 * s))
    dr = 1.0 + s2 * (-18.0 + s * (32.0 - 15.0 * s))
    ddr = s * (-36.0 + s * (96.0 - 60.0 * s))
    return b, db, ddb, r, dr, ddr


def step_start(x0, p, codes, coeffs, ctrl):
    """What a step's post-impact state ``x0`` (8,) fixes for the whole step (``step``, N_STEP): the hip's
    forward position, and with blending (``ctrl[BLEND]`` > 0) the phase span tau_b = blend 2 |p_hip(q+)| / v_hip
    (the phase the step would take at the nominal speed), the outputs' errors e0 = y_a(q+) - y_d(0) and, with
    ``blend_rates``, their rates per unit of tau (docs/model.md section 8.4; not when the hip barely moves forward,
    ``MIN_RATE_PHASE_SPEED``). With the hip above the stance foot (p_hip(q+) = 0) tau_b is 0: no blending.

    A function of ``x0`` alone, never of the previous step, so that the Poincare map depends on z only.
    """
    step = np.zeros(N_STEP)
    step_start_into(x0, p, codes, coeffs, ctrl, new_workspace(), step)
    return step


def step_start_into(x0, p, codes, coeffs, ctrl, ws, step):
    """``step_start`` into ``step`` (N_STEP,), zeroed first; ``ws`` (``new_workspace``) its scratch (the
    compiled engine's port allocates nothing)."""
    for i in range(step.size):
        step[i] = 0.0
    q, dq = x0[:4], x0[4:]
    step[S_HIP_X0] = hip_x(q, p)
    if ctrl[BLEND] > 0.0:
        closed_loop_terms_into(q, dq, p, ws.T)
        R = ws.R
        _rows_into(ws.T, q, dq, codes, coeffs, ctrl, step, R)  # tau_b = 0: unblended
        for i in range(4):
            step[S_E0 + i] = R[i, R_Y]
        dtau = dot(ws.T[T_HIP_X_JACOBIAN : T_HIP_X_JACOBIAN + 4], dq) / ctrl[V_HIP]  # = hip_x_jacobian's
        knee = int(ctrl[KNEE_OUTPUT])
        for i in range(1, 4):
            rate = ctrl[BLEND_RATES] != 0.0 or (i == knee and ctrl[BLEND_KNEE_RATE] != 0.0)
            if rate and dtau > MIN_RATE_PHASE_SPEED:
                step[S_M0 + i] = R[i, R_DY] / dtau
        step[S_TAU_B] = ctrl[BLEND] * 2.0 * abs(step[S_HIP_X0]) / ctrl[V_HIP]


def output_rows(q, dq, p, codes, coeffs, ctrl, step):
    """Rows of the output dynamics for all four outputs.

    Returns ``(J, extra, v, y, dy)``: the Jacobians ``J`` (4, 4) such that each output's highest derivative
    is ``J[i] @ ddq + extra[i]``; the feedback-linearizing target ``v`` (4,) (paper eq. 11:
    ``y1' = -y1/eps``, ``psi'' = -2/eps psi' - psi/eps^2``); the errors ``y`` and their rates ``dy``
    (``dy[0]`` is unused: the hip output has relative degree one).
    """
    R = _rows(closed_loop_terms(q, dq, p), q, dq, codes, coeffs, ctrl, step)
    return R[:, R_J : R_J + 4], R[:, R_EXTRA], R[:, R_V], R[:, R_Y], R[:, R_DY]


def _knee_pd(R, ctrl, output):
    """The PD torque on a knee from its output row of ``_rows``: y_p = q_knee - y_d(tau) is the row's error
    and y_p' = dq_knee - y_d'(tau) tau' its rate."""
    return -ctrl[KP] * R[output, R_Y] - ctrl[KD] * R[output, R_DY]


def knee_pd(q, dq, p, codes, coeffs, ctrl, step, output):
    """PD torque toward a human knee function: u_p = -kp y_p - kd y_p' (docs/model.md section 8.3), y_p' with
    the tau' term; ``output`` is the knee's output (``Y_STK`` or ``Y_NSK``)."""
    return _knee_pd(_rows(closed_loop_terms(q, dq, p), q, dq, codes, coeffs, ctrl, step), ctrl, output)


def _condition(R, M, outputs, inputs, ws):
    """The decoupling matrix A = (J M^-1)[outputs, inputs] and its 1-norm condition number ||A||_1 ||A^-1||_1
    (NaN or inf for a singular A; NaN, in the C engine, for an M that is not numerically positive definite, which a
    mass matrix with positive masses never is); A is left in ``ws.A`` (leading block).

    M is symmetric, so row r of J M^-1 solves M a = J[outputs[r]]: one LDL^T factorization, no inverse of M.
    Four outputs are always all four by all four torques (``ALL4``, in order): then A^-1 = M J^-1.
    """
    n = outputs.shape[0]
    A, B, X = ws.A, ws.B, ws.X
    for r in range(n):
        o = outputs[r]
        for k in range(4):
            B[r, k] = R[o, R_J + k]
    spd_solve_into(M, B, X, n, ws.gj)
    for r in range(n):
        for i in range(n):
            A[r, i] = X[r, inputs[i]]
    Ainv = ws.Ainv[:n, :n]
    if n == 4:  # all four outputs by all four torques: A^-1 = M J^-1, J^-1 by J's block-triangular form
        _inverse_outputs(R, X)
        for i in range(4):
            for j in range(4):
                acc = 0.0
                for k in range(4):
                    acc += M[i, k] * X[k, j]
                Ainv[i, j] = acc
    elif n == 2:
        per_det = 1.0 / (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0])
        Ainv[0, 0], Ainv[0, 1] = A[1, 1] * per_det, -A[0, 1] * per_det
        Ainv[1, 0], Ainv[1, 1] = -A[1, 0] * per_det, A[0, 0] * per_det
    else:
        inv_into(A[:n, :n], Ainv, ws.gj[:n, : 2 * n])
    return norm1(A[:n, :n]) * norm1(Ainv)


def _inverse_outputs(R, X):
    """J^-1 into ``X`` (4, 4) for the output Jacobian J = R[:, R_J:R_J + 4], by its block-triangular form (see
    ``_solve_outputs``); inf or NaN where J is singular."""
    J = R[:, R_J : R_J + 4]
    per_det = 1.0 / (J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0])
    per_33, per_22 = 1.0 / J[3, 3], 1.0 / J[2, 2]
    for c in range(4):
        x0 = (J[1, 1] * (c == 0) - J[0, 1] * (c == 1)) * per_det
        x1 = (J[0, 0] * (c == 1) - J[1, 0] * (c == 0)) * per_det
        x3 = ((c == 3) - J[3, 0] * x0 - J[3, 1] * x1) * per_33
        x2 = ((c == 2) - J[2, 0] * x0 - J[2, 1] * x1 - J[2, 3] * x3) * per_22
        X[0, c], X[1, c], X[2, c], X[3, c] = x0, x1, x2, x3


def _linearize(R, M, Minv, F0, outputs, inputs, ws, us, check):
    """Torques ``us`` on ``inputs`` making ``outputs`` follow their targets (paper eq. 11): the solution of
    A us = v - extra - J M^-1 F0 with the decoupling matrix A = (J M^-1)[outputs, inputs].

    ``R`` are the packed output rows of ``_rows``; ``ws`` a ``Workspace`` for the scratch. Returns A's
    condition number (``_condition``) if ``check``, else 0.
    """
    n = outputs.shape[0]
    A, rhs = ws.A, ws.rhs
    for r in range(n):
        o = outputs[r]
        acc_b = R[o, R_EXTRA]
        for c in range(4):  # (J M^-1)[o, c]
            jm = 0.0
            for k in range(4):
                jm += R[o, R_J + k] * Minv[k, c]
            acc_b += jm * F0[c]
            for i in range(n):
                if inputs[i] == c:
                    A[r, i] = jm
        rhs[r] = R[o, R_V] - acc_b
    solve_into(A, rhs[:n], us, ws.gj)
    return _condition(R, M, outputs, inputs, ws) if check else 0.0


def _solve_outputs(R, ddq):
    """ddq with J ddq = v - extra for all four outputs (J = R[:, R_J:R_J + 4]), by J's block-triangular
    structure.

    The hip's forward position depends on the stance leg alone (dp_hip/dq2 = dp_hip/dq3 = 0), so the rows of
    the hip speed and the stance knee involve ddq0 and ddq1 only, the swing knee's adds ddq3 and the swing
    slope's ddq2: a 2x2 solve and two substitutions instead of a pivoted 4x4 elimination (tests check J's
    sparsity). A singular J gives inf or NaN: at a Runge-Kutta stage the engines reject and shrink the step, as
    scipy does; at an accepted state the condition check reports ``singular_control``.
    """
    J = R[:, R_J : R_J + 4]
    r0 = R[Y_HIP, R_V] - R[Y_HIP, R_EXTRA]
    r1 = R[Y_STK, R_V] - R[Y_STK, R_EXTRA]
    per_det = 1.0 / (J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0])
    a0 = (r0 * J[1, 1] - J[0, 1] * r1) * per_det
    a1 = (J[0, 0] * r1 - J[1, 0] * r0) * per_det
    a3 = (R[Y_NSK, R_V] - R[Y_NSK, R_EXTRA] - J[3, 0] * a0 - J[3, 1] * a1) / J[3, 3]
    a2 = (R[Y_NSL, R_V] - R[Y_NSL, R_EXTRA] - J[2, 0] * a0 - J[2, 1] * a1 - J[2, 3] * a3) / J[2, 2]
    ddq[0], ddq[1], ddq[2], ddq[3] = a0, a1, a2, a3


def _torques(T, ddq, u):
    """u = M ddq + bias: the torques that produce the accelerations ``ddq``."""
    for i in range(4):
        acc = T[T_BIAS + i]
        for j in range(4):
            acc += T[T_M + 4 * i + j] * ddq[j]
        u[i] = acc


ALL4 = np.array([0, 1, 2, 3])
HIP_STK_NSL = np.array([0, 1, 2])
NSL_NSK = np.array([Y_NSL, Y_NSK])
HIP_SWK = np.array([2, 3])
E3 = np.array([0.0, 0.0, 0.0, 1.0])
E2 = np.array([0.0, 0.0, 1.0, 0.0])


def control_law(q, dq, p, mode, codes, coeffs, ctrl, step):
    """Joint torques and accelerations of one domain's closed loop.

    Returns ``(u, ddq, cond)``: torques (4,) in N m, accelerations (4,) in rad/s^2, and the condition number
    of the decoupling matrix (0 where none is inverted).
    """
    ws = new_workspace()
    cond = control_law_into(q, dq, p, mode, codes, coeffs, ctrl, step, ws, True)
    return ws.u.copy(), ws.ddq.copy(), cond


def control_law_into(q, dq, p, mode, codes, coeffs, ctrl, step, ws, check):
    """``control_law`` into the workspace ``ws`` (``ws.u``, ``ws.ddq``): the model's terms, then the
    construction of ``mode``.

    Returns the decoupling matrix's condition number if ``check``, else 0 (the engines check it at every
    accepted integrator step, not at every stage: a stage is not a state of the walker).
    """
    T = ws.T
    closed_loop_terms_into(q, dq, p, T)
    # a rolling stance foot's inertia and bias (nothing for a point foot); X is free scratch until the
    # construction below writes it
    if stance_arc(p):  # tested here, not only inside: a call passing five arrays costs point feet 5 % a step
        add_arc_terms(q, dq, p, T, ws.X)
    M = ws.M
    for i in range(4):
        for j in range(4):
            M[i, j] = T[T_M + 4 * i + j]
    if mode == HEALTHY or mode == HU_OVERRIDE:
        _rows_into(T, q, dq, codes, coeffs, ctrl, step, ws.R)
        cond = _healthy(T, M, ws, check)
        if mode == HU_OVERRIDE:
            _override_swing_knee(M, ctrl, ws)
    elif mode == PR:
        _rows_into(T, q, dq, codes, coeffs, ctrl, step, ws.R)
        cond = _prosthesis_stance(T, M, ctrl, ws, check)
    else:
        cond = _drift_only(T, M, q, dq, codes, coeffs, ctrl, step, mode, ws, check)
    if ctrl[SATURATE] != 0.0:
        _saturate(T, M, ctrl, ws)
    return cond


def _saturate(T, M, ctrl, ws):
    """Torque saturation (``controller.saturate``, docs/model.md section 8.5): each torque clipped to its
    joint's limit ``ctrl[U_MAX + j]``, and where one is clipped the accelerations recomputed from the torques
    applied, ddq = M^-1 (u - bias). A departure from exact feedback linearization: a clipped output no longer
    follows its target."""
    u = ws.u
    clipped = False
    for j in range(4):
        limit = ctrl[U_MAX + j]
        if u[j] > limit:
            u[j] = limit
            clipped = True
        elif u[j] < -limit:
            u[j] = -limit
            clipped = True
    if not clipped:
        return
    X, B = ws.X, ws.B
    for j in range(4):
        B[0, j] = u[j] - T[T_BIAS + j]
    spd_solve_into(M, B, X, 1, ws.gj)
    for j in range(4):
        ws.ddq[j] = X[0, j]


def _healthy(T, M, ws, check):
    """The healthy construction (docs/model.md section 8.2): all four outputs through all four torques, by
    J's block-triangular form (``_solve_outputs``); the torques from the accelerations."""
    _solve_outputs(ws.R, ws.ddq)
    _torques(T, ws.ddq, ws.u)
    return _condition(ws.R, M, ALL4, ALL4, ws) if check else 0.0


def _override_swing_knee(M, ctrl, ws):
    """HU, construction ``override``: the prosthetic swing knee's feedback-linearizing torque replaced by its PD
    (docs/model.md section 8.3); the accelerations it adds are M^-1 e3 times the difference."""
    u = ws.u
    u_p = _knee_pd(ws.R, ctrl, Y_NSK)
    X, B = ws.X, ws.B
    for j in range(4):
        B[0, j] = E3[j]
    spd_solve_into(M, B, X, 1, ws.gj)  # M^-1 e3: the accelerations a unit knee torque adds
    for j in range(4):
        ws.ddq[j] += X[0, j] * (u_p - u[3])
    u[3] = u_p


def _powered_ankle(T, M, ctrl, ws, check):
    """The powered prosthetic ankle's torque alpha u_H,0 into ``ws.u[0]`` (docs/model.md section 8.3): u_H the
    healthy 4-output torque at this state with the Table I hip speed. Returns the healthy decoupling matrix's
    condition number if ``check``, else 0."""
    R, R_h = ws.R, ws.R_h
    for i in range(4):
        for j in range(N_ROW):
            R_h[i, j] = R[i, j]
    R_h[Y_HIP, R_Y] = R[Y_HIP, R_Y] + (ctrl[V_TARGET] - ctrl[V_HIP])  # the Table I speed (blended as R)
    R_h[Y_HIP, R_V] = -R_h[Y_HIP, R_Y] * (1.0 / ctrl[EPS])  # as _rows_into
    _solve_outputs(R_h, ws.F_h)  # the healthy accelerations
    u_h = T[T_BIAS]
    for j in range(4):
        u_h += T[T_M + j] * ws.F_h[j]
    ws.u[0] = ctrl[ALPHA] * u_h
    return _condition(R_h, M, ALL4, ALL4, ws) if check else 0.0


def _prosthesis_stance(T, M, ctrl, ws, check):
    """PR (docs/model.md section 8.3): the prosthetic stance knee by PD, the ankle passive or powered (known
    torques, into the drift), then feedback linearization of [y_nsl, y_nsk] through the hip and the swing knee:
    a 2x2 system."""
    R, u = ws.R, ws.u
    u[1] = _knee_pd(R, ctrl, Y_STK)
    u[0] = 0.0
    cond_h = 0.0
    if ctrl[ALPHA] != 0.0:
        cond_h = _powered_ankle(T, M, ctrl, ws, check)
    # M^-1 of the drift (-bias with the known ankle and knee torques) and of unit hip and swing-knee torques
    X, B = ws.X, ws.B
    for j in range(4):
        B[0, j] = -T[T_BIAS + j]
        B[1, j] = E2[j]
        B[2, j] = E3[j]
    B[0, 0] += u[0]
    B[0, 1] += u[1]
    spd_solve_into(M, B, X, 3, ws.gj)
    # the swing slope and swing knee follow their targets: a 2x2 system for the hip and swing-knee torques
    a = ws.A
    for r in range(2):
        o = NSL_NSK[r]
        b = R[o, R_V] - R[o, R_EXTRA]
        for k in range(4):
            b -= R[o, R_J + k] * X[0, k]
        a00 = 0.0
        a01 = 0.0
        for k in range(4):
            a00 += R[o, R_J + k] * X[1, k]
            a01 += R[o, R_J + k] * X[2, k]
        a[r, 0], a[r, 1], ws.rhs[r] = a00, a01, b
    per_det = 1.0 / (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0])
    u[2] = (ws.rhs[0] * a[1, 1] - a[0, 1] * ws.rhs[1]) * per_det
    u[3] = (a[0, 0] * ws.rhs[1] - a[1, 0] * ws.rhs[0]) * per_det
    for j in range(4):
        ws.ddq[j] = X[0, j] + X[1, j] * u[2] + X[2, j] * u[3]
    if not check:
        return 0.0
    cond = _condition(R, M, NSL_NSK, HIP_SWK, ws)
    if ctrl[ALPHA] != 0.0 and not cond_h <= cond:  # NaN-safe: a singular healthy matrix counts
        cond = cond_h
    return cond


def _drift_only(T, M, q, dq, codes, coeffs, ctrl, step, mode, ws, check):
    """``PASSIVE`` (no torque) and HU's construction ``literal`` (the paper's wording, docs/model.md section
    8.3: the prosthetic knee's PD into the drift, then feedback linearization of [y1, y_stk, y_nsl] through the
    ankle, the stance knee and the hip), by an explicit inverse of M."""
    F, u, R, Minv = ws.F, ws.u, ws.R, ws.Minv
    cond = 0.0  # PASSIVE: no torque, no decoupling matrix
    for j in range(4):
        F[j] = -T[T_BIAS + j]  # -bias
        u[j] = 0.0
    inv_into(M, Minv, ws.gj)
    if mode == HU_LITERAL:
        _rows_into(T, q, dq, codes, coeffs, ctrl, step, R)
        u[3] = _knee_pd(R, ctrl, Y_NSK)
        F[3] += u[3]
        cond = _linearize(R, M, Minv, F, HIP_STK_NSL, HIP_STK_NSL, ws, u[0:3], check)
        F[3] -= u[3]
    for j in range(4):
        F[j] += u[j]  # the generalized forces -bias + u
    matvec_into(Minv, F, ws.ddq)
    return cond


def outputs(q, dq, p, codes, coeffs, ctrl, step):
    """Actual and desired outputs and tau: ``(y_actual (4,), y_desired (4,), tau)``.

    The hip entry is the hip speed (m/s) against its target; the others are angles (rad) or the slope (-). With
    blending the desired outputs are the blended references the controller tracks.
    """
    tau, dtau = phase(q, dq, p, ctrl[V_HIP], step[S_HIP_X0])
    ya = np.array([dot(hip_x_jacobian(q, p), dq), q[1], slope(q, p), q[3]])
    yd = np.empty(4)
    yd[0] = ctrl[V_TARGET]
    for i in range(1, 4):
        yd[i] = evaluate(codes[i], coeffs[i], tau)[0]
    if step[S_TAU_B] > 0.0:
        b, _, _, r, _, _ = blend_weights(tau / step[S_TAU_B])
        for i in range(4):
            yd[i] += step[S_E0 + i] * b + step[S_M0 + i] * step[S_TAU_B] * r
    return ya, yd, tau
