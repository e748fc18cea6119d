"""Terminal tables of a run (rich); SI inside, printed with units."""

from __future__ import annotations

from rich.markup import escape
from rich.table import Table

from prosim.analysis.record import Margin, Robustness
from prosim.analysis.run import RunResult
from prosim.model.parameters import GRAVITY

COORDS = ("q0 stance foot", "q1 stance knee", "q2 hip", "q3 swing knee")
VERDICT_STYLE = {
    "stable": "bold green",
    "unstable": "bold yellow",
    "infeasible": "bold magenta",
    "no_orbit": "bold red",
    "falls": "bold red",
}


def result_tables(run: RunResult) -> list[Table]:
    """The fixed point, the eigenvalues and the verdict with the steps, as rich tables (from the run's record)."""
    tables = []
    rec = run.record
    design = run.resolved.design
    head = Table(
        title=f"prosim: {run.resolved.subject.id} {design.model}  ({run.engine} engine)",
        show_header=False,
        title_justify="left",
    )
    head.add_column("what", style="bold")
    head.add_column("value")
    style = VERDICT_STYLE.get(rec.verdict, "bold")
    head.add_row("verdict", f"[{style}]{rec.verdict}[/]" + (f" ({rec.reason})" if rec.reason else ""))
    head.add_row("why", escape(rec.explanation))  # may quote a file name: not markup
    if rec.spectral_radius is not None:
        head.add_row("spectral radius", f"{rec.spectral_radius:.6f}")
    nw = rec.newton
    head.add_row(
        "search",
        f"{nw.forward_maps} forward map{'s' * (nw.forward_maps != 1)}, {nw.iterations} Newton "
        f"iteration{'s' * (nw.iterations != 1)}, "
        f"residual {nw.residual:.2e}; initial guess: {rec.initial_guess}",
    )
    if rec.fall is not None:
        head.add_row("fall", f"in {rec.fall.domain} at t = {rec.fall.time:.4f} s")
    if rec.feasible is not None:
        head.add_row("limits", judged_words(rec.judged))
    tables.append(head)

    state = rec.fixed_point or (rec.fall.state if rec.fall is not None else None)
    if state is not None:
        label = (
            "fixed point (post-impact, start of " + run.system.domains[0].name + ")"
            if rec.fixed_point
            else "state at the fall"
        )
        t = Table(title=label, title_justify="left")
        t.add_column("coordinate")
        t.add_column("angle (rad)", justify="right")
        t.add_column("rate (rad/s)", justify="right")
        for name, a, v in zip(COORDS, state.q, state.dq, strict=True):
            t.add_row(name, f"{a:+.6f}", f"{v:+.6f}")
        tables.append(t)

    if rec.eigenvalues:
        t = Table(title="eigenvalues of dP/dz (7 reduced coordinates), by modulus", title_justify="left")
        t.add_column("#", justify="right")
        t.add_column("eigenvalue", justify="right")
        t.add_column("modulus", justify="right")
        for i, ev in enumerate(rec.eigenvalues):
            t.add_row(str(i + 1), f"{ev.real:+.6g} {ev.imag:+.3g}j", f"{abs(ev):.6g}")
        tables.append(t)

    if rec.steps:
        t = Table(title="steps of one period", title_justify="left")
        t.add_column("domain")
        t.add_column("standing on")
        t.add_column("duration (s)", justify="right")
        t.add_column("length (m)", justify="right")
        for s in rec.steps:
            t.add_row(s.domain, s.stance_leg, f"{s.duration:.4f}", f"{s.length:.4f}")
        tables.append(t)

    if rec.contact:
        tables.append(contact_table(run))
    m = rec.metrics
    if m:
        t = Table(
            title="gait and device metrics (one period; docs/metrics.md)", title_justify="left", show_header=False
        )
        t.add_column("metric")
        t.add_column("value", justify="right")
        t.add_row("walking speed", f"{m.speed_m_per_s:.3f} m/s")
        t.add_row("period", f"{m.period_s:.4f} s")
        sym = m.symmetry
        side_a, side_b = sym.sides
        if side_a != "left":
            t.add_row(
                f"step duration on the {side_a} / {side_b} leg",
                f"{sym.step_duration_s[0]:.3f} / {sym.step_duration_s[1]:.3f} s ({sym.step_duration_pct:+.1f} %)",
            )
            t.add_row(
                f"step length on the {side_a} / {side_b} leg",
                f"{sym.step_length_m[0]:.3f} / {sym.step_length_m[1]:.3f} m ({sym.step_length_pct:+.1f} %)",
            )
            t.add_row(
                f"peak swing knee flexion, {side_a} / {side_b}",
                f"{sym.peak_swing_knee_flexion_rad[0]:.3f} / {sym.peak_swing_knee_flexion_rad[1]:.3f}"
                f" rad ({sym.swing_knee_flexion_pct:+.1f} %)",
            )
        e = m.effort
        if side_a != "left":
            t.add_row(
                "absolute joint work, human / prosthesis",
                f"{e.human_absolute_work_J:.1f} / {e.prosthesis_absolute_work_J:.1f} J",
            )
        else:
            t.add_row("absolute joint work", f"{e.total_absolute_work_J:.1f} J")
        t.add_row("mechanical cost of transport", f"{e.total_cost_of_transport:.3f}")
        for k, label in ((m.prosthetic_knee, "prosthetic knee"), (m.prosthetic_ankle, "prosthetic ankle")):
            if k is not None:
                t.add_row(f"{label}: peak / rms torque", f"{k.peak_torque_Nm:.1f} / {k.rms_torque_Nm:.1f} N m")
                t.add_row(f"{label}: peak speed", f"{k.peak_speed_rad_per_s:.2f} rad/s")
                t.add_row(
                    f"{label}: peak power + / -", f"{k.peak_positive_power_W:.0f} / {k.peak_negative_power_W:.0f} W"
                )
                t.add_row(f"{label}: work + / - per stride", f"{k.positive_work_J:.2f} / {k.negative_work_J:.2f} J")
                t.add_row(
                    f"{label}: energy per stride (no regen / ideal regen)",
                    f"{k.energy_without_regeneration_J:.2f} / {k.energy_with_ideal_regeneration_J:.2f} J",
                )
        tables.append(t)
    if m and m.robustness is not None:
        tables.append(_robustness_table(m.robustness))
    return tables


