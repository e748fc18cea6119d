"""What the orbit search's rough maps (docs/model.md section 9, "Rough maps far from the fixed point") cost and
change, on every shipped design.

    python tools/rough_maps.py

Prints, for H1 and P1, one period's RHS evaluations at the rough tolerances against the design's (and the end
state's difference); then, for every shipped design (designs/paper, paper-as-printed, walking, examples,
passive_foot), the search with rough maps against the search with every map at the design's tolerance
(``ROUGH_RTOL`` 0): forward maps, RHS evaluations, verdicts, and how far the fixed point and the dominant
eigenvalue moved.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from prosim.analysis import orbit
from prosim.analysis.run import simulate_design
from prosim.config import resolve_design
from prosim.simulate import compiled
from prosim.simulate.system import build_system, solver_settings

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("paper", "paper-as-printed", "walking", "examples", "passive_foot")


def period(system, x, settings) -> tuple[int, np.ndarray]:
    """One period from ``x``: its RHS evaluations and the state it ends at."""
    nfev, d = 0, 0
    for _ in system.domains:
        seg = compiled.integrate_domain(system.domains[d], x, settings)
        nfev += seg.rhs_evaluations
        x, d = seg.x_plus, system.next_domain(d)
    return nfev, x


def counted_run(resolved, rough_rtol: float):
    """``simulate_design`` without metrics with ``orbit.ROUGH_RTOL`` set, and the RHS evaluations it took."""
    real, count = compiled.integrate_domain, [0]

    def counting(*args, **kwargs):
        seg = real(*args, **kwargs)
        count[0] += seg.rhs_evaluations
        return seg

    saved = orbit.ROUGH_RTOL
    compiled.integrate_domain, orbit.ROUGH_RTOL = counting, rough_rtol
    try:
        run = simulate_design(resolved, metrics=False)
    finally:
        compiled.integrate_domain, orbit.ROUGH_RTOL = real, saved
    return run, count[0]


def main() -> int:
    for name in ("H1", "P1"):
        resolved = resolve_design(ROOT / "designs" / "paper" / f"{name}.yaml")
        system, settings = build_system(resolved), solver_settings(resolved)
        x = simulate_design(resolved, metrics=False).orbit.x_star
        exact_nfev, exact_end = period(system, x, settings)
        for rtol in (1e-7, 1e-6, 1e-5):
            rough = dataclasses.replace(settings, rtol=rtol, atol=settings.atol * rtol / settings.rtol)
            nfev, end = period(system, x, rough)
            print(
                f"{name} one period at rtol {rtol:g}: {nfev / exact_nfev:.2f} of the RHS evaluations at "
                f"{settings.rtol:g}; end state off by {np.max(np.abs(end - exact_end)):.1e}"
            )
    shifts, points, changed, saved = [], [], 0, []
    for folder in FOLDERS:
        for path in sorted((ROOT / "designs" / folder).glob("*.yaml")):
            resolved = resolve_design(path)
            rough, rough_nfev = counted_run(resolved, orbit.ROUGH_RTOL)
            exact, exact_nfev = counted_run(resolved, 0.0)
            changed += rough.record.verdict != exact.record.verdict
            saved.append(rough_nfev / exact_nfev)
            line = (
                f"{folder}/{path.stem}: {rough.record.verdict} (exact maps: {exact.record.verdict}); forward maps "
                f"{rough.orbit.newton.forward_maps} ({rough.orbit.newton.rough} rough) against "
                f"{exact.orbit.newton.forward_maps}; RHS evaluations {rough_nfev / exact_nfev:.2f} of the exact "
                "search's"
            )
            if rough.orbit.x_star is not None and exact.orbit.x_star is not None and exact.orbit.eigenvalues.size:
                points.append(float(np.max(np.abs(rough.orbit.x_star - exact.orbit.x_star))))
                shifts.append(abs(rough.orbit.eigenvalues[0] - exact.orbit.eigenvalues[0]))
                line += f"; fixed point moved {points[-1]:.1e}, dominant eigenvalue {shifts[-1]:.1e}"
            print(line)
    print(
        f"{len(saved)} designs: {changed} verdicts changed; RHS evaluations {min(saved):.2f}-{max(saved):.2f} of the "
        f"exact search's; fixed points moved by at most {max(points):.1e}, dominant eigenvalues by at most "
        f"{max(shifts):.1e}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
