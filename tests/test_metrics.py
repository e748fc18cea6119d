"""Device metrics, symmetry and robustness margins (docs/metrics.md)."""

from __future__ import annotations

from pathlib import Path

import pytest
from numpy.testing import assert_allclose

from prosim.analysis.run import result_document, simulate_design
from prosim.config import resolve_design
from tests import tolerances as tol
from tests.physics import design_variant

P1 = Path(__file__).resolve().parents[1] / "designs" / "paper" / "P1.yaml"
H1 = P1.with_name("H1.yaml")


def _p1_with(**changes):
    return design_variant(P1, **changes)


def _metrics(resolved, **kwargs):
    return result_document(simulate_design(resolved, **kwargs))["metrics"]


def test_healthy_symmetry_indices_are_zero():
    sym = _metrics(resolve_design(H1))["symmetry"]
    for key in ("step_duration_pct", "step_length_pct", "swing_knee_flexion_pct"):
        assert_allclose(sym[key], 0.0, rtol=0, atol=tol.ALGEBRA, err_msg=key)


def test_a_heavier_prosthesis_makes_the_gait_more_asymmetric():
    """Heavier prosthetic shank (3.5, 5.5, 7.5 kg): every index grows in magnitude, monotonically."""
    rows = [
        _metrics(_p1_with(prosthesis__shank={"mass": m, "length": 0.436, "com": 0.5, "inertia": 0.0}))
        for m in (3.5, 5.5, 7.5)
    ]
    for key in ("step_duration_pct", "step_length_pct", "swing_knee_flexion_pct"):
        values = [abs(r["symmetry"][key]) for r in rows]
        assert values[0] < values[1] < values[2], (key, values)


def test_prosthetic_knee_requirements_are_consistent():
    m = _metrics(resolve_design(P1))
    k = m["prosthetic_knee"]
    assert_allclose(k["net_work_J"], k["positive_work_J"] + k["negative_work_J"], rtol=tol.ALGEBRA, atol=0)
    assert k["positive_work_J"] >= 0.0 >= k["negative_work_J"]
    assert k["energy_with_ideal_regeneration_J"] <= k["energy_without_regeneration_J"]
    assert 0.0 < k["rms_torque_Nm"] <= k["peak_torque_Nm"]
    assert k["peak_negative_power_W"] <= 0.0 <= k["peak_positive_power_W"]
    assert "prosthetic_ankle" not in m, "a passive ankle is not an actuator"
    assert m["effort"]["prosthesis_absolute_work_J"] > 0.0


@pytest.mark.slow
def test_robustness_margins_shrink_towards_the_fall_boundary():
    """hip_velocity_scale from 2.5 down towards 1.9, where S1 stops walking (spec 8.3): the smallest
    velocity margin shrinks monotonically (bisection resolution 0.04 rad/s)."""
    margins = [
        _metrics(_p1_with(controller__hip_velocity_scale=c), robustness=True)["robustness"] for c in (2.5, 2.2, 2.0)
    ]
    values = [m["smallest_velocity_margin_rad_per_s"] for m in margins]
    assert values[0] > values[1] > values[2], values
    steps_down = [m["step_down_m"]["value"] for m in margins]
    assert steps_down[0] >= steps_down[1] >= steps_down[2] > 0.05, steps_down
