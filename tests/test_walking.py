"""The walking engine end to end: the reference numbers of docs/model.md section 10.2, falls, and sensitivities."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from prosim.analysis.orbit import FD_STEP, _sorted_eigenvalues, map_jacobian
from prosim.analysis.poincare import poincare_map, reduce_state, run_cycle
from prosim.analysis.run import simulate_design
from prosim.config import resolve_design
from prosim.control.law import PASSIVE
from prosim.model._generated import hip_x_jacobian, swing_foot_height, swing_foot_x
from prosim.model.impact import section_stance_angle
from prosim.simulate import events, reference
from prosim.simulate.engines import get_engine
from prosim.simulate.limits import STRIKE
from prosim.simulate.reference import integrate_domain
from prosim.simulate.system import Domain, SolverSettings, build_system
from tests import tolerances as tol
from tests.physics import central_difference, design_variant

DESIGNS = Path(__file__).resolve().parents[1] / "designs"

H1_REF = np.array([-0.375778, -0.149110, -2.324713, -0.271604, 6.157149, -11.367648, 3.864793, -4.434317])
P1_REF = np.array([-0.374952, -0.149106, -2.354013, -0.312116, 8.298474, -15.351593, 5.364306, -5.443827])


@pytest.fixture(scope="module")
def h1():
    return simulate_design(resolve_design(DESIGNS / "paper" / "H1.yaml"))


@pytest.fixture(scope="module")
def p1():
    return simulate_design(resolve_design(DESIGNS / "paper" / "P1.yaml"))


def _fixed_point(run):
    return run.orbit.x_star


def test_h1_reproduces_the_spec(h1):
    orbit = h1.orbit
    assert orbit.verdict == "stable"
    assert_allclose(orbit.x_star, H1_REF, rtol=0, atol=tol.SPEC_FIXED_POINT, err_msg="H1 fixed point")
    dominant = orbit.eigenvalues[0]
    assert_allclose(abs(dominant), 0.383183, rtol=0, atol=tol.SPEC_EIGENVALUE, err_msg="H1 dominant eigenvalue")
    assert dominant.real < 0 and abs(dominant.imag) < 1e-12, "H1's dominant eigenvalue is real and negative"
    (step,) = orbit.trajectory.segments
    assert_allclose([step.duration, step.length], [0.6109, 0.7093], rtol=0, atol=tol.SPEC_STEP)


def test_h1_is_a_fixed_point_of_the_map(h1):
    z = reduce_state(h1.orbit.x_star)
    again = poincare_map(h1.system, z, h1.settings, get_engine("reference").step)
    assert_allclose(again.z_next, z, rtol=0, atol=1e-9, err_msg="P(z*) != z*")


def test_h1_swing_foot_scuffs_and_the_strike_is_ahead(h1):
    """Spec 5: the point foot dips below ground just after lift-off; that crossing is not the strike."""
    (seg,) = h1.orbit.trajectory.segments
    p = h1.system.domains[0].p
    h = np.array([swing_foot_height(x[:4], p) for x in seg.x])
    behind = np.array([swing_foot_x(x[:4], p) for x in seg.x]) <= 0.05
    assert h[behind].min() < -0.01, "expected the swing foot to dip below the ground while behind"
    assert swing_foot_x(seg.x_minus[:4], p) > 0.05
    assert abs(swing_foot_height(seg.x_minus[:4], p)) < 1e-12, "strike not located on the guard"
    # the edge's own rule (prosim.simulate.events, both engines') describes what was found
    assert h1.system.transitions[0].guard == events.FOOT_STRIKE
    assert abs(events.monitor(STRIKE, seg.x_minus, p, events.collapse_height(p), 0.0)) < 1e-12
    assert events.strike_armed(seg.x_minus, p)
    assert not all(events.strike_armed(x, p) for x in seg.x[h < 0]), "the dip below ground is not armed"


def test_p1_reproduces_the_spec(p1):
    orbit = p1.orbit
    assert orbit.verdict == "stable"
    assert p1.guess_source == "healthy gait"
    assert_allclose(orbit.x_star, P1_REF, rtol=0, atol=tol.SPEC_FIXED_POINT, err_msg="P1 fixed point")
    assert_allclose(abs(orbit.eigenvalues[0]), 0.1448, rtol=0, atol=tol.SPEC_EIGENVALUE)
    hu, pr = orbit.trajectory.segments
    assert (hu.domain, pr.domain) == ("HU", "PR")
    assert_allclose(
        [hu.duration, hu.length, pr.duration, pr.length], [0.2562, 0.7210, 0.5449, 0.7021], rtol=0, atol=tol.SPEC_STEP
    )


def test_h1_non_dominant_eigenvalues_are_negligible(h1):
    """With feedback linearization six of the seven eigenvalues are ~exp(-T/eps) (docs/model.md section 9): the
    other Ritz values Arnoldi reports sit at the finite-difference noise, far below the dominant one, and the
    full central-difference Jacobian's six agree."""
    moduli = np.abs(h1.orbit.eigenvalues)
    assert 2 <= moduli.size <= 7 and moduli[0] > 0.1
    full = map_jacobian(h1.system, reduce_state(h1.orbit.x_star), h1.settings, get_engine("compiled").step)
    assert_allclose(np.abs(_sorted_eigenvalues(full))[1:], 0.0, rtol=0, atol=tol.FAST_EIGENVALUES, err_msg="full")
    assert_allclose(moduli[1:], 0.0, rtol=0, atol=tol.FAST_EIGENVALUES, err_msg="H1 non-dominant eigenvalues")


