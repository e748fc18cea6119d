"""Device metrics, symmetry and robustness margins (docs/metrics.md)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from prosim.analysis import dense
from prosim.analysis.metrics import _owner, gait_metrics
from prosim.analysis.run import body_mass, simulate_design
from prosim.analysis.trajectory import trajectory_arrays
from prosim.config import resolve_design
from prosim.simulate import compiled, reference
from tests import tolerances as tol
from tests.physics import design_variant

P1 = Path(__file__).resolve().parents[1] / "designs" / "paper" / "P1.yaml"
H1 = P1.with_name("H1.yaml")


def _p1_with(**changes):
    return design_variant(P1, **changes)


def _metrics(resolved, **kwargs):
    return simulate_design(resolved, **kwargs).record.to_json()["metrics"]


def test_symmetry_sides_are_the_orbits_steps_and_swing_knees():
    """P1's per-side values (human, prosthesis) against the orbit's steps and the swing knees' peak flexion read
    from the trajectory at the integrator's steps (the prosthetic knee swings in HU, the human one in PR)."""
    run = simulate_design(resolve_design(P1))
    doc = run.record.to_json()
    sym = doc["metrics"]["symmetry"]
    steps = {s["stance_leg"]: s for s in doc["steps"]}
    assert sym["sides"] == ["human", "prosthesis"]
    for key, field in (("step_duration_s", "duration"), ("step_length_m", "length")):
        expected = [steps["human"][field], steps["prosthesis"][field]]
        assert_allclose(sym[key], expected, rtol=tol.ALGEBRA, atol=0, err_msg=key)
    arrays = trajectory_arrays(run.system, run.orbit.trajectory, run.engine)
    names = list(arrays["domain_names"])
    flexion = {name: -arrays["state"][arrays["domain"] == names.index(name), 3].min() for name in ("PR", "HU")}
    assert_allclose(
        sym["peak_swing_knee_flexion_rad"],
        [flexion["PR"], flexion["HU"]],
        rtol=tol.WORK_QUADRATURE,
        atol=0,
        err_msg="human knee (swings in PR), prosthetic knee (swings in HU)",
    )


def test_symmetry_indices_vanish_for_equal_sides_and_change_sign_with_them():
    """An index is zero only when both sides are equal (the healthy walker: one step for both legs), its sign
    says which side is larger, and it is bounded by 200 % (docs/metrics.md)."""
    keys = {"step_duration_pct": "step_duration_s", "step_length_pct": "step_length_m"}
    keys["swing_knee_flexion_pct"] = "peak_swing_knee_flexion_rad"
    healthy = _metrics(resolve_design(H1))["symmetry"]
    prosthetic = _metrics(resolve_design(P1))["symmetry"]
    for index, sides in keys.items():
        assert healthy[index] == 0.0 and healthy[sides][0] == healthy[sides][1], index
        first, second = prosthetic[sides]
        assert np.sign(prosthetic[index]) == np.sign(first - second) != 0, (index, prosthetic[index], first, second)
        assert abs(prosthetic[index]) < 200.0, index


def test_a_heavier_prosthesis_makes_the_gait_more_asymmetric():
    """Heavier prosthetic shank (3.5, 5.5, 7.5 kg): every index grows in magnitude, monotonically."""
    rows = [
        _metrics(_p1_with(prosthesis__shank={"mass": m, "length": 0.436, "com": 0.5, "inertia": 0.0}))
        for m in (3.5, 5.5, 7.5)
    ]
    for key in ("step_duration_pct", "step_length_pct", "swing_knee_flexion_pct"):
        values = [abs(r["symmetry"][key]) for r in rows]
        assert values[0] < values[1] < values[2], (key, values)


def test_prosthetic_knee_and_joint_work_match_the_torques_along_the_steps():
    """The metrics integrate power on Hermite sub-steps; the trapezoid on the stored integrator steps (torques
    and rates of trajectory_arrays) is an independent, coarser quadrature of the same work."""
    run = simulate_design(resolve_design(P1))
    m = run.record.to_json()["metrics"]
    arrays = trajectory_arrays(run.system, run.orbit.trajectory, run.engine)
    t, u, x, seg = arrays["time"], arrays["torque"], arrays["state"], arrays["segment"]
    names = list(arrays["domain_names"])
    positive = negative = total = 0.0
    for s in np.unique(seg):
        rows = seg == s
        knee = 3 if names[arrays["domain"][rows][0]] == "HU" else 1  # the prosthetic knee: swing, then stance
        power = u[rows] * x[rows, 4:]
        positive += np.trapezoid(np.maximum(power[:, knee], 0.0), t[rows])
        negative += np.trapezoid(np.minimum(power[:, knee], 0.0), t[rows])
        total += np.trapezoid(np.abs(power).sum(axis=1), t[rows])
    k = m["prosthetic_knee"]
    assert_allclose(k["positive_work_J"], positive, rtol=tol.WORK_QUADRATURE, atol=0)
    assert_allclose(k["negative_work_J"], negative, rtol=tol.WORK_QUADRATURE, atol=0)
    assert_allclose(m["effort"]["total_absolute_work_J"], total, rtol=tol.WORK_QUADRATURE, atol=0)
    assert "prosthetic_ankle" not in m, "a passive ankle is not an actuator"


