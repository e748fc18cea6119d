"""Drawing a run's figures in two processes: this one and a forked helper that runs only matplotlib; or in helpers
forked before the run's numerical work (:class:`Prestarted`), which import matplotlib while it computes.

The run's figures are independent, each drawn on its own Agg canvas from data the fork copied, so a helper needs
nothing sent to it and nothing back but the paths it wrote (the same bytes this process would write). Used by
:func:`prosim.render.figures.write_figures`.
"""

from __future__ import annotations

import contextlib
import functools
import importlib
import multiprocessing
import multiprocessing.process
import os
import sys
import warnings
from collections.abc import Callable, Mapping, Sequence
from multiprocessing.connection import Connection
from pathlib import Path

__all__ = ["DRAW_WORKERS", "HELPER_TIMEOUT_S", "Prestarted", "default_draw_workers", "draw_in_parallel", "share_out"]


def share_out(names: Sequence[str], workers: int, cost: Mapping[str, float]) -> list[list[str]]:
    """``names`` in ``workers`` groups of about equal ``cost`` (a job's relative time, 1 where it has none;
    longest first, each to the least loaded group; empty groups dropped), each group in the order of ``names``."""
    groups: list[list[str]] = [[] for _ in range(max(1, workers))]
    load = [0.0] * len(groups)
    for name in sorted(names, key=lambda n: -cost.get(n, 1.0)):
        k = load.index(min(load))
        groups[k].append(name)
        load[k] += cost.get(name, 1.0)
    order = {name: i for i, name in enumerate(names)}
    return [sorted(g, key=order.__getitem__) for g in groups if g]


DRAW_WORKERS = 2
"""The most processes a run's figures are drawn with by default (six figures: two halves of about 1 s)."""


def default_draw_workers() -> int:
    """``DRAW_WORKERS``, but no more than this machine's CPUs."""
    return min(DRAW_WORKERS, os.cpu_count() or 1)


HELPER_TIMEOUT_S = 60.0
"""How long ``draw_in_parallel`` waits for a forked helper's share (a run's figures take a few seconds); a helper
that has not answered by then is stopped and its share drawn in this process."""


def draw_in_parallel(
    write: Callable[[str], Path], names: Sequence[str], workers: int, cost: Mapping[str, float]
) -> list[Path]:
    """``[write(name) for name in names]``, shared out by ``cost`` (:func:`share_out`) between this process and
    ``workers - 1`` forked ones.

    Each figure is drawn on its own Agg canvas from data the fork copied, so a forked helper needs nothing
    sent to it and nothing back but "done" (its files are the same bytes this process would write). A helper
    runs only matplotlib and numpy: never the engine and never the terminal (its stdout and stderr are
    /dev/null, so a lock a spinner thread of the parent held at the fork cannot block it). Where fork is not
    available (not Linux), or a helper fails or dies, this process draws that helper's share itself, so errors
    surface here as they would without helpers.
    """
    groups = share_out(names, workers, cost)
    if len(groups) == 1 or not _can_fork():
        return [write(name) for name in names]
    with Prestarted(len(groups) - 1, functools.partial(_draw_group, write, groups[1:])) as helpers:
        helpers.submit()
        written = {name: write(name) for name in groups[0]}
        answers = helpers.collect()
    for group, paths in zip(groups[1:], answers, strict=True):
        if paths is not None and len(paths) == len(group):
            written.update(zip(group, paths, strict=True))
        else:  # it failed: draw its share here, so its error (if any) is raised here
            written.update({name: write(name) for name in group})
    return [written[name] for name in names]


def _draw_group(write: Callable[[str], Path], groups: list[list[str]], k: int, n: int) -> list[Path]:
    """A :func:`draw_in_parallel` helper's job: the ``k``-th group."""
    return [write(name) for name in groups[k]]


def _can_fork() -> bool:
    return sys.platform == "linux" and "fork" in multiprocessing.get_all_start_methods()


