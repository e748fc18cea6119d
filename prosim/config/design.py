"""The design: which subject, which model, the prosthesis, the controller and the solver settings.

A design file names every setting of a run once, with its units and bounds (``prosim schema`` prints them).
Settings that do not apply (a prosthesis on a healthy design, for example) are errors, not ignored.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from prosim.config.introspect import standard_bounds
from prosim.config.subject import Foot, FrozenModel, Real, Segment, rule_error

__all__ = [
    "Ankle",
    "Blend",
    "Controller",
    "Design",
    "InitialGuess",
    "JOINT_NAMES",
    "KneePD",
    "Limits",
    "PassiveAnkle",
    "PoweredAnkle",
    "Prosthesis",
    "ProsthesisFoot",
    "Solver",
    "TorqueLimit",
    "design_json_schema",
]


class PassiveAnkle(FrozenModel):
    """A passive prosthetic ankle: no torque (docs/model.md section 8.3)."""

    mode: Literal["passive"] = Field(description="A passive ankle (torque 0)")

    @model_validator(mode="before")
    @classmethod
    def _powered_fields(cls, data: Any) -> Any:
        """A powered ankle's field on a passive one is named with its fix (not as an unknown key)."""
        fix = "applies only to mode: powered; remove it, or set mode: powered"
        if isinstance(data, dict) and (
            wrong := [(k, fix) for k in PoweredAnkle.model_fields if k != "mode" and k in data]
        ):
            raise rule_error(wrong)
        return data


class PoweredAnkle(FrozenModel):
    """A powered prosthetic ankle: a fraction of the healthy feedback-linearizing ankle torque (docs/model.md
    section 8.3)."""

    mode: Literal["powered"] = Field(description="A powered ankle")
    alpha: Real = Field(
        ge=0,
        le=2,
        description="Fraction of the healthy model's ankle torque applied in PR; 0 is the passive ankle, "
        "1 the healthy ankle",
        json_schema_extra={"units": "fraction of the healthy ankle torque"},
    )


#: A prosthetic ankle, told apart by its ``mode``.
Ankle = Annotated[PassiveAnkle | PoweredAnkle, Field(discriminator="mode")]


class KneePD(FrozenModel):
    """PD control of the prosthetic knee toward the human knee function of its role (docs/model.md section 8.3)."""

    kp: Real = Field(
        default=1000.0, gt=0, le=1e5, description="Proportional gain", json_schema_extra={"units": "N m/rad"}
    )
    kd: Real = Field(
        default=50.0, ge=0, le=1e4, description="Derivative gain", json_schema_extra={"units": "N m s/rad"}
    )


ROLLOVER_FIELDS = ("radius", "offset_forward", "offset_up")
"""The fields of ``prosthesis.foot`` that only a roll-over foot has (left out of the design hash while null)."""