WORK_KEYS = (
    ("effort", "net_joint_work_J"),
    ("effort", "total_absolute_work_J"),
    ("effort", "human_absolute_work_J"),
    ("effort", "prosthesis_absolute_work_J"),
    ("prosthetic_knee", "positive_work_J"),
    ("prosthetic_knee", "negative_work_J"),
)
"""The metrics' work integrals (docs/metrics.md); a healthy walker has no prosthetic knee."""


@pytest.fixture(scope="module", params=["H1", "P1"])
def orbit_run(request):
    return simulate_design(resolve_design(P1.with_name(f"{request.param}.yaml")))


def _work(m):
    """The work integrals of a metrics document or record (``GaitMetrics``), by (group, key)."""
    if not isinstance(m, dict):
        m = {k: v for k, v in dataclasses.asdict(m).items() if v is not None}
    return {(group, key): m[group][key] for group, key in WORK_KEYS if group in m}


def _assert_work_close(got, expected, tolerance, what):
    """Each work integral within ``tolerance`` times the period's total absolute work (J): the net work and a
    small joint's work are differences or small parts of it, so their own size is no scale."""
    scale = expected[("effort", "total_absolute_work_J")]
    for key, value in expected.items():
        assert_allclose(got[key], value, rtol=0, atol=tolerance * scale, err_msg=f"{what}: {key}")


def test_work_integrals_are_converged_in_the_hermite_sub_steps(orbit_run, monkeypatch):
    """Doubling the sub-steps (dense.SUBDIVISIONS, 8 to 16) barely changes the work (tolerances.WORK_SUBSTEPS
    says why not to 1e-6)."""
    run = orbit_run
    mass = body_mass(run.system)

    def work(subdivisions):
        monkeypatch.setattr(dense, "SUBDIVISIONS", subdivisions)
        fine = dense.period_dense(run.system, run.orbit.trajectory, compiled.contact_along)
        return _work(gait_metrics(run.system, run.orbit.trajectory, mass, fine))

    eight = work(8)
    assert eight == _work(run.record.to_json()["metrics"]), "8 is the metrics' own setting"
    _assert_work_close(work(16), eight, tol.WORK_SUBSTEPS, "16 against 8 sub-steps")


def test_work_integrals_match_the_integrators_dense_output(orbit_run):
    """The engines do not expose their dense output, so the period is integrated again with solve_ivp on the
    reference closed loop (same method, tolerances and largest step, hence the same steps), and the power is
    integrated on its DOP853 interpolant, 64 trapezoid points a step; the torques there from the compiled
    closed loop (equal to the reference one to 1e-10, test_engines)."""
    run = orbit_run
    s = run.settings
    names = [d.name for d in run.system.domains]
    dense = dict.fromkeys(_work(run.record.to_json()["metrics"]), 0.0)
    for seg in run.orbit.trajectory.segments:
        domain = run.system.domains[names.index(seg.domain)]

        def rhs(t, x, domain=domain, p0=seg.step):
            return np.concatenate((x[4:], reference.closed_loop_along(domain, x[None], p0)[1][0]))

        sol = solve_ivp(
            rhs, (0.0, seg.t[-1]), seg.x[0], s.method, rtol=s.rtol, atol=s.atol, max_step=s.max_step, dense_output=True
        )
        assert_allclose(sol.y[:, -1], seg.x_minus, rtol=0, atol=tol.ENGINE_STATE * 10, err_msg="the strike state")
        fraction = np.linspace(0.0, 1.0, 65)[:-1]
        t = np.concatenate([*(a + fraction * (b - a) for a, b in zip(sol.t[:-1], sol.t[1:], strict=True)), sol.t[-1:]])
        x = sol.sol(t).T
        power = compiled.closed_loop_along(domain, x, seg.step)[0] * x[:, 4:]
        absolute = np.trapezoid(np.abs(power), t, axis=0)
        dense[("effort", "net_joint_work_J")] += np.trapezoid(power.sum(axis=1), t)
        dense[("effort", "total_absolute_work_J")] += absolute.sum()
        for joint in range(4):
            owner = "prosthesis" if _owner(run.system, domain, joint) == "prosthesis" else "human"
            dense[("effort", f"{owner}_absolute_work_J")] += absolute[joint]
            if owner == "prosthesis" and joint in (1, 3):  # the prosthetic knee: stance in PR, swing in HU
                dense[("prosthetic_knee", "positive_work_J")] += np.trapezoid(np.maximum(power[:, joint], 0.0), t)
                dense[("prosthetic_knee", "negative_work_J")] += np.trapezoid(np.minimum(power[:, joint], 0.0), t)
    _assert_work_close(_work(run.record.to_json()["metrics"]), dense, tol.WORK_DENSE, "Hermite against dense output")


@pytest.mark.slow
def test_robustness_margins_shrink_towards_the_fall_boundary():
    """hip_velocity_scale from 2.5 down towards 1.9, where S1 stops walking (docs/model.md section 8.3): the smallest
    velocity margin shrinks monotonically (bisection resolution 0.04 rad/s)."""
    margins = [
        _metrics(_p1_with(controller__hip_velocity_scale=c), robustness=True)["robustness"] for c in (2.5, 2.2, 2.0)
    ]
    values = [m["smallest_velocity_margin_rad_per_s"] for m in margins]
    assert values[0] > values[1] > values[2], values
    steps_down = [m["step_down_m"]["value"] for m in margins]
    assert steps_down[0] >= steps_down[1] >= steps_down[2] > 0.05, steps_down