def _margin(margin: Margin, unit: str) -> str:
    """``0.734 rad/s (+-0.039)``; ``>= 5`` when the whole bisection range was survived."""
    unit = f" {unit}" if unit else ""
    if margin.at_least:
        return f">= {margin.value:g}{unit}"
    return f"{margin.value:.3g}{unit} (+-{margin.resolution:.2g})"


def _robustness_table(r: Robustness) -> Table:
    """The ``--robustness`` margins (docs/metrics.md): the largest perturbations the walker survives."""
    t = Table(
        title=f"robustness margins (survived: back within {r.return_tol:g} of the orbit in {r.steps} maps)",
        title_justify="left",
        show_header=False,
    )
    t.add_column("perturbation")
    t.add_column("margin", justify="right")
    eigen = f"{_margin(r.eigenvector_plus, '')} / {_margin(r.eigenvector_minus, '')}"
    t.add_row("least stable eigenvector (max-norm on z), + / -", eigen)
    for j in range(4):
        margins = (getattr(r, f"dq{j}_{s}_rad_per_s") for s in ("plus", "minus"))
        t.add_row(f"dq{j}, + / -", " / ".join(_margin(mg, "rad/s") for mg in margins))
    t.add_row("a step down", _margin(r.step_down_m, "m"))
    t.add_row("smallest velocity margin", f"{r.smallest_velocity_margin_rad_per_s:.3g} rad/s")
    return t