def _dominant(J):
    ev = np.linalg.eigvals(J)
    return ev[np.argmax(np.abs(ev))]


def test_p1_dominant_eigenvalue_is_the_same_on_the_hu_and_the_pr_section(p1):
    """The two-step map on the PR section (built here from the engine's public steps: the fixed point carried
    through HU, then PR then HU, q0 on PR's own guard) is conjugate to the HU-section map: same eigenvalues."""
    system, settings, x_star = p1.system, p1.settings, p1.orbit.x_star
    step = get_engine("compiled").step
    z_hu = reduce_state(x_star)
    J_hu = map_jacobian(system, z_hu, settings, step)
    pr = system.domains[1]
    z_pr = reduce_state(step(system.domains[0], x_star, settings).x_plus)

    def map_on_pr(z):
        x0 = np.concatenate(([section_stance_angle(z[:3], pr.p)], z))
        hu = run_cycle(system, x0, settings, step, start=1).segments[-1]
        assert hu.domain == "HU" and hu.struck
        return reduce_state(hu.x_plus)

    assert_allclose(map_on_pr(z_pr), z_pr, rtol=0, atol=1e-9, err_msg="the PR-section point is a fixed point")
    J_pr = central_difference(map_on_pr, z_pr, FD_STEP)
    assert_allclose(
        _dominant(J_pr), _dominant(J_hu), rtol=0, atol=tol.SECTION_EIGENVALUE, err_msg="dominant eigenvalue, PR vs HU"
    )


@pytest.mark.parametrize("eps", [0.01, 0.05])
def test_h1_is_insensitive_to_eps(h1, eps):
    run = simulate_design(
        design_variant(
            DESIGNS / "paper" / "H1.yaml",
            controller__eps=eps,
            initial_guess={"q": list(H1_REF[:4]), "dq": list(H1_REF[4:])},
        )
    )
    # docs/model.md section 10.2: about 1e-3; at eps = 0.05 the velocities move by 1.03e-3 (configurations by 2e-5)
    assert_allclose(run.orbit.x_star, h1.orbit.x_star, rtol=0, atol=1.1e-3, err_msg=f"eps = {eps}")
    assert_allclose(run.orbit.x_star[:4], h1.orbit.x_star[:4], rtol=0, atol=1e-4)
    assert_allclose(abs(run.orbit.eigenvalues[0]), abs(h1.orbit.eigenvalues[0]), rtol=0, atol=1e-4)


def test_h1_is_insensitive_to_the_integrator(h1):
    """DOP853 at rtol 1e-8 (the design) against RK45 at rtol 1e-10: fixed points within 1e-9 (docs/model.md
    section 10.2)."""
    run = simulate_design(
        design_variant(
            DESIGNS / "paper" / "H1.yaml",
            solver__method="RK45",
            solver__rtol=1e-10,
            solver__atol=1e-11,
            initial_guess={"q": list(H1_REF[:4]), "dq": list(H1_REF[4:])},
        )
    )
    assert_allclose(run.orbit.x_star, h1.orbit.x_star, rtol=0, atol=1e-9)
    assert_allclose(abs(run.orbit.eigenvalues[0]), abs(h1.orbit.eigenvalues[0]), rtol=0, atol=1e-6)


