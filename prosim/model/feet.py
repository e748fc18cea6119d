"""Roll-over (arc) feet: the guard's lowest point, the rolling range and the terms a rolling stance foot adds
(docs/model.md section 3a).

A foot is a point at the ankle (the paper's) or an arc of radius R fixed to the shank, its centre at (forward,
up) from the ankle in the shank's frame, between its heel and toe ends (angles in the shank's frame from the
arc's bottom). The generated model (``prosim.model._generated``) holds the expressions (the stance ankle's
rolling motion, the swing arc's points and Jacobians, J_com and its curvature); this module chooses between them
and assembles the rolling foot's terms of M and bias from them (``add_arc_terms``). A domain whose feet are both
points takes exactly the point-foot code paths: its callers test ``has_arc`` / ``stance_arc`` first, and nothing
here adds an operation to them. The compiled engine's port is ``prosim/simulate/c/hybrid.c``.
"""

from __future__ import annotations

import math

from prosim.model._generated import (
    FOOT_HEEL,
    FOOT_ON,
    FOOT_TOE,
    LINK_MASS,
    P_GRAVITY,
    P_HIP_MASS,
    P_STANCE_CALF,
    P_STANCE_FOOT,
    P_STANCE_THIGH,
    P_SWING_CALF,
    P_SWING_FOOT,
    P_SWING_THIGH,
    T_BIAS,
    T_M,
    com_curvature_into,
    com_jacobian,
    com_jacobian_into,
    kinetic_energy,
    potential_energy,
    stance_ankle_derivatives,
    stance_ankle_derivatives_into,
    stance_ankle_z,
    swing_arc_height,
    swing_foot_height,
)


def walker_mass(p):
    """The walker's mass (kg): the hip and the four links."""
    return (
        p[P_HIP_MASS]
        + p[P_STANCE_CALF + LINK_MASS]
        + p[P_STANCE_THIGH + LINK_MASS]
        + p[P_SWING_THIGH + LINK_MASS]
        + p[P_SWING_CALF + LINK_MASS]
    )


def stance_arc(p):
    """Whether the stance foot is a roll-over arc."""
    return p[P_STANCE_FOOT + FOOT_ON] != 0.0


def swing_arc(p):
    """Whether the swing foot is a roll-over arc."""
    return p[P_SWING_FOOT + FOOT_ON] != 0.0


def has_arc(p):
    """Whether either foot is a roll-over arc (false: the point-foot model, exactly as without feet)."""
    return p[P_STANCE_FOOT + FOOT_ON] != 0.0 or p[P_SWING_FOOT + FOOT_ON] != 0.0


def swing_shank_angle(q):
    """The swing shank's angle from the vertical (its knee leaning forward positive), wrapped to [-pi, pi]."""
    a = q[0] + q[1] + q[2] + math.pi - q[3]
    return math.atan2(math.sin(a), math.cos(a))


def swing_contact_angle(q, p):
    """The shank-frame angle of the swing arc's lowest point on its extent: the angle of the swing shank (the
    arc's point below its centre), clamped to the arc's heel and toe ends (rad; 0 for a point foot)."""
    if not swing_arc(p):
        return 0.0
    a = swing_shank_angle(q)
    return min(max(a, p[P_SWING_FOOT + FOOT_HEEL]), p[P_SWING_FOOT + FOOT_TOE])


def guard_height(q, p):
    """The guard h(q) (m): the height over the ground of the swing foot's lowest point (a point foot: its ankle;
    an arc: its lowest point on its extent), the stance foot rolling or pinned."""
    if not has_arc(p):
        return swing_foot_height(q, p)
    return stance_ankle_z(q, p) + swing_arc_height(q, p, swing_contact_angle(q, p))


def rolling_margin(q, p):
    """How far the stance arc's contact is from its nearer end (rad, shank frame; its downward zero is a fall,
    ``rolled_off_foot``); 1 for a point foot, which cannot roll off."""
    if not stance_arc(p):
        return 1.0
    return min(q[0] - p[P_STANCE_FOOT + FOOT_HEEL], p[P_STANCE_FOOT + FOOT_TOE] - q[0])


def add_arc_terms(q, dq, p, T, scratch):
    """Add a rolling stance foot's terms to ``closed_loop_terms``' output ``T`` in place (M and bias); nothing
    for a point stance foot. ``scratch`` (4, 4), overwritten (J_com in its first two rows, then c and A', A''):
    nothing is allocated (and the closed loop's workspace keeps its size, which the point-foot engine's speed
    depends on).

    Every point moves with the ankle, r = A(q0) + rho(q), so the Lagrangian gains
    m A' dq0 . (J_com dq) + m |A'|^2 dq0^2 / 2 + m g A_z (m the walker's mass, A' = dA/dq0). Lagrange's equations
    of these terms (tools/generate_model.py, ``derive_arc_feet``): M += m (e0 w^T + w e0^T + |A'|^2 e0 e0^T),
    w = J_com^T A'; bias += m (e0 (A' . c + (A' . A'') dq0^2 + g A'_z) + dq0^2 J_com^T A''), c = J_com' dq.
    """
    if not stance_arc(p):
        return
    J, c, dA = scratch[:2], scratch[2, :2], scratch[3]
    com_jacobian_into(q, p, J)  # shorthand: J_com (2, 4)
    com_curvature_into(q, dq, p, c)
    stance_ankle_derivatives_into(q, p, dA)
    m = walker_mass(p)
    ax, az, bx, bz = dA[0], dA[1], dA[2], dA[3]  # A' and A''
    w0 = dq[0] * dq[0]
    for j in range(4):
        w = m * (J[0, j] * ax + J[1, j] * az)
        T[T_M + j] += w  # row 0
        T[T_M + 4 * j] += w  # column 0 (the corner twice)
        T[T_BIAS + j] += m * w0 * (J[0, j] * bx + J[1, j] * bz)
    T[T_M] += m * (ax * ax + az * az)
    T[T_BIAS] += m * (ax * c[0] + az * c[1] + (ax * bx + az * bz) * w0 + p[P_GRAVITY] * az)


def total_kinetic_energy(q, dq, p):
    """The walker's kinetic energy (J), its stance foot pinned or rolling (``add_arc_terms``' Lagrangian)."""
    if not stance_arc(p):
        return kinetic_energy(q, dq, p)
    J, dA = com_jacobian(q, p), stance_ankle_derivatives(q, p)
    vx, vz = J[0] @ dq, J[1] @ dq
    rolling = dq[0] * (dA[0] * vx + dA[1] * vz) + 0.5 * (dA[0] * dA[0] + dA[1] * dA[1]) * dq[0] * dq[0]
    return kinetic_energy(q, dq, p) + walker_mass(p) * rolling


def total_potential_energy(q, p):
    """The walker's potential energy (J), zero at the ground, its stance foot pinned or rolling."""
    if not stance_arc(p):
        return potential_energy(q, p)
    return potential_energy(q, p) + walker_mass(p) * p[P_GRAVITY] * stance_ankle_z(q, p)
