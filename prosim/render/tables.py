"""Terminal tables of a run (rich); SI inside, printed with units."""

from __future__ import annotations

import dataclasses

from rich.markup import escape
from rich.table import Table

from prosim.analysis.explain import percent_text
from prosim.analysis.people import BEYOND, SETTLED_EPS, joint_words, load_label, settle_time
from prosim.analysis.record import GaitMetrics, JointMetrics, Margin, Robustness
from prosim.analysis.run import RunResult
from prosim.config.design import JOINT_NAMES

COORDS = ("q0 stance ankle", "q1 stance knee", "q2 hip", "q3 swing knee")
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
        title = "eigenvalues of dP/dz (Arnoldi's Ritz values; the rest are at the noise), by modulus"
        t = Table(title=title, title_justify="left")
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
    if rec.people:
        tables.append(people_table(run))
    m = rec.metrics
    if m:
        tables.append(metrics_table(m))
        tables.append(joints_table(m))
    if m and m.robustness is not None:
        tables.append(_robustness_table(m.robustness))
    return tables


JOINT_WORDS = {
    "healthy": {"ankle": "ankle (stance)", "knee": "knees (stance, swing)", "hip": "hip"},
    "prosthetic": {joint: joint_words(joint, True) for joint in JOINT_NAMES},
}
"""The physical joints (prosim.analysis.joints) in words, for a healthy and a prosthetic walker."""


def _kg(value: float, per_kg: float, fmt: str = ".1f", fmt_kg: str = ".2f") -> str:
    """``value (value per kg)``."""
    return f"{value:{fmt}} ({per_kg:{fmt_kg}})"


def metrics_table(m: GaitMetrics) -> Table:
    """Speed, symmetry (clinical: a leg's step ends at its heel strike), work and cost of transport."""
    t = Table(title="gait and device metrics (one period; docs/metrics.md)", title_justify="left", show_header=False)
    t.add_column("metric")
    t.add_column("value", justify="right")
    t.add_row("walking speed", f"{m.speed_m_per_s:.3f} m/s")
    t.add_row("period", f"{m.period_s:.4f} s")
    t.add_row("walker's mass (the per-kg numbers' divisor)", f"{m.body_mass_kg:.1f} kg")
    sym = m.symmetry
    leg_a, leg_b = sym.legs
    if leg_a != "left":
        steps = f"{sym.heel_strike_step_domain[0]} / {sym.heel_strike_step_domain[1]}"
        t.add_row(
            f"{leg_a} / {leg_b} step (ends at its heel strike: {steps}): duration",
            f"{sym.heel_strike_step_duration_s[0]:.3f} / {sym.heel_strike_step_duration_s[1]:.3f} s"
            f" ({sym.heel_strike_step_duration_pct:+.1f} %)",
        )
        t.add_row(
            f"{leg_a} / {leg_b} step: length",
            f"{sym.heel_strike_step_length_m[0]:.3f} / {sym.heel_strike_step_length_m[1]:.3f} m"
            f" ({sym.heel_strike_step_length_pct:+.1f} %)",
        )
        t.add_row(
            f"peak swing knee flexion, {leg_a} / {leg_b}",
            f"{sym.peak_swing_knee_flexion_rad[0]:.3f} / {sym.peak_swing_knee_flexion_rad[1]:.3f}"
            f" rad ({sym.swing_knee_flexion_pct:+.1f} %)",
        )
    e = m.effort
    t.add_row(
        "joint work + / - / net, J (J/kg)",
        f"{_kg(e.total_positive_work_J, e.total_positive_work_J_per_kg)} / "
        f"{_kg(e.total_negative_work_J, e.total_negative_work_J_per_kg)} / "
        f"{_kg(e.net_joint_work_J, e.net_joint_work_J_per_kg)}",
    )
    if leg_a != "left":
        t.add_row(
            "positive joint work, human / prosthesis, J (J/kg)",
            f"{_kg(e.human_positive_work_J, e.human_positive_work_J_per_kg)} / "
            f"{_kg(e.prosthesis_positive_work_J, e.prosthesis_positive_work_J_per_kg)}",
        )
        t.add_row(
            "cost of transport (positive work), whole / human / prosthesis",
            f"{e.cost_of_transport:.3f} / {e.human_cost_of_transport:.3f} / {e.prosthesis_cost_of_transport:.3f}",
        )
    else:
        t.add_row("cost of transport (positive work)", f"{e.cost_of_transport:.3f}")
    t.add_row("cost of transport from absolute work", f"{e.absolute_work_cost_of_transport:.3f}")
    return t


