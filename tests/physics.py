"""Shared test helpers: biped parameters (symmetric and asymmetric) and hypothesis strategies for states."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

from prosim.model.parameters import LegParameters, SegmentParameters, pack_parameters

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
