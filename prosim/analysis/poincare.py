"""The Poincare map on the post-impact section (docs/model.md section 9): one period of the hybrid system from a
section point back to the section.

The section is the set of post-impact states at the start of the first domain (HU for a prosthetic walker).
On it q0 follows from h(q) = 0, so the map acts on the reduced coordinates
z = (q1, q2, q3, dq0, dq1, dq2, dq3) (7,). Its fixed point and eigenvalues: prosim.analysis.orbit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from prosim.model.impact import section_stance_angle
from prosim.simulate.engines import StepFunction
from prosim.simulate.results import Fall, HybridTrajectory
from prosim.simulate.system import HybridSystem, SolverSettings


def reduce_state(x: np.ndarray) -> np.ndarray:
    """z (7,) from a post-impact state x (8,): drop q0."""
    return np.concatenate((x[1:4], x[4:8]))


def expand_state(z: np.ndarray, system: HybridSystem) -> np.ndarray:
    """The post-impact state x (8,) on the section from z (7,): q0 solves h(q) = 0 in (-pi/2, pi/2)."""
    q0 = section_stance_angle(z[:3], system.domains[0].p)
    return np.concatenate(([q0], z[:3], z[3:]))


@dataclass(frozen=True)
class MapResult:
    """One application of the Poincare map: the next section point, or the fall that stopped it."""

    z_next: np.ndarray | None
    trajectory: HybridTrajectory

    @property
    def fall(self) -> Fall | None:
        return self.trajectory.fall


def run_cycle(
    system: HybridSystem, x0: np.ndarray, settings: SolverSettings, step: StepFunction, start: int = 0
) -> HybridTrajectory:
    """Integrate once around the domain cycle from ``x0`` at the start of domain ``start``."""
    segments = []
    x, d = x0, start
    for _ in system.domains:
        seg = step(system.domains[d], x, settings)
        segments.append(seg)
        if not seg.struck:
            break
        assert seg.x_plus is not None  # a strike has its post-impact state
        x, d = seg.x_plus, system.next_domain(d)
    return HybridTrajectory(tuple(segments))


def poincare_map(system: HybridSystem, z: np.ndarray, settings: SolverSettings, step: StepFunction) -> MapResult:
    """P(z): from the section around the whole cycle back to the section."""
    traj = run_cycle(system, expand_state(z, system), settings, step)
    last = traj.segments[-1]
    if not last.struck:
        return MapResult(None, traj)
    assert last.x_plus is not None  # a strike has its post-impact state
    return MapResult(reduce_state(last.x_plus), traj)


__all__ = ["MapResult", "expand_state", "poincare_map", "reduce_state", "run_cycle"]