def test_paper_as_printed_falls_back_on_the_prosthesis():
    run = simulate_design(resolve_design(DESIGNS / "paper-as-printed" / "P1.yaml"))
    orbit = run.orbit
    assert (orbit.verdict, orbit.reason, orbit.fall.domain) == ("falls", "fell_back", "PR")
    x = orbit.fall.state
    assert hip_x_jacobian(x[:4], run.system.domains[1].p) @ x[4:] == pytest.approx(0.0, abs=1e-9)
    from prosim.analysis.explain import explain

    text = explain(run.system, orbit)
    assert "angular momentum about the prosthetic foot" in text and "hip_velocity_scale" in text


def test_literal_construction_diverges_in_hu():
    run = simulate_design(resolve_design(DESIGNS / "examples" / "literal_S1.yaml"))
    orbit = run.orbit
    assert (orbit.verdict, orbit.reason, orbit.fall.domain) == ("falls", "diverged", "HU")
    assert orbit.fall.time < 0.05, "the literal construction runs away within milliseconds (docs/model.md section 8.3)"


def _h1_domain():
    return build_system(resolve_design(DESIGNS / "paper" / "H1.yaml")).domains[0]


def test_a_step_without_strike_in_time_is_no_strike():
    x = H1_REF.copy()
    seg = integrate_domain(_h1_domain(), x, SolverSettings(max_step_time=0.3))
    assert seg.status == "no_strike" and seg.fall.time == pytest.approx(0.3)


def test_an_unactuated_walker_collapses_with_hip_too_low():
    dom = _h1_domain()
    passive = Domain("H", dom.p, PASSIVE, dom.codes, dom.coeffs, dom.ctrl, "human", "human")
    x = H1_REF.copy()
    x[4:] = [1.0, 0.0, 0.0, 0.0]  # a slow forward lean with the knees free: it buckles
    seg = integrate_domain(passive, x, SolverSettings())
    assert seg.status == "hip_too_low", seg.status
    from prosim.model._generated import hip_z

    assert hip_z(seg.x[-1, :4], dom.p) == pytest.approx(0.5 * (0.401 + 0.436), abs=1e-9)


def test_a_singular_decoupling_matrix_is_a_fall_not_a_crash(monkeypatch):
    monkeypatch.setattr(reference, "SINGULAR_CONDITION", 1.0)  # every matrix now counts as singular
    seg = integrate_domain(_h1_domain(), H1_REF.copy(), SolverSettings())
    assert seg.status == "singular_control" and "condition number" in seg.fall.detail


@pytest.mark.parametrize("fixture", ["h1", "p1"])
def test_joint_work_over_a_period_equals_the_energy_lost_at_impacts(fixture, request):
    """On a periodic orbit the total energy returns: what the joints put in, the plastic impacts take out."""
    run = request.getfixturevalue(fixture)
    m = run.record.to_json()["metrics"]
    effort = m["effort"]
    assert effort["impact_energy_loss_J"] > 1.0
    assert_allclose(
        effort["net_joint_work_J"],
        effort["impact_energy_loss_J"],
        rtol=tol.WORK_BALANCE,
        atol=0,
        err_msg="work-energy balance",
    )


def test_settle_seeds_only_with_a_settled_gait(monkeypatch):
    """``settle`` returns the point where forward iteration settled; a gait that keeps moving (here a period-2
    flip) or falls is no seed, so the prosthetic search falls back to the human strike."""
    from prosim.analysis import orbit

    class Flip:
        def __init__(self, z_next):
            self.z_next = z_next

    monkeypatch.setattr(orbit, "poincare_map", lambda system, z, settings, step: Flip(-z))
    assert orbit.settle(None, np.ones(7), SolverSettings(), None) is None
    monkeypatch.setattr(orbit, "poincare_map", lambda system, z, settings, step: Flip(None))
    assert orbit.settle(None, np.ones(7), SolverSettings(), None) is None
    monkeypatch.setattr(orbit, "poincare_map", lambda system, z, settings, step: Flip(0.5 * z))
    z = orbit.settle(None, np.ones(7), SolverSettings(), None)
    assert z is not None and np.max(np.abs(z)) < 2 * orbit.SETTLE_TOL


