"""Run the 12 paper designs and compare their fixed points with the paper's Fig. 5a (spec 10.1).

    python tools/fig5a_table.py [--engine compiled|reference]

Prints, per design: the verdict (and reason), the spectral radius, and the distance of the fixed point from
Fig. 5a's column of the same name: the largest absolute difference of the angles (rad) and of the velocities
(rad/s). Fig. 5a has no column for the paper-as-printed designs' fall; they are compared with nothing.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from prosim.analysis.run import simulate_design
from prosim.config import resolve_design

ROOT = Path(__file__).resolve().parents[1]
FIG5A = {  # post-impact fixed points, q then dq (rad, rad/s), spec section 10.1
    "P1": [-0.388, 0.011, -2.521, -0.249, 2.597, -1.854, -0.806, -1.344],
    "P2": [-0.422, -0.064, -2.412, -0.366, 14.707, -20.070, 4.857, 2.145],
    "P3": [-0.305, -0.174, -2.490, -0.387, 21.433, -29.016, 8.603, 0.852],
    "P4": [-0.370, -0.015, -2.477, -0.180, 4.286, -4.624, -0.089, -2.631],
    "H1": [-0.366, -0.006, -2.540, -0.247, 3.961, -3.990, 0.329, -0.654],
    "H2": [-0.410, -0.066, -2.432, -0.366, 10.904, -14.556, 3.238, -1.748],
    "H3": [-0.343, -0.153, -2.362, -0.264, 17.388, -23.598, 5.925, -3.221],
    "H4": [-0.326, 0.014, -2.611, -0.182, 1.093, 0.001, -0.519, -0.164],
}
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
