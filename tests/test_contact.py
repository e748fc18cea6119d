"""The walker's centre of mass (the generated com_position, com_jacobian, com_curvature): against the joints
and finite differences."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from numpy.testing import assert_allclose

from prosim.model import _generated as gen
from prosim.model.parameters import total_mass
from tests import tolerances as tol
from tests.physics import angles, central_difference, params, rates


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
