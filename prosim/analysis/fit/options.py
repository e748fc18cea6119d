"""Everything ``prosim fit`` can be told, each option once: :class:`FitOptions`.

The command line's defaults are these fields' own (``prosim fit`` passes only the options it is given).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import Field, ModelWrapValidatorHandler, ValidationError, field_validator, model_validator

from prosim.analysis.fit.anthropometrics import MASS_RANGE, AnthropometricTable
from prosim.analysis.fit.events import EventMethod
from prosim.analysis.fit.kinematics import CUTOFF_HZ, HipPoint
from prosim.analysis.fit.pelvis import HipCentreMethod
from prosim.analysis.fit.trial import MAX_GAP
from prosim.config.subject import FrozenModel, Real
from prosim.config.validation import design_error

__all__ = ["HEIGHT_RANGE", "SEGMENTS", "FitOptions"]

HEIGHT_RANGE = (0.5, 2.5)
"""Plausible body heights (m)."""

SEGMENTS = ("hip", "thigh", "shank")
"""The masses of ``segment_masses``: the hip point mass, and the thigh and the shank of each leg."""

_SOURCE = "prosim fit"
"""What the options are called in their error messages."""
_FLAGS = {"cutoff_hz": "--cutoff"}
"""The options whose ``prosim fit`` flag is not the field's name with dashes."""


def flag(path: str) -> str:
    """The ``prosim fit`` option a field of :class:`FitOptions` comes from (``mass`` -> ``--mass``); a name that is
    no field (an unknown keyword from Python) as it is."""
    head, dot, rest = path.partition(".")
    if head not in FitOptions.model_fields:
        return path
    return _FLAGS.get(head, "--" + head.replace("_", "-")) + (f" ({rest})" if dot else "")