class ProsthesisFoot(FrozenModel):
    """The prosthetic foot: a point at the ankle (the paper's), or a roll-over foot, an arc fixed to the shank that
    rolls on the ground (docs/model.md section 3a); with the heel and toe that judge the centre of pressure (null:
    the subject's foot), which for a roll-over foot are also the arc's ends."""

    shape: Literal["point", "rollover"] = Field(
        default="point",
        description="'point': the paper's point foot at the ankle; 'rollover': an arc of the given radius fixed to "
        "the shank, rolling without slipping between its heel and toe ends (a passive prosthesis)",
    )
    heel: Real | None = Field(
        default=None,
        gt=0,
        le=0.5,
        description="Heel behind the ankle; for a roll-over foot the arc's length behind its bottom point (how far "
        "the contact can roll back along the ground); null: the subject's",
        json_schema_extra={"units": "m"},
    )
    toe: Real | None = Field(
        default=None,
        gt=0,
        le=0.5,
        description="Toe ahead of the ankle; for a roll-over foot the arc's length ahead of its bottom point (how "
        "far the contact can roll forward along the ground); null: the subject's",
        json_schema_extra={"units": "m"},
    )
    radius: Real | None = Field(
        default=None,
        gt=0,
        le=2,
        description="Radius of the roll-over arc (about 0.3 of the leg's length is the cheapest to walk on, "
        "Adamczyk, Collins and Kuo 2006); shape: rollover only, and needed there",
        json_schema_extra={"units": "m"},
    )
    offset_forward: Real | None = Field(
        default=None,
        ge=-0.5,
        le=0.5,
        description="The arc centre's offset from the ankle perpendicular to the shank, forward positive; "
        "shape: rollover only; null: 0",
        json_schema_extra={"units": "m"},
    )
    offset_up: Real | None = Field(
        default=None,
        ge=-2,
        le=2,
        description="The arc centre's offset from the ankle along the shank, towards the knee positive; "
        "shape: rollover only; null: the radius (the arc's bottom at the ankle: the leg keeps its length)",
        json_schema_extra={"units": "m"},
    )

    @model_validator(mode="after")
    def _check_shape(self) -> ProsthesisFoot:
        """Roll-over fields only with a roll-over foot, and its radius given."""
        if self.shape == "point":
            problems = [
                (name, "applies only to shape: rollover; remove it, or set shape: rollover")
                for name in ROLLOVER_FIELDS
                if getattr(self, name) is not None
            ]
            if problems:
                raise rule_error(problems)
        elif self.radius is None:
            raise rule_error([("radius", "a roll-over foot needs its radius (m); add radius, or set shape: point")])
        return self

    @property
    def forward(self) -> float:
        """The arc centre's forward offset in effect (m)."""
        return 0.0 if self.offset_forward is None else self.offset_forward

    @property
    def up(self) -> float:
        """The arc centre's offset along the shank in effect (m): the radius where not given."""
        assert self.radius is not None  # a roll-over foot
        return self.radius if self.offset_up is None else self.offset_up

    @property
    def leg_length_change(self) -> float:
        """How much longer the roll-over foot makes the leg with its shank vertical (m): radius - offset_up, 0 by
        default (the arc's bottom at the ankle)."""
        assert self.radius is not None  # a roll-over foot
        return self.radius - self.up

    def effective(self, human: Foot | None) -> Foot | None:
        """The heel and toe in effect, the subject's foot filling what is null (None if neither has them)."""
        if self.heel is not None and self.toe is not None:
            return Foot(heel=self.heel, toe=self.toe)
        if human is None:
            return None
        return Foot(heel=self.heel or human.heel, toe=self.toe or human.toe)


class Prosthesis(FrozenModel):
    """The prosthetic leg: segments (the subject's own leg where omitted), ankle and knee control."""

    thigh: Segment | None = Field(
        default=None,
        description="Thigh of the prosthetic leg (socket and residual limb); null: the subject's own thigh",
    )
    shank: Segment | None = Field(
        default=None, description="Shank and foot of the prosthesis; null: the subject's own shank"
    )
    ankle: Ankle = Field(default_factory=lambda: PassiveAnkle(mode="passive"), description="Prosthetic ankle")
    knee: KneePD = Field(default_factory=KneePD, description="PD gains of the prosthetic knee")
    foot: ProsthesisFoot = Field(default_factory=ProsthesisFoot, description="The prosthetic foot")

    @model_validator(mode="after")
    def _check_passive_rollover(self) -> Prosthesis:
        """A roll-over foot is passive by construction: no ankle torque acts between it and the shank."""
        if self.foot.shape == "rollover" and isinstance(self.ankle, PoweredAnkle):
            raise rule_error(
                [
                    (
                        "ankle",
                        "a roll-over foot is rigid on the shank, so it has no ankle to power; set ankle: "
                        "{mode: passive}, or foot.shape: point",
                    )
                ]
            )
        return self


class Blend(FrozenModel):
    """Impact-smooth outputs (docs/model.md section 8.4): after each impact the outputs track the human functions
    plus the post-impact error, blended away over a fraction of the step; off (fraction 0) by default, the
    paper's controller."""

    fraction: Real = Field(
        default=0.0,
        ge=0,
        le=2,
        description="Blending span as a fraction of the step's nominal phase span 2 |p_hip(q+)| / v_hip; 0 is off "
        "(the paper's controller)",
        json_schema_extra={"units": "fraction of the step's phase span"},
    )
    rates: bool = Field(
        default=False,
        description="Also blend the post-impact output rates (not only the positions); measured harmful on H1 "
        "(docs/model.md section 8.4), an option only",
    )
    prosthetic_knee_rate: bool = Field(
        default=False,
        description="Also blend the rate the prosthetic knee's PD tracks (its position always is), which removes "
        "its post-impact torque spike (docs/model.md section 8.4); prosthetic designs only",
    )


