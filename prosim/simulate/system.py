"""The hybrid system of the paper's Definition 2, built from a resolved design: domains as plain arrays.

A healthy walker has one domain (``H``) whose transition returns to itself; a prosthetic walker has the cycle
``HU -> PR -> HU`` (standing on the human leg with the prosthesis swinging, then standing on the prosthesis).
Each ``Domain`` carries everything its closed loop needs as arrays, shared by the reference path and the
compiled engine.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from prosim.config.design import PoweredAnkle
from prosim.control import forms
from prosim.control.law import HEALTHY, HU_LITERAL, HU_OVERRIDE, N_CTRL, PR
from prosim.errors import DesignError
from prosim.model._generated import swing_foot_height, swing_foot_x
from prosim.model.parameters import LegParameters, SegmentParameters, pack_parameters
from prosim.simulate.limits import FOOT_AHEAD

if TYPE_CHECKING:
    from prosim.config import ResolvedDesign


FUNCTION_ORDER = ("hip_position", "stance_knee", "swing_slope", "swing_knee")
"""Human functions in output order (hip velocity, stance knee, swing slope, swing knee)."""


@dataclass(frozen=True)
class Guard:
    """Foot strike: the swing-foot height crossing zero downward with the foot ahead (paper eqs. 2-3).

    This is the rule both engines locate (with ``FOOT_AHEAD``, ``prosim.simulate.limits``); it describes the
    edge, it is not a setting (the engines compile the rule in).
    """

    direction: int = -1

    @property
    def armed_ahead(self) -> float:
        """How far ahead of the stance foot the swing foot must be for a strike (m)."""
        return FOOT_AHEAD

    def value(self, x: np.ndarray, domain: Domain) -> float:
        """The swing-foot height h(q) (m): the guard is its downward zero."""
        return float(swing_foot_height(x[:4], domain.p))

    def armed(self, x: np.ndarray, domain: Domain) -> bool:
        """Whether a zero of ``value`` here is a strike (the swing foot ahead), not scuffing (docs/model.md
        section 5)."""
        return float(swing_foot_x(x[:4], domain.p)) > self.armed_ahead


@dataclass(frozen=True, eq=False)
class Domain:
    """One continuous phase as data.

    ``p`` (18,) leg parameters with this domain's stance and swing legs; ``mode`` the controller construction
    (prosim.control.law); ``codes`` (4,) and ``coeffs`` (4, N_COEFFS) the human functions in output order; ``ctrl``
    (6,) the controller's scalars; ``stance_leg`` which physical leg stands (``human`` or ``prosthesis``).
    """

    name: str
    p: np.ndarray
    mode: int
    codes: np.ndarray
    coeffs: np.ndarray
    ctrl: np.ndarray
    stance_leg: str
    swing_leg: str


@dataclass(frozen=True)
class Transition:
    """An edge of the domain graph: leave ``source`` at its guard, impact and relabel, enter ``target``."""

    source: int
    target: int
    guard: Guard = field(default_factory=Guard)


@dataclass(frozen=True, eq=False)
class HybridSystem:
    """A directed cycle of domains (the paper's Gamma = (V, E)); ``domains[0]`` starts the Poincare section."""

    domains: tuple[Domain, ...]
    transitions: tuple[Transition, ...]
    kind: str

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
    return _leg(thigh, shank)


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

    def ctrl(v_target, kp=0.0, kd=0.0, alpha=0.0):
        c = np.zeros(N_CTRL)
        c[:] = (v_hip, v_target, ctl.eps, kp, kd, alpha)
        return c

    if design.model == "healthy":
        dom = Domain(
            "H", pack_parameters(human, human, hip_mass), HEALTHY, codes, coeffs, ctrl(v_hip), "human", "human"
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
        ctrl(ctl.hip_velocity_scale * v_hip, kp, kd),
        "human",
        "prosthesis",
    )
    pr = Domain(
        "PR",
        pack_parameters(prosthesis, human, hip_mass),
        PR,
        codes,
        coeffs,
        ctrl(v_hip, kp, kd, alpha),
        "prosthesis",
        "human",
    )
    return HybridSystem((hu, pr), (Transition(0, 1), Transition(1, 0)), "prosthetic")
