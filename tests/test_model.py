"""Physics invariants of the generated model (docs/model.md sections 3, 4, 6), for symmetric and asymmetric legs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from prosim.model import _generated as gen
from prosim.model.impact import impact_map, impact_velocity, relabel, section_stance_angle
from prosim.model.parameters import swap_legs
from tests import tolerances as tol
from tests.physics import ASYMMETRIC, FIG5A, SYMMETRIC, angles, central_difference, params, rates


@given(q=angles, p=params)
def test_mass_matrix_is_symmetric_positive_definite(q, p):
    M = gen.mass_matrix(q, p)
    assert_allclose(M, M.T, rtol=0, atol=tol.ALGEBRA, err_msg="M(q) not symmetric")
    assert np.linalg.eigvalsh(M).min() > 0.0, "M(q) not positive definite"


@given(q=angles, dq=rates)
def test_kinetic_energy_from_independent_point_velocities(q, dq):
    """Paper case (midpoint masses, no inertia): T from finite-difference velocities of the joints."""
    p = SYMMETRIC
    h = 1e-6
    pts = lambda s: np.vstack(([0.0, 0.0], gen.joint_points(q + s * dq, p)))  # noqa: E731
    vel = (pts(h) - pts(-h)) / (2 * h)  # foot, knee, hip, nknee, nfoot
    m_h, m_c, m_t = p[0], p[1], p[5]
    mid = lambda a, b: 0.5 * (vel[a] + vel[b])  # noqa: E731
    T = 0.5 * (
        m_h * vel[2] @ vel[2]
        + m_c * (mid(0, 1) @ mid(0, 1) + mid(3, 4) @ mid(3, 4))
        + m_t * (mid(1, 2) @ mid(1, 2) + mid(2, 3) @ mid(2, 3))
    )
    T_model = 0.5 * dq @ gen.mass_matrix(q, p) @ dq
    assert_allclose(T_model, T, rtol=1e-8, atol=1e-8, err_msg="M(q) disagrees with the joints' kinematics")
    assert_allclose(gen.kinetic_energy(q, dq, p), T_model, rtol=tol.ALGEBRA, atol=tol.ALGEBRA)


@settings(max_examples=30)
@given(q=angles, dq=rates, p=params)
def test_bias_is_lagrange_from_mass_matrix_and_potential(q, dq, p):
    """bias = (dM/dq . dq) dq - 1/2 d(dq^T M dq)/dq + dV/dq, all by central differences of M and V."""
    h = 1e-5
    dM = central_difference(lambda s: gen.mass_matrix(s, p), q, h)  # (4, 4, 4): dM[k, j, i] = dM_kj/dq_i
    coriolis = np.einsum("kji,i,j->k", dM, dq, dq) - 0.5 * np.einsum("ijk,i,j->k", dM, dq, dq)
    G = central_difference(lambda s: np.array(gen.potential_energy(s, p)), q, h)
    assert_allclose(gen.gravity(q, p), G, rtol=tol.FD_FIRST, atol=tol.FD_FIRST, err_msg="G != dV/dq")
    assert_allclose(
        gen.bias(q, dq, p), coriolis + G, rtol=tol.FD_FIRST, atol=1e-5 * (1 + dq @ dq), err_msg="bias != C dq + G"
    )


@pytest.mark.parametrize("p", [SYMMETRIC, ASYMMETRIC], ids=["symmetric", "asymmetric"])
def test_energy_is_conserved_without_torque(p):
    q0 = np.array([-0.3, -0.2, -2.6, -0.4])
    dq0 = np.array([1.5, -2.0, 1.0, -1.0])

    def f(t, x):
        return np.concatenate((x[4:], np.linalg.solve(gen.mass_matrix(x[:4], p), -gen.bias(x[:4], x[4:], p))))

    def energy(x):
        return gen.kinetic_energy(x[:4], x[4:], p) + gen.potential_energy(x[:4], p)

    sol = solve_ivp(f, (0.0, 1.0), np.concatenate((q0, dq0)), method="DOP853", rtol=1e-12, atol=1e-12)
    E = np.array([energy(x) for x in sol.y.T])
    assert np.ptp(E) / abs(E[0]) < tol.ENERGY_DRIFT, f"energy drifted by {np.ptp(E):.3g} J"
    # and the motion is real: kinetic energy changed by far more than the drift
    assert np.ptp([gen.kinetic_energy(x[:4], x[4:], p) for x in sol.y.T]) > 1.0


@given(q=angles, dq=rates)
def test_relabeling_twice_is_the_identity(q, dq):
    q2, dq2 = relabel(*relabel(q, dq))
    assert_allclose(q2, q, rtol=0, atol=tol.ALGEBRA)
    assert_allclose(dq2, dq, rtol=0, atol=tol.ALGEBRA)


@given(q=angles, p=params)
def test_relabeling_keeps_every_point_of_the_body(q, p):
    """After relabeling, the chain drawn from the old swing foot passes through the same joints."""
    old = np.vstack(([0.0, 0.0], gen.joint_points(q, p)))  # foot, knee, hip, nknee, nfoot
    q_new, _ = relabel(q, np.zeros(4))
    new = np.vstack(([0.0, 0.0], gen.joint_points(q_new, swap_legs(p)))) + old[4]
    assert_allclose(new, old[::-1], rtol=0, atol=1e-12, err_msg="relabeling moved the body")


def _on_ground(q, p):
    q = q.copy()
    q[0] = section_stance_angle(q[1:], p)
    return q


@given(q=angles, dq=rates, p=params)
def test_impact_conserves_angular_momentum_about_the_new_stance_foot(q, dq, p):
    q = _on_ground(q, p)
    dqe_minus = np.concatenate(([0.0, 0.0], dq))
    dqe_plus = impact_velocity(q, dq, p)
    L_minus = gen.angular_momentum_about_swing_foot(q, dqe_minus, p)
    L_plus = gen.angular_momentum_about_swing_foot(q, dqe_plus, p)
    assert_allclose(L_plus, L_minus, rtol=1e-11, atol=1e-11, err_msg="impact changed angular momentum")
    foot_velocity = gen.swing_foot_jacobian_ext(q, p) @ dqe_plus
    assert_allclose(foot_velocity, 0.0, rtol=0, atol=1e-11, err_msg="the struck foot still moves")


@given(q=angles, dq=rates, p=params)
def test_impact_leaves_positions_and_kinetic_energy_does_not_grow(q, dq, p):
    q = _on_ground(q, p)
    q_plus, dq_plus = impact_map(q, dq, p)
    assert_allclose(q_plus, relabel(q, dq)[0], rtol=0, atol=tol.ALGEBRA, err_msg="impact moved the body")
    T_minus = gen.kinetic_energy(q, dq, p)
    T_plus = gen.kinetic_energy(q_plus, dq_plus, swap_legs(p))  # pinned at the new foot, legs relabeled
    assert T_plus <= T_minus * (1 + 1e-12), "a plastic impact cannot add kinetic energy"


@pytest.mark.parametrize("name", sorted(FIG5A))
def test_guard_is_zero_at_the_papers_fixed_points(name):
    thigh, calf = {"1": (0.401, 0.436), "2": (0.392, 0.376), "3": (0.392, 0.376), "4": (0.403, 0.381)}[name[1]]
    p = SYMMETRIC.copy()
    p[[2, 14]], p[[6, 10]] = calf, thigh  # Fig. 2b lengths of the subject; masses do not enter h
    q = np.array(FIG5A[name][:4])
    assert abs(gen.swing_foot_height(q, p)) < tol.GUARD_AT_FIG5A, "Fig. 5a swing foot off the ground"
    # post-impact: the stance foot is ahead of the hip and the swing foot behind it
    assert gen.hip_x(q, p) < 0 and gen.swing_foot_x(q, p) < 0


@given(q=angles, p=params)
def test_section_stance_angle_puts_the_swing_foot_on_the_ground(q, p):
    q = _on_ground(q, p)
    assert abs(q[0]) < np.pi / 2
    assert_allclose(gen.swing_foot_height(q, p), 0.0, rtol=0, atol=tol.ALGEBRA)


@given(q=angles, dq=rates, p=params)
def test_analytic_jacobians_and_curvatures_match_finite_differences(q, dq, p):
    # the slope is singular where the swing foot reaches hip height; keep to walking postures
    assume(gen.hip_z(q, p) - gen.joint_points(q, p)[3, 1] > 0.4)
    for f, jac, curv in (
        (gen.hip_x, gen.hip_x_jacobian, gen.hip_x_curvature),
        (gen.slope, gen.slope_jacobian, gen.slope_curvature),
        (gen.swing_foot_height, gen.swing_foot_height_jacobian, None),
    ):
        J = central_difference(lambda s, f=f: np.array(f(s, p)), q, 1e-6)
        assert_allclose(jac(q, p), J, rtol=tol.FD_FIRST, atol=tol.FD_FIRST, err_msg=f.__name__)
        if curv is not None:  # d^2/ds^2 f(q + s dq) at s = 0

            def second(h, f=f):
                return (f(q + h * dq, p) - 2 * f(q, p) + f(q - h * dq, p)) / h**2

            h = 2e-4 / max(1.0, np.abs(dq).max())
            fd = (4 * second(h / 2) - second(h)) / 3  # Richardson: truncation O(h^4)
            assert_allclose(
                curv(q, dq, p), fd, rtol=tol.FD_SECOND, atol=tol.FD_SECOND * (1 + dq @ dq), err_msg=curv.__name__
            )


@given(q=angles, dq=rates, p=params)
def test_closed_loop_terms_in_link_angles_match_the_terms_derived_in_q(q, dq, p):
    """closed_loop_terms is derived in the links' absolute angles (M = S^T M_phi S), every other function in q:
    two derivations of the same Lagrangian and kinematics."""
    assume(gen.hip_z(q, p) - gen.joint_points(q, p)[3, 1] > 0.4)  # the slope is singular at hip height
    T = gen.closed_loop_terms(q, dq, p)
    L = gen.CLOSED_LOOP_LAYOUT
    expected = {
        "M": gen.mass_matrix(q, p).ravel(),
        "bias": gen.bias(q, dq, p),
        "hip_x": gen.hip_x(q, p),
        "hip_x_jacobian": gen.hip_x_jacobian(q, p),
        "hip_x_curvature": gen.hip_x_curvature(q, dq, p),
        "slope": gen.slope(q, p),
        "slope_jacobian": gen.slope_jacobian(q, p),
        "slope_curvature": gen.slope_curvature(q, dq, p),
    }
    for name, value in expected.items():
        where = L[name] if isinstance(L[name], int) else slice(*L[name])
        scale = 1.0 + np.max(np.abs(value))
        assert_allclose(T[where], value, rtol=0, atol=tol.ALGEBRA * 10 * scale, err_msg=name)


@pytest.mark.slow
def test_generated_module_matches_a_fresh_derivation():
    sympy = pytest.importorskip("sympy", reason="sympy is a development dependency")
    del sympy
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "tools" / "generate_model.py"
    spec = importlib.util.spec_from_file_location("generate_model", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    text = module.render()
    assert text == module.TARGET.read_text(), "run python tools/generate_model.py"
    assert module.render_c(text) == module.C_TARGET.read_text(), "run python tools/generate_model.py"
