"""The subject: a person's leg segments and human functions, with where the numbers came from.

A subject file (``subjects/<ID>/subject.yaml``) is data, never code. Everything is in SI units (m, kg, s,
rad); the paper's Fig. 2b lengths in centimetres are converted when the file is written.

The human functions are stored as a named form (``linear``, ``sinusoid``, ``gaussian``, ...) with named
coefficients. Only the hip-position function is checked here (the phase variable needs it linear,
docs/model.md section 7.3); the registry of forms and their coefficient names belongs to the control layer, so a
new form needs no change in this module.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

__all__ = [
    "Anthropometrics",
    "Foot",
    "HumanFunction",
    "HumanFunctions",
    "Segment",
    "Subject",
    "TunedFrom",
]


def _reject_bool(value: Any) -> Any:
    """Refuse ``true``/``false`` where a number is expected (pydantic would read them as 1.0 and 0.0)."""
    if isinstance(value, bool):
        raise PydanticCustomError("bool_not_number", "must be a number, not true/false")
    return value


#: A real number that is not a boolean. Finiteness is enforced by the models' ``allow_inf_nan=False``.
Real = Annotated[float, BeforeValidator(_reject_bool)]


class FrozenModel(BaseModel):
    """Base of every configuration model: immutable, closed to unknown keys, finite numbers only."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def rule_error(problems: list[tuple[str, str]]) -> PydanticCustomError:
    """A validation error for rules that involve several fields.

    Parameters
    ----------
    problems
        ``(field_path, message)`` pairs, the path dotted and relative to the model being validated.

    Returns
    -------
    PydanticCustomError
        Of type ``"rule"``; its context carries ``problems`` so that the loader can report one line per
        field, with the field's path, instead of one line for the whole model.
    """
    summary = "; ".join(f"{path}: {message}" for path, message in problems)
    return PydanticCustomError("rule", "{summary}", {"summary": summary, "problems": list(problems)})


class Segment(FrozenModel):
    """One rigid leg segment (a thigh, or a shank with its foot)."""

    mass: Real = Field(gt=0, le=200, description="Segment mass", json_schema_extra={"units": "kg"})
    length: Real = Field(
        gt=0,
        le=2,
        description="Segment length, joint to joint (or knee to foot)",
        json_schema_extra={"units": "m"},
    )
    com: Real = Field(
        default=0.5,
        ge=0,
        le=1,
        description="Centre-of-mass position along the segment, from its proximal joint",
        json_schema_extra={"units": "fraction of the segment length"},
    )
    inertia: Real = Field(
        default=0.0,
        ge=0,
        le=10,
        description="Moment of inertia about the segment's centre of mass (sagittal axis)",
        json_schema_extra={"units": "kg m^2"},
    )


class Anthropometrics(FrozenModel):
    """The masses and lengths of the model: a hip point mass and two identical legs."""

    hip_mass: Real = Field(
        gt=0,
        le=500,
        description="Point mass at the hip (head, arms and trunk)",
        json_schema_extra={"units": "kg"},
    )
    thigh: Segment = Field(description="Each thigh")
    shank: Segment = Field(description="Each shank: calf and foot")


FOOT_LENGTH_PER_HEIGHT = 0.152
"""Foot length (heel to toe) over body height: Drillis and Contini's segment-length fractions, as tabulated in
D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed. (2009), Fig. 4.1."""
HEEL_FRACTION = 0.25
"""The part of the foot's length behind the ankle joint (prosim's approximation: the ankle stands about a quarter
of the foot's length ahead of the heel; Winter's Fig. 4.1 gives the length, not this split)."""


class Foot(FrozenModel):
    """The support a foot gives the centre of pressure: how far the heel and the toe reach from the ankle,
    along the ground (the walker's feet are points at the ankle; these only judge the centre of pressure)."""

    heel: Real = Field(gt=0, le=0.5, description="Heel behind the ankle", json_schema_extra={"units": "m"})
    toe: Real = Field(gt=0, le=0.5, description="Toe ahead of the ankle", json_schema_extra={"units": "m"})

    @classmethod
    def for_height(cls, height: float) -> Foot:
        """The anthropometric foot of a person ``height`` tall (m): ``FOOT_LENGTH_PER_HEIGHT`` split by
        ``HEEL_FRACTION``."""
        length = FOOT_LENGTH_PER_HEIGHT * height
        return cls(heel=HEEL_FRACTION * length, toe=(1.0 - HEEL_FRACTION) * length)


class HumanFunction(FrozenModel):
    """One human function: a named form, its coefficients and their provenance."""

    form: str = Field(
        min_length=1,
        description="Name of the form, e.g. 'linear' (c0 + c1 t), 'sinusoid' (A sin(w t + phi) + c), "
        "'gaussian' (A exp(-((t - mu)/sigma)^2) + c); the control layer owns the registry of forms",
    )
    coefficients: dict[str, Real] = Field(
        description="Coefficients of the form by name; the time t is in s, the value in the function's units"
    )
    cor: Real | None = Field(
        default=None,
        ge=-1,
        le=1,
        description="Coefficient of correlation of the fit, as the source gives it",
        json_schema_extra={"units": "dimensionless"},
    )
    table_row: dict[str, Real | None] | None = Field(
        default=None,
        description="The raw row of the source table the coefficients were read from, as transcribed "
        "(null for a blank cell)",
    )
    note: str | None = Field(default=None, description="How the coefficients were read, in words")


