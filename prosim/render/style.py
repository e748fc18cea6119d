"""One look for every prosim figure: sizes, colours, fonts, and a Figure factory on the Agg canvas.

Nothing here touches matplotlib's global state: the rc settings are applied through
:func:`matplotlib.rc_context` around building and saving a figure, and each figure gets its own Agg canvas
(the object API; pyplot is never imported).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, Literal

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = [
    "COLUMN_WIDTH",
    "DOMAIN_COLORS",
    "DPI",
    "FALL_COLOR",
    "HUMAN_STANCE_COLOR",
    "HUMAN_SWING_COLOR",
    "PAGE_WIDTH",
    "Margins",
    "PROSTHESIS_COLOR",
    "RC",
    "domain_color",
    "figure_style",
    "fixed_subplots",
    "new_figure",
    "row_title",
    "save_figure",
    "subplot_params",
]

#: Width of one column of a two-column paper (in).
COLUMN_WIDTH = 3.5
#: Width of a figure spanning both columns (in).
PAGE_WIDTH = 7.0
#: Resolution of the written PNGs (dots per inch).
DPI = 200

#: The prosthesis, everywhere (the paper's Fig. 6: "The red leg is the prosthesis").
PROSTHESIS_COLOR = "#d62728"
#: The human stance leg and the human swing leg: both dark, the swing leg a little lighter.
HUMAN_STANCE_COLOR = "#1a1a1a"
HUMAN_SWING_COLOR = "#5a5a5a"
#: Marks of a fall (the instant, the text).
FALL_COLOR = "#d62728"
#: One colour per domain (Okabe-Ito blue and green; red is kept for the prosthesis).
DOMAIN_COLORS = MappingProxyType({"H": "#0072B2", "HU": "#0072B2", "PR": "#009E73"})
#: Colours for domains of other names, in order.
_SPARE_COLORS = ("#E69F00", "#CC79A7", "#56B4E9", "#F0E442")

#: rc settings of every figure: small sans-serif fonts legible at column width, thin lines, no top/right
#: spines.
RC = MappingProxyType(
    {
        "font.size": 7.5,
        "axes.labelsize": 7.5,
        "axes.titlesize": 8.0,
        "xtick.labelsize": 6.5,
        "ytick.labelsize": 6.5,
        "legend.fontsize": 6.5,
        "legend.frameon": False,
        "axes.linewidth": 0.6,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "xtick.major.width": 0.6,
        "ytick.major.width": 0.6,
        "xtick.major.size": 2.5,
        "ytick.major.size": 2.5,
        "lines.linewidth": 1.0,
        "lines.markersize": 3.0,
        "grid.linewidth": 0.4,
        "grid.alpha": 0.4,
        "savefig.dpi": DPI,
        "savefig.facecolor": "white",
        "figure.facecolor": "white",
        "mathtext.default": "regular",
    }
)


def domain_color(name: str, names: tuple[str, ...] | list[str] = ()) -> str:
    """The colour of the domain ``name``; unknown names take spare colours by their index in ``names``."""
    if name in DOMAIN_COLORS:
        return DOMAIN_COLORS[name]
    index = list(names).index(name) if name in names else 0
    return _SPARE_COLORS[index % len(_SPARE_COLORS)]


@contextmanager
def figure_style() -> Iterator[None]:
    """Apply :data:`RC` for the duration of a ``with`` block (and restore the previous settings after it)."""
    with matplotlib.rc_context(dict(RC)):  # type: ignore[arg-type]  # matplotlib's stub types the keys as Literal
        yield


def new_figure(width: float, height: float, layout: Literal["constrained", "fixed"] = "constrained") -> Figure:
    """A white Figure of ``width`` x ``height`` inches on its own Agg canvas.

    ``layout="constrained"`` lets matplotlib's constrained layout place the axes when the figure is saved (it
    measures every label, about half of a figure's saving time); ``"fixed"`` leaves the placing to the builder,
    through :func:`fixed_subplots` (nothing measured). Call it inside :func:`figure_style` so the figure picks up
    the prosim look.
    """
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained" if layout == "constrained" else None)
    FigureCanvasAgg(fig)
    return fig


@dataclass(frozen=True)
class Margins:
    """The room (in) a fixed layout leaves around and between a grid of axes, for tick labels, axis labels, titles
    and legends.

    Attributes
    ----------
    left, right, bottom, top
        From the figure's edges to the grid's outer axes (in).
    wspace, hspace
        Between neighbouring columns and rows of axes (in).
    """

    left: float
    right: float
    bottom: float
    top: float
    wspace: float = 0.0
    hspace: float = 0.0


def subplot_params(width: float, height: float, nrows: int, ncols: int, margins: Margins) -> dict[str, float]:
    """The GridSpec parameters (figure fractions, and spaces as fractions of the mean axes' size, matplotlib's
    convention) that put a ``nrows`` x ``ncols`` grid into a ``width`` x ``height`` (in) figure with ``margins``.

    Raises
    ------
    ValueError
        When the margins leave no room for the axes.
    """
    axes_width = (width - margins.left - margins.right - (ncols - 1) * margins.wspace) / ncols
    axes_height = (height - margins.bottom - margins.top - (nrows - 1) * margins.hspace) / nrows
    if axes_width <= 0 or axes_height <= 0:
        raise ValueError(f"margins {margins} leave no room for {nrows} x {ncols} axes in {width} x {height} in")
    return {
        "left": margins.left / width,
        "right": 1.0 - margins.right / width,
        "bottom": margins.bottom / height,
        "top": 1.0 - margins.top / height,
        "wspace": margins.wspace / axes_width,
        "hspace": margins.hspace / axes_height,
    }


def fixed_subplots(
    fig: Figure,
    nrows: int,
    ncols: int,
    margins: Margins,
    width_ratios: Sequence[float] | None = None,
    **subplots: Any,
) -> np.ndarray:
    """A ``nrows`` x ``ncols`` array of Axes placed by ``margins`` (in) in a figure of ``layout="fixed"``.

    ``subplots`` go to :meth:`matplotlib.figure.Figure.subplots` (``sharex`` ...); the array is never squeezed.
    """
    width, height = fig.get_size_inches()
    grid: dict[str, Any] = dict(subplot_params(float(width), float(height), nrows, ncols, margins))
    if width_ratios is not None:
        grid["width_ratios"] = list(width_ratios)
    axes: np.ndarray = fig.subplots(nrows, ncols, squeeze=False, gridspec_kw=grid, **subplots)
    return axes


def row_title(fig: Figure, axes_of_row: Any, text: str, pad: float = 0.06, fontsize: float = 7.5) -> None:
    """A title for a row of axes (``axes_of_row``: any of them), at the figure's left, ``pad`` (in) above it."""
    top = axes_of_row.get_position().y1 + pad / float(fig.get_size_inches()[1])
    fig.text(0.01, top, text, fontsize=fontsize, ha="left", va="bottom")


PNG_COMPRESS_LEVEL = 1
"""zlib's level for the PNG files (Pillow's default is 6). PNG is lossless, so the pixels are the same at any
level; at 1 a run's six figures were 6 % larger (585 against 550 KB for S1) and took 90-140 ms less to save on
the 2-core development VM, about a tenth of their drawing."""


def save_figure(fig: Figure, path: Path) -> Path:
    """Write ``fig`` as a PNG at :data:`DPI` (inside :func:`figure_style`; zlib level :data:`PNG_COMPRESS_LEVEL`)
    and return ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with figure_style():
        fig.savefig(path, dpi=DPI, format="png", pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    return path