class Prestarted:
    """Helpers forked *before* the numerical work, that import the drawing code while this process computes.

    ``Prestarted(workers, target)`` forks one process at once (on Linux; none elsewhere), which imports ``target``
    ("module:function", or a function the fork copies) meanwhile and then forks the other ``workers - 1`` from
    itself, so the drawing code is imported once, not once per helper (on a 2-core machine the second import
    competed with the run for the CPU). Each helper then waits for one job:
    :meth:`submit` sends every helper the same arguments plus its index and the helper count, :meth:`collect`
    gathers what each ``target(*args, k, n)`` returned (a list, or None where a helper failed, died or did not
    answer within ``HELPER_TIMEOUT_S``); :meth:`run` is both. Forking before the run starts is what makes this
    safe: the helpers never hold the engine or a thread's lock, only what a fresh interpreter running the drawing
    code holds. Their stdout and stderr are /dev/null; :meth:`close` (or leaving a
    ``with`` block) stops the ones not used. ``prepare`` ("module:function"), if given, runs once in the first
    helper after the import and before the other forks, so that what it loads (fonts, parsers) is loaded once
    for all of them; if it fails the helpers go on without it.
    """

    def __init__(self, workers: int, target: str | Callable[..., list], prepare: str | None = None):
        self._process: multiprocessing.process.BaseProcess | None = None
        self._conns: list[Connection] = []
        if workers < 1 or not _can_fork():
            return
        context = multiprocessing.get_context("fork")
        pipes = [context.Pipe(duplex=True) for _ in range(workers)]
        # one process imports the drawing code, then forks the other helpers from itself: the import is paid once
        helper = context.Process(target=_serve_all, args=(target, [there for _, there in pipes], prepare), daemon=True)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            helper.start()
        for _, there in pipes:
            there.close()
        self._process = helper
        self._conns = [here for here, _ in pipes]

    @property
    def workers(self) -> int:
        return len(self._conns)

    def submit(self, *args: object) -> None:
        """Send every helper its job: ``target(*args, k, n)``."""
        n = len(self._conns)
        for k, conn in enumerate(self._conns):
            with contextlib.suppress(BrokenPipeError, OSError):  # it died: its answer is None
                conn.send((*args, k, n))

    def collect(self) -> list[list | None]:
        """Every helper's answer, in helper order (None for one that failed); ends the helpers."""
        answers: list[list | None] = []
        for conn in self._conns:
            answer = None
            try:
                if conn.poll(HELPER_TIMEOUT_S):  # never wait on a helper that hangs
                    answer = conn.recv()
            except (EOFError, OSError):  # it died
                answer = None
            answers.append(answer if isinstance(answer, list) else None)
        self.close()
        return answers

    def run(self, *args: object) -> list[list | None]:
        """:meth:`submit` then :meth:`collect`."""
        self.submit(*args)
        return self.collect()

    def close(self) -> None:
        for conn in self._conns:
            with contextlib.suppress(BrokenPipeError, OSError):
                conn.send(None)
            conn.close()
        self._conns = []
        helper, self._process = self._process, None
        if helper is not None:  # the first helper; the ones it forked end on their own (their pipes are closed)
            helper.join(timeout=1.0)
            if helper.is_alive():
                helper.terminate()
                helper.join()

    def __enter__(self) -> Prestarted:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _resolve(target: str) -> Callable:
    """The function named by "module:function" (the module imported)."""
    module, name = target.split(":")
    return getattr(importlib.import_module(module), name)


def _serve_all(target: str | Callable[..., list], conns: list[Connection], prepare: str | None = None) -> None:
    """The first :class:`Prestarted` helper: import ``target``, run ``prepare``, fork one helper from itself for
    each further pipe (each then holds the imported code without importing it again), answer its own job, exit.
    None of them touches the terminal: their stdout and stderr are /dev/null."""
    with open(os.devnull, "w") as null, contextlib.redirect_stdout(null), contextlib.redirect_stderr(null):
        function: Callable[..., list] | None = None
        try:
            function = _resolve(target) if isinstance(target, str) else target
        except BaseException:  # noqa: BLE001 - every helper answers None: the parent draws everything itself
            function = None
        if prepare is not None and function is not None:
            with contextlib.suppress(Exception):  # only a head start: the helpers draw all the same without it
                _resolve(prepare)()
        mine = conns[0]
        for k in range(1, len(conns)):
            if os.fork() == 0:  # a forked helper serves pipe k alone
                for j, other in enumerate(conns):
                    if j != k:
                        other.close()
                _answer(function, conns[k])
                os._exit(0)
        for other in conns[1:]:
            other.close()
        _answer(function, mine)
    os._exit(0)


def _answer(function: Callable[..., list] | None, conn: Connection) -> None:
    """Wait for one job on ``conn`` (or none), answer it: the function's list, or None if it failed (the parent
    then draws this share itself and raises the error there)."""
    answer = None
    try:
        job = conn.recv()
        if job is not None and function is not None:
            answer = function(*job)
    except BaseException:  # noqa: BLE001 - the parent draws this share itself and raises the error there
        answer = None
    with contextlib.suppress(BrokenPipeError, OSError):
        conn.send(answer)
    conn.close()
