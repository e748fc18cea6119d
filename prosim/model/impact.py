"""Foot strike: the plastic impact in extended coordinates and the relabeling of the legs (docs/model.md section 6)."""

from __future__ import annotations

import math

import numpy as np

from prosim._linalg import dot, solve_into, spd_solve_into
from prosim.model._generated import (
    extended_mass_matrix,
    stance_ankle_derivatives,
    swing_arc_jacobian_ext,
    swing_foot_height,
    swing_foot_height_jacobian,
    swing_foot_jacobian_ext,
)
from prosim.model.feet import guard_height, has_arc, stance_arc, swing_contact_angle

SECTION_ITERATIONS = 60
"""Secant iterations for the section's stance angle with a roll-over foot (it converges in about 6)."""

RELABEL = np.array(
    [
        [1.0, 1.0, 1.0, -1.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ]
)
"""R of the paper's eq. 7 in the coordinates of docs/model.md section 3: an involution."""

RELABEL_OFFSET = np.array([math.pi, 0.0, -2.0 * math.pi, 0.0])
"""c: q^+ = R q^- + c."""


def impact_velocity(q: np.ndarray, dq_minus: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Extended post-impact velocities (6,) from the pre-impact shape velocities (paper eq. 6).

    The swing foot strikes plastically: ``dqe+ = (I - Me^-1 J^T (J Me^-1 J^T)^-1 J) dqe-`` with
    ``dqe- = (0, 0, dq-)``; positions do not change. Me is symmetric positive definite, so the rows of
    (Me^-1 J^T)^T solve Me x = J[r] (``spd_solve_into``); the impulse solves a 2x2 system.

    With roll-over feet (docs/model.md section 3a) the extended coordinates' base is the stance ankle, which a
    rolling stance foot moves, ``(dp_x, dp_z) = dA/dq0 dq0-``, and J is that of the swing arc's material point
    at its lowest point (``swing_contact_angle``): the new contact point, which the impact stops.
    """
    Me = extended_mass_matrix(q, p)  # shorthand: D_e
    dqe_minus = np.zeros(6)
    dqe_minus[2:] = dq_minus
    if has_arc(p):
        J = swing_arc_jacobian_ext(q, p, swing_contact_angle(q, p))
        if stance_arc(p):
            dA = stance_ankle_derivatives(q, p)
            dqe_minus[0], dqe_minus[1] = dA[0] * dq_minus[0], dA[1] * dq_minus[0]
    else:
        J = swing_foot_jacobian_ext(q, p)
    X = np.empty((2, 6))  # X = (Me^-1 J^T)^T
    spd_solve_into(Me, J, X, 2, np.empty((6, 8)))
    G = np.empty((2, 2))  # J Me^-1 J^T
    b = np.empty(2)  # J dqe-
    for r in range(2):
        b[r] = dot(J[r], dqe_minus)
        for c in range(2):
            G[r, c] = dot(J[r], X[c])
    impulse = np.empty(2)
    solve_into(G, b, impulse, np.empty((2, 3)))
    return dqe_minus - (X[0] * impulse[0] + X[1] * impulse[1])


def relabel(q: np.ndarray, dq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Swap the legs' roles: the old swing foot becomes the stance foot (paper eq. 7)."""
    return RELABEL @ q + RELABEL_OFFSET, RELABEL @ dq


def impact_map(q_minus: np.ndarray, dq_minus: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Delta: the plastic impact then the relabeling; returns the post-impact (q+, dq+) in the new labels."""
    dqe_plus = impact_velocity(q_minus, dq_minus, p)
    return relabel(q_minus, dqe_plus[2:])


def section_stance_angle(q_rest: np.ndarray, p: np.ndarray) -> float:
    """The stance-foot angle q0 that puts the swing foot on the ground (h(q) = 0), root in (-pi/2, pi/2).

    Every term of h is a length times cos(q0 + constant), so h(q0) = a cos q0 - b sin q0 exactly, with
    a = h(0) and b = -dh/dq0(0); the root is q0 = atan(a / b) (docs/model.md section 9). With roll-over feet the
    guard has other terms and the root is refined from that one (``_arc_section_angle``).
    """
    q = np.zeros(4)
    q[1:] = q_rest[:3]
    a = swing_foot_height(q, p)
    b = -swing_foot_height_jacobian(q, p)[0]
    if b == 0.0:  # the swing foot cannot reach the ground for any stance angle in (-pi/2, pi/2)
        return math.nan
    root = math.atan(a / b)
    if not has_arc(p):
        return root
    return _arc_section_angle(q, root, p)


def _arc_section_angle(q, start, p):
    """The root of the guard (``guard_height``) in q0 with roll-over feet, by the secant method from the point
    feet's root ``start``: the arcs move the root by about their height over the ankle's. NaN if it fails."""
    x0, x1 = start, start + 1e-3
    q[0] = x0
    f0 = guard_height(q, p)
    if f0 == 0.0:  # arcs of radius 0 at the ankles, or the arc's lowest point at the ankle here
        return x0
    for _ in range(SECTION_ITERATIONS):
        q[0] = x1
        f1 = guard_height(q, p)
        if f1 == f0 or abs(x1 - x0) < 1e-15 * (1.0 + abs(x1)):  # converged (or flat: the check below judges)
            break
        x0, x1, f0 = x1, x1 - f1 * (x1 - x0) / (f1 - f0), f1
    q[0] = x1
    if not (abs(x1) < 0.5 * math.pi and abs(guard_height(q, p)) < 1e-12):
        return math.nan
    return x1
