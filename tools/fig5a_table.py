"""Run the 12 paper designs and compare their fixed points with the paper's Fig. 5a (docs/model.md section 10.1).

    python tools/fig5a_table.py [--engine compiled|reference]

Prints, per design: the verdict (and reason), the spectral radius, and the distance of the fixed point from
Fig. 5a's column of the same name: the largest absolute difference of the angles (rad) and of the velocities
(rad/s). Fig. 5a has no column for the paper-as-printed designs' fall; they are compared with nothing.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from prosim.analysis.run import simulate_design
from prosim.config import resolve_design

ROOT = Path(__file__).resolve().parents[1]
FIG5A = json.loads((ROOT / "tests" / "data" / "paper_fig5a.json").read_text())["fixed_points"]
"""Post-impact fixed points, q then dq (rad, rad/s), docs/model.md section 10.1 (the golden data of the tests)."""
DESIGNS = [f"paper/{k}{i}" for k in "HP" for i in range(1, 5)] + [f"paper-as-printed/P{i}" for i in range(1, 5)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", default="compiled")
    args = ap.parse_args(argv)
    head = f"{'design':24s} {'verdict':22s} {'radius':>8s} "
    print(head + f"{'d q0 (rad)':>10s} {'max|dq| rad':>11s} {'max|ddq| rad/s':>15s}")
    for name in DESIGNS:
        run = simulate_design(resolve_design(ROOT / "designs" / f"{name}.yaml"), args.engine)
        o = run.orbit
        verdict = o.verdict + (f" ({o.reason})" if o.reason else "")
        radius = f"{o.spectral_radius:8.4f}" if o.spectral_radius is not None else f"{'-':>8s}"
        if o.x_star is not None:
            ref = np.array(FIG5A[Path(name).name])
            d = o.x_star - ref
            cols = f"{d[0]:+10.3f} {np.abs(d[:4]).max():11.3f} {np.abs(d[4:]).max():15.3f}"
        else:
            cols = f"{'-':>10s} {'-':>11s} {'-':>15s}"
        print(f"{name:24s} {verdict:22s} {radius} {cols}")


if __name__ == "__main__":
    main()
