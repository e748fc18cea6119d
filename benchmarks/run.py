"""prosim's benchmark: the compiled engine against the reference path, measured in one run.

    python benchmarks/run.py [--repeats 5] [--out benchmarks/results.json]

Prints, for H1 and P1 (designs/paper/): ms per step of the reference path and of the compiled engine (same
design, method and tolerances) and their ratio; RHS evaluations per step; ms per design (initial guess, fixed
point, Jacobian, eigenvalues) and in periods (ms a design / ms a period, a period every domain once), split into the
periods the design's integrations take (their RHS evaluations over a period's: a count, not a time) and the rest
(contact on the fine grid, the search's and the record's Python); steps per
second over 1000 steps; then the wall time of a warm ``prosim simulate designs/paper/H1.yaml --no-figures`` in a
fresh process, of the README's first design with and without figures, and the engine's first compile in a fresh
process with an empty cache. Times are medians over the repeats, after a warm-up run. Writes the same as
JSON. Single process.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np  # noqa: E402

from prosim.analysis.run import simulate_design  # noqa: E402
from prosim.config import resolve_design  # noqa: E402
from prosim.simulate import compiled, reference  # noqa: E402
from prosim.simulate.system import build_system, solver_settings  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TARGETS = {
    "ratio": 150.0,
    "H1 ms/step": 0.5,
    "H1 ms/design": 20.0,
    "P1 ms/design": 40.0,
    "warm simulate s": 2.0,
    "first compile s": 10.0,
    "warm simulate with figures s": 2.0,
    "figures / no figures": 1.3,
    "H1 periods/design": 12.0,
    "P1 periods/design": 12.0,
}


def median_time(fn, repeats):
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def cycle(step, system, x, settings):
    """One period from the fixed point: every domain once; returns the RHS evaluations."""
    nfev, d = 0, 0
    for _ in system.domains:
        seg = step(system.domains[d], x, settings)
        nfev += seg.rhs_evaluations
        x, d = seg.x_plus, system.next_domain(d)
    return nfev


def integrated_periods(resolved, period_nfev):
    """The RHS evaluations of one design's integrations (``simulate_design`` without metrics: every map of the
    search and of the eigenvalues) over those of one period: the periods a design would take with nothing but
    its integrations. A count: the same on every machine."""
    real, count = compiled.integrate_domain, [0]

    def counted(*args, **kwargs):
        seg = real(*args, **kwargs)
        count[0] += seg.rhs_evaluations
        return seg

    compiled.integrate_domain = counted
    try:
        simulate_design(resolved, "compiled", metrics=False)
    finally:
        compiled.integrate_domain = real
    return count[0] / period_nfev


def bench_design(name, repeats):
    resolved = resolve_design(ROOT / "designs" / "paper" / f"{name}.yaml")
    system, settings = build_system(resolved), solver_settings(resolved)
    run = simulate_design(resolved, "compiled")
    x = run.orbit.x_star
    steps = len(system.domains)
    t_ref = median_time(lambda: cycle(reference.integrate_domain, system, x, settings), max(3, repeats // 2))
    t_cmp = median_time(lambda: cycle(compiled.integrate_domain, system, x, settings), repeats * 20)
    nfev = cycle(compiled.integrate_domain, system, x, settings)
    # a design as a sweep without metrics runs it: orbit, eigenvalues and (from result schema 2) the contact forces
    # and the limits judged; the gait metrics on top are timed apart
    t_design = median_time(lambda: simulate_design(resolved, "compiled", metrics=False), repeats)
    map_periods = integrated_periods(resolved, nfev)
    t_metrics = median_time(lambda: simulate_design(resolved, "compiled"), max(1, repeats // 2))

    def thousand():
        xs, d = x, 0
        for _ in range(1000):
            seg = compiled.integrate_domain(system.domains[d], xs, settings, record=False)
            xs, d = seg.x_plus, system.next_domain(d)

    t_1000 = median_time(thousand, max(1, repeats // 2))
    period_ms = 1e3 * t_cmp  # one period: every domain once, from the fixed point
    return {
        "design": f"designs/paper/{name}.yaml",
        "method": settings.method,
        "rtol": settings.rtol,
        "atol": settings.atol,
        "reference_ms_per_step": 1e3 * t_ref / steps,
        "compiled_ms_per_step": 1e3 * t_cmp / steps,
        "ratio": t_ref / t_cmp,
        "rhs_evaluations_per_step": nfev / steps,
        "compiled_us_per_rhs_evaluation": 1e6 * t_cmp / nfev,
        "ms_per_design": 1e3 * t_design,
        "ms_per_design_with_metrics": 1e3 * t_metrics,
        "periods_per_design": 1e3 * t_design / period_ms,
        "map_periods_per_design": map_periods,
        "other_periods_per_design": 1e3 * t_design / period_ms - map_periods,
        "steps_per_second": 1000 / t_1000,
        "verdict": run.record.verdict,
        "spectral_radius": run.orbit.spectral_radius,
    }


FIRST_DESIGN = "designs/walking/S1.yaml"
"""The README's first command's design."""


def warm_cli(repeats, design="designs/paper/H1.yaml", figures=False):
    """Median whole-process wall time of a warm ``prosim simulate DESIGN`` (the process ends after its figures)."""
    cmd = [sys.executable, "-m", "prosim", "simulate", design, "--out", tempfile.mkdtemp()]
    if not figures:
        cmd.append("--no-figures")
    subprocess.run(cmd, cwd=ROOT, check=False, capture_output=True)  # make sure the cache is warm
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        done = subprocess.run(cmd, cwd=ROOT, capture_output=True)
        times.append(time.perf_counter() - t0)
        if done.returncode not in (0, 1):  # 1: a verdict other than stable (H1 is infeasible from result schema 2)
            raise SystemExit(f"prosim simulate failed: {done.stderr.decode()[-500:]}")
    return statistics.median(times)


def first_compile():
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, PROSIM_CACHE_DIR=cache)
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-c", "from prosim.simulate import compiled; compiled.warm_up()"], env=env, check=True
        )
        return time.perf_counter() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.json")
    args = ap.parse_args(argv)
    compiled.warm_up()
    rows = {name: bench_design(name, args.repeats) for name in ("H1", "P1")}
    cli_s = warm_cli(args.repeats)
    first_s = warm_cli(args.repeats, FIRST_DESIGN, figures=False)
    first_figures_s = warm_cli(args.repeats, FIRST_DESIGN, figures=True)
    compile_s = first_compile()
    print(
        f"prosim benchmark on {platform.node()} ({os.cpu_count()} cores), {platform.python_version()}, "
        f"numpy {np.__version__}; medians of {args.repeats} runs after warm-up"
    )
    header = f"{'':22s}" + "".join(f"{n:>14s}" for n in rows)
    print(header)
    for key, fmt in (
        ("reference_ms_per_step", "{:14.2f}"),
        ("compiled_ms_per_step", "{:14.3f}"),
        ("ratio", "{:13.0f}x"),
        ("rhs_evaluations_per_step", "{:14.0f}"),
        ("compiled_us_per_rhs_evaluation", "{:14.3f}"),
        ("ms_per_design", "{:14.1f}"),
        ("ms_per_design_with_metrics", "{:14.1f}"),
        ("periods_per_design", "{:14.1f}"),
        ("map_periods_per_design", "{:14.1f}"),
        ("other_periods_per_design", "{:14.1f}"),
        ("steps_per_second", "{:14.0f}"),
    ):
        print(f"{key:22.22s}" + "".join(fmt.format(r[key]) for r in rows.values()))
    print(f"warm `prosim simulate designs/paper/H1.yaml --no-figures`: {cli_s:.2f} s wall")
    print(f"warm `prosim simulate {FIRST_DESIGN}`: {first_figures_s:.2f} s wall with figures, {first_s:.2f} s without")
    print(f"first compile (fresh process, empty cache): {compile_s:.1f} s")
    measured = {
        "ratio": min(r["ratio"] for r in rows.values()),
        "H1 ms/step": rows["H1"]["compiled_ms_per_step"],
        "H1 ms/design": rows["H1"]["ms_per_design"],
        "P1 ms/design": rows["P1"]["ms_per_design"],
        "warm simulate s": cli_s,
        "first compile s": compile_s,
        "warm simulate with figures s": first_figures_s,
        "figures / no figures": first_figures_s / first_s,
        "H1 periods/design": rows["H1"]["periods_per_design"],
        "P1 periods/design": rows["P1"]["periods_per_design"],
    }
    print("targets:")
    for key, target in TARGETS.items():
        value = measured[key]
        ok = value >= target if key == "ratio" else value <= target
        factor = target / value if key == "ratio" else value / target
        verdict = "met" if ok else f"MISSED by {factor:.2f}x"
        print(f"  {key:18s} {value:10.3f}  target {'>=' if key == 'ratio' else '<='} {target:g}  {verdict}")
    doc = {
        "machine": {"node": platform.node(), "cores": os.cpu_count(), "python": platform.python_version()},
        "repeats": args.repeats,
        "designs": rows,
        "warm_simulate_s": cli_s,
        "first_design": FIRST_DESIGN,
        "warm_simulate_first_design_s": first_s,
        "warm_simulate_first_design_with_figures_s": first_figures_s,
        "first_compile_s": compile_s,
        "targets": TARGETS,
        "measured": measured,
    }
    args.out.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
