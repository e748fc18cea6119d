"""Device metrics, symmetry and robustness margins (docs/metrics.md)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from prosim.analysis import dense
from prosim.analysis.metrics import gait_metrics
from prosim.analysis.record import Effort, JointMetrics, units_of
from prosim.analysis.robustness import hip_push_direction
from prosim.analysis.run import body_mass, simulate_design
from prosim.analysis.trajectory import trajectory_arrays
from prosim.config import resolve_design
from prosim.model._generated import hip_x_jacobian, mass_matrix
from prosim.model.ground import walker_mass
from prosim.model.parameters import GRAVITY
from prosim.simulate import compiled, reference
from tests import tolerances as tol
from tests.physics import design_variant

P1 = Path(__file__).resolve().parents[1] / "designs" / "paper" / "P1.yaml"
H1 = P1.with_name("H1.yaml")


def _p1_with(**changes):
    return design_variant(P1, **changes)


def _metrics(resolved, **kwargs):
    return simulate_design(resolved, **kwargs).record.to_json()["metrics"]


@pytest.fixture(scope="module")
def p1_run():
    return simulate_design(resolve_design(P1))


@pytest.fixture(scope="module")
def h1_run():
    return simulate_design(resolve_design(H1))


def test_symmetry_is_by_the_step_ending_at_each_legs_heel_strike(p1_run):
    """Clinical convention: a leg's step ends at its heel strike, so the prosthetic step stands on the human leg
    (HU) and the human step on the prosthesis (PR). P1's per-leg values against the orbit's steps, and the swing
    knees' peak flexion read from the trajectory at the integrator's steps (the prosthetic knee swings in HU)."""
    run = p1_run
    doc = run.record.to_json()
    sym = doc["metrics"]["symmetry"]
    steps = {s["domain"]: s for s in doc["steps"]}
    assert sym["legs"] == ["human", "prosthesis"]
    assert sym["heel_strike_step_domain"] == ["PR", "HU"], "the human step stands on the prosthesis"
    for key, field in (("heel_strike_step_duration_s", "duration"), ("heel_strike_step_length_m", "length")):
        expected = [steps["PR"][field], steps["HU"][field]]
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
    # P1's prosthetic step (HU, 0.256 s) is the short one: the human step is longer, its index positive
    assert sym["heel_strike_step_duration_s"][0] > sym["heel_strike_step_duration_s"][1]
    assert sym["heel_strike_step_duration_pct"] > 0


def test_symmetry_indices_vanish_for_equal_sides_and_change_sign_with_them(h1_run, p1_run):
    """An index is zero only when both legs are equal (the healthy walker: one step for both legs), its sign
    says which leg is larger, and it is bounded by 200 % (docs/metrics.md)."""
    keys = {
        "heel_strike_step_duration_pct": "heel_strike_step_duration_s",
        "heel_strike_step_length_pct": "heel_strike_step_length_m",
        "swing_knee_flexion_pct": "peak_swing_knee_flexion_rad",
    }
    healthy = h1_run.record.to_json()["metrics"]["symmetry"]
    prosthetic = p1_run.record.to_json()["metrics"]["symmetry"]
    assert healthy["legs"] == ["left", "right"] and healthy["heel_strike_step_domain"] == ["H", "H"]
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
    for key in ("heel_strike_step_duration_pct", "heel_strike_step_length_pct", "swing_knee_flexion_pct"):
        values = [abs(r["symmetry"][key]) for r in rows]
        assert values[0] < values[1] < values[2], (key, values)


def test_prosthetic_knee_and_joint_work_match_the_torques_along_the_steps(p1_run):
    """The metrics integrate power on Hermite sub-steps; the trapezoid on the stored integrator steps (torques
    and rates of trajectory_arrays) is an independent, coarser quadrature of the same work."""
    run = p1_run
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
    k = m["joints"]["prosthetic_knee"]
    assert_allclose(k["positive_work_J"], positive, rtol=tol.WORK_QUADRATURE, atol=0)
    assert_allclose(k["negative_work_J"], negative, rtol=tol.WORK_QUADRATURE, atol=0)
    assert_allclose(m["effort"]["total_absolute_work_J"], total, rtol=tol.WORK_QUADRATURE, atol=0)
    assert "prosthetic_ankle" not in m["joints"], "a passive ankle is not an actuator"


ROLES = {
    "H": ("ankle", "knee", "hip", "knee"),
    "HU": ("ankle", "knee", "hip", "prosthetic_knee"),
    "PR": ("prosthetic_ankle", "prosthetic_knee", "hip", "knee"),
}
"""Which physical joint each coordinate (0 stance ankle, 1 stance knee, 2 hip, 3 swing knee) is, per domain, as
docs/metrics.md states it: written out here, independently of prosim.analysis.joints."""


def _role_peaks(run, outside: bool):
    """Per physical joint, the peaks |u| of the roles it is built from (a coordinate in a step), on the run's own
    fine grid; ``outside`` from the post-impact window on."""
    window = run.resolved.design.limits.post_impact_window
    peaks: dict[str, list[float]] = {}
    for seg, d in zip(run.orbit.trajectory.segments, run.dense, strict=True):
        keep = d.t >= window if outside else np.ones_like(d.t, dtype=bool)
        for j, joint in enumerate(ROLES[seg.domain]):
            peaks.setdefault(joint, []).append(float(np.abs(d.u[keep, j]).max()))
    return peaks


@pytest.mark.parametrize("name", ["h1_run", "p1_run"])
def test_a_physical_joints_peak_is_the_largest_of_its_roles(name, request):
    """``joints.<joint>.peak_torque_Nm`` is the max over the role peaks it is built from (a healthy walker's
    knee: the stance and the swing knee), overall and outside the window; outside <= overall; a coordinate never
    counts for two joints."""
    run = request.getfixturevalue(name)
    joints = run.record.metrics.joints
    overall, outside = _role_peaks(run, False), _role_peaks(run, True)
    expected = {"ankle", "knee", "hip"} | ({"prosthetic_knee"} if name == "p1_run" else set())
    present = {f.name for f in dataclasses.fields(joints) if getattr(joints, f.name) is not None}
    assert present == expected
    for joint in present:
        got = getattr(joints, joint)
        assert got.peak_torque_Nm == max(overall[joint]), joint
        assert got.peak_torque_outside_Nm == max(outside[joint]), joint
        assert got.peak_torque_outside_Nm <= got.peak_torque_Nm, joint
        assert got.peak_positive_power_outside_W <= got.peak_positive_power_W, joint
        assert got.peak_negative_power_outside_W >= got.peak_negative_power_W, joint
    if name == "h1_run":
        assert len(overall["knee"]) == 2, "both knees"


def _per_kg_pairs(record, path=""):
    """Every (path, value, per-kg value) of a record and the records inside it."""
    for f in dataclasses.fields(record):
        value = getattr(record, f.name)
        if dataclasses.is_dataclass(value):
            yield from _per_kg_pairs(value, f"{path}{f.name}.")
        elif f.name.endswith("_per_kg"):
            yield f"{path}{f.name}", getattr(record, f.name.removesuffix("_per_kg")), value


@pytest.mark.parametrize("name", ["h1_run", "p1_run"])
def test_per_kg_is_the_value_over_the_walkers_whole_mass(name, request):
    """Every torque, power and work has a per-kg twin equal to it over the walker's mass (the hip and both legs,
    prosthesis included: prosim.model.ground.walker_mass on the domain's parameters), and its units say so."""
    run = request.getfixturevalue(name)
    m = run.record.metrics
    mass = walker_mass(run.system.domains[0].p)
    assert_allclose(m.body_mass_kg, mass, rtol=tol.ALGEBRA, atol=0, err_msg="body mass")
    assert_allclose(m.body_mass_kg * GRAVITY, run.record.body_weight_N, rtol=tol.ALGEBRA, atol=0, err_msg="weight")
    pairs = list(_per_kg_pairs(m))
    n_joints = sum(getattr(m.joints, f.name) is not None for f in dataclasses.fields(m.joints))
    # per joint: 3 torques, 4 peak powers, 4 works; the effort: 9 works
    assert len(pairs) == 11 * n_joints + 9, [path for path, _, _ in pairs]
    for path, value, per_kg in pairs:
        assert per_kg == value / m.body_mass_kg, path
    for cls in (JointMetrics, Effort):
        for f in dataclasses.fields(cls):
            if f.name.endswith("_per_kg"):
                assert units_of(cls, f.name) == units_of(cls, f.name.removesuffix("_per_kg")) + "/kg", f.name


