"""A sweep in the terminal: the progress bar and the summary tables (the figures are in
:mod:`prosim.render.sweep_figures`).

- :class:`SweepProgress`: a rich progress bar fed by the sweep's ``progress(done, total, counts)`` callback
  (done / total, the counts by class of verdict, elapsed time and ETA);
- :func:`summary_tables`: the summary as rich tables (counts per verdict, stable range per axis, best designs).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import Any

from rich.console import Console, RenderableType
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table
from rich.text import Text

from prosim.analysis.sweep import SweepRun, SweepSummary

__all__ = ["CLASSES", "ETA_AFTER", "ETA_SHARE", "SweepProgress", "summary_tables"]

#: The bar's classes of verdicts: (label, colour, verdicts counted).
CLASSES = (
    ("stable", "green", ("stable",)),
    ("infeasible", "magenta", ("infeasible",)),
    ("unstable", "yellow", ("unstable",)),
    ("falls", "red", ("falls", "no_orbit")),
    ("error", "bold red", ("error",)),
)
#: The ETA is shown once this session has computed at least this many designs and this share of its work.
ETA_AFTER = 5
ETA_SHARE = 0.10


class _TwoLines(Progress):
    """The bar on its first line and the counts by class on the second, so that neither is cut short on an
    80-column terminal (on one line they need about 95)."""

    def __init__(self, *columns: Any, console: Console):
        self.counts = Text("  starting")
        """The second line (set by ``SweepProgress``)."""
        super().__init__(*columns, console=console)

    def get_renderables(self) -> Iterable[RenderableType]:
        yield self.make_tasks_table(self.tasks)
        yield self.counts


class SweepProgress:
    """A rich progress bar for :func:`~prosim.analysis.sweep.run_sweep`; use as a context manager and pass
    :meth:`update` as the ``progress`` callback.

    The first line shows the bar, done / total, the elapsed time and an ETA from this session's speed, once it
    has computed at least :data:`ETA_AFTER` designs and :data:`ETA_SHARE` of those it has to compute (``ETA
    --:--`` before); the second the designs by class (stable, infeasible, unstable, falls: ``falls`` and
    ``no_orbit``, error) or what the sweep is doing before its first design. :attr:`text` is the last state
    drawn, on one line, without markup.
    """

    def __init__(self, console: Console, clock: Callable[[], float] = time.monotonic):
        self._clock = clock
        self._progress = _TwoLines(
            TextColumn("sweep"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            TextColumn("{task.fields[eta]}"),
            console=console,
        )
        self.text = "starting"
        self._task = self._progress.add_task("sweep", total=None, eta="ETA --:--")
        self._first: tuple[int, float] | None = None  # designs done and the time at the first update

    def __enter__(self) -> SweepProgress:
        self._progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._progress.stop()

    def note(self, text: str, status: str | None) -> None:
        """Print ``text`` above the bar (plain, never markup) and show ``status`` in the bar while it lasts (the
        elapsed time keeps ticking), or ``starting`` again for None."""
        self._progress.console.print(text, highlight=False, markup=False, soft_wrap=True)
        self.text = status or "starting"
        self._progress.counts = Text(f"  {self.text}")
        self._progress.refresh()

    def eta(self, done: int, total: int) -> str:
        """``ETA mm:ss`` (``h:mm:ss`` beyond an hour) from this session's speed, or ``ETA --:--`` too early."""
        if self._first is None:
            return "ETA --:--"
        first_done, first_time = self._first
        computed, to_compute = done - first_done, total - first_done
        elapsed = self._clock() - first_time
        if computed < ETA_AFTER or computed < ETA_SHARE * to_compute or elapsed <= 0:
            return "ETA --:--"
        seconds = round((total - done) * elapsed / computed)
        hours, rest = divmod(seconds, 3600)
        return f"ETA {hours}:{rest // 60:02d}:{rest % 60:02d}" if hours else f"ETA {rest // 60:02d}:{rest % 60:02d}"

    def update(self, done: int, total: int, counts: dict[str, int]) -> None:
        """``progress(done, total, counts)``: redraw the bar (the first call sets the designs already stored,
        so they do not count into the speed behind the ETA)."""
        if self._first is None:
            self._first = (done, self._clock())
        parts = [(label, colour, sum(counts.get(v, 0) for v in verdicts)) for label, colour, verdicts in CLASSES]
        line = Text("  ")
        for i, (label, colour, n) in enumerate(parts):
            line.append(f"{' ' if i else ''}{n} {label}", style=colour)
        eta = self.eta(done, total)
        self.text = f"{done}/{total} " + " ".join(f"{n} {label}" for label, _, n in parts) + f" {eta}"
        self._progress.counts = line
        self._progress.update(self._task, total=total, completed=done, eta=escape(eta))


