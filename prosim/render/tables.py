"""Terminal tables of a run (rich); SI inside, printed with units."""

from __future__ import annotations

from rich.markup import escape
from rich.table import Table

from prosim.analysis.run import RunResult

COORDS = ("q0 stance foot", "q1 stance knee", "q2 hip", "q3 swing knee")
VERDICT_STYLE = {"stable": "bold green", "unstable": "bold yellow", "no_orbit": "bold red", "falls": "bold red"}


def result_tables(run: RunResult, doc: dict) -> list[Table]:
    """The fixed point, the eigenvalues and the verdict with the steps, as rich tables."""
    tables = []
    design = run.resolved.design
    head = Table(
        title=f"prosim: {run.resolved.subject.id} {design.model}  ({run.engine} engine)",
        show_header=False,
        title_justify="left",
    )
    head.add_column("what", style="bold")
    head.add_column("value")
    style = VERDICT_STYLE.get(doc["verdict"], "bold")
    head.add_row("verdict", f"[{style}]{doc['verdict']}[/]" + (f" ({doc['reason']})" if doc["reason"] else ""))
    head.add_row("why", escape(doc["explanation"]))  # may quote a file name: not markup
    if doc["spectral_radius"] is not None:
        head.add_row("spectral radius", f"{doc['spectral_radius']:.6f}")
    nw = doc["newton"]
    head.add_row(
        "search",
        f"{nw['forward_maps']} forward maps, {nw['iterations']} Newton iterations, "
        f"residual {nw['residual']:.2e}; initial guess: {doc['initial_guess']}",
    )
    if doc["fall"] is not None:
        f = doc["fall"]
        head.add_row("fall", f"in {f['domain']} at t = {f['time']:.4f} s")
    tables.append(head)

    state = doc["fixed_point"] or (doc["fall"] or {}).get("state")
    if state is not None:
        label = (
            "fixed point (post-impact, start of " + run.system.domains[0].name + ")"
            if doc["fixed_point"]
            else "state at the fall"
        )
        t = Table(title=label, title_justify="left")
        t.add_column("coordinate")
        t.add_column("angle (rad)", justify="right")
        t.add_column("rate (rad/s)", justify="right")
        for name, a, v in zip(COORDS, state["q"], state["dq"], strict=True):
            t.add_row(name, f"{a:+.6f}", f"{v:+.6f}")
        tables.append(t)

    if doc["eigenvalues"]:
        t = Table(title="eigenvalues of dP/dz (7 reduced coordinates), by modulus", title_justify="left")
        t.add_column("#", justify="right")
        t.add_column("eigenvalue", justify="right")
        t.add_column("modulus", justify="right")
        for i, (re, im) in enumerate(doc["eigenvalues"]):
            t.add_row(str(i + 1), f"{re:+.6g} {im:+.3g}j", f"{abs(complex(re, im)):.6g}")
        tables.append(t)

    if doc["steps"]:
        t = Table(title="steps of one period", title_justify="left")
        t.add_column("domain")
        t.add_column("standing on")
        t.add_column("duration (s)", justify="right")
        t.add_column("length (m)", justify="right")
        for s in doc["steps"]:
            t.add_row(s["domain"], s["stance_leg"], f"{s['duration']:.4f}", f"{s['length']:.4f}")
        tables.append(t)

    m = doc.get("metrics")
    if m:
        t = Table(
            title="gait and device metrics (one period; docs/metrics.md)", title_justify="left", show_header=False
        )
        t.add_column("metric")
        t.add_column("value", justify="right")
        t.add_row("walking speed", f"{m['speed_m_per_s']:.3f} m/s")
        t.add_row("period", f"{m['period_s']:.4f} s")
        sym = m["symmetry"]
        a, b = sym["sides"]
        if a != "left":
            t.add_row(
                f"step duration on the {a} / {b} leg",
                f"{sym['step_duration_s'][0]:.3f} / {sym['step_duration_s'][1]:.3f} s "
                f"({sym['step_duration_pct']:+.1f} %)",
            )
            t.add_row(
                f"step length on the {a} / {b} leg",
                f"{sym['step_length_m'][0]:.3f} / {sym['step_length_m'][1]:.3f} m ({sym['step_length_pct']:+.1f} %)",
            )
            t.add_row(
                f"peak swing knee flexion, {a} / {b}",
                f"{sym['peak_swing_knee_flexion_rad'][0]:.3f} / {sym['peak_swing_knee_flexion_rad'][1]:.3f}"
                f" rad ({sym['swing_knee_flexion_pct']:+.1f} %)",
            )
        e = m["effort"]
        if a != "left":
            t.add_row(
                "absolute joint work, human / prosthesis",
                f"{e['human_absolute_work_J']:.1f} / {e['prosthesis_absolute_work_J']:.1f} J",
            )
        else:
            t.add_row("absolute joint work", f"{e['total_absolute_work_J']:.1f} J")
        t.add_row("mechanical cost of transport", f"{e['total_cost_of_transport']:.3f}")
        for key, label in (("prosthetic_knee", "prosthetic knee"), ("prosthetic_ankle", "prosthetic ankle")):
            if key in m:
                k = m[key]
                t.add_row(f"{label}: peak / rms torque", f"{k['peak_torque_Nm']:.1f} / {k['rms_torque_Nm']:.1f} N m")
                t.add_row(f"{label}: peak speed", f"{k['peak_speed_rad_per_s']:.2f} rad/s")
                t.add_row(
                    f"{label}: peak power + / -",
                    f"{k['peak_positive_power_W']:.0f} / {k['peak_negative_power_W']:.0f} W",
                )
                t.add_row(
                    f"{label}: work + / - per stride", f"{k['positive_work_J']:.2f} / {k['negative_work_J']:.2f} J"
                )
                t.add_row(
                    f"{label}: energy per stride (no regen / ideal regen)",
                    f"{k['energy_without_regeneration_J']:.2f} / {k['energy_with_ideal_regeneration_J']:.2f} J",
                )
        tables.append(t)
    if m and m.get("robustness"):
        tables.append(_robustness_table(m["robustness"]))
    return tables


def _margin(margin: dict, unit: str) -> str:
    """``0.734 rad/s (+-0.039)``; ``>= 5`` when the whole bisection range was survived."""
    unit = f" {unit}" if unit else ""
    if margin["at_least"]:
        return f">= {margin['value']:g}{unit}"
    return f"{margin['value']:.3g}{unit} (+-{margin['resolution']:.2g})"


def _robustness_table(r: dict) -> Table:
    """The ``--robustness`` margins (docs/metrics.md): the largest perturbations the walker survives."""
    t = Table(
        title=f"robustness margins (survived: back within {r['return_tol']:g} of the orbit in {r['steps']} maps)",
        title_justify="left",
        show_header=False,
    )
    t.add_column("perturbation")
    t.add_column("margin", justify="right")
    eigen = " / ".join(_margin(r[f"eigenvector_{s}"], "") for s in ("plus", "minus"))
    t.add_row("least stable eigenvector (max-norm on z), + / -", eigen)
    for j in range(4):
        t.add_row(f"dq{j}, + / -", " / ".join(_margin(r[f"dq{j}_{s}_rad_per_s"], "rad/s") for s in ("plus", "minus")))
    t.add_row("a step down", _margin(r["step_down_m"], "m"))
    t.add_row("smallest velocity margin", f"{r['smallest_velocity_margin_rad_per_s']:.3g} rad/s")
    return t
