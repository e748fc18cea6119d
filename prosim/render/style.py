"""One look for every prosim figure: sizes, colours, fonts, and a Figure factory on the Agg canvas.

Nothing here touches matplotlib's global state: the rc settings are applied through
:func:`matplotlib.rc_context` around building and saving a figure, and each figure gets its own Agg canvas
(the object API; pyplot is never imported).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import MappingProxyType

import matplotlib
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
    "PROSTHESIS_COLOR",
    "RC",
    "domain_color",
    "figure_style",
    "new_figure",
    "save_figure",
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


def new_figure(width: float, height: float) -> Figure:
    """A white Figure of ``width`` x ``height`` inches on its own Agg canvas, with constrained layout.

    Call it inside :func:`figure_style` so the figure picks up the prosim look.
    """
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: Path) -> Path:
    """Write ``fig`` as a PNG at :data:`DPI` (inside :func:`figure_style`) and return ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with figure_style():
        fig.savefig(path, dpi=DPI, format="png")
    return path
