"""A sweep's work: the base's initial guess, the chunks, and one design's computation (in a worker).

Each design's computation is deterministic and self-contained (its initial guess is part of the design), so
results do not depend on the worker count or the order of completion. A design that fails (any exception)
becomes a row with verdict ``error`` and the exception as its reason; it never stops the sweep. Where the work
runs (this process, worker processes, Dask) is :mod:`prosim.analysis.sweep.execute`'s business.
"""

from __future__ import annotations

import json
import math
import os
import socket
import time
from collections.abc import Sequence
from typing import Any

import prosim
import prosim.analysis.run as single
from prosim.analysis.record import STORE_FIELDS
from prosim.analysis.record import VERDICTS as RECORD_VERDICTS
from prosim.analysis.sweep.plan import PlannedDesign, SweepPlan
from prosim.analysis.sweep.store import SweepStore, utc_now
from prosim.config import ResolvedDesign, design_hash
from prosim.errors import ProsimError

__all__ = [
    "INTERRUPT",
    "VERDICTS",
    "Item",
    "base_guess",
    "compute_design",
    "ensure_engine",
    "make_chunks",
    "run_chunk",
    "solve_base_guess",
]

#: Verdicts a stored row can carry: the four of ``result.json`` and ``error`` (an exception in prosim).
VERDICTS = (*RECORD_VERDICTS, "error")
#: Designs per chunk at most, and chunks per worker at least (where there are enough designs). Workers are
#: long-lived, so a chunk costs only its pickling and one commit (milliseconds); small chunks keep the load
#: balanced (designs cost 2 ms to 4 s) and lose little to a kill.
MAX_CHUNK = 4
CHUNKS_PER_WORKER = 32

#: Work item sent to a worker: (index, key, design hash, params, resolved design).
Item = tuple[int, str, str, dict[str, Any], ResolvedDesign]


class _Interrupt:
    """Whether SIGINT or SIGTERM arrived during this process's sweep (set by the handler that
    :mod:`prosim.analysis.sweep.execute` installs, read by :func:`compute_design`)."""

    requested = False


INTERRUPT = _Interrupt()

# ----------------------------------------------------------------------------------------------------------
# One design (in a worker)

_WARM: set[str] = set()


def ensure_engine(engine: str) -> None:
    """Load (or compile) the compiled engine once per process."""
    if engine == "compiled" and engine not in _WARM:
        from prosim.simulate import compiled

        compiled.warm_up()
        _WARM.add(engine)


def compute_design(item: Item, engine: str, metrics: bool) -> dict[str, Any]:
    """Find and judge one design's orbit; a row of the store (never raises for the design's own failure).

    Parameters
    ----------
    item
        ``(index, key, design_hash, params, resolved)``.
    engine
        ``compiled`` or ``reference``.
    metrics
        Whether to compute the gait and device metrics (the record's ``metrics``).

    Returns
    -------
    dict
        The row, with the :data:`~prosim.analysis.sweep.store.RESULT_COLUMNS` except ``session``.
    """
    index, key, digest, params, resolved = item
    start = time.perf_counter()
    guess = None
    try:
        run = single.simulate_design(resolved, engine, metrics=metrics)
        guess = run.guess_source
        fields = run.record.fields_json(STORE_FIELDS)
    except Exception as exc:  # noqa: BLE001 - one failing design never stops the sweep: it is stored as such
        if INTERRUPT.requested or isinstance(exc.__cause__ or exc.__context__, KeyboardInterrupt):
            # Ctrl-C inside compiled code comes out as a SystemError: the design was cut short, not failed
            raise KeyboardInterrupt from exc
        known = isinstance(exc, ProsimError)  # bad input or a failed run, said with its fix; anything else is a bug
        fields = {
            "verdict": "error",
            "reason": f"{type(exc).__name__}: {exc}",
            "explanation": str(exc)
            if known
            else f"prosim raised {type(exc).__name__} on this design (a bug; please report it): {exc}",
            "spectral_radius": None,
            "eigenvalues": [],
            "fixed_point": None,
            "steps": [],
            "feasible": None,
            "violations": [],
            "contact": [],
            "metrics": None,
        }
    return {
        "key": key,
        "idx": index,
        "design_hash": digest,
        "params": params,
        **fields,
        "initial_guess": guess,
        "duration_s": time.perf_counter() - start,
        "computed_at": utc_now(),
        "worker": f"{socket.gethostname()}:{os.getpid()}",
        "session": None,
        "prosim_version": prosim.__version__,
        "engine": engine,
    }


def run_chunk(items: Sequence[Item], engine: str, metrics: bool) -> list[dict[str, Any]]:
    """Compute a chunk of designs in this process (the engine warmed once per process); their rows."""
    ensure_engine(engine)
    return [compute_design(item, engine, metrics) for item in items]


# ----------------------------------------------------------------------------------------------------------
# The base's initial guess, and the chunks


def solve_base_guess(plan: SweepPlan) -> tuple[dict[str, list[float]] | None, str]:
    """The base design's fixed point ``{q, dq}`` (solved here, once), or ``None`` and why not.

    With ``initial_guess: own`` in the spec nothing is solved: each design keeps its own rule.
    """
    if plan.spec.initial_guess == "own":
        return None, "each design's own rule (initial_guess: own)"
    base_name = plan.spec.base
    ensure_engine(plan.engine)
    run = single.simulate_design(plan.base, plan.engine)
    if run.orbit.x_star is None:
        return None, (
            f"each design's own rule: the base {base_name} has no orbit ({run.orbit.verdict}, {run.orbit.reason})"
        )
    fixed_point = run.record.fields_json(("fixed_point",))["fixed_point"]
    record = run.record
    verdict = record.verdict + (f": {record.reason}" if record.reason else "")
    return fixed_point, f"the fixed point of the base {base_name} ({verdict})"


def base_guess(plan: SweepPlan, store: SweepStore) -> tuple[dict[str, list[float]] | None, str]:
    """The stored guess if the base design is unchanged (so a resumed sweep has the same keys), else solved."""
    base_hash = design_hash(plan.base)
    meta = store.meta()
    wanted = plan.spec.initial_guess
    if meta.get("base_hash") == base_hash and meta.get("guess_mode") == wanted and "base_guess" in meta:
        return json.loads(meta["base_guess"]), meta.get("guess_note", "")
    guess, note = solve_base_guess(plan)
    store.set_meta({"base_hash": base_hash, "guess_mode": wanted, "base_guess": json.dumps(guess), "guess_note": note})
    return guess, note


def make_chunks(todo: list[PlannedDesign], workers: int, size: int | None) -> list[list[Item]]:
    """The work items of ``todo`` in chunks of ``size`` designs (default: at least
    :data:`CHUNKS_PER_WORKER` chunks per worker where there are enough designs, at most :data:`MAX_CHUNK`)."""
    if size is None:
        size = max(1, min(MAX_CHUNK, math.ceil(len(todo) / (workers * CHUNKS_PER_WORKER))))
    items = [(p.index, p.key, p.design_hash, p.params, p.resolved) for p in todo]
    return [items[i : i + size] for i in range(0, len(items), size)]