class HumanFunctions(FrozenModel):
    """The four human functions of the controller (docs/model.md section 7), each a function of the phase
    variable tau (s)."""

    hip_position: HumanFunction = Field(
        description="Forward hip position p_hip; must be linear: c0 + c1 t with c1 = v_hip",
        json_schema_extra={"units": "m"},
    )
    swing_slope: HumanFunction = Field(
        description="Slope dx/dz of the hip-to-swing-foot line (m_nsl), positive when the foot is behind the hip",
        json_schema_extra={"units": "dimensionless"},
    )
    stance_knee: HumanFunction = Field(
        description="Stance knee angle (th_stk), negative when flexed", json_schema_extra={"units": "rad"}
    )
    swing_knee: HumanFunction = Field(
        description="Swing (non-stance) knee angle (th_nsk), negative when flexed",
        json_schema_extra={"units": "rad"},
    )


class TunedFrom(FrozenModel):
    """Where a subject tuned by ``prosim tune`` came from: the fitted subject, its file's hash, the design it was
    tuned to walk in, the fit's data, and how far each tuned function lies from the data."""

    subject: str = Field(description="Id of the fitted subject the functions were tuned from")
    sha256: str = Field(pattern=r"^[0-9a-f]{64}$", description="sha256 of that subject's subject.yaml")
    design: str = Field(description="The design file the subject was tuned to walk in (its name)")
    fit_sha256: str = Field(pattern=r"^[0-9a-f]{64}$", description="sha256 of the fit.json the distance is measured to")
    distance: dict[str, Real] = Field(
        description="Per tuned function, the RMS over the step of its difference from the data's mean curve, in "
        "between-step spreads (docs/fit.md)",
        json_schema_extra={"units": "between-step spreads"},
    )
    evaluations: int = Field(
        ge=1, description="Designs evaluated by the search", json_schema_extra={"units": "designs"}
    )


class Subject(FrozenModel):
    """A subject: who it is, where the numbers came from, the leg segments and the human functions."""

    id: str = Field(
        pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$",
        description="Identifier, also the name of the subject's folder under subjects/",
    )
    description: str = Field(description="One line saying who this is")
    source: str = Field(description="Where the numbers come from (a citation, a data set)")
    sex: Literal["M", "F"] | None = Field(default=None, description="Sex as the source gives it")
    age: int | None = Field(default=None, ge=0, le=150, description="Age", json_schema_extra={"units": "years"})
    height: Real | None = Field(default=None, gt=0, le=3, description="Body height", json_schema_extra={"units": "m"})
    weight_printed: Real | None = Field(
        default=None,
        gt=0,
        le=500,
        description="Body weight as the source prints it; the model uses the segment masses, not this",
        json_schema_extra={"units": "kg"},
    )
    notes: list[str] = Field(default_factory=list, description="Remarks on the data, e.g. discrepancies")
    segments: Anthropometrics = Field(description="Masses and lengths")
    foot: Foot | None = Field(
        default=None,
        description="Heel and toe of the human foot from the ankle, for judging the centre of pressure; null: "
        f"from the height ({FOOT_LENGTH_PER_HEIGHT} x height, a quarter of it behind the ankle; Winter 2009)",
    )
    human_functions: HumanFunctions = Field(description="The human functions of the controller")
    tuned_from: TunedFrom | None = Field(
        default=None, description="For a subject written by `prosim tune`: what it was tuned from (else null)"
    )

    @model_validator(mode="after")
    def _check_hip_position(self) -> Subject:
        """The phase variable needs a linear hip function with a positive speed (docs/model.md section 7.3)."""
        base = "human_functions.hip_position"
        hip = self.human_functions.hip_position
        problems: list[tuple[str, str]] = []
        if hip.form != "linear":
            problems.append((f"{base}.form", "must be 'linear' (c0 + c1 t): the phase variable divides by c1"))
        elif set(hip.coefficients) != {"c0", "c1"}:
            names = ", ".join(sorted(hip.coefficients)) or "none"
            problems.append((f"{base}.coefficients", f"must have exactly the keys c0, c1 (got {names})"))
        elif hip.coefficients["c1"] <= 0:
            problems.append((f"{base}.coefficients.c1", "must be > 0 (v_hip, the hip's forward speed, m/s)"))
        if problems:
            raise rule_error(problems)
        return self

    @property
    def v_hip(self) -> float:
        """The hip's forward speed of the human functions, c1 of the hip position (m/s)."""
        return self.human_functions.hip_position.coefficients["c1"]

    @property
    def effective_foot(self) -> Foot | None:
        """The foot in effect: the file's, else the anthropometric one for the height, else None (no height)."""
        if self.foot is not None:
            return self.foot
        return Foot.for_height(self.height) if self.height is not None else None

    @property
    def total_mass(self) -> float:
        """Hip mass plus two thighs and two shanks (kg)."""
        seg = self.segments
        return seg.hip_mass + 2.0 * (seg.thigh.mass + seg.shank.mass)
