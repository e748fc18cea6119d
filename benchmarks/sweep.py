"""prosim's sweep benchmark: 1000 prosthetic designs with the compiled engine, wall time and where it goes.

    python benchmarks/sweep.py [--workers 2] [--designs 1000] [--metrics] [--profile 20] [--out FILE.json]

The designs are P1 (designs/paper/P1.yaml) over a log grid of the knee gains around P1's own (kp 300-10000
N m/rad x kd 5-200 N m s/rad; nearly all of them walk), each starting from P1's fixed point (the sweep default), by
default without the gait metrics (``metrics: false``; ``--metrics`` to include them). Prints the wall time of
``run_sweep`` into a fresh store (worker start-up, the base's solve and every commit included), the wall time
per design, the mean compute time per design inside the workers, and issue 13's target (<= 12 s for 1000
designs on the 2-core development machine). ``--profile K`` then profiles K of the designs in this process and
prints where their time goes. The engine is built (or loaded from the cache) before the clock starts.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import math
import os
import platform
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml  # noqa: E402

from prosim.analysis.sweep import STORE_FILE, SweepStore, compute_design, load_sweep, run_sweep  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 12.0
"""Issue 13's wall time for 1000 designs on the 2-core development machine, after the first build (0.1's
target, before the faster orbit search, was 30 s)."""


def spec_for(n: int, metrics: bool) -> dict:
    kp_num = max(1, round(math.sqrt(n * 1.6)))
    kd_num = max(1, math.ceil(n / kp_num))
    return {
        "base": str(ROOT / "designs" / "paper" / "P1.yaml"),
        "axes": {
            "prosthesis.knee.kp": {"start": 300, "stop": 10000, "num": kp_num, "scale": "log"},
            "prosthesis.knee.kd": {"start": 5, "stop": 200, "num": kd_num, "scale": "log"},
        },
        "metrics": metrics,
    }


def profile(plan, k: int) -> dict:
    """Profile k designs spread over the plan, in this process; the time of the main stages."""
    from prosim.simulate import compiled

    picks = plan.designs[:: max(1, len(plan.designs) // k)][:k]
    items = [(p.index, p.key, p.design_hash, p.params, p.resolved) for p in picks]
    calls = {"integrations": 0}
    real = compiled.integrate_domain

    def counted(*args, **kwargs):
        calls["integrations"] += 1
        return real(*args, **kwargs)

    compiled.integrate_domain = counted
    profiler = cProfile.Profile()
    start = time.perf_counter()
    profiler.enable()
    for item in items:
        compute_design(item, plan.engine, plan.spec.metrics)
    profiler.disable()
    total = time.perf_counter() - start
    compiled.integrate_domain = real
    stats = pstats.Stats(profiler)
    by_name: dict[str, float] = {}
    for (file, _, name), (_, _, _, cumulative, _) in stats.stats.items():
        by_name[f"{Path(file).name}:{name}"] = max(by_name.get(f"{Path(file).name}:{name}", 0.0), cumulative)

    def cum(key):
        return by_name.get(key, 0.0)

    stages = {
        "compiled integrate (C, whole steps)": cum("compiled.py:integrate"),
        "orbit search incl. integrations": cum("orbit.py:find_periodic_orbit"),
        "  of which forward maps + Newton": cum("orbit.py:find_periodic_orbit") - cum("orbit.py:map_eigenvalues"),
        "  of which Newton's Jacobians": cum("orbit.py:map_jacobian"),
        "  of which the eigenvalues (Arnoldi)": cum("orbit.py:map_eigenvalues"),
        "build_system": cum("system.py:build_system"),
        "gait metrics": cum("metrics.py:gait_metrics"),
        "explain + row": cum("run.py:explain"),
    }
    out = {
        "designs": len(items),
        "total_s": total,
        "per_design_ms": 1e3 * total / len(items),
        "integrations_per_design": calls["integrations"] / len(items),
        "ms_per_integration": 1e3 * cum("compiled.py:integrate") / max(1, calls["integrations"]),
        "stages_ms_per_design": {k: 1e3 * v / len(items) for k, v in stages.items()},
    }
    print(
        f"\nprofile of {len(items)} designs in one process: {out['per_design_ms']:.1f} ms a design, "
        f"{out['integrations_per_design']:.1f} domain integrations a design at {out['ms_per_integration']:.2f} ms"
    )
    for name, ms in out["stages_ms_per_design"].items():
        print(f"  {name:45s} {ms:8.1f} ms/design")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--designs", type=int, default=1000)
    parser.add_argument("--metrics", action="store_true", help="also compute the gait metrics of every design")
    parser.add_argument("--profile", type=int, default=0, metavar="K", help="then profile K designs")
    parser.add_argument("--out", type=Path, help="write the figures as JSON here")
    args = parser.parse_args()

    from prosim.simulate import compiled

    t0 = time.perf_counter()
    compiled.warm_up()
    warm = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        spec_path = Path(tmp) / "bench.yaml"
        spec_path.write_text(yaml.safe_dump(spec_for(args.designs, args.metrics)))
        plan = load_sweep(spec_path)
        n = len(plan.designs)
        print(
            f"{n} designs (P1, kp x kd {plan.grid_shape}), metrics {'on' if args.metrics else 'off'}, "
            f"{args.workers} workers; engine ready in {warm:.1f} s"
        )
        start = time.perf_counter()
        run = run_sweep(plan, Path(tmp) / "out", workers=args.workers)
        wall = time.perf_counter() - start
        with SweepStore(Path(tmp) / "out" / STORE_FILE) as store:
            rows = list(store.rows().values())
        durations = [r["duration_s"] for r in rows]
        result = {
            "designs": n,
            "workers": args.workers,
            "metrics": args.metrics,
            "wall_s": wall,
            "wall_per_design_ms": 1e3 * wall / n,
            "compute_mean_ms": 1e3 * statistics.mean(durations),
            "compute_median_ms": 1e3 * statistics.median(durations),
            "compute_sum_s": sum(durations),
            "counts": run.counts,
            "target_s": TARGET_S * n / 1000,
            "machine": {
                "node": platform.node(),
                "python": sys.version.split()[0],
                "platform": platform.platform(),
                "cpus": os.cpu_count(),
            },
        }
        ideal = result["compute_sum_s"] / args.workers
        print(
            f"wall {wall:.1f} s = {result['wall_per_design_ms']:.1f} ms a design "
            f"(target {result['target_s']:.0f} s: {'met' if wall <= result['target_s'] else 'NOT met'}, "
            f"{wall / result['target_s']:.2f}x the target)"
        )
        print(
            f"compute in the workers: mean {result['compute_mean_ms']:.1f} ms, median "
            f"{result['compute_median_ms']:.1f} ms a design; {result['compute_sum_s']:.1f} s in all, "
            f"{ideal:.1f} s ideal on {args.workers} workers; the other {wall - ideal:.1f} s: worker start-up, "
            "the base's solve, idle tail, commits"
        )
        print(f"verdicts: {run.counts}")
        if args.profile:
            result["profile"] = profile(run.plan, args.profile)
    if args.out:
        args.out.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
