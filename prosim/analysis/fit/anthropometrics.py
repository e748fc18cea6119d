"""Segment masses, centres of mass and inertias of the model from the body mass: Winter's or de Leva's tables.

D. A. Winter, Biomechanics and Motor Control of Human Movement, 4th ed., Wiley 2009, Table 4.1: thigh 0.100,
leg 0.0465 and foot 0.0145 of body mass, so shank plus foot 0.061 per leg; the rest (head, arms, trunk:
1 - 2 (0.100 + 0.061) = 0.678) is the model's hip point mass. The paper's four subjects (docs/model.md section 2) follow
these fractions (with their masses at the segment midpoints and no inertia; a fitted subject is not the
paper's, so it gets the table's centres of mass and radii of gyration instead, :func:`segment_inertias`).

Each table gives, as fractions of the segment length, each centre of mass from the proximal joint and the
radius of gyration about it: Winter's thigh 0.433 and 0.323, leg 0.433 and 0.302. The model's foot is a point at
the ankle, so the model's shank is the table's leg plus the foot's mass at its distal end (the ankle).

``deleva-male`` and ``deleva-female``: P. de Leva, "Adjustments to Zatsiorsky-Seluyanov's segment inertia
parameters", J Biomech 29 (1996) 1223-1230, Table 4 (thigh from the hip joint centre to the knee joint centre,
shank from the knee joint centre to the lateral malleolus; the "sagittal" radius of gyration column, within
0.006 of the length of the "transverse" one for these segments).
"""

from __future__ import annotations

import typing
from collections.abc import Mapping
from typing import Literal

from prosim.errors import DesignError

__all__ = [
    "ANTHROPOMETRICS",
    "SOURCES",
    "TABLES",
    "AnthropometricTable",
    "parse_segment_masses",
    "segment_inertias",
    "segment_masses",
]

AnthropometricTable = Literal["winter", "deleva-male", "deleva-female"]
"""The segment tables ``--anthropometrics`` chooses from."""

ANTHROPOMETRICS: tuple[str, ...] = typing.get_args(AnthropometricTable)
"""The choices of :data:`AnthropometricTable`, in order."""

TABLES: Mapping[str, Mapping[str, Mapping[str, float]]] = {
    "winter": {
        "thigh": {"mass": 0.100, "com": 0.433, "gyration": 0.323},
        "leg": {"mass": 0.0465, "com": 0.433, "gyration": 0.302},
        "foot": {"mass": 0.0145},
    },
    "deleva-male": {
        "thigh": {"mass": 0.1416, "com": 0.4095, "gyration": 0.329},
        "leg": {"mass": 0.0433, "com": 0.4459, "gyration": 0.255},
        "foot": {"mass": 0.0137},
    },
    "deleva-female": {
        "thigh": {"mass": 0.1478, "com": 0.3612, "gyration": 0.369},
        "leg": {"mass": 0.0481, "com": 0.4416, "gyration": 0.271},
        "foot": {"mass": 0.0129},
    },
}
"""Per table: mass / body mass, centre of mass from the proximal joint and radius of gyration about it (both /
segment length), of the thigh, the leg (shank without the foot) and the foot (module docstring)."""

SOURCES: Mapping[str, str] = {
    "winter": "Winter, Biomechanics and Motor Control of Human Movement, 4th ed. (2009), Table 4.1",
    "deleva-male": "de Leva, J Biomech 29 (1996) 1223-1230, Table 4, males",
    "deleva-female": "de Leva, J Biomech 29 (1996) 1223-1230, Table 4, females",
}
"""Where each table is from, for the subject's notes."""

MASS_RANGE = (20.0, 300.0)
"""Plausible body masses (kg)."""


def segment_masses(mass: float, where: str = "--mass", table: str = "winter") -> dict[str, float]:
    """``{"hip": ..., "thigh": ..., "shank": ...}`` (kg, thigh and shank each leg) from the body mass (kg) by
    ``table``'s fractions (shank = leg + foot, the rest at the hip); ``where`` names the mass's origin in an
    error (the option, or the data file's field)."""
    if not MASS_RANGE[0] <= mass <= MASS_RANGE[1]:
        message = f"{where} {mass:g}: a body mass must be between {MASS_RANGE[0]:g} and {MASS_RANGE[1]:g} kg"
        if where != "--mass":
            message += "; pass --mass KG to override it"
        raise DesignError(message, [("mass", message)])
    t = TABLES[table]
    thigh, shank = t["thigh"]["mass"] * mass, (t["leg"]["mass"] + t["foot"]["mass"]) * mass
    return {"hip": mass - 2.0 * (thigh + shank), "thigh": thigh, "shank": shank}


def parse_segment_masses(text: str | None) -> dict[str, float] | None:
    """``"hip=47.5,thigh=7,shank=4.3"`` (kg) -> a dict with exactly those three keys, each > 0."""
    if not text:
        return None
    out: dict[str, float] = {}
    for entry in text.split(","):
        name, sep, value = (part.strip() for part in entry.partition("="))
        try:
            number = float(value)
        except ValueError:
            number = float("nan")
        if not sep or name not in ("hip", "thigh", "shank") or not number > 0:
            message = (
                f"--segment-masses: {entry.strip()!r} is not name=kg with a name among hip, thigh, shank "
                "and a mass > 0; e.g. --segment-masses hip=47.5,thigh=7.0,shank=4.27"
            )
            raise DesignError(message, [("segment_masses", message)])
        out[name] = number
    if set(out) != {"hip", "thigh", "shank"}:
        message = "--segment-masses needs hip, thigh and shank (kg; thigh and shank each leg)"
        raise DesignError(message, [("segment_masses", message)])
    return out


def segment_inertias(
    masses: Mapping[str, float], lengths: Mapping[str, float], table: str = "winter"
) -> dict[str, dict[str, float]]:
    """Centre of mass (fraction of the length from the proximal joint) and inertia about it (kg m^2) of the
    model's thigh and shank, from ``table`` (:data:`TABLES`; module docstring).

    The shank's mass ``masses["shank"]`` is split between the table's leg and foot in their proportion (Winter:
    0.0465 : 0.0145), the leg's at its centre of mass with its radius of gyration (Winter: 0.433 and 0.302 of
    the length), the foot's a point at the ankle.

    Parameters
    ----------
    masses
        ``thigh`` and ``shank`` (kg, each leg).
    lengths
        ``thigh`` and ``shank`` (m).

    Returns
    -------
    dict
        ``{"thigh": {"com": ..., "inertia": ...}, "shank": {...}}``.
    """
    w = TABLES[table]
    m_t, L_t = masses["thigh"], lengths["thigh"]
    thigh = {"com": w["thigh"]["com"], "inertia": m_t * (w["thigh"]["gyration"] * L_t) ** 2}
    m_s, L_s = masses["shank"], lengths["shank"]
    m_leg = m_s * w["leg"]["mass"] / (w["leg"]["mass"] + w["foot"]["mass"])
    m_foot = m_s - m_leg
    x_leg, x_foot = w["leg"]["com"] * L_s, L_s  # from the knee (m)
    c = (m_leg * x_leg + m_foot * x_foot) / m_s
    inertia = m_leg * (w["leg"]["gyration"] * L_s) ** 2 + m_leg * (x_leg - c) ** 2 + m_foot * (x_foot - c) ** 2
    return {"thigh": thigh, "shank": {"com": c / L_s, "inertia": inertia}}
