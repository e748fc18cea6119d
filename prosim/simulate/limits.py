"""The walker's fixed limits, shared by both engines (docs/model.md section 5).

A module of constants and nothing else: the compiled engine reads them, and its cache is keyed on this file
(``prosim._jit.ENGINE_SOURCES``), not on the system builder, which would recompile the engine at every edit.
"""

FOOT_AHEAD = 0.05
"""The guard is armed once the swing foot is this far ahead of the stance foot (m, docs/model.md section 5)."""
MAX_JOINT_SPEED = 100.0
"""A joint faster than this (rad/s) means the closed loop ran away (fall reason ``diverged``, docs/model.md
section 5)."""
SINGULAR_CONDITION = 1e12
"""A decoupling matrix with a larger condition number is singular (fall reason ``singular_control``)."""
