"""What impact-smooth outputs and torque saturation cost: the same designs with them off and on, in one run.

    python benchmarks/blend.py [--repeats 5]

For H1 and designs/walking/S1.yaml (docs/model.md sections 8.4-8.5) prints the compiled engine's microseconds per
right-hand-side evaluation over one period at the design's own fixed point and the milliseconds of a whole design
(orbit search, Jacobian, eigenvalues, contact and limits; no metrics), with blending off (the baseline, measured
in the same run) and on, and with saturation on; then the ratios. Medians over the repeats after a warm-up.
Single process, single thread.
"""

from __future__ import annotations

import argparse
import os
import platform
from pathlib import Path

from run import median_time as median  # noqa: E402  (benchmarks/run.py: this script's folder is on sys.path)

from prosim.analysis.run import simulate_design  # noqa: E402
from prosim.config import parse_design, resolve, resolve_design  # noqa: E402
from prosim.simulate import compiled  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def variant(path: Path, blend: float, saturate: bool):
    data = resolve_design(path).design.model_dump(mode="json")
    data["controller"]["blend"]["fraction"] = blend
    if saturate:
        data["controller"]["saturate"] = True
        data["limits"]["torque"] = {"hip": {"value": 1e4, "units": "N m"}}  # never reached: the cost of the check
    return resolve(parse_design(data, str(path)), path)


def measure(resolved, x_star, repeats: int) -> tuple[float, float | None]:
    """(us per RHS evaluation over one period from ``x_star``, ms per design, None where it has no orbit)."""
    run = simulate_design(resolved, "compiled", metrics=False)
    system, settings = run.system, run.settings

    def period() -> int:
        x, d, n = x_star, 0, 0
        for _ in system.domains:
            seg = compiled.integrate_domain(system.domains[d], x, settings)
            n += seg.rhs_evaluations
            if not seg.struck:
                break
            x, d = seg.x_plus, system.next_domain(d)
        return n

    evaluations = period()
    per_period = median(period, repeats)
    if run.orbit.x_star is None:
        return 1e6 * per_period / evaluations, None
    per_design = median(lambda: simulate_design(resolved, "compiled", metrics=False), repeats)
    return 1e6 * per_period / evaluations, 1e3 * per_design


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"prosim blending benchmark on {platform.node()} ({os.cpu_count()} cores), medians of {args.repeats} runs")
    cases = {"H1": (ROOT / "designs/paper/H1.yaml", 0.6), "walking/S1": (ROOT / "designs/walking/S1.yaml", None)}
    for name, (path, on) in cases.items():
        fraction = resolve_design(path).design.controller.blend.fraction
        on = fraction if on is None else on
        on_design = variant(path, on, False)
        x_star = simulate_design(on_design, "compiled", metrics=False).orbit.x_star  # every variant from here
        rows = {
            "blend off": measure(variant(path, 0.0, False), x_star, args.repeats),
            f"blend {on:g}": measure(on_design, x_star, args.repeats),
            f"blend {on:g}, saturate": measure(variant(path, on, True), x_star, args.repeats),
        }
        base_us, base_ms = rows["blend off"]
        print(f"{name} (one period from the blended fixed point; a design without an orbit has no ms/design):")
        for label, (us, ms) in rows.items():
            design = "no orbit" if ms is None else f"{ms:8.1f} ms/design"
            if ms is not None and base_ms is not None:
                design += f" ({ms / base_ms:5.2f}x)"
            print(f"  {label:24s} {us:7.3f} us/RHS ({us / base_us:5.2f}x)   {design}")


if __name__ == "__main__":
    main()
