"""One design, start to verdict: build the hybrid system, pick the initial guess, find the orbit, measure it, and
record it (prosim.analysis.record)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from datetime import UTC, datetime

import numpy as np

import prosim
from prosim.analysis.contact import ContactSummary, PeriodContact, period_contact
from prosim.analysis.dense import DenseSegment, period_dense
from prosim.analysis.explain import explain, explain_infeasible
from prosim.analysis.feasibility import judged_checks, limits_broken_until, violations
from prosim.analysis.initial import initial_guess
from prosim.analysis.metrics import gait_metrics
from prosim.analysis.orbit import PeriodicOrbit, find_periodic_orbit
from prosim.analysis.people import beyond_people, compare_with_people
from prosim.analysis.people import summary as people_summary
from prosim.analysis.record import (
    ContactRecord,
    FallRecord,
    FootRecord,
    GaitMetrics,
    GuessSource,
    NewtonRecord,
    PeopleLoad,
    Robustness,
    RunRecord,
    SolverRecord,
    State,
    StepRecord,
    StrikeRecord,
    Violation,
)
from prosim.analysis.robustness import robustness_margins
from prosim.config import ResolvedDesign, design_hash
from prosim.config.subject import Foot
from prosim.model.feet import has_arc
from prosim.model.parameters import GRAVITY, total_mass
from prosim.simulate.engines import EngineName, get_engine
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import HybridSystem, Leg, SolverSettings, arc_foot, build_system, solver_settings


@dataclass(frozen=True)
class RunResult:
    """One design's run: its record (what ``result.json`` holds) and what produced it (the resolved design, the
    hybrid system, the orbit with its trajectory, the engine and its settings), for the run folder's other files."""

    resolved: ResolvedDesign
    system: HybridSystem
    orbit: PeriodicOrbit
    engine: EngineName
    settings: SolverSettings
    record: RunRecord
    dense: tuple[DenseSegment, ...] | None = None
    contact: PeriodContact | None = None

    @property
    def guess_source(self) -> GuessSource:
        return self.record.initial_guess


def body_mass(system: HybridSystem) -> float:
    """The walker's mass (kg): the hip, both legs as built (a prosthesis with its own masses included)."""
    return total_mass(system.domains[0].p)


def orbit_steps(system: HybridSystem, orbit: PeriodicOrbit) -> tuple[StepRecord, ...]:
    """The steps of one period of a periodic orbit (none without one)."""
    if orbit.trajectory is None or orbit.verdict not in ("stable", "unstable"):
        return ()
    stance = {d.name: d.stance_leg for d in system.domains}
    return tuple(
        StepRecord(domain=s.domain, duration=s.duration, length=s.length, stance_leg=stance[s.domain])
        for s in orbit.trajectory.segments
    )


def run_metrics(
    system: HybridSystem,
    orbit: PeriodicOrbit,
    dense: tuple[DenseSegment, ...],
    window: float,
    robustness: Robustness | None = None,
) -> GaitMetrics | None:
    """The metrics of a periodic orbit's period from its fine grids (None without an orbit), their ``*_outside``
    peaks from ``window`` (s) after each impact, with its robustness margins if given."""
    if not orbit_steps(system, orbit) or orbit.trajectory is None:
        return None
    metrics = gait_metrics(system, orbit.trajectory, body_mass(system), dense, window)
    if robustness is None:
        return metrics
    return replace(metrics, robustness=robustness)


def feet(resolved: ResolvedDesign) -> dict[Leg, Foot | None]:
    """The heel and toe of each leg's foot: the subject's, and the prosthesis' (the subject's where not given)."""
    human = resolved.subject.effective_foot
    pros = resolved.design.effective_prosthesis()
    return {"human": human, "prosthesis": pros.foot.effective(human) if pros is not None else None}


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def _range(pair: tuple[float, float]) -> tuple[float, ...] | None:
    return tuple(float(v) for v in pair) if np.all(np.isfinite(pair)) else None


