"""What ``prosim tune`` shows: a summary table (rich) and ``tune.png``, per tuned function the data (each step
thin, the mean thick, a band of one weight either side), the fitted function and the tuned one (matplotlib)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from rich.markup import escape
from rich.table import Table

from prosim.analysis.fit.fitting import EXTRAPOLATION
from prosim.analysis.tune import TuneResult
from prosim.render.fit_figure import MEAN_COLOR, PANELS
from prosim.render.style import COLUMN_WIDTH, figure_style, new_figure, save_figure

__all__ = ["tune_figure", "tune_table", "write_tune_figure"]

FITTED_COLOR = "#0072B2"
TUNED_COLOR = "#d62728"
STEP_COLOR = "0.55"


def _column(result: TuneResult) -> str:
    """What the written subject is: tuned, the best point of an interrupted search, or the best attempt."""
    if result.found:
        return "tuned"
    if result.outcome.interrupted:
        return "best so far (interrupted)"
    return "best attempt (not walking)"


def _verdict(e) -> str:
    if e is None:
        return "-"
    rho = "" if e.spectral_radius is None else f", radius {e.spectral_radius:.4f}"
    fz = "" if e.min_fz_N is None else f", min Fz {e.min_fz_N:.0f} N"
    return f"{e.verdict}{f' ({e.reason})' if e.reason else ''}{rho}{fz}"


def _healthy(e) -> str:
    if e is None or e.healthy_verdict is None:
        return "-"
    rho = "" if e.healthy_radius is None else f", radius {e.healthy_radius:.4f}"
    return f"{e.healthy_verdict}{f' ({e.healthy_reason})' if e.healthy_reason else ''}{rho}"


def tune_table(result: TuneResult) -> Table:
    """Before and after, and per function its distance and the CMC of the steps with the tuned curve."""
    problem, best = result.problem, result.best
    table = Table(title=escape(f"prosim tune: {problem.resolved.subject.id} in {problem.resolved.design_path}"),
                  title_justify="left")  # fmt: skip
    table.add_column("", justify="left")
    table.add_column("start (the subject's functions)", justify="left")
    table.add_column(_column(result), justify="left")
    table.add_row("verdict", _verdict(result.start), _verdict(best))
    tuned = result.curves("tuned")
    for name in problem.functions:
        weight = problem.data.weight(name)
        start = result.start.distances[name] if result.start else float("nan")
        after = best.distances[name] if best else float("nan")
        steps_cmc = problem.data.steps_cmc(name)
        curve = problem.curve(name, tuned[name])
        cmc = problem.data.cmc_with(name, curve)
        raw = float(np.sqrt(np.mean((curve - problem.data.mean[name]) ** 2))) / problem.data.spread[name]
        table.add_row(
            f"{name}: distance (in weights of {weight:.4g})",
            f"{start:.3f}",
            f"{after:.3f} ({raw:.2f} of the data's spread {problem.data.spread[name]:.4g}); CMC steps + tuned "
            f"{cmc:.3f} (steps {steps_cmc:.3f})",
        )
    table.add_row("evaluations", "", f"{len(result.outcome.evaluations)} ({result.resumed} from tune.json)")
    table.add_row("search", "", escape(result.outcome.stopped))
    if problem.healthy is not None:
        table.add_row("its healthy design", _healthy(result.start), _healthy(best))
    return table


def tune_figure(result: TuneResult) -> Figure:
    """The data, fitted and tuned function of every function with a free coefficient."""
    problem = result.problem
    data = problem.data
    T = data.duration
    t = np.linspace(0.0, EXTRAPOLATION * T, 240)
    fitted, tuned = result.curves("fitted"), result.curves("tuned")
    names = problem.functions
    with figure_style():
        fig = new_figure(2 * COLUMN_WIDTH, 0.62 * COLUMN_WIDTH * len(names) + 0.5)
        axes = np.atleast_1d(fig.subplots(len(names), 1, sharex=True))
        for ax, name in zip(axes, names, strict=True):
            title, label, _ = PANELS[name]
            mean, w = data.mean[name], data.weight(name)
            ax.fill_between(data.tau, mean - w, mean + w, color="0.85", lw=0)
            for step in data.steps[name]:
                ax.plot(data.tau, step, color=STEP_COLOR, lw=0.5)
            ax.plot(data.tau, mean, color=MEAN_COLOR, lw=1.8)
            ax.plot(t, problem.curve(name, fitted[name], t), color=FITTED_COLOR, lw=1.0, ls="--")
            ax.plot(t, problem.curve(name, tuned[name], t), color=TUNED_COLOR, lw=1.3)
            ax.axvline(T, color="0.6", lw=0.5)
            d = result.best.distances[name] if result.best else float("nan")
            ax.set_title(f"{title}: distance {d:.2f} from the data's mean (in weights)", loc="left")
            ax.set_ylabel(label)
            ax.grid(True)
        axes[-1].set_xlabel(r"$\tau$, time from heel strike (s); the line marks the data's mean step T")
        handles = [
            Line2D([], [], color=STEP_COLOR, lw=0.5, label="steps"),
            Line2D([], [], color=MEAN_COLOR, lw=1.8, label="mean of the steps"),
            Patch(color="0.85", label="mean +- the distance's weight"),
            Line2D([], [], color=FITTED_COLOR, lw=1.0, ls="--", label="fitted (prosim fit)"),
            Line2D(
                [],
                [],
                color=TUNED_COLOR,
                lw=1.3,
                label=_column(result),
            ),
        ]
        fig.legend(handles=handles, loc="outside lower center", ncols=3)
        fig.suptitle(f"{problem.resolved.subject.id}: human functions tuned to walk ({_verdict(result.best)})")
    return fig


def write_tune_figure(result: TuneResult, path: str | Path) -> Path:
    """Draw :func:`tune_figure` and write it as a PNG at ``path``."""
    return save_figure(tune_figure(result), Path(path))
