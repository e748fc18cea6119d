"""Hip joint centres from the pelvis markers, for files with no hip or trochanter landmark.

Clinical marker sets (Plug-in Gait, CAST, IOR) put markers on the pelvis, not on the hips: both anterior
superior iliac spines (ASIS) and both posterior ones (PSIS, or one sacrum marker between them). The hip joint
centres are then predicted, in 3-D and in the file's own axes, before the sagittal projection.

**Pelvis frame** (ISB, Wu et al. 2002, as Harrington et al. used it): origin ``O`` the midpoint of the two
ASIS; ``z`` from the left ASIS to the right one; ``x`` anterior, the part of ``O - P`` perpendicular to ``z``
(``P`` the midpoint of the two PSIS, or the sacrum marker); ``y = z x x``, superior.

**Harrington** (the default): Harrington, Zavatsky, Lawson, Yuan and Theologis (2007), "Prediction of the hip
joint centre in adults, children, and patients with cerebral palsy based on magnetic resonance imaging",
Journal of Biomechanics 40:595-602; the equations from the pelvis width ``PW`` (the distance between the
ASIS) and depth ``PD`` (from ``O`` to ``P``) alone, in mm::

    x = -0.24 PD - 9.9        y = -0.30 PW - 10.9        z = +-(0.33 PW + 7.3)   (+ right, - left)

**Davis** (``--hip-centre davis``): Davis, Ounpuu, Tyburski and Gage (1991), "A gait analysis data collection
and reduction technique", Human Movement Science 10:575-587, as Vicon's Plug-in Gait applies it: from the leg
length ``LL`` (mm), with ``theta`` = 28.4 deg, ``beta`` = 18 deg and the marker radius ``r``::

    C = 0.115 LL - 15.3       d = 0.1288 LL - 48.56   (the ASIS-to-trochanter distance)
    x = C cos(theta) sin(beta) - (d + r) cos(beta)
    y = -C cos(theta) cos(beta) - (d + r) sin(beta)
    z = +-(PW / 2 - C sin(theta))

Both regressions are fitted to adults' (and, for Harrington, children's) pelvises; Harrington's predicts the
MRI hip centre to about 5 mm, Davis's is known to be off by 1-2 cm (Leardini et al. 1999), which is why it is
not the default. ``PW``, ``PD`` and ``LL`` are subject constants: their medians over the trial's frames.

All lengths here are metres (the published millimetre constants converted); the callers convert the file's
units.
"""

from __future__ import annotations

import math
import typing
from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = [
    "DAVIS_MARKER_RADIUS",
    "HIP_CENTRE_METHODS",
    "PELVIS_LABELS",
    "PLAUSIBLE_PELVIS_WIDTH",
    "HipCentreMethod",
    "HipCentres",
    "davis_hip_centres",
    "harrington_hip_centres",
    "pelvis_axes",
]

HipCentreMethod = Literal["harrington", "davis"]
"""How hip joint centres are predicted from the pelvis (module docstring): the ``--hip-centre`` choices."""

HIP_CENTRE_METHODS: tuple[str, ...] = typing.get_args(HipCentreMethod)
"""The methods of :data:`HipCentreMethod`, in order."""

CITATIONS = {
    "harrington": "Harrington et al. (2007), J Biomech 40:595-602",
    "davis": "Davis et al. (1991), Hum Mov Sci 10:575-587",
}
"""Each method's source, for the notes."""

SHORT_NAMES = {"harrington": "Harrington 2007", "davis": "Davis 1991"}
"""Each method in the labels of the hip centres it predicts (``LHJC (Harrington 2007)``)."""

PELVIS_LABELS: dict[str, tuple[str, ...]] = {
    "asis": ("{side}ASI", "{side}ASIS", "{side}IAS", "ASIS{side}"),
    "psis": ("{side}PSI", "{side}PSIS", "{side}IPS", "PSIS{side}"),
    "sacrum": ("SACR", "SACRUM", "SAC"),
}
"""Pelvis marker labels recognised, per marker, in order of preference (``{side}`` is L or R; Plug-in Gait
``LASI``, CAST ``L_IAS``, ...). The sacrum stands in for the midpoint of the two PSIS."""

PLAUSIBLE_PELVIS_WIDTH = (0.15, 0.45)
"""Range (m) of the distance between the two ASIS markers, used to tell the units of a file that declares none."""

DAVIS_MARKER_RADIUS = 0.007
"""Marker radius (m) in Davis's formula: Plug-in Gait's default 14 mm markers."""

_HARRINGTON = {"x": (-0.24, -9.9e-3), "y": (-0.30, -10.9e-3), "z": (0.33, 7.3e-3)}
"""Harrington et al. (2007): coordinate = slope * (PD for x, PW for y and z) + intercept (m)."""

