"""Shared test helpers: biped parameters (symmetric and asymmetric) and hypothesis strategies for states."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from prosim.model.parameters import (
    LegParameters,
    SegmentParameters,
    gravitational_acceleration,
    pack_parameters,
    total_mass,
)
from tests import tolerances as tol

S1_LEG = LegParameters(SegmentParameters(9.1, 0.401), SegmentParameters(5.5, 0.436))
S1_HIP = 61.5
PROSTHESIS = LegParameters(SegmentParameters(6.0, 0.42, 0.4, 0.08), SegmentParameters(2.2, 0.45, 0.35, 0.05))

SYMMETRIC = pack_parameters(S1_LEG, S1_LEG, S1_HIP)
ASYMMETRIC = pack_parameters(S1_LEG, PROSTHESIS, S1_HIP)

FIG5A = json.loads((Path(__file__).parent / "data" / "paper_fig5a.json").read_text())["fixed_points"]
"""The paper's Fig. 5a post-impact fixed points (docs/model.md section 10.1): q then dq, rad and rad/s, 3 decimals."""

angles = st.tuples(st.floats(-0.6, 0.6), st.floats(-1.2, 0.1), st.floats(-3.6, -2.0), st.floats(-1.4, 0.0)).map(
    np.array
)
rates = st.tuples(*[st.floats(-15.0, 15.0)] * 4).map(np.array)
params = st.sampled_from([SYMMETRIC, ASYMMETRIC])


def central_difference(f, x, h):
    """Central-difference derivative of f (scalar or array valued) at x along each coordinate."""
    cols = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        cols.append((np.asarray(f(x + e)) - np.asarray(f(x - e))) / (2 * h))
    return np.stack(cols, axis=-1)


def design_variant(path, **changes):
    """The design file at ``path`` with fields changed (``a__b__c=value`` sets a.b.c), resolved like a file
    beside it."""
    from prosim.config import parse_design, resolve, resolve_design

    data = resolve_design(path).design.model_dump(mode="json")
    for dotted, value in changes.items():
        node = data
        *head, last = dotted.split("__")
        for key in head:
            node = node[key]
        node[last] = value
    return resolve(parse_design(data, str(path)), path)


def assert_momentum_balance(system, traj, contact, com_velocity) -> None:
    """The orbit is periodic, so the walker's momentum returns: per step, integral of F dt = m (v_com(end) -
    v_com(0)) + m g t; over the period, the steps' integrals plus the strikes' impulses = (0, m g T).
    ``com_velocity(q, dq, p)`` is the centre of mass's velocity over the ground (the caller's own formula)."""
    m, g = total_mass(system.domains[0].p), gravitational_acceleration(system.domains[0].p)
    total, period = np.zeros(2), 0.0
    for seg, c, strike in zip(traj.segments, contact.stance, contact.strikes, strict=True):
        assert strike is not None
        p = next(d for d in system.domains if d.name == seg.domain).p
        momentum = np.trapezoid(np.stack((c.fx, c.fz)), c.t)
        v0, v1 = (com_velocity(x[:4], x[4:], p) for x in (seg.x[0], seg.x_minus))
        assert_allclose(
            momentum,
            m * (v1 - v0) + [0.0, m * g * seg.duration],
            rtol=tol.MOMENTUM_BALANCE,
            atol=tol.MOMENTUM_BALANCE * m * g * seg.duration,
            err_msg=f"{seg.domain}: integral of F dt",
        )
        total += momentum + strike.impulse
        period += seg.duration
    assert_allclose(
        total,
        [0.0, m * g * period],
        rtol=tol.MOMENTUM_BALANCE,
        atol=tol.MOMENTUM_BALANCE * m * g * period,
        err_msg="momentum over a period",
    )
