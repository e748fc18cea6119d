"""The roll-over foot study (issue 17, docs/passive_foot.md): from the sweeps to the tables, the maps and the designs.

    prosim sweep designs/sweeps/rollover_S1.yaml --out runs/sweeps/rollover_S1       # and S2-S4
    prosim sweep designs/sweeps/point_foot_S1.yaml --out runs/sweeps/point_foot_S1   # and S2-S4
    python tools/passive_foot_study.py            # summarize, write the JSON, the block, the maps, the designs
    python tools/passive_foot_study.py --check    # exit 1 if docs/passive_foot.md's block differs from the JSON

Per subject, foot (the point foot of P1-P4, or the roll-over foot at any radius and forward offset of the sweep)
and blending (off, or position-only over 0.6 of the step): the smallest c (controller.hip_velocity_scale) with a
stable orbit (verdict ``stable`` or ``infeasible``: the spectral radius below 1), and the smallest with a stable
and contact-feasible one (verdict ``stable``), with the radius and offset there. The best passive-foot design of a
subject is its stable, feasible roll-over design with the smallest c (ties: the smallest spectral radius), written
as ``designs/passive_foot/S<k>.yaml``; a subject with none gets no design, and the summary names the stable orbit
that comes closest (where the ground never pulls, the least friction needed; else the largest least vertical
force).
The numbers go to ``tests/data/passive_foot_study.json``; ``docs/passive_foot.md``'s block between
``<!-- study:passive-foot -->`` markers is rendered from it (a fast test checks), the maps are copied to
``docs/figures/rollover_S<k>.png``.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import shutil
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "passive_foot_study.json"
DOC = ROOT / "docs" / "passive_foot.md"
SWEEPS = ROOT / "runs" / "sweeps"
SUBJECTS = ("S1", "S2", "S3", "S4")
C, RADIUS, OFFSET, BLEND = (
    "controller.hip_velocity_scale",
    "prosthesis.foot.radius",
    "prosthesis.foot.offset_forward",
    "controller.blend.fraction",
)
BLOCK = re.compile(r"(<!-- study:passive-foot -->\n)(?P<body>.*?)(<!-- /study:passive-foot -->)", re.DOTALL)
UNDER_BLOCK = re.compile(r"(<!-- study:under-ankle -->\n)(?P<body>.*?)(<!-- /study:under-ankle -->)", re.DOTALL)
UP, SHANK = "prosthesis.foot.offset_up", "prosthesis.shank.length"
ORBIT = ("stable", "infeasible")


def _rows(path: Path) -> list[dict]:
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for key in (C, RADIUS, OFFSET, BLEND, UP, SHANK, "spectral_radius", "min_fz_N", "max_friction"):
            if key in r:
                r[key] = float(r[key]) if r[key] not in ("", None) else None
        r["violations"] = [v for v in (r.get("violations") or "").split() if v]
    return rows


def _pick(rows: list[dict], verdicts: tuple[str, ...]) -> dict | None:
    """The row of the smallest c among ``verdicts``; ties: the smallest spectral radius."""
    chosen = [r for r in rows if r["verdict"] in verdicts]
    return min(chosen, key=lambda r: (r[C], r["spectral_radius"], r["index"])) if chosen else None


def _where(row: dict | None) -> dict | None:
    if row is None:
        return None
    out = {"c": round(row[C], 3), "spectral_radius": float(f"{row['spectral_radius']:.4g}")}
    if row.get(RADIUS) is not None:
        out["radius_m"] = row[RADIUS]
        out["offset_forward_m"] = row[OFFSET]
    if row["verdict"] == "infeasible":
        out["broken"] = row["violations"]
    out["min_fz_N"] = None if row.get("min_fz_N") is None else round(row["min_fz_N"], 1)
    return out


def _closest_row(rows: list[dict]) -> dict | None:
    """The stable orbit nearest feasible: the fewest broken limits; among those, where the ground never pulls
    (outside the post-impact window) the least friction needed, else the largest least vertical force; ties: the
    smallest c, then the smallest spectral radius."""
    orbits = [r for r in rows if r["verdict"] == "infeasible" and r["min_fz_N"] is not None]
    if not orbits:
        return None
    fewest = min(len(set(r["violations"])) for r in orbits)
    orbits = [r for r in orbits if len(set(r["violations"])) == fewest]
    pushing = [r for r in orbits if "ground_pull" not in r["violations"] and r["max_friction"] is not None]
    if pushing:
        return min(pushing, key=lambda r: (r["max_friction"], r[C], r["spectral_radius"], r["index"]))
    return min(orbits, key=lambda r: (-r["min_fz_N"], r[C], r["spectral_radius"], r["index"]))


def _closest(rows: list[dict]) -> dict | None:
    best = _closest_row(rows)
    if best is None:
        return None
    return {
        **_where(best),
        "blend": best[BLEND],
        "index": int(best["index"]),
        "max_friction": float(f"{best['max_friction']:.3g}") if best["max_friction"] else None,
    }


def summarize_under() -> dict:
    """The second sweep's numbers (designs/sweeps/rollover_under_S<k>.yaml: the arc under the ankle, the shank
    shortened) from its results.csv: verdict counts, the fall reasons, the stable designs' leg-length change
    (the arc's drop below the ankle, radius - offset_up, minus the shank's shortening) and the first stable row
    with the smallest c."""
    out: dict = {}
    for subject in SUBJECTS:
        rows = _rows(SWEEPS / f"rollover_under_{subject}" / "results.csv")
        shank = float(
            yaml.safe_load((ROOT / "subjects" / subject / "subject.yaml").read_text())["segments"]["shank"]["length"]
        )
        stable = [r for r in rows if r["verdict"] == "stable"]
        changes = [round(r[RADIUS] - r[UP] - (shank - r[SHANK]), 3) for r in stable]
        first = _pick(rows, ("stable",))
        out[subject] = {
            "designs": len(rows),
            "verdicts": {v: sum(r["verdict"] == v for r in rows) for v in sorted({r["verdict"] for r in rows})},
            "falls": dict(
                sorted(
                    {
                        x: sum(r["reason"] == x for r in rows if r["verdict"] == "falls")
                        for x in {r["reason"] for r in rows if r["verdict"] == "falls"}
                    }.items(),
                    key=lambda kv: -kv[1],
                )
            ),
            "leg_length_change_m": [min(changes), max(changes)] if changes else None,
            "centre_behind_m": [min(-r[OFFSET] for r in stable), max(-r[OFFSET] for r in stable)] if stable else None,
            "ankle_inside_circle": sum(r[UP] ** 2 + r[OFFSET] ** 2 <= r[RADIUS] ** 2 for r in stable),
            "example": None
            if first is None
            else {
                "row": int(first["index"]),
                "radius_m": first[RADIUS],
                "offset_forward_m": first[OFFSET],
                "offset_up_m": first[UP],
                "shank_m": first[SHANK],
                "shorter_cm": round(100 * (shank - first[SHANK])),
                "c": first[C],
                "blend": first[BLEND],
                "spectral_radius": float(f"{first['spectral_radius']:.3g}"),
            },
        }
    return out


def under_block(data: dict) -> str:
    lines = [
        "| subject | stable (and feasible) | stable but infeasible | falls (the commonest reasons) "
        "| of the stable ones: leg length change (cm) | arc centre behind the ankle (cm) "
        "| ankle inside the arc's circle | the stable one with the smallest c (`results.csv` row) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for subject, e in data["under"].items():
        v = e["verdicts"]
        falls = ", ".join(f"{reason} {n}" for reason, n in list(e["falls"].items())[:3])
        change = (
            "-"
            if e["leg_length_change_m"] is None
            else " to ".join(f"{100 * x:+.0f}" for x in e["leg_length_change_m"])
        )
        behind = "-" if e["centre_behind_m"] is None else " to ".join(f"{100 * x:.0f}" for x in e["centre_behind_m"])
        inside = f"{e['ankle_inside_circle']} of {v.get('stable', 0)}" if v.get("stable") else "-"
        x = e["example"]
        example = (
            "none"
            if x is None
            else (
                f"row {x['row']}: R {x['radius_m']:g} m, centre {-100 * x['offset_forward_m']:.0f} cm behind, "
                f"offset_up {x['offset_up_m']:g} m, shank {x['shank_m']:g} m ({x['shorter_cm']} cm shorter), "
                f"c {x['c']:g}, blending {x['blend']:g}, spectral radius {x['spectral_radius']:g}"
            )
        )
        lines.append(
            f"| {subject} | {v.get('stable', 0)} | {v.get('infeasible', 0)} | {v.get('falls', 0)} ({falls}) | {change} "
            f"| {behind} | {inside} | {example} |"
        )
    return "\n".join(lines) + "\n"


def summarize() -> dict:
    """The study's numbers from the sweeps' results.csv."""
    out: dict = {"generated_by": "python tools/passive_foot_study.py", "subjects": {}}
    for subject in SUBJECTS:
        rollover = _rows(SWEEPS / f"rollover_{subject}" / "results.csv")
        point = _rows(SWEEPS / f"point_foot_{subject}" / "results.csv")
        entry: dict = {"designs": {"rollover": len(rollover), "point": len(point)}}
        for blend in (0.0, 0.6):
            key = "blend_off" if blend == 0.0 else "blend_0.6"
            for foot, rows in (("point", point), ("rollover", rollover)):
                mine = [r for r in rows if r[BLEND] == blend]
                entry[f"{foot}_{key}"] = {
                    "smallest_stable": _where(_pick(mine, ORBIT)),
                    "smallest_stable_feasible": _where(_pick(mine, ("stable",))),
                    "verdicts": {v: sum(r["verdict"] == v for r in mine) for v in sorted({r["verdict"] for r in mine})},
                }
        aligned = [r for r in rollover if r[OFFSET] == 0.0 and r["verdict"] in ORBIT]
        entry["aligned"] = {
            "stable_orbits": len(aligned),
            "feasible": sum(r["verdict"] == "stable" for r in aligned),
            "ankle_through_ground": sum("ankle_through_ground" in r["violations"] for r in aligned),
            "ground_pull": sum("ground_pull" in r["violations"] for r in aligned),
            "slips": sum("slips" in r["violations"] for r in aligned),
            "smallest_c": None if not aligned else round(min(r[C] for r in aligned), 3),
        }
        entry["only_ankle_through_ground"] = sum(
            r["verdict"] == "infeasible" and set(r["violations"]) == {"ankle_through_ground"} for r in rollover
        )
        best = _pick(rollover, ("stable",))
        entry["best"] = None if best is None else {**_where(best), "blend": best[BLEND], "index": int(best["index"])}
        entry["closest"] = None if best is not None else _closest(rollover)
        out["subjects"][subject] = entry
    return out


def _c(where: dict | None) -> str:
    if where is None:
        return "none"
    text = f"{where['c']:.1f}"
    if "radius_m" in where:
        text += f" (R {where['radius_m']:.3f} m, offset {100 * where['offset_forward_m']:.0f} cm)"
    return text


def block(data: dict) -> str:
    lines = [
        "| subject | foot | blending | smallest c with a stable orbit | smallest c stable and feasible | verdicts |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for subject, entry in data["subjects"].items():
        for foot in ("point", "rollover"):
            for key, words in (("blend_off", "off"), ("blend_0.6", "0.6")):
                cell = entry[f"{foot}_{key}"]
                verdicts = ", ".join(f"{v} {n}" for v, n in cell["verdicts"].items())
                lines.append(
                    f"| {subject} | {'roll-over' if foot == 'rollover' else 'point'} | {words} | "
                    f"{_c(cell['smallest_stable'])} | {_c(cell['smallest_stable_feasible'])} | {verdicts} |"
                )
    lines.append("")
    lines.append(
        "| subject | best passive-foot design (stable, feasible, smallest c; radius and Fz as in its sweep) "
        "| or the closest |"
    )
    lines.append("| --- | --- | --- |")
    for subject, entry in data["subjects"].items():
        best, closest = entry["best"], entry["closest"]
        if best is not None:
            text = (
                f"`designs/passive_foot/{subject}.yaml`: c {best['c']:.1f}, R {best['radius_m']:.3f} m, offset "
                f"{100 * best['offset_forward_m']:.0f} cm, blending {best['blend']:g}, spectral radius in the sweep "
                f"{best['spectral_radius']:.4g}, least Fz {best['min_fz_N']:.0f} N"
            )
            lines.append(f"| {subject} | {text} | |")
        else:
            text = "none" if closest is None else (
                f"c {closest['c']:.1f}, R {closest['radius_m']:.3f} m, offset {100 * closest['offset_forward_m']:.0f} "
                f"cm: breaks {', '.join(closest['broken'])}; least Fz {closest['min_fz_N']:.0f} N, max friction "
                f"{closest['max_friction']}"
            )  # fmt: skip
            lines.append(f"| {subject} | none | {text} |")
    lines.append("")
    lines.append(
        "| subject | stable orbits (any offset) whose only broken limit is ankle_through_ground "
        "| arc centred on the shank's line (offset 0): stable orbits | feasible | the ground pulls "
        "| slips | ankle below the ground | smallest c with a stable orbit |"
    )
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for subject, entry in data["subjects"].items():
        a = entry["aligned"]
        smallest = "none" if a["smallest_c"] is None else f"{a['smallest_c']:.1f}"
        lines.append(
            f"| {subject} | {entry['only_ankle_through_ground']} | {a['stable_orbits']} | {a['feasible']} "
            f"| {a['ground_pull']} | {a['slips']} "
            f"| {a['ankle_through_ground']} | {smallest} |"
        )
    return "\n".join(lines) + "\n"


def write_designs(data: dict) -> list[Path]:
    """designs/passive_foot/S<k>.yaml for each subject's best design, or else its closest (the sweep's base with
    the row's values); none for a subject with neither."""
    written = []
    for subject, entry in data["subjects"].items():
        best = entry["best"] or entry["closest"]
        path = ROOT / "designs" / "passive_foot" / f"{subject}.yaml"
        if best is None:
            path.unlink(missing_ok=True)
            continue
        base = yaml.safe_load((ROOT / "designs" / "passive_foot" / f"base_{subject}.yaml").read_text())
        base["prosthesis"]["foot"].update({"radius": best["radius_m"], "offset_forward": best["offset_forward_m"]})
        base["controller"]["hip_velocity_scale"] = best["c"]
        if best["blend"]:
            base["controller"]["blend"] = {"fraction": best["blend"]}
        row = f"row {best['index']} of runs/sweeps/rollover_{subject}/results.csv"
        if entry["best"] is not None:
            lines = [
                f"The best passive-foot design of subject {subject} in the roll-over foot study",
                "(docs/passive_foot.md, issue 17): stable and contact-feasible with the smallest sound-side push-off c",
                f"(ties: the smallest spectral radius), {row}.",
            ]
        else:
            lines = [
                f"Subject {subject} in the roll-over foot study (docs/passive_foot.md, issue 17): no design of the",
                f"study is stable and feasible. This is the closest, {row}: a stable orbit",
                f"that breaks {', '.join(best['broken'])} (the fewest broken limits; then the least friction where",
                "the ground never pulls).",
            ]
        lines.append(
            "Written by python tools/passive_foot_study.py; its result is in README's table (tools/results_table.py)."
        )
        header = "".join(f"# {line}\n" for line in lines)
        path.write_text(header + yaml.safe_dump(base, sort_keys=False, width=110))
        written.append(path)
    return written