def contact_record(summary: ContactSummary, penetration_outside: float) -> ContactRecord:
    """One step's contact summary as the record holds it (no NaN or inf: None where a quantity has no value)."""
    strike = summary.strike
    return ContactRecord(
        domain=summary.domain,
        window_s=summary.window,
        min_fz_N=summary.min_fz,
        min_fz_outside_N=_finite(summary.min_fz_outside),
        pull_fraction=summary.nonpositive_fraction,
        pull_fraction_outside=_finite(summary.nonpositive_fraction_outside),
        max_friction=_finite(summary.max_friction),
        max_friction_outside=_finite(summary.max_friction_outside),
        cop_range_m=_range(summary.cop_range),
        cop_range_outside_m=_range(summary.cop_range_outside),
        max_swing_penetration_m=summary.max_penetration,
        max_swing_penetration_outside_m=penetration_outside,
        strike=None
        if strike is None
        else StrikeRecord(impulse_Ns=tuple(float(v) for v in strike.impulse), friction_ratio=_finite(strike.ratio)),
    )


def foot_record(resolved: ResolvedDesign, system: HybridSystem, orbit: PeriodicOrbit) -> FootRecord | None:
    """The roll-over prosthetic foot's record (None for a point foot): its arc, and the range of the contact's
    shank-frame angle (q0 of the steps on the prosthesis) on the period or the run up to a fall."""
    pros = resolved.design.effective_prosthesis()
    if pros is None or pros.foot.shape != "rollover":
        return None
    arc = arc_foot(resolved)
    on_prosthesis = {d.name for d in system.domains if d.stance_leg == "prosthesis"}
    segments = orbit.trajectory.segments if orbit.trajectory is not None else ()
    stance = [seg.x[:, 0] for seg in segments if seg.domain in on_prosthesis]
    contact = None
    if stance:
        contact = (float(min(a.min() for a in stance)), float(max(a.max() for a in stance)))
    return FootRecord(
        radius_m=arc.radius,
        offset_forward_m=arc.forward,
        offset_up_m=float(arc.up if arc.up is not None else arc.radius),
        leg_length_change_m=pros.foot.leg_length_change,
        arc_ends_rad=(arc.heel, arc.toe),
        contact_range_rad=contact,
        contact_travel_m=None if contact is None else arc.radius * (contact[1] - contact[0]),
    )


def _rolls(system: HybridSystem) -> bool:
    """Whether some foot of the walker is a roll-over arc (in some domain, standing or swinging)."""
    return any(has_arc(d.p) for d in system.domains)


def run_record(
    resolved: ResolvedDesign,
    system: HybridSystem,
    orbit: PeriodicOrbit,
    engine: EngineName,
    settings: SolverSettings,
    guess_source: GuessSource,
    metrics: GaitMetrics | None,
    contact: PeriodContact | None = None,
    found: tuple[Violation, ...] = (),
    dense: tuple[DenseSegment, ...] | None = None,
    people: tuple[PeopleLoad, ...] = (),
) -> RunRecord:
    """The record of one run (``result.json``): the orbit's verdict, made ``infeasible`` for a stable orbit
    that breaks a judged limit (``found``), its contact forces, and its loads beside people's (``people``,
    said in the explanation where they are beyond people's)."""
    fall = orbit.fall
    newton = orbit.newton
    limits = resolved.design.limits
    has_orbit = contact is not None
    verdict = "infeasible" if orbit.verdict == "stable" and found else orbit.verdict
    weight = body_mass(system) * GRAVITY
    records: tuple[ContactRecord, ...] = ()
    if contact is not None:
        window = limits.post_impact_window
        records = tuple(
            contact_record(s, max(0.0, float(-c.swing_height[c.t >= window].min(initial=0.0))))
            for s, c in zip(contact.summaries, contact.stance, strict=True)
        )
    text = explain(system, orbit)
    if verdict == "infeasible" or (orbit.verdict == "unstable" and found):
        assert contact is not None
        assert dense is not None
        text += ". " + explain_infeasible(system, contact, dense, found, weight, verdict == "infeasible")
    if verdict == "stable" and contact is not None:  # how far the verdict rests on the post-impact window
        until = limits_broken_until(contact, limits)
        if until > 0.0:
            text = text.rstrip(".") + (
                f". The judged contact limits break until {1000 * until:.2f} ms after an impact, inside the "
                f"{1000 * limits.post_impact_window:g} ms window that is not judged: a window of {1000 * until:.2f} "
                "ms or less would make the gait infeasible"
            )
    beyond = beyond_people(people, system.kind == "prosthetic")
    if beyond:
        text = text.rstrip(".") + ". " + beyond
    return RunRecord(
        verdict=verdict,
        reason=orbit.reason if verdict != "infeasible" else found[0].code,
        explanation=text,
        fall=None
        if fall is None
        else FallRecord(domain=fall.domain, time=fall.time, state=State.of(fall.state), explanation=fall.explanation),
        spectral_radius=orbit.spectral_radius,
        eigenvalues=tuple(complex(e) for e in orbit.eigenvalues),
        fixed_point=None if orbit.x_star is None else State.of(orbit.x_star),
        newton=NewtonRecord(
            forward_maps=newton.forward_maps,
            iterations=newton.iterations,
            residual=newton.residual,
            message=newton.message,
        ),
        initial_guess=guess_source,
        steps=orbit_steps(system, orbit),
        feasible=(not found) if has_orbit else None,
        judged=judged_checks(limits, rolling=_rolls(system)) if has_orbit else (),
        violations=found,
        contact=records,
        body_weight_N=weight if has_orbit else None,
        foot=foot_record(resolved, system, orbit),
        metrics=metrics,
        people=people,
        design_hash=design_hash(resolved),
        prosim_version=prosim.__version__,
        engine=engine,
        solver=SolverRecord(
            method=settings.method,
            rtol=settings.rtol,
            atol=settings.atol,
            max_step_time=settings.max_step_time,
            max_step=settings.max_step,
        ),
        created=datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    )


