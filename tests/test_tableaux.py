"""The integrators' tableaux (prosim.simulate.tableaux): scipy's to the bit, and consistent Runge-Kutta pairs.

The reference path runs scipy's ``solve_ivp``, which reads its tableaux from its private modules; the compiled
engine reads prosim's copy. Only this test imports scipy's private arrays: if a scipy release changed them, the
two engines would no longer integrate with the same numbers, and this test says so.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate._ivp import dop853_coefficients as scipy_dop853
from scipy.integrate._ivp.rk import RK45 as ScipyRK45

from prosim.simulate import build, tableaux
from tests import tolerances as tol

SCIPY = {
    "DOP853_N_STAGES": scipy_dop853.N_STAGES,
    "DOP853_N_STAGES_EXTENDED": scipy_dop853.N_STAGES_EXTENDED,
    "DOP853_INTERPOLATOR_POWER": scipy_dop853.INTERPOLATOR_POWER,
    "DOP853_C": scipy_dop853.C,
    "DOP853_A": scipy_dop853.A,
    "DOP853_B": scipy_dop853.B,
    "DOP853_E3": scipy_dop853.E3,
    "DOP853_E5": scipy_dop853.E5,
    "DOP853_D": scipy_dop853.D,
    "RK45_N_STAGES": ScipyRK45.n_stages,
    "RK45_C": ScipyRK45.C,
    "RK45_A": ScipyRK45.A,
    "RK45_B": ScipyRK45.B,
    "RK45_E": ScipyRK45.E,
    "RK45_P": ScipyRK45.P,
}


def test_every_table_is_compared():
    assert set(SCIPY) == set(tableaux.__all__)


@pytest.mark.parametrize("name", sorted(SCIPY))
def test_equal_to_scipys_to_the_bit(name):
    ours, theirs = getattr(tableaux, name), SCIPY[name]
    assert np.shape(ours) == np.shape(theirs), name
    assert np.array_equal(ours, theirs), f"{name} differs from scipy's"
    if isinstance(ours, np.ndarray):
        assert ours.dtype == np.float64 and ours.flags.c_contiguous and not ours.flags.writeable, name


@pytest.mark.parametrize(
    "C, A, B, stages",
    [
        (tableaux.DOP853_C, tableaux.DOP853_A, tableaux.DOP853_B, tableaux.DOP853_N_STAGES_EXTENDED),
        (tableaux.RK45_C, tableaux.RK45_A, tableaux.RK45_B, tableaux.RK45_N_STAGES),
    ],
    ids=["DOP853", "RK45"],
)
def test_each_pair_is_consistent(C, A, B, stages):
    """Each stage's node is its row sum, the weights sum to one and reproduce t^2/2 (order >= 2)."""
    assert_allclose(A[:stages].sum(axis=1), C[:stages], rtol=0, atol=tol.ALGEBRA, err_msg="row sums")
    assert_allclose(B.sum(), 1.0, rtol=0, atol=tol.ALGEBRA, err_msg="sum of the weights")
    assert_allclose(B @ C[: B.size], 0.5, rtol=0, atol=tol.ALGEBRA, err_msg="second-order condition")


@pytest.mark.parametrize("E", [tableaux.DOP853_E3, tableaux.DOP853_E5, tableaux.RK45_E], ids=["E3", "E5", "E"])
def test_the_error_weights_are_differences_of_consistent_weights(E):
    assert_allclose(E.sum(), 0.0, rtol=0, atol=tol.ALGEBRA, err_msg="both weight sets sum to one")


@pytest.mark.parametrize(
    "name", ["DOP853_A", "DOP853_B", "DOP853_D", "DOP853_E3", "DOP853_E5", "RK45_A", "RK45_B", "RK45_E", "RK45_P"]
)
def test_the_c_engine_reads_the_same_tableaux_to_the_bit(name):
    """The C engine's copy is written into its constants header from these arrays (prosim.simulate.build):
    each number there parses back to the same double."""
    header = build.constants_header()
    match = re.search(rf"static const double {name}(\[\d+\])+ = \{{(.*?)\}};", header, re.S)
    assert match, name
    values = [float(v) for v in re.findall(r"[-+0-9.eE]+(?=[,}\s])", match.group(2) + " ")]
    assert np.array_equal(np.array(values), np.asarray(getattr(tableaux, name), dtype=float).ravel()), name