class FitOptions(FrozenModel):
    """Everything ``prosim fit`` can be told; None means detect, or take from the file.

    A bad option is a :class:`~prosim.errors.DesignError` (``prosim fit`` exits 2) naming the field, the value
    and what is allowed, one line each, as for a design file.
    """

    mass: Real | None = Field(
        default=None,
        ge=MASS_RANGE[0],
        le=MASS_RANGE[1],
        description="Body mass; the segments follow Winter's fractions. None: the file's, if it records one",
        json_schema_extra={"units": "kg"},
    )
    height: Real | None = Field(
        default=None,
        ge=HEIGHT_RANGE[0],
        le=HEIGHT_RANGE[1],
        description="Body height, recorded in the subject. None: the file's, if it records one",
        json_schema_extra={"units": "m"},
    )
    segment_masses: Mapping[str, Annotated[Real, Field(gt=0)]] | None = Field(
        default=None,
        description="Explicit segment masses, each > 0: hip (point mass), thigh and shank (each leg); all three "
        "or None (then from the body mass)",
        json_schema_extra={"units": "kg"},
    )
    markers: Mapping[str, str] = Field(
        default_factory=dict,
        description="Landmark -> the file's marker label ({side} stands for L or R); unnamed landmarks are "
        "recognised by their usual labels",
    )
    subject_id: str | None = Field(
        default=None,
        description="The subject's id: letters, digits, '_', '.' and '-'. None: the output folder's name",
    )
    source: str | None = Field(
        default=None,
        description="Citation of the data, for the subject file",
    )
    forward: str | None = Field(
        default=None,
        description="The file's forward axis, e.g. x or -y. None: detected from the walking direction",
    )
    vertical: str | None = Field(
        default=None,
        description="The file's vertical axis, e.g. z. None: detected",
    )
    units: str | None = Field(
        default=None,
        description="The file's length unit: m, cm or mm. None: the file's, or detected from the thigh length",
    )
    treadmill_speed: Real = Field(
        default=0.0,
        description="Belt speed added to the forward positions of treadmill data (x += v t); any sign, 0 for "
        "overground walking",
        json_schema_extra={"units": "m/s"},
    )
    cutoff_hz: Real | None = Field(
        default=CUTOFF_HZ,
        ge=0.0,
        description="Low-pass cutoff of the zero-lag Butterworth filter, below the data's Nyquist frequency; "
        "0 or None: unfiltered",
        json_schema_extra={"units": "Hz"},
    )
    events: EventMethod = Field(
        default="auto",
        description="Where the heel strikes come from: auto (the file's if plausible, else zeni), file, zeni "
        "or heel-height",
    )
    max_gap: Real = Field(
        default=MAX_GAP,
        ge=0.0,
        description="Longest gap in a marker's trajectory filled by interpolation",
        json_schema_extra={"units": "s"},
    )
    forms: Mapping[str, tuple[str, ...]] = Field(
        default_factory=dict,
        description="Human function -> the forms to try for it. Functions not named: every candidate form",
    )
    hip_centre: HipCentreMethod = Field(
        default="harrington",
        description="How hip joint centres are predicted from the pelvis markers (both ASIS, both PSIS or the "
        "sacrum) in a file with no hip or trochanter landmark: harrington (Harrington et al. 2007) or davis "
        "(Davis et al. 1991)",
    )
    hip_point: HipPoint = Field(
        default="leg",
        description="Where the hip position and the slope are measured from: leg (each leg's own hip landmark) "
        "or midpoint (of the two hips)",
    )

    anthropometrics: AnthropometricTable = Field(
        default="winter",
        description="The segment table for the masses (from the body mass), the centres of mass and the inertias: "
        "winter (Winter 2009, Table 4.1), deleva-male or deleva-female (de Leva 1996, Table 4)",
    )
    side: Literal["left", "right", "both"] = Field(
        default="both",
        description="The steps averaged, by their stance leg: left, right or both (a step standing on a leg gives "
        "that leg's stance functions and the other's swing functions)",
    )
    allow_implausible: bool = Field(
        default=False,
        description="Write the subject even when a leg fails the physiological checks (a warning, not an "
        "error; prosim.analysis.fit.plausibility)",
    )
    prosthetic_side: Literal["left", "right"] | None = Field(
        default=None,
        description="The leg that is a prosthesis, checked against the prosthetic ranges (its knee may "
        "hyperextend); None: both legs are human",
    )

    @model_validator(mode="wrap")
    @classmethod
    def _design_error(cls, data: Any, handler: ModelWrapValidatorHandler[FitOptions]) -> FitOptions:
        """A bad option is a ``DesignError`` (exit 2), not pydantic's ``ValidationError``."""
        try:
            return handler(data)
        except ValidationError as exc:
            raise design_error(exc, cls, _SOURCE, flag) from exc

    @field_validator("height", mode="before")
    @classmethod
    def _height_in_metres(cls, value: Any) -> Any:
        """A height given in cm (175) is named so, with the value in metres."""
        if isinstance(value, int | float) and not isinstance(value, bool) and value > HEIGHT_RANGE[1]:
            if HEIGHT_RANGE[0] <= value / 100.0 <= HEIGHT_RANGE[1]:
                raise ValueError(f"must be <= {HEIGHT_RANGE[1]:g} (m); in cm? give --height {value / 100.0:g}")
        return value

    @field_validator("segment_masses")
    @classmethod
    def _all_three_masses(cls, value: Mapping[str, float] | None) -> Mapping[str, float] | None:
        if value and set(value) != set(SEGMENTS):
            raise ValueError(f"give all of {', '.join(SEGMENTS)} (kg; thigh and shank each leg), or none")
        return value

    def as_dict(self) -> dict:
        """The options as plain data (for provenance)."""
        out = self.model_dump()
        out["markers"], out["forms"] = dict(self.markers), {k: list(v) for k, v in self.forms.items()}
        out["segment_masses"] = dict(self.segment_masses) if self.segment_masses else None
        return out