def _reported_and_fresh(run, engine):
    """The run's reported dominant eigenvalue (Arnoldi), that of a fresh full central-difference Jacobian at its
    fixed point, and how far the tolerance for their difference: 1e-7, or 3x the fresh one's own spread over its
    step (5e-7, 2e-6 against 1e-6: the noise floor of an ill-conditioned eigenvalue, see the tolerance)."""
    z, step = reduce_state(run.orbit.x_star), get_engine(engine).step
    compiled = get_engine("compiled").step

    def dominant(h, on=step):
        return _sorted_eigenvalues(map_jacobian(run.system, z, run.settings, on, h=h))[0]

    fresh = dominant(FD_STEP)
    spread = max(abs(dominant(h, compiled) - dominant(FD_STEP, compiled)) for h in (0.5 * FD_STEP, 2 * FD_STEP))
    return run.orbit.eigenvalues[0], fresh, max(tol.REPORTED_EIGENVALUE, 3 * spread)


@pytest.mark.parametrize("name", ["H1", "P2"])
def test_the_reported_eigenvalue_is_a_fresh_jacobians_at_the_fixed_point_whatever_the_path(name):
    """From its own guess and from another start (P1's fixed point for P2, docs/model.md section 10's rounded one
    for H1): each reports the dominant eigenvalue of dP/dz at its own converged fixed point, within 1e-7 of a
    fresh full central-difference Jacobian's where that is well-conditioned (H1: the spread over the step is
    4e-8) and within the fresh one's own noise floor where it is not (P2, condition ~8.5e3: spread 9e-6), never
    Newton's last one (issue 13)."""
    path = DESIGNS / "paper" / f"{name}.yaml"
    start = P1_REF if name == "P2" else H1_REF  # P1's fixed point; docs/model.md section 10's, rounded
    own = simulate_design(resolve_design(path), metrics=False)
    other = simulate_design(design_variant(path, initial_guess={"q": list(start[:4]), "dq": list(start[4:])}))
    for label, run in (("own guess", own), ("another fixed point", other)):
        reported, fresh, atol = _reported_and_fresh(run, "compiled")
        atol = tol.REPORTED_EIGENVALUE if name == "H1" else atol  # H1's is well-conditioned: the strict bar
        assert_allclose(reported, fresh, rtol=0, atol=atol, err_msg=label)
    assert_allclose(other.orbit.x_star, own.orbit.x_star, rtol=0, atol=tol.ENGINE_STATE, err_msg="fixed points")
    assert_allclose(
        other.orbit.eigenvalues[0],
        own.orbit.eigenvalues[0],
        rtol=0,
        atol=tol.REPORTED_EIGENVALUE if name == "H1" else tol.ILL_CONDITIONED_EIGENVALUE,
        err_msg="dominant eigenvalue by path (P2 ill-conditioned: see the tolerance)",
    )


@pytest.mark.slow
def test_both_engines_report_p2s_eigenvalue_from_a_fresh_jacobian():
    """simulate_design on P2 with each engine: the reported dominant eigenvalue is a fresh Jacobian's at the fixed
    point (to the fresh one's noise floor); between the engines they agree to P2's noise floor (about 90 s on the
    reference path)."""
    resolved = resolve_design(DESIGNS / "paper" / "P2.yaml")
    reported = {}
    for engine in ("compiled", "reference"):
        run = simulate_design(resolved, engine, metrics=False)
        reported[engine], fresh, atol = _reported_and_fresh(run, engine)
        assert_allclose(reported[engine], fresh, rtol=0, atol=atol, err_msg=engine)
    assert_allclose(
        reported["compiled"],
        reported["reference"],
        rtol=0,
        atol=tol.ILL_CONDITIONED_EIGENVALUE,
        err_msg="compiled against reference (ill-conditioned: see the tolerance)",
    )


class _Linear:
    """A stand-in Poincare map z -> A (z - z_star) + z_star that falls (z_next None) outside a box."""

    def __init__(self, A, z_star, box=np.inf):
        self.A, self.z_star, self.box, self.calls = A, z_star, box, []

    def __call__(self, system, z, settings, step):
        self.calls.append(np.array(z))

        class Result:
            trajectory = None
            fall = None

        out = Result()
        inside = np.max(np.abs(z - self.z_star)) < self.box
        out.z_next = self.A @ (z - self.z_star) + self.z_star if inside else None
        return out


