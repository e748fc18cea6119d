"""How accurate the reported dominant eigenvalue is (docs/model.md section 9, "How accurate").

    python tools/eigen_accuracy.py            # shipped designs, and a sample of each sweep folder in runs/sweeps
    python tools/eigen_accuracy.py --check    # exit 1 if docs/model.md's block differs from the JSON

For each design with an orbit, three numbers about the dominant eigenvalue the search reports (Arnoldi at the
converged fixed point, central differences of step FD_STEP, the design's tolerances):

* ``integration``: |lambda - lambda_fine|, lambda_fine the same computation at the same point with rtol 1e-11 and
  atol 1e-13: the share of its error that comes from the integration's accuracy;
* ``path``: the largest change of lambda when the fixed point moves by 1e-11 (three random directions): what two
  search paths (another guess, a sweep's base, the other engine) leave between their fixed points;
* ``|lambda|`` itself.

The shipped designs (designs/paper, designs/paper-as-printed, designs/walking, designs/examples,
designs/passive_foot) each get a row; a sweep folder ``runs/sweeps/<name>`` with a ``results.csv`` gets one row
summarizing ``SAMPLE`` of its designs with an orbit (drawn with a fixed seed; the sweep spec is
``designs/sweeps/<name>.yaml``, each design starting from the store's base guess as in the sweep). The sweep
folders are not in the repository (``runs/`` is ignored): run the sweeps first (``prosim sweep
designs/sweeps/<name>.yaml --out runs/sweeps/<name>``), or the JSON gets the shipped rows only. Folders and
designs are read in sorted order, so the same files give the same JSON.

The numbers go to ``tests/data/eigen_accuracy.json``; docs/model.md's block between ``<!-- study:eigen-accuracy -->``
markers is rendered from it (a fast test checks).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "eigen_accuracy.json"
DOC = ROOT / "docs" / "model.md"
SWEEPS = ROOT / "runs" / "sweeps"
SHIPPED = ("paper", "paper-as-printed", "walking", "examples", "passive_foot")
SAMPLE = 8
FINE_RTOL, FINE_ATOL = 1e-11, 1e-13
MOVE = 1e-11
ERRORS = ("integration", "path")
BLOCK = re.compile(r"(<!-- study:eigen-accuracy -->\n)(?P<body>.*?)(<!-- /study:eigen-accuracy -->)", re.DOTALL)


def measure(run) -> dict:
    """The three numbers of one run with an orbit (compiled engine)."""
    from prosim.analysis.orbit import map_eigenvalues
    from prosim.analysis.poincare import reduce_state
    from prosim.simulate.engines import get_engine

    step = get_engine("compiled").step
    z = reduce_state(run.orbit.x_star)
    reported = complex(run.orbit.eigenvalues[0])
    fine = dataclasses.replace(run.settings, rtol=FINE_RTOL, atol=FINE_ATOL)
    fine_value = complex(map_eigenvalues(run.system, z, fine, step).eigenvalues[0])
    rng = np.random.default_rng(13)
    moved = [
        complex(map_eigenvalues(run.system, z + MOVE * rng.standard_normal(z.size), run.settings, step).eigenvalues[0])
        for _ in range(3)
    ]
    return {
        "modulus": abs(reported),
        "integration": abs(reported - fine_value),
        "path": max(abs(m - reported) for m in moved),
    }


def shipped_rows() -> list[dict]:
    from prosim.analysis.run import simulate_design
    from prosim.config import resolve_design

    rows = []
    for folder in SHIPPED:
        for path in sorted((ROOT / "designs" / folder).glob("*.yaml")):
            name = f"{folder}/{path.stem}"
            try:
                run = simulate_design(resolve_design(path), metrics=False)
            except Exception as exc:  # noqa: BLE001 - a design that needs what this machine lacks is skipped, named
                print(f"{name}: skipped ({type(exc).__name__})", file=sys.stderr)
                continue
            if run.orbit.x_star is None or not run.orbit.eigenvalues.size:
                continue
            rows.append({"design": name, **measure(run)})
            print(f"{name}: {rows[-1]}", file=sys.stderr)
    return rows


def sweep_rows() -> list[dict]:
    from prosim.analysis.run import simulate_design
    from prosim.analysis.sweep import load_sweep
    from prosim.analysis.sweep.store import SweepStore

    rows = []
    for folder in sorted(p for p in SWEEPS.iterdir() if (p / "results.csv").is_file()) if SWEEPS.is_dir() else []:
        spec = ROOT / "designs" / "sweeps" / f"{folder.name}.yaml"
        if not spec.is_file():
            continue
        with (folder / "results.csv").open(newline="") as f:
            indices = [int(r["index"]) for r in csv.DictReader(f) if r["spectral_radius"]]
        if not indices:
            continue
        plan = load_sweep(spec)
        meta = SweepStore(folder / "results.sqlite").meta()
        if meta.get("base_guess") not in (None, "null"):
            plan = plan.with_guess(json.loads(meta["base_guess"]), meta.get("guess_note", ""))
        rng = np.random.default_rng(7)
        picked = sorted(rng.choice(indices, size=min(SAMPLE, len(indices)), replace=False).tolist())
        found = []
        for i in picked:
            run = simulate_design(plan.designs[i].resolved, metrics=False)
            if run.orbit.x_star is not None and run.orbit.eigenvalues.size:
                found.append(measure(run))
        if found:
            spread = {key: [float(np.median([r[key] for r in found])), max(r[key] for r in found)] for key in ERRORS}
            modulus = [min(r["modulus"] for r in found), max(r["modulus"] for r in found)]
            rows.append({"sweep": folder.name, "designs": len(found), "modulus": modulus, **spread})
            print(f"{folder.name}: {rows[-1]}", file=sys.stderr)
    return rows


def _e(x: float) -> str:
    return f"{x:.1e}"


def block(data: dict) -> str:
    lines = [
        f"`python tools/eigen_accuracy.py` (tests/data/eigen_accuracy.json): the dominant eigenvalue as reported,"
        f" against the same computation at rtol {FINE_RTOL:g} (integration), and its largest change when the fixed"
        f" point moves by {MOVE:g} (path).",
        "",
        "| shipped design | abs(lambda) | integration | path |",
        "| --- | --- | --- | --- |",
    ]
    for r in data["shipped"]:
        lines.append(f"| {r['design']} | {r['modulus']:.6f} | {_e(r['integration'])} | {_e(r['path'])} |")
    if data["sweeps"]:
        lines += [
            "",
            f"Sweeps (runs/sweeps, {SAMPLE} designs with an orbit drawn from each; median and largest):",
            "",
            "| sweep | designs | abs(lambda) | integration | path |",
            "| --- | --- | --- | --- | --- |",
        ]
        lines += [
            f"| {r['sweep']} | {r['designs']} | {r['modulus'][0]:.4f}-{r['modulus'][1]:.4f} | "
            f"{_e(r['integration'][0])}, {_e(r['integration'][1])} | {_e(r['path'][0])}, {_e(r['path'][1])} |"
            for r in data["sweeps"]
        ]
    return "\n".join(lines) + "\n"


def render(text: str, data: dict) -> str:
    match = BLOCK.search(text)
    if match is None:
        raise SystemExit(f"{DOC}: no <!-- study:eigen-accuracy --> block")
    return text[: match.start("body")] + block(data) + text[match.end("body") :]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if docs/model.md's block differs from the JSON")
    args = ap.parse_args(argv)
    text = DOC.read_text()
    if args.check:
        data = json.loads(DATA.read_text())
        if render(text, data) != text:
            print(f"{DOC}: the eigen-accuracy block differs from {DATA.name}; run python tools/eigen_accuracy.py")
            return 1
        return 0
    data = {"fine_rtol": FINE_RTOL, "move": MOVE, "sample": SAMPLE, "shipped": shipped_rows(), "sweeps": sweep_rows()}
    DATA.write_text(json.dumps(data, indent=1) + "\n")
    DOC.write_text(render(text, data))
    print(f"wrote {DATA.relative_to(ROOT)} and {DOC.relative_to(ROOT)}'s block")
    return 0


if __name__ == "__main__":
    sys.exit(main())
