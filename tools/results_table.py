"""One source for every shipped design's result a user reads: run them, store the numbers, write the tables.

    python tools/results_table.py            # run every shipped design, write the JSON and the blocks
    python tools/results_table.py --check    # exit 1 if a block in README.md or docs/ differs from the JSON

Runs every design under ``designs/`` (not the sweep specs) with the compiled engine and writes
``tests/data/shipped_results.json`` (the numbers, each rounded once as printed: ``FORMATS``), then rewrites each
block between ``<!-- results:NAME -->`` and ``<!-- /results:NAME -->`` in README.md and docs/*.md from that JSON.
A fast test checks that the blocks match the JSON; a slow one runs the designs again and compares them with the
JSON.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "shipped_results.json"
DOCUMENTS = (ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")))
BLOCK = re.compile(r"(<!-- results:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /results:(?P=name) -->)", re.DOTALL)


def shipped_designs() -> list[Path]:
    return sorted(p for p in (ROOT / "designs").rglob("*.yaml") if "sweeps" not in p.parts)


FORMATS = {
    "spectral_radius": ".4g",
    "min_fz_body_weights": "+.2f",
    "max_friction_outside": ".2f",
    "max_swing_penetration_mm": ".1f",
    "speed_m_per_s": ".2f",
    "cost_of_transport": ".3f",
    "absolute_work_cost_of_transport": ".3f",
    "peak_torque": ".1f",
    "people_ratio": ".1f",
}
"""How the tables print each number: the JSON stores each rounded once, from the run's own value, to exactly
these digits, so a table shows what the command prints (rounding a rounded value again can move the last digit:
2.8498 N m/kg is 2.8, but 2.85 printed to one decimal is 2.9)."""


def rounded(value: float | None, key: str) -> float | None:
    """``value`` rounded as the tables print ``key`` (``FORMATS``)."""
    return None if value is None else float(format(value, FORMATS[key]))


PEAK_JOINTS = ("ankle", "knee", "hip", "prosthetic_knee", "prosthetic_ankle")
"""The physical joints (prosim.analysis.joints) in the table's order: the human (sound) ankle and knee, the hip,
the prosthesis' knee and (when powered) ankle."""


def design_row(path: Path) -> dict:
    """The numbers of one shipped design, rounded to the digits the tables print."""
    from prosim.analysis.run import simulate_design
    from prosim.config import resolve_design

    run = simulate_design(resolve_design(path))
    rec = run.record
    row: dict = {
        "design": str(path.relative_to(ROOT)),
        "model": run.system.kind,
        "verdict": rec.verdict,
        "reason": rec.reason,
        "spectral_radius": rounded(rec.spectral_radius, "spectral_radius"),
        "judged": list(rec.judged),
        "violations": list(dict.fromkeys(v.code for v in rec.violations)),
    }
    if rec.contact and rec.body_weight_N:
        fz = [c.min_fz_outside_N for c in rec.contact if c.min_fz_outside_N is not None]
        mu = [c.max_friction_outside for c in rec.contact if c.max_friction_outside is not None]
        row["min_fz_body_weights"] = rounded(min(fz) / rec.body_weight_N, "min_fz_body_weights") if fz else None
        row["max_friction_outside"] = rounded(max(mu), "max_friction_outside") if mu else None
        dip = 1000 * max(c.max_swing_penetration_outside_m for c in rec.contact)
        row["max_swing_penetration_mm"] = rounded(dip, "max_swing_penetration_mm")
    m = rec.metrics
    if m is not None:
        joints = {j: getattr(m.joints, j) for j in PEAK_JOINTS if getattr(m.joints, j) is not None}
        row["speed_m_per_s"] = rounded(m.speed_m_per_s, "speed_m_per_s")
        row["cost_of_transport"] = rounded(m.effort.cost_of_transport, "cost_of_transport")
        row["absolute_work_cost_of_transport"] = rounded(
            m.effort.absolute_work_cost_of_transport, "absolute_work_cost_of_transport"
        )
        row["peak_torque_Nm_per_kg"] = {j: rounded(a.peak_torque_Nm_per_kg, "peak_torque") for j, a in joints.items()}
        row["peak_torque_outside_Nm_per_kg"] = {
            j: rounded(a.peak_torque_outside_Nm_per_kg, "peak_torque") for j, a in joints.items()
        }
    if rec.people:
        from prosim.analysis.people import load_label

        worst = max(rec.people, key=lambda load: load.ratio)
        row["people_worst"] = {
            "load": load_label(worst.joint, worst.words, rec.prosthetic),
            "ratio": rounded(worst.ratio, "people_ratio"),
            "settled_ratio": None if worst.settled is None else rounded(worst.settled / worst.people, "people_ratio"),
        }
        row["people_beyond"] = sum(load.beyond for load in rec.people)
    return row