def _low_rank(rank_values, noise, seed=3):
    """A non-normal 7 x 7 matrix: the given eigenvalues on random directions plus entries of size ``noise``."""
    rng = np.random.default_rng(seed)
    X = rng.standard_normal((7, 7))
    D = np.diag(list(rank_values) + [0.0] * (7 - len(rank_values)))
    return X @ D @ np.linalg.inv(X) + noise * rng.standard_normal((7, 7))


@pytest.mark.parametrize("values", [(-0.38,), (0.6, 0.2), (0.5 + 0.3j, 0.5 - 0.3j)])
def test_arnoldi_finds_the_dominant_eigenvalues_of_a_low_rank_map(monkeypatch, values):
    """map_eigenvalues on a linear map whose Jacobian has one or two eigenvalues above 1e-11: the dominant one to
    1e-8 of numpy's on the same matrix (the central difference of a linear map is exact but for rounding,
    eps |z| / h ~ 4e-10 an entry, times the eigenvalue's condition), with rank + 1 products or fewer."""
    from prosim.analysis import orbit

    if np.iscomplexobj(values):  # a real matrix with the complex pair 0.5 +- 0.3j: a rotation block, changed basis
        X = np.random.default_rng(5).standard_normal((7, 7))
        B = np.zeros((7, 7))
        B[:2, :2] = [[0.5, 0.3], [-0.3, 0.5]]
        A = X @ B @ np.linalg.inv(X)
    else:
        A = _low_rank(values, 1e-11)
    z_star = np.linspace(-1.0, 2.0, 7)
    fake = _Linear(A, z_star)
    monkeypatch.setattr(orbit, "poincare_map", fake)
    eigen = orbit.map_eigenvalues(None, z_star, None, None)
    expected = orbit._sorted_eigenvalues(A)
    assert_allclose(abs(eigen.eigenvalues[0]), abs(expected[0]), rtol=0, atol=1e-8)
    assert eigen.maps == len(fake.calls) <= 2 * (len(values) + 1)
    assert_allclose(
        np.linalg.eigvals(eigen.jacobian)[np.argmax(abs(np.linalg.eigvals(eigen.jacobian)))],
        eigen.eigenvalues[0],
        rtol=0,
        atol=1e-12,
    )


def test_anderson_reaches_the_fixed_point_in_a_few_maps_where_forward_iteration_takes_many(monkeypatch):
    """A rank-1 contraction with eigenvalue 0.9: plain forward iteration needs ~200 maps from 1e-2 to 1e-9 (it
    would stop at FORWARD_MAPS and need Newton); accelerated, the search converges in a handful, with no Newton."""
    from prosim.analysis import orbit

    A = _low_rank((0.9,), 0.0)
    z_star = np.full(7, 0.3)
    monkeypatch.setattr(orbit, "poincare_map", _Linear(A, z_star))
    monkeypatch.setattr(orbit, "expand_state", lambda z, system: np.concatenate(([0.0], z)))
    monkeypatch.setattr(orbit, "map_eigenvalues", lambda *a: orbit.Eigen(np.array([0.9]), np.zeros(1), A, 2))
    found = orbit.find_periodic_orbit(None, z_star + 1e-3, SolverSettings(), None)
    assert found.newton.converged and found.newton.iterations == 0
    assert found.newton.forward_maps <= 6 and found.newton.accelerated >= 1
    assert_allclose(found.x_star[1:], z_star, rtol=0, atol=1e-8)


def test_an_extrapolated_point_that_falls_is_dropped_for_the_walkers_own_map(monkeypatch):
    """Anderson's safeguard: the map falls outside a box that the extrapolation leaves (its first extrapolated
    point lands outside), so the search takes the plain map instead; a fall is reported only when the walker's
    own map falls."""
    from prosim.analysis import orbit

    A = _low_rank((0.5,), 0.0)
    z_star = np.zeros(7)
    fake = _Linear(A, z_star, box=0.5)
    monkeypatch.setattr(orbit, "poincare_map", fake)
    monkeypatch.setattr(orbit, "expand_state", lambda z, system: np.concatenate(([0.0], z)))
    monkeypatch.setattr(orbit, "_anderson", lambda history: history[-1][1] + 1.0)  # always out of the box
    monkeypatch.setattr(orbit, "map_eigenvalues", lambda *a: orbit.Eigen(np.array([0.5]), np.zeros(1), A, 2))
    found = orbit.find_periodic_orbit(None, np.full(7, 1e-3), SolverSettings(), None)
    assert found.verdict != "falls" and found.newton.accelerated >= 1
    assert found.newton.residual < orbit.NEWTON_TOL


