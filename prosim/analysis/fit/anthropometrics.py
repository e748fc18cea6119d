"""Segment masses of the model from the body mass: Winter's segment fractions, as the paper's Fig. 2b.

D. A. Winter, Biomechanics and Motor Control of Human Movement, 4th ed., Wiley 2009, Table 4.1: thigh 0.100,
leg 0.0465 and foot 0.0145 of body mass, so shank plus foot 0.061 per leg; the rest (head, arms, trunk:
1 - 2 (0.100 + 0.061) = 0.678) is the model's hip point mass. The paper's four subjects (docs/model.md section 2) follow
these fractions.
"""

from __future__ import annotations

from collections.abc import Mapping

from prosim.errors import DesignError

__all__ = ["WINTER_FRACTIONS", "parse_segment_masses", "segment_masses"]

WINTER_FRACTIONS: Mapping[str, float] = {"thigh": 0.100, "shank": 0.061}
"""Fraction of body mass per leg (Winter 2009, Table 4.1; shank = leg + foot)."""

WINTER_SOURCE = "Winter, Biomechanics and Motor Control of Human Movement, 4th ed. (2009), Table 4.1"

MASS_RANGE = (20.0, 300.0)
"""Plausible body masses (kg)."""


def segment_masses(mass: float, where: str = "--mass") -> dict[str, float]:
    """``{"hip": ..., "thigh": ..., "shank": ...}`` (kg, thigh and shank each leg) from the body mass (kg);
    ``where`` names the mass's origin in an error (the option, or the data file's field)."""
    if not MASS_RANGE[0] <= mass <= MASS_RANGE[1]:
        message = f"{where} {mass:g}: a body mass must be between {MASS_RANGE[0]:g} and {MASS_RANGE[1]:g} kg"
        if where != "--mass":
            message += "; pass --mass KG to override it"
        raise DesignError(message, [("mass", message)])
    thigh, shank = WINTER_FRACTIONS["thigh"] * mass, WINTER_FRACTIONS["shank"] * mass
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