@pytest.mark.parametrize("name", ["h1_run", "p1_run"])
def test_work_splits_into_positive_and_absorbed_and_the_cost_of_transport(name, request):
    """Per joint: positive >= 0 >= negative (absorbed), positive + negative = net to rounding (not clipped at
    0), absolute = positive - negative; the joints add up to the walker's work; the cost of transport is
    positive work over m g d and never above the absolute-work form."""
    run = request.getfixturevalue(name)
    m = run.record.metrics
    e = m.effort
    joints = [getattr(m.joints, f.name) for f in dataclasses.fields(m.joints) if getattr(m.joints, f.name)]
    for j in joints:
        assert j.positive_work_J >= 0.0 >= j.negative_work_J
        assert j.positive_work_J >= j.net_work_J
        assert_allclose(j.positive_work_J + j.negative_work_J, j.net_work_J, rtol=tol.ALGEBRA, atol=0)
        assert_allclose(j.positive_work_J - j.negative_work_J, j.absolute_work_J, rtol=tol.ALGEBRA, atol=0)
    scale = e.total_absolute_work_J
    for key, kind in (("total_positive_work_J", "positive"), ("total_negative_work_J", "negative")):
        total = sum(getattr(j, f"{kind}_work_J") for j in joints)
        assert_allclose(getattr(e, key), total, rtol=tol.ALGEBRA, atol=0, err_msg=key)
    summed_net = sum(j.net_work_J for j in joints)
    assert_allclose(e.net_joint_work_J, summed_net, rtol=0, atol=tol.ALGEBRA * scale, err_msg="net, to rounding")
    assert any(j.net_work_J < 0.0 for j in joints), "net work is not clipped at 0"
    weight_distance = m.body_mass_kg * GRAVITY * m.distance_m
    assert_allclose(e.cost_of_transport, e.total_positive_work_J / weight_distance, rtol=tol.ALGEBRA, atol=0)
    assert_allclose(
        e.cost_of_transport,
        e.human_cost_of_transport + e.prosthesis_cost_of_transport,
        rtol=tol.ALGEBRA,
        atol=0,
        err_msg="human + prosthesis",
    )
    assert_allclose(e.absolute_work_cost_of_transport, scale / weight_distance, rtol=tol.ALGEBRA, atol=0)
    assert 0.0 < e.cost_of_transport <= e.absolute_work_cost_of_transport
    assert e.human_cost_of_transport <= e.human_absolute_work_cost_of_transport
    assert e.prosthesis_cost_of_transport <= e.prosthesis_absolute_work_cost_of_transport
    if name == "h1_run":
        assert e.prosthesis_positive_work_J == 0.0 and e.prosthesis_cost_of_transport == 0.0