def _fmt(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        if value == 0.0 or 1e-3 <= abs(value) < 1e6:
            return f"{value:.5g}" if abs(value) >= 1e4 else f"{value:.4g}"
        return f"{value:.3e}"
    return str(value)


def summary_tables(summary: SweepSummary, run: SweepRun | None = None) -> list[Any]:
    """The summary as rich renderables: a headline, counts per verdict, the stable range of each axis, the best
    designs, and where the orbit searches started."""
    head = f"sweep: {summary.total} designs, {summary.stored} stored"
    if run is not None:
        unit = "worker" if run.workers == 1 else "workers"
        head += (
            f"; {run.computed} computed now in {run.elapsed:.1f} s on {run.workers} {unit} ({run.backend}), "
            f"{run.skipped} found in the store"
        )
    counts = Table(title="designs by verdict", title_justify="left")
    counts.add_column("verdict", no_wrap=True)
    counts.add_column("designs", justify="right")
    counts.add_column("share", justify="right")
    for verdict, n in summary.counts.items():
        share = f"{100.0 * n / summary.stored:.1f} %" if summary.stored else "-"
        counts.add_row(verdict, str(n), share)
    if summary.stored < summary.total:
        counts.add_row("not yet computed", str(summary.total - summary.stored), "")
    lines = ["[bold]stable range per axis[/]"]
    for r in summary.ranges:
        units = f" {r.units}" if r.units and r.units != "dimensionless" else ""
        if r.stable == 0:
            where = "no stable design"
        elif r.values:
            where = f"stable at {', '.join(map(str, r.values))}"
        else:
            where = f"stable from {_fmt(r.low)} to {_fmt(r.high)}{units}"
        of = f"{r.tried} values" if r.tried == r.planned else f"the {r.tried} values computed so far, of {r.planned}"
        lines.append(f"  {r.path}: {where} ({r.stable} of {of})")
    ranges = "\n".join(lines)
    order = "largest first" if summary.descending else "smallest first"
    pool = "stable designs" if summary.counts.get("stable", 0) else "designs (none is stable)"
    best = Table(title=f"best {pool} by {summary.best_column}, {order}", title_justify="left")
    best.add_column("#", justify="right")
    axis_names = [r.path for r in summary.ranges]
    for name in axis_names:
        best.add_column(name, justify="right", overflow="fold")
    best.add_column("verdict")
    best.add_column("spectral radius", justify="right", overflow="fold")
    extra = summary.best_column not in ("spectral_radius", *axis_names)
    if extra:  # named in full in the title
        best.add_column(summary.best_column.rsplit(".", 1)[-1], justify="right", overflow="fold")
    for record in summary.best:
        cells = [
            str(record["index"]),
            *(_fmt(record.get(n)) for n in axis_names),
            record["verdict"],
            _fmt(record.get("spectral_radius")),
        ]
        if extra:
            cells.append(_fmt(record.get(summary.best_column)))
        best.add_row(*cells)
    if not summary.best:  # nothing to rank (no orbit, or no value in the column): said instead of an empty table
        orbits = sum(summary.counts.get(v, 0) for v in ("stable", "unstable", "infeasible"))
        why = " (none has a periodic orbit)" if orbits == 0 else ""
        ranked: Any = f"no design has a value of {summary.best_column} to rank by{why}"
    else:
        ranked = best
    return [head, counts, ranges, ranked, f"initial guess of every orbit search: {summary.guess_note}"]
