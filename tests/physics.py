"""Shared test helpers: biped parameters (symmetric and asymmetric) and hypothesis strategies for states."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from prosim.model.parameters import LegParameters, SegmentParameters, pack_parameters

S1_LEG = LegParameters(SegmentParameters(9.1, 0.401), SegmentParameters(5.5, 0.436))
S1_HIP = 61.5
PROSTHESIS = LegParameters(SegmentParameters(6.0, 0.42, 0.4, 0.08), SegmentParameters(2.2, 0.45, 0.35, 0.05))

SYMMETRIC = pack_parameters(S1_LEG, S1_LEG, S1_HIP)
ASYMMETRIC = pack_parameters(S1_LEG, PROSTHESIS, S1_HIP)

FIG5A = {  # the paper's Fig. 5a post-impact fixed points (spec 10.1): q then dq
    "P1": [-0.388, 0.011, -2.521, -0.249, 2.597, -1.854, -0.806, -1.344],
    "P2": [-0.422, -0.064, -2.412, -0.366, 14.707, -20.070, 4.857, 2.145],
    "P3": [-0.305, -0.174, -2.490, -0.387, 21.433, -29.016, 8.603, 0.852],
    "P4": [-0.370, -0.015, -2.477, -0.180, 4.286, -4.624, -0.089, -2.631],
    "H1": [-0.366, -0.006, -2.540, -0.247, 3.961, -3.990, 0.329, -0.654],
    "H2": [-0.410, -0.066, -2.432, -0.366, 10.904, -14.556, 3.238, -1.748],
    "H3": [-0.343, -0.153, -2.362, -0.264, 17.388, -23.598, 5.925, -3.221],
    "H4": [-0.326, 0.014, -2.611, -0.182, 1.093, 0.001, -0.519, -0.164],
}

angles = st.tuples(
    st.floats(-0.6, 0.6), st.floats(-1.2, 0.1), st.floats(-3.6, -2.0), st.floats(-1.4, 0.0)
).map(np.array)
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
