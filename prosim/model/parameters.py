"""Physical parameters of the biped as the SI arrays the generated model terms take.

The parameter vector ``p`` (shape (18,)) is the single layout shared by the reference path and the compiled
engine: ``p[0]`` hip mass (kg), then for the stance calf, stance thigh, swing thigh and swing calf, in that
order, (mass kg, length m, centre of mass as a fraction of the length from the link's proximal joint, inertia
about the centre of mass kg m^2), and ``p[17]`` gravity (m/s^2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from prosim.model._generated import (
    LINK_LENGTH,
    LINK_MASS,
    N_PARAMS,
    P_GRAVITY,
    P_HIP_MASS,
    P_STANCE_CALF,
    P_STANCE_THIGH,
    P_SWING_CALF,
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


@dataclass(frozen=True)
class LegParameters:
    """A leg: thigh (hip to knee) and shank (knee to the point foot, foot mass included)."""

    thigh: SegmentParameters
    shank: SegmentParameters

    @property
    def length(self) -> float:
        """Hip-to-foot length with the knee straight (m)."""
        return self.thigh.length + self.shank.length


def pack_parameters(
    stance: LegParameters, swing: LegParameters, hip_mass: float, gravity: float = GRAVITY
) -> np.ndarray:
    """Parameter vector ``p`` (18,) for a domain with the given stance and swing legs."""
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
    return p


def swap_legs(p: np.ndarray) -> np.ndarray:
    """The same biped with the stance and swing legs exchanged (what the relabeling does to the parameters)."""
    out = p.copy()
    for a, b in ((P_STANCE_CALF, P_SWING_CALF), (P_STANCE_THIGH, P_SWING_THIGH)):
        out[a : a + LINK_SIZE], out[b : b + LINK_SIZE] = p[b : b + LINK_SIZE], p[a : a + LINK_SIZE]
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