def simulate_design(
    resolved: ResolvedDesign,
    engine: str = "compiled",
    progress: Callable[[str], None] | None = None,
    robustness: bool = False,
    metrics: bool = True,
) -> RunResult:
    """Find and judge the periodic orbit of one resolved design, with its metrics (unless ``metrics`` is off, as
    sweeps may ask) and its robustness margins (if asked)."""
    say = progress or (lambda _m: None)
    chosen = get_engine(engine)
    system = build_system(resolved)
    settings = solver_settings(resolved)
    z0, source = initial_guess(resolved, system, settings, chosen.step, say)
    orbit = find_periodic_orbit(system, z0, settings, chosen.step, say)
    dense = contact = None
    found: tuple[Violation, ...] = ()
    limits = resolved.design.limits
    if orbit_steps(system, orbit) and orbit.trajectory is not None:  # judged on the converged orbit only
        dense = period_dense(system, orbit.trajectory, chosen.contact_along)
        contact = period_contact(system, orbit.trajectory, dense, limits.post_impact_window)
        found = violations(system, contact, dense, limits, feet(resolved), body_mass(system))
    margins = None
    if robustness and orbit.jacobian is not None:
        say("robustness margins (bisecting perturbations and a step down)")

        def within(steps: HybridTrajectory) -> bool:  # the recovery's steps judged as the orbit's are
            fine = period_dense(system, steps, chosen.contact_along)
            along = period_contact(system, steps, fine, limits.post_impact_window)
            return not violations(system, along, fine, limits, feet(resolved), body_mass(system))

        judged = within if dense is not None and not found else None  # an orbit that breaks a limit: dynamics only
        margins = robustness_margins(system, orbit, settings, chosen.step, judged)
    window = limits.post_impact_window
    measured = run_metrics(system, orbit, dense, window, margins) if metrics and dense is not None else None
    people: tuple[PeopleLoad, ...] = ()
    if measured is not None and dense is not None and contact is not None and orbit.trajectory is not None:
        people = compare_with_people(system, orbit.trajectory, dense, contact, measured, window)
        measured = replace(measured, against_people=people_summary(people))
    record = run_record(resolved, system, orbit, chosen.name, settings, source, measured, contact, found, dense, people)
    return RunResult(resolved, system, orbit, chosen.name, settings, record, dense, contact)


__all__ = ["RunResult", "body_mass", "orbit_steps", "run_metrics", "run_record", "simulate_design"]