TERMINAL_DESIGN = "designs/paper/H1.yaml"
TERMINAL_COLUMNS = "100"


def terminal_text() -> str:
    """What ``prosim simulate designs/paper/H1.yaml --no-figures`` prints on a 100-column terminal: its verdict
    table and its contact table (the README's example)."""
    import os
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "COLUMNS": TERMINAL_COLUMNS, "NO_COLOR": "1", "TERM": "dumb"}
        done = subprocess.run(
            [sys.executable, "-m", "prosim", "simulate", TERMINAL_DESIGN, "--no-figures", "--out", tmp],
            capture_output=True,
            text=True,
            cwd=ROOT,
            env=env,
        )
    lines = [line.rstrip() for line in done.stdout.splitlines()]
    head = lines[: next(i for i, line in enumerate(lines) if line.startswith("└")) + 1]
    start = next(i for i, line in enumerate(lines) if line.startswith("contact with the ground"))
    stop = next(i for i in range(start + 1, len(lines)) if lines[i].startswith("gait and device metrics"))
    return "\n".join([f"$ prosim simulate {TERMINAL_DESIGN} --no-figures", *head, "...", *lines[start:stop], "..."])


def run_all() -> dict:
    rows = []
    for path in shipped_designs():
        rows.append(design_row(path))
        print(f"{rows[-1]['design']}: {rows[-1]['verdict']}", flush=True)
    return {"generated_by": "python tools/results_table.py", "designs": rows, "terminal": terminal_text()}


def _cell(row: dict, key: str) -> str:
    value = row.get(key)
    return "" if value is None else format(value, FORMATS[key])


FRICTION_SHOWN = 10.0
"""Above this the required friction is printed as ``> 10``: |Fx|/Fz grows without bound where Fz falls to 0."""


def _friction(value: float | None) -> str:
    if value is None:
        return ""
    return f"> {FRICTION_SHOWN:g}" if value > FRICTION_SHOWN else format(value, FORMATS["max_friction_outside"])


def _verdict(row: dict) -> str:
    return row["verdict"] + (f" (`{row['reason']}`)" if row["reason"] else "")


JUDGED_WORDS = {
    "ground_pull": "pull",
    "slips": "friction",
    "foot_through_ground": "dip",
    "ankle_through_ground": "ankle",
    "cop_outside_foot": "CoP",
    "torque_limit": "torque",
}
"""The judged limits (docs/limits.md) by a word each, for the table's ``judged`` column."""


def _peaks(peaks: dict | None) -> str:
    if peaks is None:
        return ""
    return " / ".join("-" if peaks.get(j) is None else format(peaks[j], FORMATS["peak_torque"]) for j in PEAK_JOINTS)


def _people(row: dict) -> str:
    """The largest of the loads beside people's (docs/limits.md, Against people): which, how many times people's
    outside the window and from the settled time on, and how many loads are at 2x people's or more."""
    from prosim.analysis.people import BEYOND

    worst = row.get("people_worst")
    if worst is None:
        return ""
    ratio = format(worst["ratio"], FORMATS["people_ratio"])
    settled = (
        ""
        if worst["settled_ratio"] is None
        else f", settled {format(worst['settled_ratio'], FORMATS['people_ratio'])}x"
    )
    return f"{worst['load']}: {ratio}x{settled}; {row['people_beyond']} loads at {BEYOND:g}x or more"