JOINT_ROWS = (
    ("peak |torque|", "peak_torque_Nm", "N m", ".1f"),
    ("peak |torque| outside the window", "peak_torque_outside_Nm", "N m", ".1f"),
    ("rms torque", "rms_torque_Nm", "N m", ".1f"),
    ("peak speed", "peak_speed_rad_per_s", "rad/s", ".2f"),
    ("peak power +", "peak_positive_power_W", "W", ".0f"),
    ("peak power -", "peak_negative_power_W", "W", ".0f"),
    ("peak power + outside the window", "peak_positive_power_outside_W", "W", ".0f"),
    ("peak power - outside the window", "peak_negative_power_outside_W", "W", ".0f"),
    ("positive work", "positive_work_J", "J", ".1f"),
    ("negative (absorbed) work", "negative_work_J", "J", ".1f"),
    ("net work (ideal regeneration)", "net_work_J", "J", ".1f"),
)
"""The joints table's rows: (words, JointMetrics field, units, format); a field with a ``_per_kg`` twin gets a
``per kg`` row under it."""


def joints_table(m: GaitMetrics) -> Table:
    """Per physical joint (a column each): torque peaks (overall and outside the post-impact window), rms, speed,
    power, work; under each torque, power and work its value per kilogram of the walker's mass."""
    words = JOINT_WORDS["prosthetic" if m.symmetry.legs[0] == "human" else "healthy"]
    present = {name: getattr(m.joints, name) for name in words if getattr(m.joints, name) is not None}
    t = Table(
        title=f"joints over one period (per kg: of the walker's {m.body_mass_kg:.1f} kg; the window: "
        f"{1000 * m.window_s:g} ms after each impact)",
        title_justify="left",
    )
    t.add_column("")
    for name in present:
        t.add_column(words[name], justify="right")
    names = {f.name for f in dataclasses.fields(JointMetrics)}
    for label, key, units, fmt in JOINT_ROWS:
        t.add_row(f"{label} ({units})", *(format(getattr(j, key), fmt) for j in present.values()))
        if f"{key}_per_kg" in names:
            per_kg = (format(getattr(j, f"{key}_per_kg"), ".2f") for j in present.values())
            t.add_row(f"  per kg ({units}/kg)", *per_kg, style="dim")
    return t


def _margin(margin: Margin, unit: str) -> str:
    """``0.734 rad/s (+-0.039)``; ``>= 5`` when the whole bisection range was survived."""
    unit = f" {unit}" if unit else ""
    if margin.at_least:
        return f">= {margin.value:g}{unit}"
    return f"{margin.value:.3g}{unit} (+-{margin.resolution:.2g})"


def _robustness_table(r: Robustness) -> Table:
    """The ``--robustness`` margins (docs/metrics.md): the largest perturbations the walker survives."""
    within = (
        ", every step within the judged limits"
        if r.limits_judged
        else "; the orbit itself breaks a judged limit, so the margins are of its dynamics alone"
    )
    t = Table(
        title=f"robustness margins (survived: back within {r.return_tol:g} of the orbit in {r.steps} maps{within})",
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
    push = f"{_margin(r.hip_push_plus_m_per_s, 'm/s')} / {_margin(r.hip_push_minus_m_per_s, 'm/s')}"
    t.add_row(f"a push at the hip (its speed {r.hip_speed_m_per_s:.2f} m/s), + / -", push)
    return t


CHECK_WORDS = {
    "ground_pull": "the ground never pulls",
    "slips": "no slipping (friction)",
    "foot_through_ground": "the swing foot dips at most limits.swing_penetration below ground",
    "ankle_through_ground": "a roll-over foot's ankle stays above ground",
    "cop_outside_foot": "centre of pressure under the foot",
    "torque_limit": "joint torques within their limits",
}


def judged_words(judged: tuple[str, ...]) -> str:
    """Which limits were judged and which only reported, in words."""
    reported = [  # an ankle above a roll-over arc is judged wherever there is one: never only reported
        REPORTED_WORDS.get(c, CHECK_WORDS[c]) for c in CHECK_WORDS if c not in judged and c != "ankle_through_ground"
    ]
    text = "judged: " + ", ".join(CHECK_WORDS[c] for c in judged)
    return text + ("; reported only: " + ", ".join(reported) if reported else "")


REPORTED_WORDS = {
    "cop_outside_foot": "the centre of pressure against the foot",
    "torque_limit": "joint torques (no limits set; beside people's in the table against people walking)",
}
"""What a check not judged is reported as (the words of ``CHECK_WORDS`` say what judging it asks)."""


def _opt(value: float | None, fmt: str) -> str:
    return "-" if value is None else format(value, fmt)


def _cm(metres: float) -> str:
    """A centre-of-pressure position in whole cm with its sign; exactly at the ankle (rounding to 0), "0"."""
    text = f"{100 * metres:+.0f}"
    return "0" if text in ("+0", "-0") else text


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
            "-" if c.pull_fraction_outside is None else percent_text(c.pull_fraction_outside),
            _opt(c.max_friction_outside, ".3f"),
            "-" if cop is None else f"{_cm(cop[0])} .. {_cm(cop[1])}",
            f"{1000 * c.max_swing_penetration_outside_m:.1f}",
            "-" if c.strike is None else _opt(c.strike.friction_ratio, ".3f"),
        )
    lines = []
    for v in rec.violations:
        joint = f" ({v.joint})" if v.joint else ""
        where = f"in {v.domain} at t = {v.time:.3f} s"
        value = f"{v.value:.4g} {v.units}" if v.units else f"{v.value:.4g}"
        lines.append(f"broken: {v.code}{joint} {where}: {value} (limit {v.limit:g})")
    inside = window_note(run)
    if inside:
        lines.append(inside)
    note = point_foot_note(run)
    if note:
        lines.append(note)
    if lines:
        t.caption = escape("\n".join(lines))
        t.caption_justify = "left"
    return t