def test_rough_maps_are_looser_only_far_from_the_fixed_point():
    """``rough_settings``: the loosest tolerance while the residual is unknown or large, tied to the residual below
    that, the design's own from ACCEL_START on, never tighter than the design's; atol scales with rtol, capped at
    ROUGH_ATOL_RATIO x the rough rtol unless the design's own is larger."""
    from prosim.analysis import orbit

    design = SolverSettings()
    first = orbit.rough_settings(design, float("inf"))
    assert first.rtol == orbit.ROUGH_RTOL and first.atol == design.atol * orbit.ROUGH_RTOL / design.rtol
    assert (first.method, first.max_step, first.max_step_time) == (design.method, design.max_step, design.max_step_time)
    assert orbit.rough_settings(design, 0.3).rtol == orbit.ROUGH_FACTOR * 0.3
    assert orbit.rough_settings(design, 0.999 * orbit.ACCEL_START) is design
    assert orbit.rough_settings(design, 1e-4 * orbit.ACCEL_START) is design
    loose = SolverSettings(rtol=1e-4, atol=1e-6)  # a design looser than any rough map keeps its own
    assert orbit.rough_settings(loose, float("inf")) is loose
    # a large atol against rtol is not scaled up into one that switches the error control off
    wide = orbit.rough_settings(SolverSettings(rtol=1e-8, atol=1e-4), float("inf"))
    assert wide.rtol == orbit.ROUGH_RTOL and wide.atol == 1e-4
    tight = orbit.rough_settings(SolverSettings(rtol=1e-12, atol=1e-3), float("inf"))
    assert tight.atol == 1e-3, "never looser than the design's own, never scaled past it"
    scaled = orbit.rough_settings(SolverSettings(rtol=1e-10, atol=1e-13), float("inf"))
    assert scaled.atol == pytest.approx(1e-13 * orbit.ROUGH_RTOL / 1e-10, rel=1e-12), "a smaller ratio: scaled"
    capped = orbit.rough_settings(SolverSettings(rtol=1e-10, atol=1e-11), float("inf"))
    assert capped.atol == pytest.approx(orbit.ROUGH_ATOL_RATIO * orbit.ROUGH_RTOL, rel=1e-12), "a larger: capped"


class _Tagged:
    """A stand-in linear Poincare map that tags each result's trajectory with the rtol it was integrated at."""

    def __init__(self, value, z_star):
        v = np.ones(7) / np.sqrt(7)
        self.A, self.z_star, self.tolerances = value * np.outer(v, v), z_star, []

    def __call__(self, system, z, settings, step):
        self.tolerances.append(settings.rtol)

        class Result:
            fall = None

        out = Result()
        out.trajectory = ("rtol", settings.rtol)
        out.z_next = self.A @ (z - self.z_star) + self.z_star
        return out


def _with_stand_in(monkeypatch, fake):
    from prosim.analysis import orbit

    monkeypatch.setattr(orbit, "poincare_map", fake)
    monkeypatch.setattr(orbit, "expand_state", lambda z, system: np.concatenate(([0.0], z)))
    monkeypatch.setattr(orbit, "map_eigenvalues", lambda *a: orbit.Eigen(np.array([0.5]), np.zeros(1), np.eye(7), 2))
    return orbit


def test_a_rough_map_that_lands_below_newton_tol_does_not_end_the_search(monkeypatch):
    """A contraction of 1e-12: the second map, rough after a step of 0.4, lands below NEWTON_TOL; the search goes
    on to a map at the design's tolerance, and that one's trajectory is the orbit's (review of the rough maps)."""
    fake = _Tagged(1e-12, np.zeros(7))
    orbit = _with_stand_in(monkeypatch, fake)
    design = SolverSettings()
    found = orbit.find_periodic_orbit(None, np.full(7, 0.4), design, None)
    assert found.newton.converged and fake.tolerances[1] > design.rtol
    assert found.trajectory == ("rtol", design.rtol), fake.tolerances


