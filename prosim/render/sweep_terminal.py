"""A sweep in the terminal: the progress bar and the summary tables (the figures are in
:mod:`prosim.render.sweep_figures`).

- :class:`SweepProgress`: a rich progress bar fed by the sweep's ``progress(done, total, counts)`` callback
  (done / total, stable / unstable / failed counts, elapsed time and ETA);
- :func:`summary_tables`: the summary as rich tables (counts per verdict, stable range per axis, best designs).
"""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table

from prosim.analysis.sweep import SweepRun, SweepSummary

__all__ = ["FAILED", "SweepProgress", "summary_tables"]

#: Verdicts counted as "failed" on the progress bar.
FAILED = ("falls", "no_orbit", "error")


class SweepProgress:
    """A rich progress bar for :func:`~prosim.analysis.sweep.run_sweep`; use as a context manager and pass
    :meth:`update` as the ``progress`` callback."""

    def __init__(self, console: Console):
        self._progress = Progress(
            TextColumn("sweep"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[counts]}"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=console,
        )
        self._task = self._progress.add_task("sweep", total=None, counts="")
        self._started = False

    def __enter__(self) -> SweepProgress:
        self._progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._progress.stop()

    def update(self, done: int, total: int, counts: dict[str, int]) -> None:
        """``progress(done, total, counts)``: redraw the bar (the first call sets the designs already stored,
        so they do not count into the speed behind the ETA)."""
        failed = sum(counts.get(v, 0) for v in FAILED)
        text = (
            f"[green]{counts.get('stable', 0)} stable[/] [magenta]{counts.get('infeasible', 0)} infeasible[/] "
            f"[yellow]{counts.get('unstable', 0)} unstable[/] [red]{failed} failed[/]"
        )
        if not self._started:
            self._progress.reset(self._task, total=total, completed=done, counts=text)
            self._started = True
        else:
            self._progress.update(self._task, total=total, completed=done, counts=text)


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
        lines.append(f"  {r.path}: {where} ({r.stable} of {r.tried} values)")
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
    return [head, counts, ranges, best, f"initial guess of every orbit search: {summary.guess_note}"]
