"""The biped's continuous dynamics and kinematics (docs/model.md sections 3-4): thin names over the generated terms."""

from __future__ import annotations

import numpy as np

from prosim.model._generated import (
    angular_momentum_about_swing_foot,
    bias,
    extended_mass_matrix,
    gravity,
    hip_x,
    hip_x_curvature,
    hip_x_jacobian,
    hip_z,
    joint_points,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    slope,
    slope_curvature,
    slope_jacobian,
    swing_foot_height,
    swing_foot_height_jacobian,
    swing_foot_jacobian_ext,
    swing_foot_x,
)


def input_matrix():
    """Torque distribution B = I_4: a torque per shape coordinate, u0 between ground and stance calf
    (docs/model.md section 4)."""
    return np.eye(4)


__all__ = [
    "angular_momentum_about_swing_foot",
    "bias",
    "extended_mass_matrix",
    "gravity",
    "hip_x",
    "hip_x_curvature",
    "hip_x_jacobian",
    "hip_z",
    "input_matrix",
    "joint_points",
    "kinetic_energy",
    "mass_matrix",
    "potential_energy",
    "slope",
    "slope_curvature",
    "slope_jacobian",
    "swing_foot_height",
    "swing_foot_height_jacobian",
    "swing_foot_jacobian_ext",
    "swing_foot_x",
]
