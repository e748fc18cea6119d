"""The hybrid edge, written once for both engines: the guard, the fall monitors and the reset (docs/model.md
sections 5 and 6).

The reference path calls these functions with numpy; the compiled engine runs their C port
(``prosim/simulate/c/hybrid.c``) in its integration loop, as it does the control law's. A ``Transition``
(prosim.simulate.system) names its guard and its reset by the integer kinds below; both engines dispatch on them.

A step ends at the first downward zero of one of the ``N_MONITORS`` signed monitors (``monitor``): the
guard's (the swing-foot height; a zero while the swing foot is not yet ahead, ``strike_armed``, is scuffing and
is ignored) or a fall's (the hip's forward speed, the hip's height over the collapse threshold, the margin to
the largest joint speed, a roll-over stance foot's margin to its ends). The outcome codes and their names are in
prosim.simulate.limits.
"""

from __future__ import annotations

import numpy as np

from prosim.model._generated import (
    LINK_LENGTH,
    P_STANCE_CALF,
    P_STANCE_THIGH,
    hip_x_rate,
    hip_z,
    stance_ankle_z,
    swing_foot_height,
    swing_foot_x,
)
from prosim.model.feet import guard_height, has_arc, rolling_margin, stance_arc
from prosim.model.impact import impact_map
from prosim.simulate.limits import (
    DIVERGED,
    FELL_BACK,
    FOOT_AHEAD,
    HIP_TOO_LOW,
    HIP_TOO_LOW_FRACTION,
    MAX_JOINT_SPEED,
    STRIKE,
)

FOOT_STRIKE = 0
"""Guard kind: the swing foot's height crosses the ground downward with the foot ahead (paper eqs. 2-3)."""
PLASTIC_IMPACT = 0
"""Reset kind: the plastic impact of the striking foot, then the relabeling of the legs (paper eqs. 6-7)."""

GUARD_NAMES = ("foot strike",)
RESET_NAMES = ("plastic impact and relabeling",)


def collapse_height(p):
    """The hip height below which the walker has collapsed (m): a fraction of the stance leg's length."""
    return HIP_TOO_LOW_FRACTION * (p[P_STANCE_CALF + LINK_LENGTH] + p[P_STANCE_THIGH + LINK_LENGTH])


def monitor(k, x, p, collapse, drop):
    """The k-th signed monitor at the state ``x`` (8,): its downward zero ends the step.

    ``k`` is an outcome code below ``N_MONITORS`` (``STRIKE``: the guard, the swing-foot height above the
    ground, which is ``drop`` below the stance foot; ``FELL_BACK``: the hip's forward speed; ``HIP_TOO_LOW``: the
    hip's height over ``collapse`` (``collapse_height``); ``DIVERGED``: the margin of the fastest joint to
    ``MAX_JOINT_SPEED``; ``ROLLED_OFF``: a roll-over stance foot's margin to its nearer end, 1 for a point foot).
    Units: m, m/s, m, rad/s, rad. With roll-over feet (docs/model.md section 3a) the guard is the swing foot's
    lowest point and the hip's height is over the ground, the stance ankle's height added; the hip's speed stays
    relative to the stance ankle (p_hip's, section 7.3).
    """
    if k == STRIKE:
        if has_arc(p):  # the feet are tested here, before any call (point feet: the calls of the paper's model)
            return guard_height(x[:4], p) + drop
        return swing_foot_height(x[:4], p) + drop
    if k == FELL_BACK:
        return hip_x_rate(x[:4], x[4:], p)
    if k == HIP_TOO_LOW:
        if stance_arc(p):
            return hip_z(x[:4], p) + stance_ankle_z(x[:4], p) - collapse
        return hip_z(x[:4], p) - collapse
    if k == DIVERGED:
        fastest = 0.0
        for j in range(4, 8):
            fastest = max(fastest, abs(x[j]))
        return MAX_JOINT_SPEED - fastest
    if stance_arc(p):
        return rolling_margin(x[:4], p)
    return 1.0  # a point foot cannot roll off


def strike_armed(x, p):
    """Whether a zero of the guard at ``x`` is a strike: the swing foot is more than ``FOOT_AHEAD`` ahead of the
    stance foot (behind, the point foot's dip just after lift-off is scuffing, ignored)."""
    return swing_foot_x(x[:4], p) > FOOT_AHEAD


def reset_into(x_minus, p, x_plus):
    """The reset of a ``PLASTIC_IMPACT`` edge: the post-impact, relabeled state into ``x_plus`` (8,) from the
    state at the strike ``x_minus`` (8,) (paper eq. 6, then the relabeling R of eq. 7)."""
    q_plus, dq_plus = impact_map(x_minus[:4], x_minus[4:], p)
    for j in range(4):
        x_plus[j] = q_plus[j]
        x_plus[4 + j] = dq_plus[j]


def reset(x_minus, p):
    """``reset_into`` into a new array (8,)."""
    x_plus = np.empty(8)
    reset_into(x_minus, p, x_plus)
    return x_plus