def test_forward_maps_run_out_far_from_the_fixed_point_and_newton_starts_from_an_exact_map(monkeypatch):
    """An eigenvalue of 0.99 from 100 away: all FORWARD_MAPS forward maps are rough (the residual stays above
    ACCEL_START); the point Newton starts from is mapped again at the design's tolerance, and so is every Newton
    map (review of the rough maps)."""
    fake = _Tagged(0.99, np.zeros(7))
    orbit = _with_stand_in(monkeypatch, fake)
    design = SolverSettings()
    found = orbit.find_periodic_orbit(None, np.full(7, 100.0), design, None)
    assert found.newton.converged and found.newton.iterations >= 1
    assert found.newton.rough == orbit.FORWARD_MAPS
    first_exact = fake.tolerances.index(design.rtol)
    assert first_exact == orbit.FORWARD_MAPS and set(fake.tolerances[first_exact:]) == {design.rtol}
    assert found.trajectory == ("rtol", design.rtol)


def test_a_rough_map_that_falls_is_integrated_again_at_the_designs_tolerance(monkeypatch):
    """Whether the walker falls is decided at the design's tolerance: a stand-in map that falls at every looser
    tolerance is integrated again and goes on; one that falls at the design's too is the walker's fall."""
    from prosim.analysis import orbit

    A = _low_rank((0.5,), 0.0)
    z_star = np.zeros(7)
    design = SolverSettings()
    linear = _Linear(A, z_star)
    tolerances = []

    def falls_when_rough(system, z, settings, step):
        tolerances.append(settings.rtol)
        out = linear(system, z, settings, step)
        if settings.rtol > design.rtol:
            out.z_next = None
        return out

    monkeypatch.setattr(orbit, "poincare_map", falls_when_rough)
    monkeypatch.setattr(orbit, "expand_state", lambda z, system: np.concatenate(([0.0], z)))
    monkeypatch.setattr(orbit, "map_eigenvalues", lambda *a: orbit.Eigen(np.array([0.5]), np.zeros(1), A, 2))
    found = orbit.find_periodic_orbit(None, np.full(7, 0.4), design, None)
    assert found.verdict == "stable" and found.newton.rough == 0
    assert tolerances[:2] == [orbit.ROUGH_RTOL, design.rtol], "the first map rough, then again exact"
    assert sum(t > design.rtol for t in tolerances) >= 2, "every map far from the fixed point is tried rough"

    class Fell:
        reason = "fell_back"
        explanation = "fell back"

    def always_falls(system, z, settings, step):
        out = linear(system, z, settings, step)
        out.z_next, out.fall = None, Fell()
        tolerances.append(settings.rtol)
        return out

    tolerances.clear()
    monkeypatch.setattr(orbit, "poincare_map", always_falls)
    fell = orbit.find_periodic_orbit(None, np.full(7, 0.4), design, None)
    assert fell.verdict == "falls" and fell.reason == "fell_back"
    assert tolerances == [orbit.ROUGH_RTOL, design.rtol], "a fall is reported from the map at the design's"


def test_rough_maps_reach_the_exact_searchs_orbit_with_fewer_rhs_evaluations(monkeypatch):
    """H1 (its guess 3.6 off its fixed point: seven maps are rough) searched with rough maps and with every map at
    the design's tolerance: the same fixed point to 1e-8 and dominant eigenvalue to 1e-7 (both stop at a residual
    below NEWTON_TOL = 1e-9 with a contraction of 0.38), fewer RHS evaluations (a count, not a time); the orbit
    reported is a map at the design's tolerance from the fixed point, bit for bit."""
    from prosim.analysis import orbit
    from prosim.simulate import compiled

    real, count = compiled.integrate_domain, [0]

    def counted(*args, **kwargs):
        seg = real(*args, **kwargs)
        count[0] += seg.rhs_evaluations
        return seg

    resolved = resolve_design(DESIGNS / "paper" / "H1.yaml")
    monkeypatch.setattr(compiled, "integrate_domain", counted)
    rough = simulate_design(resolved, metrics=False)
    rough_count, count[0] = count[0], 0
    monkeypatch.setattr(orbit, "ROUGH_RTOL", 0.0)  # every map at the design's tolerance
    exact = simulate_design(resolved, metrics=False)
    assert exact.orbit.newton.rough == 0 and rough.orbit.newton.rough >= 5
    assert rough_count < 0.8 * count[0], (rough_count, count[0])
    assert_allclose(rough.orbit.x_star, exact.orbit.x_star, rtol=0, atol=1e-8)
    assert_allclose(rough.orbit.eigenvalues[0], exact.orbit.eigenvalues[0], rtol=0, atol=tol.REPORTED_EIGENVALUE)
    again = poincare_map(rough.system, reduce_state(rough.orbit.x_star), rough.settings, real)
    (step,), (fresh,) = rough.orbit.trajectory.segments, again.trajectory.segments
    assert_allclose(step.x, fresh.x, rtol=0, atol=0)