CHECK_WORDS = {
    "ground_pull": "the ground never pulls",
    "slips": "no slipping (friction)",
    "foot_through_ground": "the swing foot stays above ground",
    "cop_outside_foot": "centre of pressure under the foot",
    "torque_limit": "joint torques within their limits",
}
PUBLISHED_PEAKS = {"ankle": 1.5, "knee": 1.0, "hip": 1.0}
"""Typical peak joint moments of level walking (N m/kg; Winter 2009: ankle about 1.5, knee and hip 0.5-1)."""


def judged_words(judged: tuple[str, ...]) -> str:
    """Which limits were judged and which only reported, in words."""
    reported = [c for c in CHECK_WORDS if c not in judged]
    text = "judged: " + ", ".join(CHECK_WORDS[c] for c in judged)
    return text + ("; reported only: " + ", ".join(CHECK_WORDS[c] for c in reported) if reported else "")


def _opt(value: float | None, fmt: str) -> str:
    return "-" if value is None else format(value, fmt)


def contact_table(run: RunResult) -> Table:
    """Each step's contact (docs/limits.md), the broken limits, and what a point foot asks of an ankle."""
    rec = run.record
    weight = rec.body_weight_N or float("nan")
    t = Table(title="contact with the ground, per step (outside the post-impact window)", title_justify="left")
    for name, right in (
        ("domain", False),
        ("min Fz (N, x weight)", True),
        ("Fz <= 0", True),
        ("max |Fx|/Fz", True),
        ("CoP (cm)", True),
        ("swing dip (mm)", True),
        ("strike |Ix|/Iz", True),
    ):
        t.add_column(name, justify="right" if right else "left")
    for c in rec.contact:
        fz = c.min_fz_outside_N
        cop = c.cop_range_outside_m
        t.add_row(
            c.domain,
            "-" if fz is None else f"{fz:.0f} ({fz / weight:+.2f})",
            "-" if c.pull_fraction_outside is None else f"{100 * c.pull_fraction_outside:.0f} %",
            _opt(c.max_friction_outside, ".3f"),
            "-" if cop is None else f"{100 * cop[0]:+.0f} .. {100 * cop[1]:+.0f}",
            f"{1000 * c.max_swing_penetration_outside_m:.1f}",
            "-" if c.strike is None else _opt(c.strike.friction_ratio, ".3f"),
        )
    lines = []
    for v in rec.violations:
        joint = f" ({v.joint})" if v.joint else ""
        where = f"in {v.domain} at t = {v.time:.3f} s"
        lines.append(f"broken: {v.code}{joint} {where}: {v.value:.4g} {v.units} (limit {v.limit:g})")
    note = point_foot_note(run)
    if note:
        lines.append(note)
    if lines:
        t.caption = escape("\n".join(lines))
        t.caption_justify = "left"
    return t


def point_foot_note(run: RunResult) -> str:
    """What the point-foot ankles ask for, per kilogram, against people's walking and a real foot's length,
    when the centre of pressure is not judged."""
    rec, resolved = run.record, run.resolved
    if "cop_outside_foot" in rec.judged or not rec.contact:
        return ""
    mass = (rec.body_weight_N or 0.0) / GRAVITY
    ranges = [c.cop_range_outside_m for c in rec.contact if c.cop_range_outside_m is not None]
    foot = resolved.subject.effective_foot
    parts = []
    if ranges and foot is not None:
        low, high = min(r[0] for r in ranges), max(r[1] for r in ranges)
        if low < -foot.heel or high > foot.toe:
            parts.append(
                f"the centre of pressure the ankle torque implies runs {100 * low:+.0f} to {100 * high:+.0f} cm from "
                f"the ankle, where a foot reaches {-100 * foot.heel:+.0f} to {100 * foot.toe:+.0f} cm"
            )
    if rec.metrics is not None and mass > 0:
        per_kg = rec.metrics.peak_torque_Nm.ankle / mass
        if per_kg > PUBLISHED_PEAKS["ankle"]:
            parts.append(
                f"the ankle peaks at {per_kg:.1f} N m/kg (people walking: about {PUBLISHED_PEAKS['ankle']:g} N m/kg)"
            )
    if not parts:
        return ""
    return "not judged (limits.cop: off): a point foot under an actuated ankle: " + "; ".join(parts)
