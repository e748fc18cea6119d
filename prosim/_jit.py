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
    "model/feet.py",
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


PACKAGE_ROOT = Path(__file__).resolve().parent
"""The folder of this prosim package (a checkout's ``prosim/`` or an install's)."""


def _shared_locator() -> type | None:
    """numba's cache locator for prosim's own files, or None where this numba cannot share a cache across paths.

    numba's own locator for ``NUMBA_CACHE_DIR`` puts each source folder's cache under a SHA-1 of its absolute
    path, so another checkout or install of the same prosim compiled the engine again (45-90 s on 2 cores).
    This one (a subclass of numba's public ``UserProvidedCacheLocator``, put first through numba's documented
    ``NUMBA_CACHE_LOCATOR_CLASSES`` setting) names the folder by its place in the package instead
    (``prosim_simulate``): the engine folder is already keyed on the content of every engine source, and numba
    stamps each index with a hash of the source file's content, so every checkout of the same engine shares
    one cache. Where numba's stamp is not a content hash (older numba stamped mtime and size, which differ per
    checkout and would make checkouts overwrite each other's index) it declines and numba's own locators apply.
    """
    try:
        from numba.core.caching import UserProvidedCacheLocator
    except ImportError:  # pragma: no cover - a numba without this public locator
        return None

    class EngineCacheLocator(UserProvidedCacheLocator):
        @classmethod
        def from_function(cls, py_func: Any, py_file: str) -> Any:
            try:
                inside = Path(py_file).resolve().is_relative_to(PACKAGE_ROOT)
            except OSError:
                inside = False
            if not inside:
                return None  # not prosim's: numba's own locators
            locator = super().from_function(py_func, py_file)
            if locator is None or not isinstance(locator.get_source_stamp(), bytes):
                return None  # no cache folder, or an mtime stamp (not shareable): numba's own locators
            return locator

        @classmethod
        def get_suitable_cache_subpath(cls, py_file: str) -> str:
            folder = Path(py_file).resolve().parent.relative_to(PACKAGE_ROOT.parent)
            return "_".join(folder.parts)  # prosim_simulate: the same in every checkout

    EngineCacheLocator.__module__, EngineCacheLocator.__qualname__ = __name__, "EngineCacheLocator"
    return EngineCacheLocator


EngineCacheLocator = _shared_locator()
"""The locator class (None where numba cannot share; see ``_shared_locator``)."""


def _share_across_paths() -> bool:
    """Put ``EngineCacheLocator`` before numba's own locators (unless the user chose locators through
    ``NUMBA_CACHE_LOCATOR_CLASSES``, or this numba has no such setting); whether prosim's files use it."""
    from numba.core import caching

    config: Any = numba.config
    if EngineCacheLocator is None or not hasattr(config, "CACHE_LOCATOR_CLASSES"):
        return False
    ours = f"{__name__}.EngineCacheLocator"
    current = config.CACHE_LOCATOR_CLASSES
    if current:
        return current.split(",")[0].strip() == ours
    defaults = getattr(caching.CacheImpl, "_locator_classes", None)
    if not defaults:
        return False
    config.CACHE_LOCATOR_CLASSES = ",".join([ours, *(f"{c.__module__}.{c.__qualname__}" for c in defaults)])
    return True


def use_engine_cache() -> Path:
    """Point numba's cache at ``engine_cache_dir()`` (call before the engine's functions are decorated), shared
    by every checkout and install where numba allows it (``EngineCacheLocator``), and prune stale engine caches
    beside it."""
    folder = engine_cache_dir()
    numba.config.CACHE_DIR = str(folder)  # type: ignore[attr-defined]  # set at runtime, not in the stubs
    _share_across_paths()
    prune_engine_caches(folder)
    return folder


def cache_entry_ready(dispatcher: Any, folder: Path | None = None) -> bool | None:
    """Whether numba's cache index of ``dispatcher`` (an ``@njit(cache=True)`` function) in ``folder``
    (default: where numba looks for it) holds an entry this process can load: an index of this numba version,
    stamped with this source file's current content (or stat, by numba's version), with a key of this machine's
    CPU and this function's bytecode. None where numba's cache classes do not say (another numba version).

    What numba itself checks when it loads (``numba.core.caching``), read without compiling anything.
    """
    try:
        from numba.core.caching import IndexDataCacheFile

        cache = dispatcher._cache
        path = Path(cache._cache_path)
        if folder is not None:
            path = Path(folder) / path.name
        index = IndexDataCacheFile(
            cache_path=str(path),
            filename_base=cache._impl.filename_base,
            source_stamp=cache._impl.locator.get_source_stamp(),
        )
        overloads = index._load_index()  # {} when missing, of another numba version or stale
        codegen = dispatcher.targetctx.codegen()
        return any(cache._index_key(key[0], codegen) == key for key in overloads)
    except Exception:  # noqa: BLE001 - numba's private layout changed: cannot tell
        return None


__all__ = [
    "EngineCacheLocator",
    "cache_entry_ready",
    "engine_cache_dir",
    "jitable",
    "prune_engine_caches",
    "use_engine_cache",
]