class Controller(FrozenModel):
    """Settings of the human-inspired controller (docs/model.md section 8)."""

    eps: Real = Field(
        default=0.02,
        gt=0,
        le=0.5,
        description="Feedback-linearization time constant: the output errors decay like exp(-t/eps)",
        json_schema_extra={"units": "s"},
    )
    construction: Literal["override", "literal"] = Field(
        default="override",
        description="How the HU domain's control is built (docs/model.md section 8.3): 'override' (the healthy "
        "torque with the prosthetic knee's replaced by its PD torque) or 'literal' (the paper's wording; diverges); "
        "prosthetic designs only",
    )
    hip_velocity_scale: Real = Field(
        default=1.0,
        gt=0,
        le=10,
        description="Factor c on the hip-velocity target in HU (y1 = p_hip' - c v_hip; docs/model.md section 8.3); "
        "1.0 is the paper as printed; prosthetic designs only",
        json_schema_extra={"units": "dimensionless"},
    )
    blend: Blend = Field(default_factory=Blend, description="Impact-smooth outputs (off by default)")
    saturate: bool = Field(
        default=False,
        description="Clip each joint's torque to its limits.torque and recompute the accelerations (docs/model.md "
        "section 8.5; a departure from exact feedback linearization); needs limits.torque",
    )


class Solver(FrozenModel):
    """Settings of the integrator."""

    method: Literal["DOP853", "RK45"] = Field(default="DOP853", description="Runge-Kutta method (scipy's names)")
    rtol: Real = Field(
        default=1.0e-8,
        gt=1e-14,
        le=1e-2,
        description="Relative tolerance",
        json_schema_extra={"units": "dimensionless"},
    )
    atol: Real = Field(
        default=1.0e-10,
        gt=1e-16,
        le=1e-2,
        description="Absolute tolerance",
        json_schema_extra={"units": "rad, rad/s (the state's units)"},
    )
    max_step_time: Real = Field(
        default=2.0,
        gt=0,
        le=20,
        description="Longest a step may last before it is reported as a fall (no_strike)",
        json_schema_extra={"units": "s"},
    )


class InitialGuess(FrozenModel):
    """A post-impact state to start the periodic-orbit search from (docs/model.md section 9), in the coordinates
    of its section 3."""

    q: tuple[Real, ...] = Field(
        min_length=4,
        max_length=4,
        description="Shape coordinates (q_sf, q_stk, q_hip, q_swk)",
        json_schema_extra={"units": "rad"},
    )
    dq: tuple[Real, ...] = Field(
        min_length=4, max_length=4, description="Their velocities", json_schema_extra={"units": "rad/s"}
    )


#: The physical joints a torque limit may name: the human ankle and knee (either leg), the hip (the torque between
#: the thighs), the prosthetic knee and ankle.
JOINT_NAMES = ("ankle", "knee", "hip", "prosthetic_knee", "prosthetic_ankle")
Joint = Literal["ankle", "knee", "hip", "prosthetic_knee", "prosthetic_ankle"]


class TorqueLimit(FrozenModel):
    """The largest torque a joint may need, in N m or per kilogram of the walker's mass."""

    value: Real = Field(gt=0, le=1e5, description="The limit", json_schema_extra={"units": "N m or N m/kg"})
    units: Literal["N m", "N m/kg"] = Field(default="N m", description="'N m', or 'N m/kg' of body mass")

    def newton_metres(self, body_mass: float) -> float:
        """The limit in N m for a walker of ``body_mass`` (kg)."""
        return self.value * body_mass if self.units == "N m/kg" else self.value