def window_note(run: RunResult) -> str:
    """What the first ``post_impact_window`` of each step asks, reported and not judged, when it asks more of the
    ground than the judged part: the friction needed and the least vertical force there, step by step (a verdict
    judged from the window's end may hang on its length: docs/limits.md)."""
    rec = run.record
    weight = rec.body_weight_N or float("nan")
    parts = []
    for c in rec.contact:
        words = []
        if c.max_friction is not None and (c.max_friction_outside is None or c.max_friction > c.max_friction_outside):
            mu = c.max_friction
            words.append(f"friction {mu:.2f}" if mu <= 10 else "friction > 10")
        if c.min_fz_outside_N is not None and c.min_fz_N < c.min_fz_outside_N:
            words.append(f"least Fz {c.min_fz_N / weight:+.2f} weights")
        if words:
            parts.append(f"{c.domain} {', '.join(words)}")
    if not parts:
        return ""
    window = 1000 * rec.contact[0].window_s
    return f"in the first {window:g} ms after each impact (reported, not judged): " + "; ".join(parts)


def point_foot_note(run: RunResult) -> str:
    """Where the point-foot ankles put the centre of pressure, step by step, against a real foot's length, when
    the centre of pressure is not judged (the ankles' torques beside people's: ``people_table``)."""
    rec, resolved = run.record, run.resolved
    if "cop_outside_foot" in rec.judged or not rec.contact:
        return ""
    rolling = {s.domain for s in rec.steps if s.stance_leg == "prosthesis"} if rec.foot is not None else set()
    words = {"ankle": "", "prosthetic_ankle": ""} if not rec.prosthetic else JOINT_WORDS["prosthetic"]
    ranges = []
    for c, step in zip(rec.contact, rec.steps, strict=True):
        if c.cop_range_outside_m is None or c.domain in rolling:  # a roll-over foot's CoP is its contact point
            continue
        ankle = "prosthetic_ankle" if step.stance_leg == "prosthesis" else "ankle"
        low, high = c.cop_range_outside_m
        which = f" ({words[ankle]})" if words[ankle] else ""
        ranges.append((low, high, f"{_cm(low)} to {_cm(high)} cm in {c.domain}{which}"))
    if not ranges:
        return ""
    foot = resolved.subject.effective_foot
    head = "not judged (limits.cop: off): a point foot under an actuated ankle: "
    if foot is None:
        return head + (
            "the centre of pressure the ankle torque implies runs "
            + ", ".join(text for *_, text in ranges)
            + " from the ankle (the subject has no height, so no foot length to compare with)"
        )
    outside = [text for low, high, text in ranges if low < -foot.heel or high > foot.toe]
    if not outside:
        return ""
    return head + (
        "the centre of pressure the ankle torque implies runs "
        + ", ".join(outside)
        + f" from the ankle, where a foot reaches {_cm(-foot.heel)} to {_cm(foot.toe)} cm"
    )


def people_table(run: RunResult) -> Table:
    """The period's loads beside what people do in level walking (prosim.analysis.people), the ones at least
    ``BEYOND`` times people's in bold red."""
    rec = run.record
    window = rec.metrics.window_s if rec.metrics else 0.0
    settle_ms = 1000 * settle_time(run.system.domains[0], window)
    t = Table(title="against people walking on level ground (docs/limits.md, Against people)", title_justify="left")
    t.add_column("load (units)", ratio=1)
    for name in ("model", f"from {settle_ms:.0f} ms", "people", "x people", "where"):
        t.add_column(name, justify="right", no_wrap=True)
    for load in rec.people:
        units = f" ({load.units.replace('x body weight', 'x weight')})" if load.units else ""
        ratio = f"{load.ratio:.1f}"
        t.add_row(
            f"{load_label(load.joint, load.words, rec.prosthetic)}{units}",
            f"{load.model:.3g}",
            "-" if load.settled is None else f"{load.settled:.3g}",
            f"{load.people:g}",
            f"[bold red]{ratio}[/]" if load.beyond else ratio,
            "" if load.domain is None else f"{load.domain} {load.step_pct:.0f} %",
        )
    t.caption = escape(
        f"model: the largest value outside the {1000 * window:g} ms post-impact window (the cost of transport "
        f"and the step asymmetry: over the period); from {settle_ms:.0f} ms: the largest from {SETTLED_EPS:g} "
        "controller time constants after each impact on, where the outputs' error has decayed to a few "
        "percent (a few percent of a large transient can still be above people's: docs/limits.md); people: "
        "the upper end of able-bodied values (per kg of body mass, per body weight); in bold at "
        f"{BEYOND:g}x or more; where: the model's step and how far into it"
    )
    t.caption_justify = "left"
    return t
