"""The hybrid system of the paper's Definition 2, built from a resolved design: domains as plain arrays.

A healthy walker has one domain (``H``) whose transition returns to itself; a prosthetic walker has the cycle
``HU -> PR -> HU`` (standing on the human leg with the prosthesis swinging, then standing on the prosthesis).
Each ``Domain`` carries everything its closed loop needs as arrays, shared by the reference path and the
compiled engine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Literal

import numpy as np

from prosim.config.design import Joint, PoweredAnkle
from prosim.control import forms
from prosim.control.law import (
    ALPHA,
    BLEND,
    BLEND_KNEE_RATE,
    BLEND_RATES,
    EPS,
    HEALTHY,
    HU_LITERAL,
    HU_OVERRIDE,
    KD,
    KNEE_OUTPUT,
    KP,
    N_CTRL,
    PR,
    SATURATE,
    U_MAX,
    V_HIP,
    V_TARGET,
    Y_NSK,
    Y_STK,
)
from prosim.errors import DesignError
from prosim.model.ground import walker_mass
from prosim.model.parameters import ArcFoot, LegParameters, SegmentParameters, pack_parameters
from prosim.simulate.events import FOOT_STRIKE, GUARD_NAMES, PLASTIC_IMPACT, RESET_NAMES

if TYPE_CHECKING:
    from prosim.config import ResolvedDesign


FUNCTION_ORDER = ("hip_position", "stance_knee", "swing_slope", "swing_knee")
MAX_ARC_ANGLE = 0.5 * math.pi
"""A roll-over arc reaches at most a quarter circle each side of its bottom (rad): beyond it the shank would be
past horizontal."""
"""Human functions in output order (hip velocity, stance knee, swing slope, swing knee)."""


DomainName = Literal["H", "HU", "PR"]
"""A domain's name: the healthy walker's one domain, standing on the human leg, standing on the prosthesis."""
Leg = Literal["human", "prosthesis"]
"""A physical leg."""
SystemKind = Literal["healthy", "prosthetic"]
DOMAINS: dict[SystemKind, tuple[DomainName, ...]] = {"healthy": ("H",), "prosthetic": ("HU", "PR")}
"""Each system's domains in their cycle's order (``build_system`` builds them so; a test checks)."""


@dataclass(frozen=True, eq=False)
class Domain:
    """One continuous phase as data.

    ``p`` (18,) leg parameters with this domain's stance and swing legs; ``mode`` the controller construction
    (prosim.control.law); ``codes`` (4,) and ``coeffs`` (4, N_COEFFS) the human functions in output order; ``ctrl``
    (6,) the controller's scalars; ``stance_leg`` which physical leg stands (``human`` or ``prosthesis``).
    """

    name: DomainName
    p: np.ndarray
    mode: int
    codes: np.ndarray
    coeffs: np.ndarray
    ctrl: np.ndarray
    stance_leg: Leg
    swing_leg: Leg


def joint_name(kind: SystemKind, stance_leg: Leg, swing_leg: Leg, coordinate: int) -> Joint:
    """The physical joint that coordinate ``coordinate`` (0 ankle, 1 stance knee, 2 hip, 3 swing knee) drives in a
    domain standing on ``stance_leg``: the hip is the torque between the thighs; the others belong to the stance
    or the swing leg."""
    if coordinate == 2:
        return "hip"
    leg = stance_leg if coordinate in (0, 1) else swing_leg
    if kind == "prosthetic" and leg == "prosthesis":
        return "prosthetic_ankle" if coordinate == 0 else "prosthetic_knee"
    return "ankle" if coordinate == 0 else "knee"


@dataclass(frozen=True)
class Transition:
    """An edge of the domain graph: leave domain ``source`` at its guard, apply its reset, enter ``target``.

    The guard and the reset are named together by their kinds (``prosim.simulate.events``: ``FOOT_STRIKE``, the
    swing foot striking the ground ahead; ``PLASTIC_IMPACT``, the impact then the relabeling), which both engines
    implement once, in that module. A walker on level ground has only these; a new kind of edge is a new kind
    there, dispatched on by both engines.
    """

    source: int
    target: int
    guard: int = FOOT_STRIKE
    reset: int = PLASTIC_IMPACT

    def __post_init__(self) -> None:
        if not (0 <= self.guard < len(GUARD_NAMES) and 0 <= self.reset < len(RESET_NAMES)):
            raise ValueError(f"unknown guard {self.guard} or reset {self.reset}")

    @property
    def description(self) -> str:
        return f"{GUARD_NAMES[self.guard]}, then {RESET_NAMES[self.reset]}"


@dataclass(frozen=True, eq=False)
class HybridSystem:
    """A directed cycle of domains (the paper's Gamma = (V, E)); ``domains[0]`` starts the Poincare section."""

    domains: tuple[Domain, ...]
    transitions: tuple[Transition, ...]
    kind: SystemKind

    def next_domain(self, index: int) -> int:
        return self.transitions[index].target


@dataclass(frozen=True)
class SolverSettings:
    """Integration settings: method (``DOP853`` or ``RK45``), tolerances, the step's time limit (s) and the
    integrator's largest step (s), small enough that a grazing guard is not stepped over."""

    method: str = "DOP853"
    rtol: float = 1e-8
    atol: float = 1e-10
    max_step_time: float = 2.0
    max_step: float = 0.02


def human_functions(resolved: ResolvedDesign) -> tuple[np.ndarray, np.ndarray, float]:
    """(codes (4,), coeffs (4, N_COEFFS), v_hip) of the subject's human functions, in output order."""
    subject = resolved.subject
    codes = np.zeros(4, dtype=np.int64)
    coeffs = np.zeros((4, forms.N_COEFFS))
    for i, name in enumerate(FUNCTION_ORDER):
        fn = getattr(subject.human_functions, name)
        try:
            codes[i], coeffs[i] = forms.pack(fn.form, dict(fn.coefficients))
        except (KeyError, ValueError) as exc:
            msg = exc.args[0]
            raise DesignError(
                f"{resolved.subject_path}: human_functions.{name}: {msg}",
                [(f"human_functions.{name}", msg)],
            ) from exc
    v_hip = float(coeffs[0, 1])
    return codes, coeffs, v_hip


def _leg(thigh, shank) -> LegParameters:
    def seg(s):
        return SegmentParameters(s.mass, s.length, s.com, s.inertia)

    return LegParameters(seg(thigh), seg(shank))


def human_leg(resolved: ResolvedDesign) -> LegParameters:
    seg = resolved.subject.segments
    return _leg(seg.thigh, seg.shank)


def prosthetic_leg(resolved: ResolvedDesign) -> LegParameters:
    thigh, shank = resolved.effective_prosthesis_segments()
    leg = _leg(thigh, shank)
    pros = resolved.design.effective_prosthesis()
    if pros is None or pros.foot.shape == "point":
        return leg
    return replace(leg, foot=arc_foot(resolved))


def arc_foot(resolved: ResolvedDesign) -> ArcFoot:
    """The prosthesis' roll-over foot as the model takes it (docs/model.md section 3a): the heel and toe (the
    design's, else the subject's foot) are arc lengths from the arc's bottom, so its ends are at the shank-frame
    angles -heel/R and toe/R, each at most a quarter circle (``MAX_ARC_ANGLE``)."""
    pros = resolved.design.effective_prosthesis()
    assert pros is not None and pros.foot.shape == "rollover" and pros.foot.radius is not None
    ends = pros.foot.effective(resolved.subject.effective_foot)
    if ends is None:
        where = f"{resolved.design_path or 'the design'}: prosthesis.foot"
        msg = "a roll-over foot needs its heel and toe (the subject has no foot and no height); add heel and toe (m)"
        raise DesignError(f"{where}: {msg}", [("prosthesis.foot", msg)])
    radius = pros.foot.radius
    return ArcFoot(
        radius=radius,
        forward=pros.foot.forward,
        up=pros.foot.up,
        heel=-min(ends.heel / radius, MAX_ARC_ANGLE),
        toe=min(ends.toe / radius, MAX_ARC_ANGLE),
    )


def solver_settings(resolved: ResolvedDesign) -> SolverSettings:
    s = resolved.design.solver
    return SolverSettings(method=s.method, rtol=s.rtol, atol=s.atol, max_step_time=s.max_step_time)


def build_system(resolved: ResolvedDesign) -> HybridSystem:
    """The design's hybrid system: one healthy domain, or the prosthetic cycle HU -> PR."""
    design = resolved.design
    codes, coeffs, v_hip = human_functions(resolved)
    hip_mass = resolved.subject.segments.hip_mass
    human = human_leg(resolved)
    ctl = design.controller

    mass = walker_mass(pack_parameters(human, prosthetic_leg(resolved), hip_mass))

    def ctrl(kind: SystemKind, stance: Leg, swing: Leg, v_target, kp=0.0, kd=0.0, alpha=0.0):
        c = np.zeros(N_CTRL)
        c[[V_HIP, V_TARGET, EPS, KP, KD, ALPHA]] = (v_hip, v_target, ctl.eps, kp, kd, alpha)
        c[BLEND], c[BLEND_RATES] = ctl.blend.fraction, float(ctl.blend.rates)
        c[BLEND_KNEE_RATE] = float(ctl.blend.prosthetic_knee_rate)
        if kind == "prosthetic":  # the output the prosthetic knee's PD tracks
            c[KNEE_OUTPUT] = Y_STK if stance == "prosthesis" else Y_NSK
        c[SATURATE] = float(ctl.saturate)
        for j in range(4):  # each coordinate's torque limit in N m (inf: none)
            limit = design.limits.torque.get(joint_name(kind, stance, swing, j))
            c[U_MAX + j] = np.inf if limit is None else limit.newton_metres(mass)
        return c

    if design.model == "healthy":
        dom = Domain(
            "H",
            pack_parameters(human, human, hip_mass),
            HEALTHY,
            codes,
            coeffs,
            ctrl("healthy", "human", "human", v_hip),
            "human",
            "human",
        )
        return HybridSystem((dom,), (Transition(0, 0),), "healthy")

    pros = design.effective_prosthesis()
    assert pros is not None  # a prosthetic design always has one in effect
    prosthesis = prosthetic_leg(resolved)
    kp, kd = pros.knee.kp, pros.knee.kd
    alpha = pros.ankle.alpha if isinstance(pros.ankle, PoweredAnkle) else 0.0
    hu_mode = HU_OVERRIDE if ctl.construction == "override" else HU_LITERAL
    hu = Domain(
        "HU",
        pack_parameters(human, prosthesis, hip_mass),
        hu_mode,
        codes,
        coeffs,
        ctrl("prosthetic", "human", "prosthesis", ctl.hip_velocity_scale * v_hip, kp, kd),
        "human",
        "prosthesis",
    )
    pr = Domain(
        "PR",
        pack_parameters(prosthesis, human, hip_mass),
        PR,
        codes,
        coeffs,
        ctrl("prosthetic", "prosthesis", "human", v_hip, kp, kd, alpha),
        "prosthesis",
        "human",
    )
    return HybridSystem((hu, pr), (Transition(0, 1), Transition(1, 0)), "prosthetic")