def designs_table(data: dict, under: str = "designs/") -> str:
    """Every shipped design (under ``under``): verdict, judged limits, spectral radius, the contact limits, speed,
    cost of transport, peak torques per kg per physical joint (outside the post-impact window, and overall)."""
    lines = [
        "| design | verdict | judged | spectral radius | min Fz / weight | max friction | swing dip (mm) | speed (m/s) "
        "| CoT | peak torque outside the window (N m/kg) | peak torque overall (N m/kg) "
        "| largest load against people's |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in (r for r in data["designs"] if r["design"].startswith(under)):
        judged = ", ".join(JUDGED_WORDS.get(c, c) for c in r["judged"])
        lines.append(
            f"| `{r['design']}` | {_verdict(r)} | {judged} | {_cell(r, 'spectral_radius')} "
            f"| {_cell(r, 'min_fz_body_weights')} | {_friction(r.get('max_friction_outside'))} "
            f"| {_cell(r, 'max_swing_penetration_mm')} | {_cell(r, 'speed_m_per_s')} "
            f"| {_cell(r, 'cost_of_transport')} | {_peaks(r.get('peak_torque_outside_Nm_per_kg'))} "
            f"| {_peaks(r.get('peak_torque_Nm_per_kg'))} | {_people(r)} |"
        )
    return "\n".join(lines) + "\n"


def terminal_block(data: dict) -> str:
    return "```text\n" + data["terminal"] + "\n```\n"


def walking_table(data: dict) -> str:
    """The designs that walk feasibly (designs/walking/), as ``designs_table``."""
    return designs_table(data, "designs/walking/")


BENCHMARK = ROOT / "benchmarks" / "results.json"
SWEEP_BENCHMARK = ROOT / "benchmarks" / "sweep_results.json"
POINT_FEET_BENCHMARK = ROOT / "benchmarks" / "point_feet_results.json"


def speed_table(data: dict) -> str:
    """The speed benchmark's last run (``benchmarks/results.json``, written by ``python benchmarks/run.py``), with
    the machine it ran on: not a number typed by hand."""
    bench = json.loads(BENCHMARK.read_text())
    m = bench["machine"]
    d = bench["designs"]
    lines = [
        f"`benchmarks/results.json`: `python benchmarks/run.py` on `{m['node']}` ({m['cores']} cores, Python "
        f"{m['python']}), medians of {bench['repeats']} runs:",
        "",
        "| | H1 | P1 |",
        "| --- | --- | --- |",
        f"| compiled engine, ms per step | {d['H1']['compiled_ms_per_step']:.3f} "
        f"| {d['P1']['compiled_ms_per_step']:.3f} |",
        f"| reference path, ms per step | {d['H1']['reference_ms_per_step']:.1f} "
        f"| {d['P1']['reference_ms_per_step']:.1f} |",
        f"| compiled / reference | {d['H1']['ratio']:.0f}x | {d['P1']['ratio']:.0f}x |",
        f"| right-hand-side evaluations per step | {d['H1']['rhs_evaluations_per_step']:.0f} "
        f"| {d['P1']['rhs_evaluations_per_step']:.0f} |",
        f"| us per evaluation | {d['H1']['compiled_us_per_rhs_evaluation']:.3f} "
        f"| {d['P1']['compiled_us_per_rhs_evaluation']:.3f} |",
        f"| ms per design (orbit search, eigenvalues, contact, limits) | {d['H1']['ms_per_design']:.1f} "
        f"| {d['P1']['ms_per_design']:.1f} |",
        f"| ms per design with the metrics | {d['H1']['ms_per_design_with_metrics']:.1f} "
        f"| {d['P1']['ms_per_design_with_metrics']:.1f} |",
        f"| periods per design (ms a design / ms a period) | {d['H1']['periods_per_design']:.1f} "
        f"| {d['P1']['periods_per_design']:.1f} |",
        f"| of which the integrations (their RHS evaluations / a period's) "
        f"| {d['H1']['map_periods_per_design']:.1f} | {d['P1']['map_periods_per_design']:.1f} |",
        f"| of which the rest (contact on the fine grid, Python) "
        f"| {d['H1']['other_periods_per_design']:.1f} | {d['P1']['other_periods_per_design']:.1f} |",
        "",
        f"A warm `prosim simulate designs/paper/H1.yaml --no-figures` took {bench['warm_simulate_s']:.2f} s (whole "
        f"process), `prosim simulate {bench['first_design']}` {bench['warm_simulate_first_design_with_figures_s']:.2f} "
        f"s with its figures and {bench['warm_simulate_first_design_s']:.2f} s without, and the engine's first build "
        f"(a fresh process with an empty cache, both builds, imports included) {bench['first_compile_s']:.1f} s.",
    ]
    return "\n".join(lines) + "\n"


def passive_foot_table(data: dict) -> str:
    """The roll-over foot study's designs (designs/passive_foot/: the sweeps' bases and each subject's best), as
    ``designs_table``."""
    return designs_table(data, "designs/passive_foot/")


def sweep_speed(data: dict) -> str:
    """The sweep benchmark's last run (``benchmarks/sweep_results.json``, ``python benchmarks/sweep.py --out
    benchmarks/sweep_results.json``), with the machine it ran on."""
    run = json.loads(SWEEP_BENCHMARK.read_text())
    m, counts = run["machine"], run["counts"]
    verdicts = ", ".join(f"{n} `{v}`" for v, n in counts.items() if n)
    return (
        f"`benchmarks/sweep_results.json`: `python benchmarks/sweep.py --out benchmarks/sweep_results.json` on "
        f"`{m['node']}` ({m['cpus']} cores, Python {m['python']}), {run['designs']} P1 designs on {run['workers']} "
        f"workers, metrics {'on' if run['metrics'] else 'off'}: {run['wall_s']:.1f} s wall (issue 13's target "
        f"{run['target_s']:.0f} s), {run['compute_mean_ms']:.1f} ms of compute a design on average (median "
        f"{run['compute_median_ms']:.1f} ms); {verdicts}.\n"
    )


def point_feet_speed(data: dict) -> str:
    """What the roll-over feet's code would cost point-foot designs (``benchmarks/point_feet_results.json``,
    ``python benchmarks/point_feet.py --out benchmarks/point_feet_results.json``)."""
    run = json.loads(POINT_FEET_BENCHMARK.read_text())
    lines = [
        f"`benchmarks/point_feet_results.json`: `python benchmarks/point_feet.py` on `{run['machine']}`, "
        f"{run['rounds']} alternating rounds of {run['periods_per_round']} periods, ms a step:",
        "",
        "| design | full build, best | median | point-foot build, best | median | full / point-foot, best | median "
        "| same states |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, r in run["designs"].items():
        a, b = r["with arc feet"], r["point feet only"]
        lines.append(
            f"| {name} | {a['best_ms_per_step']:.4f} | {a['median_ms_per_step']:.4f} | {b['best_ms_per_step']:.4f} "
            f"| {b['median_ms_per_step']:.4f} | {r['ratio_best']:.3f} | {r['ratio_median']:.3f} "
            f"| {'yes' if r['same_states'] else 'NO'} |"
        )
    return "\n".join(lines) + "\n"


BLOCKS = {
    "designs": designs_table,
    "walking": walking_table,
    "passive-foot": passive_foot_table,
    "simulate-h1": terminal_block,
    "speed": speed_table,
    "sweep-speed": sweep_speed,
    "point-feet-speed": point_feet_speed,
}
"""The generated blocks by name."""


def render(text: str, data: dict) -> str:
    """``text`` with every results block rewritten from ``data``."""

    def replace(match: re.Match) -> str:
        name = match.group("name")
        if name not in BLOCKS:
            raise SystemExit(f"unknown results block {name!r}; known: {', '.join(BLOCKS)}")
        return match.group(1) + BLOCKS[name](data) + match.group(4)

    return BLOCK.sub(replace, text)


def stale_blocks(data: dict) -> list[str]:
    """The documents whose blocks differ from what ``data`` gives."""
    return [str(p.relative_to(ROOT)) for p in DOCUMENTS if render(p.read_text(), data) != p.read_text()]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only check the blocks against the stored JSON")
    ap.add_argument("--blocks", action="store_true", help="only rewrite the blocks from the stored JSON")
    args = ap.parse_args(argv)
    if args.check:
        stale = stale_blocks(json.loads(DATA.read_text()))
        for name in stale:
            print(f"{name}: a results block differs from {DATA.relative_to(ROOT)}; run python tools/results_table.py")
        return 1 if stale else 0
    if args.blocks:
        data = json.loads(DATA.read_text())
    else:
        data = run_all()
        DATA.write_text(json.dumps(data, indent=1) + "\n")
    for path in DOCUMENTS:
        text = path.read_text()
        new = render(text, data)
        if new != text:
            path.write_text(new)
            print(f"wrote the results blocks of {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