def render(text: str, data: dict) -> str:
    """``text`` with both study blocks rendered from ``data``; a missing block is an error, not a silent no-op
    (``--check`` would then pass whatever the JSON)."""
    for pattern, body in ((BLOCK, block(data)), (UNDER_BLOCK, under_block(data))):
        text, found = pattern.subn(lambda m, body=body: m.group(1) + body + m.group(3), text)
        if found != 1:
            raise SystemExit(f"{DOC}: expected one {pattern.pattern[:30]}... block, found {found}")
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if the doc's block differs from the JSON")
    args = parser.parse_args(argv)
    if args.check:
        data = json.loads(DATA.read_text())
        text = DOC.read_text()
        if render(text, data) != text:
            print(f"{DOC}: the study block differs from {DATA}; run python tools/passive_foot_study.py")
            return 1
        return 0
    data = summarize()
    data["under"] = summarize_under()
    DATA.write_text(json.dumps(data, indent=1) + "\n")
    DOC.write_text(render(DOC.read_text(), data))
    for subject in SUBJECTS:
        shutil.copy(
            SWEEPS / f"rollover_{subject}" / "stability_map.png", ROOT / "docs" / "figures" / f"rollover_{subject}.png"
        )
    for path in write_designs(data):
        print(f"wrote {path.relative_to(ROOT)}")
    print(block(data))
    print(under_block(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())
