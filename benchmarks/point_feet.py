"""What the roll-over feet's code costs point-foot designs: the engine's full build against its point-foot build
(the same sources with that code compiled out, ``PROSIM_POINT_FEET_ONLY``; what point-foot designs run, see
prosim.simulate.build.LIBRARIES), in one process, alternately.

    python benchmarks/point_feet.py [--rounds 7] [--out FILE.json]

For each point-foot design (designs/paper/H1.yaml, designs/paper/P1.yaml, designs/walking/S1.yaml) one period
from its fixed point is integrated repeatedly with each library in turn (``rounds`` rounds of 40 periods each,
the libraries alternating, so that the machine's drifts hit both alike); prints the best and the median
ms a step of each and their ratio, and checks that both give the same states bit for bit (every arc branch
tests the foot first, so point feet compute the same either way). Issue 17 asks that point-foot designs be no
slower with the roll-over feet than without them.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from prosim.analysis.run import simulate_design  # noqa: E402
from prosim.config import resolve_design  # noqa: E402
from prosim.simulate import compiled  # noqa: E402
from prosim.simulate.system import build_system, solver_settings  # noqa: E402

DESIGNS = ("paper/H1", "paper/P1", "walking/S1")
PERIODS = 40


def period(system, settings, x):
    """One period from ``x``: every domain once; returns the states at the domains' ends."""
    ends = []
    d = 0
    for _ in system.domains:
        seg = compiled.integrate_domain(system.domains[d], x, settings, record=False)
        ends.append(seg.x_minus)
        x, d = seg.x_plus, system.next_domain(d)
    return np.concatenate(ends)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    libraries = {"with arc feet": "full", "point feet only": "point_feet"}
    rows = {}
    for name in DESIGNS:
        resolved = resolve_design(ROOT / "designs" / f"{name}.yaml")
        system, settings = build_system(resolved), solver_settings(resolved)
        x = simulate_design(resolved, "compiled", metrics=False).orbit.x_star
        times: dict[str, list[float]] = {k: [] for k in libraries}
        ends = {}
        for _ in range(args.rounds):
            for label, variant in libraries.items():
                with compiled.forced_build(variant):
                    ends[label] = period(system, settings, x)
                    t0 = time.perf_counter()
                    for _ in range(PERIODS):
                        period(system, settings, x)
                    times[label].append((time.perf_counter() - t0) / (PERIODS * len(system.domains)))
        rows[name] = {
            label: {"best_ms_per_step": 1e3 * min(t), "median_ms_per_step": 1e3 * statistics.median(t)}
            for label, t in times.items()
        }
        rows[name]["ratio_best"] = min(times["with arc feet"]) / min(times["point feet only"])
        rows[name]["ratio_median"] = statistics.median(times["with arc feet"]) / statistics.median(
            times["point feet only"]
        )
        rows[name]["same_states"] = bool(np.array_equal(ends["with arc feet"], ends["point feet only"]))
    print(f"point-foot designs, ms a step, {args.rounds} alternating rounds of {PERIODS} periods on {platform.node()}")
    print(
        f"{'design':12s} {'with arcs: best':>16s} {'median':>8s} {'points only: best':>18s} {'median':>8s} "
        f"{'ratio best':>11s} {'median':>7s}  same states"
    )
    for name, r in rows.items():
        a, b = r["with arc feet"], r["point feet only"]
        print(
            f"{name:12s} {a['best_ms_per_step']:16.4f} {a['median_ms_per_step']:8.4f} {b['best_ms_per_step']:18.4f} "
            f"{b['median_ms_per_step']:8.4f} {r['ratio_best']:11.3f} {r['ratio_median']:7.3f}  {r['same_states']}"
        )
    if args.out:
        doc = {"machine": platform.node(), "rounds": args.rounds, "periods_per_round": PERIODS, "designs": rows}
        args.out.write_text(json.dumps(doc, indent=2) + "\n")
        print(f"wrote {args.out}")
    return 0 if all(r["same_states"] for r in rows.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
