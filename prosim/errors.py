"""The errors prosim raises, each with a message that says what is wrong and how to fix it.

Exit codes (see ``docs`` and the architecture): ``DesignError`` and ``SetupError`` -> 2 (bad input, a missing
tool), ``SimulationError`` -> 1
(the work ran, the answer is negative), anything else escaping the CLI -> 3 (a bug).
"""

from __future__ import annotations


class ProsimError(Exception):
    """Base of all prosim errors; ``exit_code`` is what the CLI returns for it."""

    exit_code = 3


class DesignError(ProsimError):
    """Bad input: a design, subject, spec or data file that does not validate, or a missing file.

    Parameters
    ----------
    message
        What is wrong and how to fix it.
    problems
        Optional list of ``(field_path, message)`` pairs, one per invalid field.
    """

    exit_code = 2

    def __init__(self, message: str, problems: list[tuple[str, str]] | None = None):
        super().__init__(message)
        self.problems = list(problems or [])


class SetupError(ProsimError):
    """The machine lacks what prosim needs (a C compiler to build the compiled engine): the message names it and
    how to get it."""

    exit_code = 2


class SimulationError(ProsimError):
    """A run that could not produce an answer (the integrator failed outside a step, for example)."""

    exit_code = 1
