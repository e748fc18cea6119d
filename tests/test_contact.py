"""The ground's force on the stance foot and its impulse at a strike (prosim.analysis.contact): the centre of
mass terms against finite differences, statics, Newton along real orbits, momentum over a period, the impact's
own multiplier."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from prosim.analysis.contact import (
    POST_IMPACT_WINDOW,
    StanceContact,
    center_of_pressure,
    contact_summary,
    ground_reaction,
    period_contact,
    required_friction,
    strike_impulse,
)
from prosim.analysis.dense import period_dense
from prosim.analysis.run import simulate_design
from prosim.config import resolve_design
from prosim.model import _generated as gen
from prosim.model.impact import impact_velocity
from prosim.model.parameters import total_mass
from prosim.simulate.engines import get_engine
from tests import tolerances as tol
from tests.physics import ASYMMETRIC, angles, assert_momentum_balance, central_difference, params, rates

DESIGNS = Path(__file__).resolve().parents[1] / "designs"


def _links(q, p):
    """The hip and the four links' centres of mass (5, 2) and their masses (5,), from the joints and the com
    fractions (from the proximal joint: the knee for a calf, the hip for a thigh)."""
    foot, knee, hip, nknee, nfoot = np.vstack(([0.0, 0.0], gen.joint_points(q, p)))
    c_sc, c_st, c_wt, c_wc = p[3], p[7], p[11], p[15]
    points = np.array(
        [
            hip,
            knee + c_sc * (foot - knee),
            hip + c_st * (knee - hip),
            hip + c_wt * (nknee - hip),
            nknee + c_wc * (nfoot - nknee),
        ]
    )
    return points, p[[0, 1, 5, 9, 13]]


@given(q=angles, p=params)
def test_com_position_is_the_mass_weighted_mean_of_the_links(q, p):
    points, masses = _links(q, p)
    assert_allclose(masses.sum(), total_mass(p), rtol=tol.ALGEBRA, atol=0, err_msg="the masses counted")
    expected = masses @ points / masses.sum()
    assert_allclose(gen.com_position(q, p), expected, rtol=tol.ALGEBRA, atol=tol.ALGEBRA, err_msg="com_position")


@given(q=angles, dq=rates, p=params)
def test_com_jacobian_and_curvature_match_finite_differences(q, dq, p):
    J = central_difference(lambda s: gen.com_position(s, p), q, 1e-6)
    assert_allclose(gen.com_jacobian(q, p), J, rtol=tol.FD_FIRST, atol=tol.FD_FIRST, err_msg="com_jacobian")

    def second(h):  # d^2/ds^2 com(q + s dq) at s = 0
        return (gen.com_position(q + h * dq, p) - 2 * gen.com_position(q, p) + gen.com_position(q - h * dq, p)) / h**2

    h = 2e-4 / max(1.0, np.abs(dq).max())
    fd = (4 * second(h / 2) - second(h)) / 3  # Richardson: truncation O(h^4)
    assert_allclose(
        gen.com_curvature(q, dq, p), fd, rtol=tol.FD_SECOND, atol=tol.FD_SECOND * (1 + dq @ dq), err_msg="curvature"
    )


@given(q=angles, p=params)
def test_a_walker_held_still_presses_with_its_weight_under_its_centre_of_mass(q, p):
    """dq = 0, ddq = 0: F = (0, m g); the ankle torque that holds it is u0 = G0 = dV/dq0 (M ddq + bias = u),
    and the centre of pressure it implies lies under the centre of mass (the sign of ``center_of_pressure``)."""
    zero = np.zeros(4)
    fx, fz = ground_reaction(q, zero, zero, p)
    weight = total_mass(p) * p[17]
    assert fx.shape == fz.shape == ()
    assert_allclose([fx, fz], [0.0, weight], rtol=tol.ALGEBRA, atol=tol.ALGEBRA * weight, err_msg="statics")
    u0 = gen.gravity(q, p)[0]
    cop = center_of_pressure(np.array([u0]), np.array([fz]))[0]
    x_com = gen.com_position(q, p)[0]
    assert_allclose(cop, x_com, rtol=tol.ALGEBRA, atol=tol.ALGEBRA, err_msg="centre of pressure under the com")
    if x_com > 0.01:  # leaning forward: held by a plantarflexing (negative) torque, the pressure ahead
        assert u0 < 0 and cop > 0


def test_ground_reaction_keeps_the_samples_shape():
    rng = np.random.default_rng(0)
    p = ASYMMETRIC
    q = np.array([-0.3, -0.2, -2.6, -0.4]) + 0.1 * rng.standard_normal((3, 5, 4))
    dq, ddq = rng.standard_normal((3, 5, 4)), rng.standard_normal((3, 5, 4))
    fx, fz = ground_reaction(q, dq, ddq, p)
    assert fx.shape == fz.shape == (3, 5)
    one = ground_reaction(q[2, 1], dq[2, 1], ddq[2, 1], p)
    assert_allclose([fx[2, 1], fz[2, 1]], one, rtol=0, atol=0, err_msg="a sample on its own")


def test_friction_and_centre_of_pressure_where_the_ground_would_pull():
    fx, fz, u0 = np.array([30.0, 30.0, -30.0]), np.array([100.0, 0.0, -100.0]), np.array([-50.0, -50.0, -50.0])
    assert_allclose(required_friction(fx, fz), [0.3, np.inf, np.inf], rtol=tol.ALGEBRA, atol=0)
    assert_allclose(center_of_pressure(u0, fz), [0.5, np.nan, np.nan], rtol=tol.ALGEBRA, atol=0)


def _contact(t, fz, height=None):
    n = t.size
    zero = np.zeros(n)
    fx = 0.1 * np.abs(fz)
    height = zero if height is None else height
    return StanceContact(
        "HU", t, fx, fz, required_friction(fx, fz), center_of_pressure(-0.05 * fz, fz), zero, height, zero + 0.3
    )


def test_summary_measures_time_below_zero_between_the_samples():
    """Fz = 1000 (t - 0.3) N on [0, 1] s, sampled where no sample falls on the zero: 30 % of the step pulls;
    outside a window of 0.1 s, 0.2 of the remaining 0.9 s."""
    t = np.linspace(0.0, 1.0, 8)
    c = _contact(t, 1000.0 * (t - 0.3), height=-0.01 * np.sin(np.pi * t))
    s = contact_summary(c, window=0.1)
    assert_allclose(s.nonpositive_fraction, 0.3, rtol=tol.ALGEBRA, atol=tol.ALGEBRA)
    assert_allclose(s.nonpositive_fraction_outside, 0.2 / 0.9, rtol=tol.ALGEBRA, atol=tol.ALGEBRA)
    assert s.min_fz == -300.0 and s.min_fz_outside == 1000.0 * (t[1] - 0.3)
    assert_allclose(s.max_friction, 0.1, rtol=tol.ALGEBRA, atol=0)  # only where Fz > 0
    assert_allclose(s.cop_range, (0.05, 0.05), rtol=tol.ALGEBRA, atol=0)
    assert_allclose(s.max_penetration, 0.01 * np.sin(np.pi * t[3]), rtol=tol.ALGEBRA, atol=0)
    assert s.liftoff_speed == 0.3 and s.window == 0.1 and s.strike is None
    pushed = contact_summary(_contact(t, 500.0 + t))
    assert pushed.nonpositive_fraction == 0.0 and pushed.nonpositive_fraction_outside == 0.0
    assert pushed.window == POST_IMPACT_WINDOW


def _period_contact(run, traj):
    """The contact along ``traj`` from the run's engine's contact kernel on the fine grid."""
    return period_contact(run.system, traj, period_dense(run.system, traj, get_engine(run.engine).contact_along))


@pytest.fixture(scope="module", params=["H1", "P1"])
def orbit(request):
    """(system, one period of the design's orbit, its contact along the compiled engine's closed loop)."""
    run = simulate_design(resolve_design(DESIGNS / "paper" / f"{request.param}.yaml"))
    assert run.orbit.verdict == "stable" and run.orbit.trajectory is not None
    traj = run.orbit.trajectory
    return run.system, traj, _period_contact(run, traj)


def test_force_is_mass_times_the_centre_of_mass_acceleration_plus_weight(orbit):
    """Newton for the whole walker along each step. The step is integrated again (DOP853, rtol 1e-12, the
    engine's closed loop); at its states the force from the closed-loop accelerations must be m (a_com + g e_z)
    with a_com the second central difference of com_position along that solution, and the dense grid's force
    (the engine's steps, Hermite sub-steps) must match it to the interpolation's accuracy."""
    system, traj, contact = orbit
    closed_loop_along = get_engine("compiled").closed_loop_along
    for seg, c in zip(traj.segments, contact.stance, strict=True):
        dom = next(d for d in system.domains if d.name == seg.domain)

        def rhs(t, x, dom=dom, seg=seg):
            return np.concatenate((x[4:], closed_loop_along(dom, x[None], seg.step)[1][0]))

        sol = solve_ivp(rhs, (0.0, seg.duration), seg.x[0], method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
        h = 2e-5
        pick = np.flatnonzero((c.t > 2 * h) & (c.t < seg.duration - 2 * h))[::3]
        ts = c.t[pick]

        def second(k, sol=sol, dom=dom, ts=ts):  # the com's second central difference with step k
            com = [np.array([gen.com_position(sol.sol(t)[:4], dom.p) for t in ts + d]) for d in (-k, 0.0, k)]
            return (com[0] - 2 * com[1] + com[2]) / k**2

        a_com = (4 * second(h / 2) - second(h)) / 3  # Richardson: truncation O(h^4)
        m, g = total_mass(dom.p), dom.p[17]
        xs = sol.sol(ts).T
        force = np.stack(ground_reaction(xs[:, :4], xs[:, 4:], closed_loop_along(dom, xs, seg.step)[1], dom.p), axis=1)
        assert_allclose(
            force,
            m * (a_com + [0.0, g]),
            rtol=tol.CONTACT_FORCE_FD,
            atol=tol.CONTACT_FORCE_FD * m * g,
            err_msg=f"{seg.domain}: ground force != m (a_com + g)",
        )
        assert_allclose(
            np.stack((c.fx[pick], c.fz[pick]), axis=1),
            force,
            rtol=tol.CONTACT_FORCE_DENSE,
            atol=tol.CONTACT_FORCE_DENSE * m * g,
            err_msg=f"{seg.domain}: the dense grid's force",
        )


def test_momentum_over_a_period_is_the_weight_times_the_period(orbit):
    """The orbit is periodic, so the walker's momentum returns: sum over the steps of (integral of F dt) plus
    the strikes' impulses = (0, m g T); each step alone: integral of F dt = m (v_com(end) - v_com(0)) + m g t."""
    system, traj, contact = orbit
    assert_momentum_balance(system, traj, contact, lambda q, dq, p: gen.com_jacobian(q, p) @ dq)


def test_strike_impulse_is_the_impacts_lagrange_multiplier(orbit):
    """m (v_com+ - v_com-) from the relabeled post-impact state equals the impulse of the impact model
    (extended coordinates, old labels): Lambda = -(J Me^-1 J^T)^-1 J dqe-, the force's impulse on the striking
    foot; and v_com+ is also the extended post-impact velocities' (the old stance foot moving)."""
    system, traj, contact = orbit
    for seg, strike in zip(traj.segments, contact.strikes, strict=True):
        assert strike is not None
        p = next(d for d in system.domains if d.name == seg.domain).p
        q, dq = seg.x_minus[:4], seg.x_minus[4:]
        Me, J = gen.extended_mass_matrix(q, p), gen.swing_foot_jacobian_ext(q, p)  # shorthand: D_e, J
        dqe_minus = np.concatenate(([0.0, 0.0], dq))
        multiplier = -np.linalg.solve(J @ np.linalg.solve(Me, J.T), J @ dqe_minus)
        scale = np.abs(multiplier).max()
        assert_allclose(
            strike.impulse,
            multiplier,
            rtol=tol.ALGEBRA,
            atol=tol.ALGEBRA * scale,
            err_msg=f"{seg.domain}: impulse != multiplier",
        )
        dqe_plus = impact_velocity(q, dq, p)
        v_plus = dqe_plus[:2] + gen.com_jacobian(q, p) @ dqe_plus[2:]
        assert_allclose(strike.v_plus, v_plus, rtol=tol.ALGEBRA, atol=tol.ALGEBRA, err_msg="v_com+ in the old labels")
        assert strike.impulse[1] > 0.0, "the ground pushes the striking foot up"
        assert_allclose(strike.ratio, abs(strike.impulse[0]) / strike.impulse[1], rtol=tol.ALGEBRA, atol=0)


@pytest.mark.slow
def test_paper_designs_contact_as_spec_12_measured():
    """Spec 12: the healthy walkers keep Fz > 0 (min 201-616 N); the prosthetic c = 2.5 designs pull on the
    ground in HU (P1 -823, P2 -969, P3 -1087, P4 -152 N) for 27-79 % of the step."""
    expected_hu = {"P1": -822.9, "P2": -969.1, "P3": -1086.6, "P4": -152.4}
    for name in ("H1", "H2", "H3", "H4", "P1", "P2", "P3", "P4"):
        run = simulate_design(resolve_design(DESIGNS / "paper" / f"{name}.yaml"))
        assert run.orbit.trajectory is not None
        summaries = _period_contact(run, run.orbit.trajectory).summaries
        by_domain = {s.domain: s for s in summaries}
        if name.startswith("H"):
            assert 200.0 < by_domain["H"].min_fz < 620.0, (name, by_domain["H"].min_fz)
        else:
            hu = by_domain["HU"]
            assert_allclose(hu.min_fz, expected_hu[name], rtol=0, atol=1.0, err_msg=f"{name} HU min Fz (N)")
            assert 0.27 <= hu.nonpositive_fraction <= 0.79, (name, hu.nonpositive_fraction)


def test_a_run_that_falls_has_contact_up_to_the_fall_and_no_last_strike():
    """The paper as printed (P1, c = 1) falls back in PR: the HU step ends in a strike, the PR step in the fall."""
    run = simulate_design(resolve_design(DESIGNS / "paper-as-printed" / "P1.yaml"))
    assert run.orbit.verdict == "falls" and run.orbit.trajectory is not None
    contact = _period_contact(run, run.orbit.trajectory)
    assert [s.domain for s in contact.summaries][-1] == "PR"
    assert contact.strikes[-1] is None and contact.summaries[-1].strike is None
    assert all(s is not None for s in contact.strikes[:-1])
    fell = run.orbit.trajectory.segments[-1]
    assert_allclose(contact.stance[-1].t[-1], fell.duration, rtol=tol.ALGEBRA, atol=0, err_msg="up to the fall")
    with pytest.raises(ValueError, match="not in a strike"):
        strike_impulse(run.system.domains[1], run.system.domains[0], fell)


def test_the_pull_explanation_names_the_designs_own_push_off_and_a_share_that_is_not_nothing():
    """Where the ground would have to pull, the explanation says the design's own hip_velocity_scale (P1: 2.5) is
    what to lower, and at the paper's 1.0 points to what the designs that walk do instead; a share of the step
    that would print as 0 % reads "under 1 %"."""
    from prosim.analysis.explain import _slower_hip, percent_text

    p1 = simulate_design(resolve_design(DESIGNS / "paper" / "P1.yaml"))
    assert p1.record.verdict == "infeasible" and p1.record.reason == "ground_pull"
    assert "controller.hip_velocity_scale is 2.5; 1.0 is the paper's" in p1.record.explanation
    printed = simulate_design(resolve_design(DESIGNS / "walking" / "S1.yaml"))  # hip_velocity_scale 1.0
    assert "designs/walking/" in _slower_hip(printed.system)
    assert [percent_text(s) for s in (0.0, 0.003, 0.005, 0.0051, 0.46)] == [
        "0 %",
        "under 1 %",
        "under 1 %",
        "1 %",
        "46 %",
    ]


def test_the_contact_table_says_under_1_percent_for_a_pull_that_rounds_to_0():
    """P4's prosthetic stance needs a pull for 0.06 % of its step (its least Fz about -6 N): the table says "under
    1 %", as the explanation does, not "0 %" beside a broken ground_pull."""
    from rich.console import Console

    from prosim.render.tables import contact_table

    run = simulate_design(resolve_design(DESIGNS / "paper" / "P4.yaml"))
    pr = next(c for c in run.record.contact if c.domain == "PR")
    assert 0.0 < pr.pull_fraction_outside < 0.005, pr.pull_fraction_outside
    console = Console(width=200, record=True, color_system=None)
    console.print(contact_table(run))
    row = next(line for line in console.export_text().splitlines() if line.lstrip("│ ").startswith("PR"))
    assert "under 1 %" in row, row
