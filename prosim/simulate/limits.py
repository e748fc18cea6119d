"""The walker's fixed limits and the outcomes of a step, shared by both engines (docs/model.md section 5).

A module of constants and nothing else, the one definition of each: the thresholds, the integer status codes
the engines return, their names (the codes of ``result.json``) and the sentences a designer reads. The compiled
engine's constants header is written from it when the engine is built (prosim.simulate.build), and the build is
keyed on that header.
"""

from __future__ import annotations

from typing import Literal

FOOT_AHEAD = 0.05
"""The guard is armed once the swing foot is this far ahead of the stance foot (m)."""
MAX_JOINT_SPEED = 100.0
"""A joint faster than this (rad/s) means the closed loop ran away (fall reason ``diverged``)."""
SINGULAR_CONDITION = 1e12
"""A decoupling matrix with a larger condition number is singular (fall reason ``singular_control``)."""
HIP_TOO_LOW_FRACTION = 0.5
"""The walker has collapsed when the hip is below this fraction of the stance leg's length."""

# The outcome of one step, as the engines return it. The first four are also the signed monitors whose
# downward zero ends a step (prosim.simulate.events.monitor), in this order.
STRIKE, FELL_BACK, HIP_TOO_LOW, DIVERGED, ROLLED_OFF, NO_STRIKE, SINGULAR = 0, 1, 2, 3, 4, 5, 6
N_MONITORS = 5
"""The monitors are the outcomes ``STRIKE`` .. ``ROLLED_OFF``."""

Status = Literal["strike", "fell_back", "hip_too_low", "diverged", "rolled_off_foot", "no_strike", "singular_control"]
FallReason = Literal["fell_back", "hip_too_low", "diverged", "rolled_off_foot", "no_strike", "singular_control"]

STATUS: tuple[Status, ...] = (
    "strike",
    "fell_back",
    "hip_too_low",
    "diverged",
    "rolled_off_foot",
    "no_strike",
    "singular_control",
)
"""The outcomes' names by code: ``STATUS[STRIKE] == "strike"``; the others are the fall reasons."""

FALL_REASONS: dict[str, str] = {
    "hip_too_low": (
        f"the hip dropped below {'half' if HIP_TOO_LOW_FRACTION == 0.5 else f'{HIP_TOO_LOW_FRACTION:g} of'} the"
        " stance leg's length: the walker collapsed"
    ),
    "fell_back": (
        "the hip's forward speed became negative: the walker could not get over its stance foot and fell back"
    ),
    "rolled_off_foot": (
        "the stance foot's roll-over arc rolled past its heel or toe end (prosthesis.foot: make the arc longer, "
        "heel or toe, or change its radius)"
    ),
    "no_strike": "the swing foot did not strike the ground in front within the step's time limit",
    "singular_control": (
        "the controller's decoupling matrix became singular (condition number above "
        + f"{SINGULAR_CONDITION:.0e})".replace("e+", "e")
    ),
    "diverged": (
        f"the integration failed or a joint speed exceeded {MAX_JOINT_SPEED:g} rad/s: the closed loop ran away"
    ),
}
"""Each fall reason with a sentence a designer can read (its numbers are the thresholds above)."""
