"""A run's figures drawn by helpers forked before the run is computed (``prosim simulate``'s default).

Drawing the figures costs the import of matplotlib and the drawing itself, after the run. Helpers forked as the
command starts import matplotlib and the figure code while this process loads the engine and finds the orbit
(on another core), then each draws its share of the figures from the run folder
(``prosim.render.figures.draw_share``). This module imports neither matplotlib nor the analysis, so that the
fork happens before both.
"""

from __future__ import annotations

from pathlib import Path

from prosim.render.parallel import Prestarted, default_draw_workers

TARGET = "prosim.render.figures:draw_share"
PREPARE = "prosim.render.figures:prepare_drawing"


def start_figure_helpers(figures: bool = True) -> Prestarted:
    """Fork the helpers now, ``default_draw_workers()`` of them (none without ``figures``, or where fork is not
    available: then ``finish_figures`` draws here)."""
    return Prestarted(default_draw_workers() if figures else 0, TARGET, PREPARE)


def finish_figures(helpers: Prestarted, run_dir: Path, gif: bool = False) -> list[Path]:
    """The figures of the run folder ``run_dir`` (``write_figures(run_dir, gif=gif)``'s files, the same bytes), drawn
    by ``helpers``; if any helper failed or there are none, all drawn here by ``write_figures``, so an error is
    raised here as it would be without helpers."""
    answers = helpers.run(str(run_dir), gif) if helpers.workers else [None]
    if any(answer is None for answer in answers):
        from prosim.render.figures import write_figures

        return write_figures(run_dir, gif=gif)
    done = sorted(pair for answer in answers if answer is not None for pair in answer)
    return [Path(path) for _, path in done]


__all__ = ["finish_figures", "start_figure_helpers"]