def test_the_remembered_seeds_are_the_computed_ones_and_their_copies():
    """The initial guess's memo (prosim.analysis.initial): the human strike of a domain is the one computed
    afresh, bit for bit; a caller that changes its copy does not change the next caller's; a prosthetic
    design's healthy seed is the same whether remembered or not."""
    from prosim.analysis import initial

    p1 = resolve_design(DESIGNS / "paper" / "P1.yaml")
    system = build_system(p1)
    initial._memo.clear()
    fresh = initial._human_strike_guess(system.domains[0])
    first = initial.human_strike_guess(system.domains[0])
    first[:] = 0.0
    again = initial.human_strike_guess(system.domains[0])
    assert np.array_equal(again, fresh) and np.array_equal(initial.human_strike_guess(system.domains[0]), fresh)
    step = get_engine("compiled").step
    settings = SolverSettings()
    initial._memo.clear()
    computed, source = initial.initial_guess(p1, system, settings, step, lambda _m: None)
    stored = len(initial._memo)
    remembered, _ = initial.initial_guess(p1, system, settings, step, lambda _m: None)
    assert source == "healthy gait" and stored == 2 and len(initial._memo) == 2, "the strike and the settled seed"
    assert np.array_equal(remembered, computed)


def test_a_passive_ankle_fall_points_to_what_walks_within_the_limits(failed_run):
    """The paper as printed falls back over its passive prosthetic foot. The explanation says what gets over the
    foot and what of that walks within the ground's limits: a stronger push-off gets over it but needs the
    ground to pull (the paper designs' verdict), a powered ankle with blended outputs walks (designs/walking/)."""
    import json

    text = json.loads((failed_run / "result.json").read_text())["explanation"]
    assert "fell back" in text and "hip_velocity_scale about 2 to 2.5" in text
    assert "need the ground to pull on the stance foot (infeasible)" in text
    walking = resolve_design(DESIGNS / "walking" / "S1.yaml").design
    assert walking.prosthesis is not None and walking.prosthesis.ankle.mode == "powered"
    ankle, blend = walking.prosthesis.ankle.alpha, walking.controller.blend.fraction
    assert f"{{mode: powered, alpha: {ankle:g}}}" in text and f"blend: {{fraction: {blend:g}}}" in text
    assert "designs/walking/" in text


@pytest.mark.parametrize("name", ["walking/S1", "paper/H1"])
def test_the_dominant_eigenvalue_does_not_move_with_the_fixed_point_by_1e_11(name):
    """Two search paths leave fixed points about 1e-11 apart. Arnoldi's dominant eigenvalue there must not move by
    more than 1e-7: at a finite-difference step of 1e-6 it moved by 2.1e-6 on S1 (the integrator's step
    sequence changes between nearby points); at FD_STEP = 1e-4 by 1.0e-9 (python tools/eigen_step.py)."""
    from prosim.analysis.orbit import map_eigenvalues
    from prosim.simulate.engines import get_engine

    run = simulate_design(resolve_design(DESIGNS / f"{name}.yaml"), metrics=False)
    z, step = reduce_state(run.orbit.x_star), get_engine("compiled").step
    rng = np.random.default_rng(11)
    moduli = [
        abs(map_eigenvalues(run.system, z + 1e-11 * rng.standard_normal(7) * k, run.settings, step).eigenvalues[0])
        for k in range(4)
    ]
    assert moduli[0] == abs(run.orbit.eigenvalues[0]), "the reported one is Arnoldi's at the fixed point"
    assert max(moduli) - min(moduli) < tol.REPORTED_EIGENVALUE, moduli
