"""The ground's force on the stance foot (docs/model.md section 12): Newton's law for the whole walker.

The stance foot is pinned, so the ground supplies whatever force holds it: the rate of change of the walker's
linear momentum plus its weight, F = m (a_com + g e_z), a_com = J_com(q) q'' + d/dt(J_com) q'. In single
support only the stance foot touches the ground, so F is the ground reaction force. The reference
path evaluates it with numpy, the compiled engine its C port (``prosim/simulate/c/hybrid.c``) in its contact kernel.
"""

from __future__ import annotations

import math

import numpy as np

from prosim.model._generated import (
    FOOT_FORWARD,
    FOOT_UP,
    P_GRAVITY,
    P_STANCE_FOOT,
    com_curvature_into,
    com_jacobian_into,
    stance_ankle_derivatives_into,
    swing_arc_height_jacobian_into,
    swing_foot_height,
    swing_foot_height_jacobian_into,
)
from prosim.model.feet import guard_height, has_arc, stance_arc, swing_contact_angle, walker_mass

# what ``contact_into`` writes, by column
FX, FZ, SWING_HEIGHT, SWING_SPEED, CONTACT_X = 0, 1, 2, 3, 4
N_CONTACT = 5


def new_scratch():
    """Scratch arrays for ``contact_into``: J_com (2, 4), its rate term (2,), the swing height's Jacobian (4,), the
    stance ankle's derivatives (4,)."""
    return np.empty((2, 4)), np.empty(2), np.empty(4), np.empty(4)


def contact_into(q, dq, ddq, p, J, c, Jh, dA, out):
    """The stance foot's ground force and the swing foot's height at one state, into ``out`` (N_CONTACT,):
    ``FX``, ``FZ`` (N, world axes, Fz > 0 pushes the walker up), ``SWING_HEIGHT`` (m, negative below the ground),
    ``SWING_SPEED`` (m/s, its vertical velocity, positive rising) and ``CONTACT_X`` (m, where the stance foot
    touches the ground, ahead of its ankle positive: 0 for a point foot, for a roll-over arc the contact point,
    which is the centre of pressure). ``ddq`` the closed loop's accelerations; ``J``, ``c``, ``Jh``, ``dA``
    scratch (``new_scratch``), so that compiled code allocates nothing here.

    With a rolling stance foot (docs/model.md section 3a) the centre of mass's acceleration over the ground adds
    the ankle's, dA/dq0 ddq0 + d^2A/dq0^2 dq0^2; the swing foot's height and speed are those of its lowest point.
    """
    com_jacobian_into(q, p, J)  # shorthand: J_com (2, 4)
    com_curvature_into(q, dq, p, c)
    m = walker_mass(p)
    ax, az = c[0], c[1]
    for j in range(4):
        ax += J[0, j] * ddq[j]
        az += J[1, j] * ddq[j]
    out[CONTACT_X] = 0.0
    if stance_arc(p):
        stance_ankle_derivatives_into(q, p, dA)
        ax += dA[0] * ddq[0] + dA[2] * dq[0] * dq[0]
        az += dA[1] * ddq[0] + dA[3] * dq[0] * dq[0]
        # the contact is below the arc's centre: (up sin q0 + forward cos q0) ahead of the ankle
        out[CONTACT_X] = p[P_STANCE_FOOT + FOOT_UP] * math.sin(q[0]) + p[P_STANCE_FOOT + FOOT_FORWARD] * math.cos(q[0])
    out[FX] = m * ax
    out[FZ] = m * (az + p[P_GRAVITY])
    if has_arc(p):
        out[SWING_HEIGHT] = guard_height(q, p)
        swing_arc_height_jacobian_into(q, p, swing_contact_angle(q, p), Jh)  # the lowest point's, psi held
    else:
        out[SWING_HEIGHT] = swing_foot_height(q, p)
        swing_foot_height_jacobian_into(q, p, Jh)
    v = 0.0
    for j in range(4):
        v += Jh[j] * dq[j]
    if stance_arc(p):
        stance_ankle_derivatives_into(q, p, dA)
        v += dA[1] * dq[0]
    out[SWING_SPEED] = v
