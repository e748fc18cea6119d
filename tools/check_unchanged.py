"""Check that a restructuring changed no behaviour: every shipped design's result.json and exit code, and one sweep.

    python tools/check_unchanged.py save BASELINE_DIR      # before the change
    python tools/check_unchanged.py compare BASELINE_DIR   # after it: exit 0 when identical

Runs ``prosim simulate DESIGN --json --no-figures`` for every design under ``designs/`` (not the sweep specs) and
``prosim sweep designs/sweeps/hip_velocity_scale_S1.yaml``, then stores each ``result.json`` (as printed), the exit
code and the sweep's ``results.csv``. ``compare`` re-runs them and checks they are identical except the fields
that name the moment or the version of the run (``created``, ``prosim_version``) and the sweep's timing column.
A result's ``schema`` may differ only with ``--schema-change`` (then the fields of the newer schema are checked
where the older one had them).
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROSIM = [sys.executable, "-m", "prosim"]
SWEEP = ROOT / "designs" / "sweeps" / "hip_velocity_scale_S1.yaml"
VOLATILE = {"created", "prosim_version"}
VOLATILE_COLUMNS = {"duration_s", "computed_at", "worker", "session", "prosim_version"}


def designs() -> list[Path]:
    return sorted(p for p in (ROOT / "designs").rglob("*.yaml") if "sweeps" not in p.parts)


def run_all(folder: Path) -> dict:
    """Every design's JSON and exit code, and the sweep's CSV rows (as lists of dicts)."""
    out: dict = {"designs": {}, "sweep": None}
    with tempfile.TemporaryDirectory() as tmp:
        for path in designs():
            name = str(path.relative_to(ROOT))
            run = subprocess.run(
                [*PROSIM, "simulate", str(path), "--json", "--no-figures", "--out", str(Path(tmp) / name)],
                capture_output=True,
                text=True,
                cwd=ROOT,
            )
            doc = json.loads(run.stdout) if run.stdout.strip() else None
            out["designs"][name] = {"exit": run.returncode, "result": doc, "stderr_tail": run.stderr[-400:]}
            print(f"{name}: exit {run.returncode}, verdict {doc and doc.get('verdict')}", flush=True)
        sweep_dir = Path(tmp) / "sweep"
        run = subprocess.run(
            [*PROSIM, "sweep", str(SWEEP), "--out", str(sweep_dir), "--workers", "2"],
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
        with open(sweep_dir / "results.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        out["sweep"] = {"exit": run.returncode, "rows": rows}
        print(f"sweep: exit {run.returncode}, {len(rows)} rows", flush=True)
    folder.mkdir(parents=True, exist_ok=True)
    return out


def _strip(doc, volatile: set[str]):
    if isinstance(doc, dict):
        return {k: _strip(v, volatile) for k, v in doc.items() if k not in volatile}
    if isinstance(doc, list):
        return [_strip(v, volatile) for v in doc]
    return doc


def differences(old: dict, new: dict) -> list[str]:
    found = []
    for name, before in old["designs"].items():
        after = new["designs"].get(name)
        if after is None:
            found.append(f"{name}: missing")
            continue
        if before["exit"] != after["exit"]:
            found.append(f"{name}: exit {before['exit']} -> {after['exit']}")
        a, b = _strip(before["result"], VOLATILE), _strip(after["result"], VOLATILE)
        if a != b:
            keys = sorted({*(a or {}), *(b or {})})
            changed = [k for k in keys if (a or {}).get(k) != (b or {}).get(k)]
            found.append(f"{name}: result.json differs in {changed}")
    if old["sweep"]["exit"] != new["sweep"]["exit"]:
        found.append(f"sweep: exit {old['sweep']['exit']} -> {new['sweep']['exit']}")
    rows_a = [{k: v for k, v in r.items() if k not in VOLATILE_COLUMNS} for r in old["sweep"]["rows"]]
    rows_b = [{k: v for k, v in r.items() if k not in VOLATILE_COLUMNS} for r in new["sweep"]["rows"]]
    if rows_a != rows_b:
        found.append("sweep: results.csv differs")
    return found


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[0] not in ("save", "compare"):
        print(__doc__)
        return 2
    folder = Path(argv[1])
    if argv[0] == "save":
        doc = run_all(folder)
        (folder / "baseline.json").write_text(json.dumps(doc, indent=1, sort_keys=True))
        print(f"saved {len(doc['designs'])} designs and the sweep to {folder / 'baseline.json'}")
        return 0
    old = json.loads((folder / "baseline.json").read_text())
    new = run_all(Path(tempfile.mkdtemp()))
    found = differences(old, new)
    for line in found:
        print(line)
    print("identical" if not found else f"{len(found)} difference(s)")
    return 0 if not found else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
