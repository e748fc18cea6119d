"""Physical parameters of the biped as the SI arrays the generated model terms take.

The parameter vector ``p`` (shape (N_PARAMS,) = (30,)) is the single layout shared by the reference path and the
compiled engine: ``p[0]`` hip mass (kg), then for the stance calf, stance thigh, swing thigh and swing calf, in
that order, (mass kg, length m, centre of mass as a fraction of the length from the link's proximal joint,
inertia about the centre of mass kg m^2), ``p[17]`` gravity (m/s^2), then the stance foot and the swing foot, each
(on: 1 for a roll-over arc, 0 for the point foot; radius m; the arc centre's forward and up offsets from the ankle
in the shank's frame, m; the heel and toe ends, rad in the shank's frame; docs/model.md section 3a). A point foot
is all zeros.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from prosim.model._generated import (
    FOOT_FORWARD,
    FOOT_HEEL,
    FOOT_ON,
    FOOT_RADIUS,
    FOOT_TOE,
    FOOT_UP,
    LINK_LENGTH,
    LINK_MASS,
    N_PARAMS,
    P_GRAVITY,
    P_HIP_MASS,
    P_STANCE_CALF,
    P_STANCE_FOOT,
    P_STANCE_THIGH,
    P_SWING_CALF,
    P_SWING_FOOT,
    P_SWING_THIGH,
)

GRAVITY = 9.81
"""Gravitational acceleration (m/s^2), docs/model.md section 1."""

LINK_OFFSETS = {
    "stance_calf": P_STANCE_CALF,
    "stance_thigh": P_STANCE_THIGH,
    "swing_thigh": P_SWING_THIGH,
    "swing_calf": P_SWING_CALF,
}
"""Each link's first entry in ``p`` (the generated layout's constants)."""
LINK_SIZE = 4
"""Entries per link: mass, length, centre of mass, inertia (``LINK_MASS`` .. ``LINK_INERTIA``)."""


@dataclass(frozen=True)
class SegmentParameters:
    """One rigid link: mass (kg), length (m), centre of mass (fraction from the proximal joint), inertia (kg m^2)."""

    mass: float
    length: float
    com: float = 0.5
    inertia: float = 0.0


FOOT_SIZE = 6
"""Entries per foot: on, radius, forward, up, heel, toe (``FOOT_ON`` .. ``FOOT_TOE``)."""


@dataclass(frozen=True)
class ArcFoot:
    """A roll-over foot: an arc of ``radius`` (m) fixed to the shank, its centre ``forward`` and ``up`` of the
    ankle in the shank's frame (m), between its ``heel`` and ``toe`` ends, angles in the shank's frame from the
    arc's bottom (rad; heel < 0 < toe). ``up = radius``, ``forward = 0`` puts the arc's bottom at the ankle."""

    radius: float
    forward: float = 0.0
    up: float | None = None
    heel: float = -0.6
    toe: float = 0.6

    def packed(self) -> tuple[float, ...]:
        """The foot's entries of ``p``: (on, radius, forward, up, heel, toe)."""
        up = self.radius if self.up is None else self.up
        return (1.0, self.radius, self.forward, up, self.heel, self.toe)


@dataclass(frozen=True)
class LegParameters:
    """A leg: thigh (hip to knee), shank (knee to the ankle, foot mass included) and foot (None: the point foot
    at the ankle)."""

    thigh: SegmentParameters
    shank: SegmentParameters
    foot: ArcFoot | None = None

    @property
    def length(self) -> float:
        """Hip-to-foot length with the knee straight (m)."""
        return self.thigh.length + self.shank.length


def pack_parameters(
    stance: LegParameters, swing: LegParameters, hip_mass: float, gravity: float = GRAVITY
) -> np.ndarray:
    """Parameter vector ``p`` (N_PARAMS,) for a domain with the given stance and swing legs."""
    p = np.empty(N_PARAMS)
    p[P_HIP_MASS] = hip_mass
    for link, seg in (
        ("stance_calf", stance.shank),
        ("stance_thigh", stance.thigh),
        ("swing_thigh", swing.thigh),
        ("swing_calf", swing.shank),
    ):
        i = LINK_OFFSETS[link]
        p[i : i + 4] = (seg.mass, seg.length, seg.com, seg.inertia)  # LINK_MASS, LINK_LENGTH, LINK_COM, LINK_INERTIA
    p[P_GRAVITY] = gravity
    for at, leg in ((P_STANCE_FOOT, stance), (P_SWING_FOOT, swing)):
        p[at : at + FOOT_SIZE] = 0.0 if leg.foot is None else leg.foot.packed()
    assert (FOOT_ON, FOOT_RADIUS, FOOT_FORWARD, FOOT_UP, FOOT_HEEL, FOOT_TOE) == tuple(range(FOOT_SIZE))
    return p


def swap_legs(p: np.ndarray) -> np.ndarray:
    """The same biped with the stance and swing legs exchanged (what the relabeling does to the parameters)."""
    out = p.copy()
    for a, b in ((P_STANCE_CALF, P_SWING_CALF), (P_STANCE_THIGH, P_SWING_THIGH)):
        out[a : a + LINK_SIZE], out[b : b + LINK_SIZE] = p[b : b + LINK_SIZE], p[a : a + LINK_SIZE]
    a, b = P_STANCE_FOOT, P_SWING_FOOT
    out[a : a + FOOT_SIZE], out[b : b + FOOT_SIZE] = p[b : b + FOOT_SIZE], p[a : a + FOOT_SIZE]
    return out


def total_mass(p: np.ndarray) -> float:
    """The biped's mass (kg): the hip and the four links, as packed."""
    return float(p[P_HIP_MASS] + sum(p[i + LINK_MASS] for i in LINK_OFFSETS.values()))


def gravitational_acceleration(p: np.ndarray) -> float:
    """The gravity the parameter vector carries (m/s^2)."""
    return float(p[P_GRAVITY])


def stance_leg_length(p: np.ndarray) -> float:
    """Straight-knee length of the stance leg (m)."""
    return float(p[P_STANCE_CALF + LINK_LENGTH] + p[P_STANCE_THIGH + LINK_LENGTH])
