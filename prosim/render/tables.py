"""Terminal tables of a run (rich); SI inside, printed with units."""

from __future__ import annotations

from rich.table import Table

from prosim.analysis.run import RunResult

COORDS = ("q0 stance foot", "q1 stance knee", "q2 hip", "q3 swing knee")
VERDICT_STYLE = {"stable": "bold green", "unstable": "bold yellow", "no_orbit": "bold red", "falls": "bold red"}


def result_tables(run: RunResult, doc: dict) -> list[Table]:
    """The fixed point, the eigenvalues and the verdict with the steps, as rich tables."""
    tables = []
    design = run.resolved.design
    head = Table(title=f"prosim: {run.resolved.subject.id} {design.model}  ({run.engine} engine)",
                 show_header=False, title_justify="left")
    head.add_column("what", style="bold")
    head.add_column("value")
    style = VERDICT_STYLE.get(doc["verdict"], "bold")
    head.add_row("verdict", f"[{style}]{doc['verdict']}[/]" + (f" ({doc['reason']})" if doc["reason"] else ""))
    head.add_row("why", doc["explanation"])
    if doc["spectral_radius"] is not None:
        head.add_row("spectral radius", f"{doc['spectral_radius']:.6f}")
    nw = doc["newton"]
    head.add_row("search", f"{nw['forward_maps']} forward maps, {nw['iterations']} Newton iterations, "
                 f"residual {nw['residual']:.2e}; initial guess: {doc['initial_guess']}")
    if doc["fall"] is not None:
        f = doc["fall"]
        head.add_row("fall", f"in {f['domain']} at t = {f['time']:.4f} s")
    tables.append(head)

    state = doc["fixed_point"] or (doc["fall"] or {}).get("state")
    if state is not None:
        label = "fixed point (post-impact, start of " + run.system.domains[0].name + ")" \
            if doc["fixed_point"] else "state at the fall"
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
        t = Table(title="gait and device metrics (one period)", title_justify="left", show_header=False)
        t.add_column("metric")
        t.add_column("value", justify="right")
        t.add_row("walking speed", f"{m['speed']:.3f} m/s")
        t.add_row("period", f"{m['period']:.4f} s")
        if "step_time_asymmetry" in m:
            t.add_row("step-time asymmetry (HU - PR)", f"{100 * m['step_time_asymmetry']:+.1f} %")
            t.add_row("step-length asymmetry (HU - PR)", f"{100 * m['step_length_asymmetry']:+.1f} %")
        t.add_row("mechanical cost of transport", f"{m['mechanical_cost_of_transport']:.3f}")
        if "prosthetic_knee" in m:
            k = m["prosthetic_knee"]
            t.add_row("prosthetic knee: peak torque", f"{k['peak_torque']:.1f} N m")
            t.add_row("prosthetic knee: work (+ / -)", f"{k['positive_work']:.2f} / {k['negative_work']:.2f} J")
            t.add_row("prosthetic knee: peak power", f"{k['peak_power']:.0f} W")
        tables.append(t)
    return tables
