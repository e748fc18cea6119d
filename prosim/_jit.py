"""One decorator for code shared by the reference path and the compiled engine.

``jitable`` leaves a function an ordinary Python function (the reference path calls it with numpy) and lets
numba compile it into any ``@njit`` caller (numba's ``register_jitable``). It is the only place below the
engine that knows numba exists.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any

import numba
from numba.extending import register_jitable

JIT_OPTIONS: dict[str, Any] = {"error_model": "numpy"}
"""Compiled code follows IEEE arithmetic (a division by zero gives inf or NaN, which the engine checks for)
instead of raising: no branch per division. No fastmath: results stay reproducible bit for bit."""

NO_RUNTIME: dict[str, Any] = {**JIT_OPTIONS, "_nrt": False}
"""``JIT_OPTIONS`` for code that must run without numba's runtime (no allocation, no reference counting)."""

OVERLOAD_OPTIONS: Any = {"cache": True, **JIT_OPTIONS}
"""The ``jit_options`` of the numba implementations behind numpy-facing functions (typed ``Any``: numba's
type stubs do not list ``cache``, which numba accepts)."""

jitable = register_jitable(**JIT_OPTIONS)

ENGINE_SOURCES = (
    "_jit.py",
    "_linalg.py",
    "model/_generated.py",
    "model/ground.py",
    "model/impact.py",
    "control/forms.py",
    "control/law.py",
    "simulate/compiled.py",
    "simulate/events.py",
    "simulate/limits.py",
    "simulate/tableaux.py",
)
"""Every file whose code the compiled engine contains."""


def engine_cache_dir() -> Path:
    """Where numba caches the compiled engine: one folder per content hash of the engine's sources.

    numba invalidates a cached function only when its own file changes, not when a ``jitable`` function it
    inlines from another module does; keying the folder on all the sources makes a stale engine impossible.
    The integrators' tableaux are among them (``simulate/tableaux.py``), not taken from scipy, so scipy's version
    is not part of the key.
    """
    root = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for name in ENGINE_SOURCES:
        digest.update((root / name).read_bytes())
    base = Path(
        os.environ.get("PROSIM_CACHE_DIR")
        or Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "prosim"
    )
    return base / f"engine-{numba.__version__}-{digest.hexdigest()[:16]}"


STALE_DAYS = 30
"""An engine cache folder unused this long (another prosim or numba version's) is removed."""


def prune_engine_caches(folder: Path, now: float | None = None) -> list[Path]:
    """Mark ``folder`` used (its mtime) and remove its sibling ``engine-*`` folders unused for ``STALE_DAYS``.

    Every engine version (a change of prosim's engine sources or of numba) gets its own folder of about
    2 MB; without pruning they would pile up. Returns the folders removed. Errors (a folder in use elsewhere,
    no permission) leave that folder in place: pruning is housekeeping, never a reason to fail.
    """
    import shutil
    import time

    now = time.time() if now is None else now
    removed: list[Path] = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        os.utime(folder, (now, now))
        siblings = [f for f in folder.parent.glob("engine-*") if f.is_dir() and f != folder]
    except OSError:
        return removed
    for old in siblings:
        try:
            if now - old.stat().st_mtime > STALE_DAYS * 86400:
                shutil.rmtree(old)
                removed.append(old)
        except OSError:
            continue
    return removed


def use_engine_cache() -> Path:
    """Point numba's cache at ``engine_cache_dir()`` (call before the engine's functions are decorated), and
    prune stale engine caches beside it."""
    folder = engine_cache_dir()
    numba.config.CACHE_DIR = str(folder)  # type: ignore[attr-defined]  # set at runtime, not in the stubs
    prune_engine_caches(folder)
    return folder


__all__ = ["engine_cache_dir", "jitable", "prune_engine_caches", "use_engine_cache"]