def test_the_hip_push_changes_the_hip_speed_by_an_impulse_at_the_hip(p1_run):
    """The push direction of the robustness margin: J dq = 1 m/s exactly, and M dq is along J^T (a horizontal
    impulse at the hip, nothing else), at P1's fixed point."""
    x, p = p1_run.orbit.x_star, p1_run.system.domains[0].p
    direction = hip_push_direction(x, p)
    J = hip_x_jacobian(x[:4], p)
    assert_allclose(J @ direction, 1.0, rtol=tol.ALGEBRA, atol=0, err_msg="J dq")
    impulse = mass_matrix(x[:4], p) @ direction
    assert_allclose(impulse, (impulse @ J) / (J @ J) * J, rtol=0, atol=tol.ALGEBRA * np.abs(impulse).max())


WORK_KEYS = (
    ("effort", "net_joint_work_J"),
    ("effort", "total_absolute_work_J"),
    ("effort", "human_absolute_work_J"),
    ("effort", "prosthesis_absolute_work_J"),
    ("joints.prosthetic_knee", "positive_work_J"),
    ("joints.prosthetic_knee", "negative_work_J"),
)
"""The metrics' work integrals (docs/metrics.md), by (group, key); a healthy walker has no prosthetic knee."""


@pytest.fixture(scope="module", params=["H1", "P1"])
def orbit_run(request):
    return simulate_design(resolve_design(P1.with_name(f"{request.param}.yaml")))


