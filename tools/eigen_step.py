"""How the finite-difference step of the eigenvalues was chosen (prosim.analysis.orbit.FD_STEP, docs/model.md
section 9): Arnoldi's dominant eigenvalue at a design's fixed point and how far it moves when the fixed point
moves by 1e-11 (what two search paths leave between their fixed points), for several steps.

    python tools/eigen_step.py [DESIGN ...]          # default: designs/walking/S1.yaml, paper/P2, paper/H1
    python tools/eigen_step.py --fresh [DESIGN ...]  # the reported one against a fresh full 7 x 7 Jacobian's

A step too small turns the adaptive integrator's step-sequence changes between nearby points into eigenvalue
noise (the spread); a step too large adds truncation (the modulus drifting from step to step).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from prosim.analysis.orbit import FD_STEP, _sorted_eigenvalues, map_eigenvalues, map_jacobian
from prosim.analysis.poincare import reduce_state
from prosim.analysis.run import simulate_design
from prosim.config import resolve_design
from prosim.simulate.engines import get_engine

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ("designs/walking/S1.yaml", "designs/paper/P2.yaml", "designs/paper/H1.yaml")
STEPS = (1e-6, 1e-5, 1e-4, 3e-4)
MOVE = 1e-11
MOVES = 4


FRESH = (
    "designs/paper/H1.yaml", "designs/paper/H2.yaml", "designs/paper/H3.yaml", "designs/paper/H4.yaml",
    "designs/paper/P1.yaml", "designs/paper/P2.yaml", "designs/paper/P3.yaml", "designs/paper/P4.yaml",
    "designs/walking/S1.yaml", "designs/walking/S2.yaml", "designs/passive_foot/S3.yaml",
)  # fmt: skip


def fresh(names: list[str]) -> int:
    """The reported dominant eigenvalue against a fresh full central-difference Jacobian's at the same point, and
    how far the fresh one moves when its step is halved or doubled (its own noise floor)."""
    step = get_engine("compiled").step
    print(f"{'design':30s} {'reported |lambda_1|':>20s} {'|reported - fresh|':>19s} {'fresh spread':>13s}")
    for name in names or FRESH:
        run = simulate_design(resolve_design(ROOT / name), metrics=False)
        z = reduce_state(run.orbit.x_star)

        def dominant(h: float, run=run, z=z) -> complex:
            return complex(_sorted_eigenvalues(map_jacobian(run.system, z, run.settings, step, h=h))[0])

        full = dominant(FD_STEP)
        spread = max(abs(dominant(k * FD_STEP) - full) for k in (0.5, 2.0))
        reported = complex(run.orbit.eigenvalues[0])
        print(f"{name:30s} {abs(reported):20.9f} {abs(reported - full):19.1e} {spread:13.1e}")
    return 0


def main(argv: list[str]) -> int:
    if argv[:1] == ["--fresh"]:
        return fresh(argv[1:])
    step = get_engine("compiled").step
    print(f"{'design':28s} {'step':>7s} {'|lambda_1| at z*':>18s} {'spread over 1e-11 moves':>24s}")
    for name in argv or DEFAULT:
        run = simulate_design(resolve_design(ROOT / name), metrics=False)
        z = reduce_state(run.orbit.x_star)
        for h in STEPS:
            rng = np.random.default_rng(1)  # the same moves for every step
            moved = [z + MOVE * rng.standard_normal(7) * (k > 0) for k in range(MOVES)]
            moduli = [abs(map_eigenvalues(run.system, m, run.settings, step, h=h).eigenvalues[0]) for m in moved]
            print(f"{name:28s} {h:7.0e} {moduli[0]:18.9f} {max(moduli) - min(moduli):24.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
