"""Roll-over (arc) feet: the guard's lowest point, the rolling range and the terms a rolling stance foot adds
(docs/model.md section 3a).

A foot is a point at the ankle (the paper's) or an arc of radius R fixed to the shank, its centre at (forward,
up) from the ankle in the shank's frame, between its heel and toe ends (angles in the shank's frame from the
arc's bottom). The generated model (``prosim.model._generated``) holds every expression; this module chooses
between them. A domain whose feet are both points takes exactly the point-foot code paths: ``has_arc`` is
false and nothing here adds an operation to them. Everything is ``jitable`` and allocates nothing (the compiled
integration loop runs without numba's runtime).
"""

from __future__ import annotations

import math

from prosim._jit import jitable
from prosim.model._generated import (
    FOOT_HEEL,
    FOOT_ON,
    FOOT_TOE,
    P_STANCE_FOOT,
    P_SWING_FOOT,
    T_BIAS,
    T_M,
    arc_kinetic_energy,
    arc_potential_energy,
    arc_stance_terms_into,
    kinetic_energy,
    potential_energy,
    stance_ankle_z,
    swing_arc_height,
    swing_foot_height,
)

N_ARC_TERMS = 20
"""Size of ``arc_stance_terms``' output: M's addition (16, row-major), then bias's (4)."""


@jitable
def stance_arc(p):
    """Whether the stance foot is a roll-over arc."""
    return p[P_STANCE_FOOT + FOOT_ON] != 0.0


@jitable
def swing_arc(p):
    """Whether the swing foot is a roll-over arc."""
    return p[P_SWING_FOOT + FOOT_ON] != 0.0


@jitable
def has_arc(p):
    """Whether either foot is a roll-over arc (false: the point-foot model, exactly as without feet)."""
    return p[P_STANCE_FOOT + FOOT_ON] != 0.0 or p[P_SWING_FOOT + FOOT_ON] != 0.0


@jitable
def swing_shank_angle(q):
    """The swing shank's angle from the vertical (its knee leaning forward positive), wrapped to [-pi, pi]."""
    a = q[0] + q[1] + q[2] + math.pi - q[3]
    return math.atan2(math.sin(a), math.cos(a))


@jitable
def swing_contact_angle(q, p):
    """The shank-frame angle of the swing arc's lowest point on its extent: the angle of the swing shank (the
    arc's point below its centre), clamped to the arc's heel and toe ends (rad; 0 for a point foot)."""
    if not swing_arc(p):
        return 0.0
    a = swing_shank_angle(q)
    return min(max(a, p[P_SWING_FOOT + FOOT_HEEL]), p[P_SWING_FOOT + FOOT_TOE])


@jitable
def guard_height(q, p):
    """The guard h(q) (m): the height over the ground of the swing foot's lowest point (a point foot: its ankle;
    an arc: its lowest point on its extent), the stance foot rolling or pinned."""
    if not has_arc(p):
        return swing_foot_height(q, p)
    return stance_ankle_z(q, p) + swing_arc_height(q, p, swing_contact_angle(q, p))


@jitable
def rolling_margin(q, p):
    """How far the stance arc's contact is from its nearer end (rad, shank frame; its downward zero is a fall,
    ``rolled_off_foot``); 1 for a point foot, which cannot roll off."""
    if not stance_arc(p):
        return 1.0
    return min(q[0] - p[P_STANCE_FOOT + FOOT_HEEL], p[P_STANCE_FOOT + FOOT_TOE] - q[0])


@jitable
def add_arc_terms(q, dq, p, T, scratch):
    """Add a rolling stance foot's terms to ``closed_loop_terms``' output ``T`` in place (M and bias); nothing
    for a point stance foot. ``scratch`` (N_ARC_TERMS,)."""
    if not stance_arc(p):
        return
    arc_stance_terms_into(q, dq, p, scratch)
    for j in range(16):
        T[T_M + j] += scratch[j]
    for j in range(4):
        T[T_BIAS + j] += scratch[16 + j]


@jitable
def total_kinetic_energy(q, dq, p):
    """The walker's kinetic energy (J), its stance foot pinned or rolling."""
    if not stance_arc(p):
        return kinetic_energy(q, dq, p)
    return kinetic_energy(q, dq, p) + arc_kinetic_energy(q, dq, p)


@jitable
def total_potential_energy(q, p):
    """The walker's potential energy (J), zero at the ground, its stance foot pinned or rolling."""
    if not stance_arc(p):
        return potential_energy(q, p)
    return potential_energy(q, p) + arc_potential_energy(q, p)