def _work(m):
    """The work integrals of a metrics document or record (``GaitMetrics``), by (group, key)."""
    if not isinstance(m, dict):
        m = dataclasses.asdict(m)
    out = {}
    for group, key in WORK_KEYS:
        node = m
        for part in group.split("."):
            node = node.get(part) or {}
        if node:
            out[group, key] = node[key]
    return out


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
        window = run.resolved.design.limits.post_impact_window
        return _work(gait_metrics(run.system, run.orbit.trajectory, mass, fine, window))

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
            name = ROLES[seg.domain][joint]
            owner = "prosthesis" if name.startswith("prosthetic") else "human"
            dense[("effort", f"{owner}_absolute_work_J")] += absolute[joint]
            if name == "prosthetic_knee":  # stance in PR, swing in HU
                pk = power[:, joint]
                dense[("joints.prosthetic_knee", "positive_work_J")] += np.trapezoid(np.maximum(pk, 0.0), t)
                dense[("joints.prosthetic_knee", "negative_work_J")] += np.trapezoid(np.minimum(pk, 0.0), t)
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


def test_a_recovery_the_ground_could_not_give_is_not_survived():
    """walking/S1 keeps its limits, so its margins judge every step of a recovery against them: +5 rad/s on dq0
    comes back to the orbit only if the ground pulls on the stance foot (a review measured -2017 N), so the
    judged dq0+ margin is below the dynamics-only one, which survives the whole range. H1 breaks a limit itself:
    its margins are its dynamics' alone, and say so."""
    from prosim.analysis.robustness import robustness_margins
    from prosim.analysis.run import simulate_design
    from prosim.config import resolve_design
    from prosim.simulate.engines import get_engine

    root = Path(__file__).resolve().parents[1] / "designs"
    run = simulate_design(resolve_design(root / "walking" / "S1.yaml"), robustness=True)
    judged = run.record.metrics.robustness
    assert judged.limits_judged and run.record.verdict == "stable"
    dynamics = robustness_margins(run.system, run.orbit, run.settings, get_engine("compiled").step)
    assert not dynamics.limits_judged and dynamics.dq0_plus_rad_per_s.at_least
    assert not judged.dq0_plus_rad_per_s.at_least and judged.dq0_plus_rad_per_s.value < 1.0
    for name in ("dq0_minus_rad_per_s", "dq1_plus_rad_per_s", "step_down_m", "hip_push_plus_m_per_s"):
        assert getattr(judged, name).value <= getattr(dynamics, name).value, name  # the limits only shrink them
    h1 = simulate_design(resolve_design(root / "paper" / "H1.yaml"), robustness=True)
    assert h1.record.verdict == "infeasible" and not h1.record.metrics.robustness.limits_judged
