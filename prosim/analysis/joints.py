"""Which physical joint each shape coordinate drives, domain by domain: the one mapping that the metrics, the
feasibility checks and the tables share.

The coordinates are roles (0 the stance ankle, 1 the stance knee, 2 the hip, 3 the swing knee); the joints are
the walker's own (``prosim.config.design.JOINT_NAMES``): ``ankle`` and ``knee`` the human (sound) leg's, ``hip``
the torque between the thighs, ``prosthetic_knee`` and ``prosthetic_ankle`` the prosthesis'. In a prosthetic
walker's ``HU`` (standing on the human leg) coordinate 3 is the prosthetic knee; in ``PR`` (standing on the
prosthesis) coordinates 0 and 1 are the prosthetic ankle and knee and 3 the human knee. In a healthy walker both
legs are human: coordinates 1 and 3 are both ``knee``.
"""

from __future__ import annotations

from prosim.config.design import JOINT_NAMES, Joint
from prosim.simulate.system import Domain, HybridSystem, Leg
from prosim.simulate.system import joint_name as system_joint_name

__all__ = ["JOINT_NAMES", "PROSTHETIC_JOINTS", "joint_name", "joint_owner", "joints_of"]

PROSTHETIC_JOINTS: tuple[Joint, ...] = ("prosthetic_knee", "prosthetic_ankle")
"""The joints of the prosthesis; the others (the hip included) are the human's."""


def joint_name(system: HybridSystem, domain: Domain, coordinate: int) -> Joint:
    """The physical joint that coordinate ``coordinate`` (0 ankle, 1 stance knee, 2 hip, 3 swing knee) drives in
    ``domain`` (prosim.simulate.system.joint_name, which also gives the torque saturation its limits)."""
    return system_joint_name(system.kind, domain.stance_leg, domain.swing_leg, coordinate)


def joint_owner(joint: Joint) -> Leg:
    """``prosthesis`` for a joint of the prosthesis, else ``human`` (the hip torque acts between the thighs: it
    counts as human)."""
    return "prosthesis" if joint in PROSTHETIC_JOINTS else "human"


def joints_of(system: HybridSystem) -> tuple[Joint, ...]:
    """The joints some coordinate drives in some domain of ``system``, in the order of ``JOINT_NAMES``."""
    found = {joint_name(system, d, j) for d in system.domains for j in range(4)}
    return tuple(name for name in JOINT_NAMES if name in found)