_DAVIS_THETA, _DAVIS_BETA = math.radians(28.4), math.radians(18.0)


@dataclass(frozen=True, eq=False)
class HipCentres:
    """Predicted hip joint centres: ``left``, ``right`` (n, 3) in the markers' axes (m), the pelvis frame's
    superior axis ``superior`` (n, 3), and the dimensions used (m): ``width``, and ``depth`` (Harrington) or
    ``leg_length_L``, ``leg_length_R`` (Davis)."""

    left: np.ndarray
    right: np.ndarray
    superior: np.ndarray
    method: str
    dimensions: dict[str, float]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def pelvis_axes(
    left_asis: np.ndarray, right_asis: np.ndarray, posterior: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The pelvis frame (module docstring) of each frame: origin ``O`` and unit axes ``x`` (anterior), ``y``
    (superior), ``z`` (right), each (n, 3).

    Parameters
    ----------
    left_asis, right_asis
        (n, 3) the ASIS markers.
    posterior
        (n, 3) the midpoint of the two PSIS markers, or the sacrum marker.
    """
    origin = 0.5 * (left_asis + right_asis)
    z = _unit(right_asis - left_asis)
    back_to_front = origin - posterior
    x = _unit(back_to_front - np.sum(back_to_front * z, axis=-1, keepdims=True) * z)
    y = np.cross(z, x)
    return origin, x, y, z


def _median(values: np.ndarray) -> float:
    return float(np.nanmedian(values))


def _place(origin, x, y, z, local: tuple[float, float, float]) -> np.ndarray:
    return origin + local[0] * x + local[1] * y + local[2] * z


def harrington_hip_centres(left_asis: np.ndarray, right_asis: np.ndarray, posterior: np.ndarray) -> HipCentres:
    """Hip joint centres by Harrington et al. (2007) from the pelvis width and depth (module docstring).

    Parameters
    ----------
    left_asis, right_asis, posterior
        (n, 3) marker positions (m): the two ASIS, and the PSIS midpoint or the sacrum.
    """
    origin, x, y, z = pelvis_axes(left_asis, right_asis, posterior)
    PW = _median(np.linalg.norm(right_asis - left_asis, axis=-1))  # shorthand: Harrington's PW and PD
    PD = _median(np.linalg.norm(origin - posterior, axis=-1))
    (ax, bx), (ay, by), (az, bz) = _HARRINGTON["x"], _HARRINGTON["y"], _HARRINGTON["z"]
    hx, hy, hz = ax * PD + bx, ay * PW + by, az * PW + bz
    return HipCentres(
        _place(origin, x, y, z, (hx, hy, -hz)),
        _place(origin, x, y, z, (hx, hy, hz)),
        y,
        "harrington",
        {"width": PW, "depth": PD},
    )


def davis_hip_centres(
    left_asis: np.ndarray,
    right_asis: np.ndarray,
    posterior: np.ndarray,
    leg_length: dict[str, float],
    marker_radius: float = DAVIS_MARKER_RADIUS,
) -> HipCentres:
    """Hip joint centres by Davis et al. (1991) from the leg lengths and the pelvis width (module docstring).

    Parameters
    ----------
    left_asis, right_asis, posterior
        (n, 3) marker positions (m): the two ASIS, and the PSIS midpoint or the sacrum.
    leg_length
        ``{"L": ..., "R": ...}`` each leg's length (m), ASIS to malleolus.
    marker_radius
        The markers' radius (m).
    """
    origin, x, y, z = pelvis_axes(left_asis, right_asis, posterior)
    PW = _median(np.linalg.norm(right_asis - left_asis, axis=-1))
    ct, st, cb, sb = math.cos(_DAVIS_THETA), math.sin(_DAVIS_THETA), math.cos(_DAVIS_BETA), math.sin(_DAVIS_BETA)
    centres = {}
    for side, sign in (("L", -1.0), ("R", 1.0)):
        LL = leg_length[side] * 1e3  # the regression is in mm
        C, d = (0.115 * LL - 15.3) * 1e-3, (0.1288 * LL - 48.56) * 1e-3
        local = (
            C * ct * sb - (d + marker_radius) * cb,
            -C * ct * cb - (d + marker_radius) * sb,
            sign * (PW / 2 - C * st),
        )
        centres[side] = _place(origin, x, y, z, local)
    dimensions = {"width": PW, "leg_length_L": leg_length["L"], "leg_length_R": leg_length["R"]}
    return HipCentres(centres["L"], centres["R"], y, "davis", dimensions)