class Limits(FrozenModel):
    """What a physically possible gait must respect, judged on the converged orbit outside a short window after
    each impact (docs/limits.md). Thresholds and switches only: limits never end a step or change the orbit
    search, except that ``controller.saturate`` clips the torques to ``torque`` inside the closed loop."""

    friction: Real = Field(
        default=0.6,
        gt=0,
        le=5,
        description="Coefficient of static friction between the stance foot and the ground: a required "
        "|Fx|/Fz above it slips",
        json_schema_extra={"units": "dimensionless"},
    )
    post_impact_window: Real = Field(
        default=0.01,
        ge=0,
        le=0.2,
        description="Time after every impact that is reported but not judged (a rigid impact is instantaneous, "
        "a real one lasts tens of ms)",
        json_schema_extra={"units": "s"},
    )
    swing_penetration: Real = Field(
        default=0.01,
        ge=0,
        le=0.5,
        description="How far the swing foot may dip below the ground between lift-off and strike",
        json_schema_extra={"units": "m"},
    )
    cop: Literal["off", "on"] = Field(
        default="off",
        description="'on' judges the centre of pressure an actuated ankle implies against the foot's heel and "
        "toe (the subject's foot, prosthesis.foot); 'off' reports it only",
    )
    torque: dict[Joint, TorqueLimit] = Field(
        default_factory=dict,
        description="Torque limits per joint (ankle, knee, hip, prosthetic_knee, prosthetic_ankle); none by default",
    )

    @field_validator("cop", mode="before")
    @classmethod
    def _yaml_switch(cls, value: Any) -> Any:
        """YAML 1.1 reads an unquoted ``off`` / ``on`` as false / true: take them as the words written."""
        if value is False:
            return "off"
        if value is True:
            return "on"
        return value


class Design(FrozenModel):
    """One design: a subject, a model, a prosthesis, controller and solver settings.

    A prosthetic design without ``prosthesis`` uses ``Prosthesis()``: the subject's own leg segments, a
    passive ankle and the default knee gains; see :meth:`effective_prosthesis`.
    """

    subject: str = Field(
        min_length=1,
        description="A subject id (looked up in a subjects/ folder beside the design or above it, then "
        "among the subjects installed with prosim) or a path to a subject file, relative to the design file",
    )
    model: Literal["healthy", "prosthetic"] = Field(
        description="'healthy' (one domain) or 'prosthetic' (HU and PR domains, docs/model.md section 8.3)"
    )
    prosthesis: Prosthesis | None = Field(
        default=None, description="The prosthesis; prosthetic designs only; omitted: all defaults"
    )
    controller: Controller = Field(default_factory=Controller, description="Controller settings")
    solver: Solver = Field(default_factory=Solver, description="Integrator settings")
    limits: Limits = Field(default_factory=Limits, description="Physical limits the gait is judged against")
    initial_guess: InitialGuess | None = Field(
        default=None,
        description=(
            "Post-impact state (q, dq) on the section to start the orbit search from; q0 must put the swing foot "
            "on the ground (it is checked). null: for a prosthetic design the same subject's healthy gait (settled "
            "by forward iteration), else the zero-dynamics state at the human's foot strike carried through the impact"
        ),
    )

    @model_validator(mode="after")
    def _check_fields_apply(self) -> Design:
        """Reject settings that have no meaning for this design."""
        if self.controller.saturate and not self.limits.torque:
            raise rule_error(
                [
                    (
                        "controller.saturate",
                        "clips each torque to limits.torque, which is empty; add limits.torque, or set saturate: false",
                    )
                ]
            )
        if self.model != "healthy":
            return self
        why = "applies only to model: prosthetic"
        problems: list[tuple[str, str]] = []
        if self.prosthesis is not None:
            problems.append(("prosthesis", f"{why}; remove it, or set model: prosthetic"))
        if self.controller.construction != "override":
            problems.append(("controller.construction", f"{why}; remove it, or set model: prosthetic"))
        if self.controller.hip_velocity_scale != 1.0:
            problems.append(("controller.hip_velocity_scale", f"{why}; remove it (or set 1.0)"))
        if self.controller.blend.prosthetic_knee_rate:
            problems.append(("controller.blend.prosthetic_knee_rate", f"{why}; remove it (or set false)"))
        for joint in ("prosthetic_knee", "prosthetic_ankle"):
            if joint in self.limits.torque:
                problems.append((f"limits.torque.{joint}", f"{why}; remove it, or set model: prosthetic"))
        if problems:
            raise rule_error(problems)
        return self

    def effective_prosthesis(self) -> Prosthesis | None:
        """The prosthesis in effect: ``None`` for a healthy design, ``Prosthesis()`` where it is omitted."""
        if self.model == "healthy":
            return None
        return self.prosthesis if self.prosthesis is not None else Prosthesis()


def design_json_schema() -> dict[str, Any]:
    """JSON Schema of a design file, with each field's description, bounds and ``units``.

    Returns
    -------
    dict
        The schema, as ``Design.model_json_schema()`` gives it (for editors and ``prosim schema``).
    """
    return standard_bounds(Design.model_json_schema())
