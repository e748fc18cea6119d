"""A self-contained HTML report of one or more run folders, built from their files only.

One module on purpose (over 450 lines): what the report's templates read, gathered in one place.

The document embeds its figures as base64 data URIs and its CSS inline, and names no external address at all
(the browser never goes to the network to show it). It never simulates: a run folder without figures gets them
drawn from its ``trajectory.npz`` (:func:`prosim.render.figures.write_figures`) in a temporary folder, or into
its own ``figures/`` when asked (``prosim report --write-figures``).

This module gathers what the report shows; the Jinja2 templates in ``prosim/render/templates/`` (shipped with
the package) lay it out, escaping every value (autoescape) and removing any ``scheme://`` from it.
"""

from __future__ import annotations

import base64
import contextlib
import dataclasses
import math
import re
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

import jinja2
import numpy as np
import yaml
from markupsafe import Markup

import prosim
from prosim.analysis.people import BEYOND, SETTLED_EPS, load_label
from prosim.analysis.record import GaitMetrics, Margin
from prosim.analysis.sweep.summary import count_verdicts, load_last_sweep, rank_records
from prosim.config import load_subject, parse_design
from prosim.config.sweep import axis_field
from prosim.errors import DesignError, ProsimError
from prosim.render.figures import FIGURE_NAMES, JOINTS, write_figures
from prosim.render.run_folder import RunData, load_run
from prosim.render.sweep_figures import sweep_figure_paths

__all__ = ["FIGURE_CAPTIONS", "SECTIONS", "build_report", "write_report"]

#: The sections of each run, in order: (id suffix, heading); each is a macro of ``templates/run.html``.
SECTIONS = (
    ("verdict", "Verdict"),
    ("results", "Results"),
    ("contact", "Contact with the ground"),
    ("people", "Against people walking"),
    ("metrics", "Metrics"),
    ("eigenvalues", "Eigenvalues"),
    ("figures", "Figures"),
    ("design", "Design"),
    ("subject", "Subject"),
    ("provenance", "Provenance"),
)

#: What each figure shows, under it.
FIGURE_CAPTIONS = MappingProxyType(
    {
        "tiles": (
            "Walking tiles: the walker at evenly spaced instants of each domain, walking left to right "
            "(the paper's Figs. 4 and 6). The prosthesis is red, the human legs dark; a triangle marks the "
            "stance foot."
        ),
        "phase": (
            "Phase portraits over one period: each joint's rate against its angle. Dashed lines are the "
            "impacts (pre- to post-impact state); the circle is the fixed point."
        ),
        "outputs": (
            "Outputs against the human functions over the phase variable tau, per domain (the paper's "
            "Fig. 6, top rows). Solid: actual; dashed: desired; red: the prosthetic knee, tracked by its PD "
            "law."
        ),
        "torques": ("Joint torques over one period; the prosthetic knee red and thick. Dotted lines are the impacts."),
        "contact": (
            "The ground's force on the stance foot over one period, against the design's limits: the vertical "
            "force over body weight (below 0 the ground would have to pull), the friction the foot needs "
            "(|Fx|/Fz) against the friction coefficient, and the centre of pressure an actuated ankle implies "
            "against the foot's heel and toe (shaded), and the swing foot's height against the ground and the "
            "depth allowed below it (a cross marks the deepest point past it). Dotted lines are the impacts; the "
            "post-impact windows, reported but not judged, are shaded."
        ),
        "eigenvalues": (
            "Eigenvalues of the Poincare map's Jacobian on the guard (Arnoldi's Ritz values): the complex "
            "plane with the unit circle (all inside: a stable gait) and the moduli on a log scale."
        ),
        "walking": "Animation: the walker repeating its period (or until the fall).",
    }
)

#: Figures drawn two columns wide: on a phone they keep a legible size and scroll sideways.
_WIDE_FIGURES = frozenset({"tiles", "outputs", "walking"})
#: The leg a step stands on, in words.
_STANCE_WORDS = MappingProxyType({"human": "the human leg", "prosthesis": "the prosthesis"})
#: Metric key suffixes and their units, longest first (docs/metrics.md).
_UNITS = (
    ("_rad_per_s", "rad/s"),
    ("_m_per_s", "m/s"),
    ("_pct", "%"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_Nm", "N m"),
    ("_W", "W"),
    ("_J", "J"),
    ("_s", "s"),
    ("_m", "m"),
)
#: Comparison rows from the metrics: (path in ``metrics``, row name, number format).
_COMPARED_METRICS = (
    *(
        (("joints", joint, "peak_torque_outside_Nm_per_kg"), f"{words}: peak torque outside the window (N m/kg)", ".2f")
        for joint, words in (
            ("ankle", "ankle"),
            ("knee", "knee"),
            ("hip", "hip"),
            ("prosthetic_knee", "prosthetic knee"),
            ("prosthetic_ankle", "prosthetic ankle"),
        )
    ),
    (("joints", "prosthetic_knee", "rms_torque_Nm"), "prosthetic knee rms torque (N m)", ".1f"),
    (("joints", "prosthetic_knee", "positive_work_J"), "prosthetic knee positive work per stride (J)", ".2f"),
    (("joints", "prosthetic_knee", "net_work_J"), "prosthetic knee net work per stride (J)", ".2f"),
    (
        ("symmetry", "heel_strike_step_duration_pct"),
        "step-duration symmetry index (%): the human leg's step (ending at its heel strike: the one standing on "
        "the prosthesis) minus the prosthesis' step, over their mean",
        "+.1f",
    ),
    (
        ("symmetry", "heel_strike_step_length_pct"),
        "step-length symmetry index (%), the same clinical steps",
        "+.1f",
    ),
    (("effort", "cost_of_transport"), "cost of transport (positive work)", ".3f"),
    (("effort", "absolute_work_cost_of_transport"), "cost of transport (absolute work)", ".3f"),
)
_URL = re.compile(r"\b[a-z][a-z0-9+.-]*://", re.IGNORECASE)


# ----------------------------------------------------------------------------------------------------
# Values as text (the templates' filter and finalizer)


def _num(value: float | str | None, fmt: str = ".4f") -> str:
    """A number for a table cell; None as a dash, non-finite numbers as words, text (and a bool) as it is."""
    if isinstance(value, str | bool):
        return str(value)
    if value is None:
        return "\u2014"
    if isinstance(value, float) and not math.isfinite(value):
        return "inf" if value > 0 else ("-inf" if value < 0 else "nan")
    return format(value, fmt)


def _without_address(value: object) -> object:
    """Every value a template prints, as text with any ``scheme://`` removed, so the report names no address
    (markup that the templates made themselves passes as it is)."""
    return value if isinstance(value, Markup) else _URL.sub("", str(value))


@cache
def _templates() -> tuple[jinja2.Environment, Markup]:
    """The templates' environment (autoescape, every printed value through :func:`_without_address`) and the
    style sheet (the package's own file, inlined as it is)."""
    loader = jinja2.PackageLoader("prosim.render", "templates")
    env = jinja2.Environment(
        loader=loader,
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        finalize=_without_address,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["num"] = _num
    env.filters["load_label"] = load_label
    env.globals.update(sections=SECTIONS, joints=JOINTS, beyond=BEYOND, settled_eps=SETTLED_EPS)
    css, _, _ = loader.get_source(env, "report.css")
    return env, Markup(css)


def _data_uri(path: Path) -> str:
    kind = "gif" if path.suffix.lower() == ".gif" else "png"
    return f"data:image/{kind};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


# ----------------------------------------------------------------------------------------------------
# One run


@dataclass(frozen=True)
class _Figure:
    """A figure file (its stem) embedded as a data URI."""

    name: str
    uri: str

    @property
    def caption(self) -> str:
        return FIGURE_CAPTIONS.get(self.name, self.name)

    @property
    def wide(self) -> bool:
        return self.name in _WIDE_FIGURES


@dataclass(frozen=True)
class _Run:
    """A run folder as the report needs it: its files, its figures, its subject, a label and an anchor."""

    data: RunData
    anchor: str
    figures: tuple[_Figure, ...]  # in the report's order
    subject: Mapping  # subject.yaml validated and dumped ({} when unreadable)
    label: str  # the folder's shortest path suffix that no other run of the report shares

    @property
    def result(self) -> Mapping:
        """The run's record as ``result.json`` writes it."""
        return self.data.result.to_json()

    @property
    def link(self) -> tuple[str, str]:
        """The run's label and anchor, for a link to its section."""
        return self.label, self.anchor

    @property
    def model(self) -> str:
        """``healthy`` or ``prosthetic``: the trajectory's kind, else the run folder's design."""
        if self.data.trajectory is not None:
            return str(self.data.trajectory["kind"])
        try:
            return parse_design(yaml.safe_load(self.data.design_text) or {}, "design.yaml").model
        except (ProsimError, yaml.YAMLError):
            return "?"

    @property
    def first_domain(self) -> str:
        return self.data.domain_names[0] if self.data.domain_names else "the period"

    @property
    def peak_prosthetic_knee(self) -> float | None:
        traj = self.data.trajectory
        if traj is None:
            return None
        torque = np.abs(np.asarray(traj["prosthetic_knee_torque"], dtype=float))
        return None if torque.size == 0 or np.all(np.isnan(torque)) else float(np.nanmax(torque))

    @property
    def steps(self) -> list[dict[str, Any]]:
        """The steps of one period, each with its stance leg in words."""
        steps = self.result.get("steps") or []
        return [
            {**s, "standing_on": _STANCE_WORDS.get(s.get("stance_leg", ""), s.get("stance_leg", "?"))} for s in steps
        ]

    @property
    def eigenvalues(self) -> list[tuple[float, float, float]]:
        """``(re, im, modulus)`` of each eigenvalue, in the file's order."""
        return [(re_, im, abs(complex(re_, im))) for re_, im in self.result.get("eigenvalues") or []]

    @property
    def metric_rows(self) -> list[tuple[str, str]]:
        return _metric_rows(self.data.result.metrics)

    @property
    def subject_rows(self) -> list[tuple[str, str]]:
        return _subject_rows(self.subject)


def _figure_files(folder: Path) -> list[Path]:
    """The PNGs (and the GIF) in ``folder``: the known figures in their order, then the others by name."""
    if not folder.is_dir():
        return []
    found = {p.stem: p for p in sorted(folder.glob("*.png"))}
    ordered = [found.pop(name) for name in FIGURE_NAMES if name in found]
    ordered += list(found.values())
    gif = folder / "walking.gif"
    return ordered + ([gif] if gif.is_file() else [])


def _figures(run_dir: Path, into_run_folder: bool = False) -> tuple[_Figure, ...]:
    """The run's figures as data URIs. A folder without any is not written to: its figures are drawn from the
    trajectory in a temporary folder, or, with ``into_run_folder``, into its own ``figures/`` (elsewhere when
    that folder is read-only)."""
    files = _figure_files(run_dir / "figures")
    if any(p.suffix == ".png" for p in files):
        return tuple(_Figure(p.stem, _data_uri(p)) for p in files)
    if into_run_folder:
        with contextlib.suppress(OSError):  # a read-only run folder: drawn in a temporary folder below
            write_figures(run_dir)
            return tuple(_Figure(p.stem, _data_uri(p)) for p in _figure_files(run_dir / "figures"))
    with tempfile.TemporaryDirectory() as tmp:
        write_figures(run_dir, out=Path(tmp))
        return tuple(_Figure(p.stem, _data_uri(p)) for p in _figure_files(Path(tmp)))


def _subject_of(run_dir: Path) -> dict:
    """The subject's id and anthropometrics (from subject.yaml, validated; {} when unreadable)."""
    path = run_dir / "subject.yaml"
    if not path.is_file():
        return {}
    try:
        subject = load_subject(path)
    except ProsimError:
        return {}
    return subject.model_dump(mode="json")


def _distinct_labels(folders: Sequence[Path]) -> list[str]:
    """Each folder's shortest path suffix that no other folder's path ends with (``paper/P1`` and
    ``paper-as-printed/P1``); a folder given again is numbered (``P1``, ``P1 #2``)."""
    parts = [Path(f).absolute().parts for f in folders]
    labels = []
    for i, mine in enumerate(parts):
        others = [p for j, p in enumerate(parts) if j != i and p != mine]
        k = 1
        while k < len(mine) and any(p[-k:] == mine[-k:] for p in others):
            k += 1
        again = parts[:i].count(mine)
        labels.append("/".join(mine[-k:]) + (f" #{again + 1}" if again else ""))
    return labels


def _load(run_dirs: Sequence[Path], into_run_folders: bool = False) -> list[_Run]:
    runs = []
    labels = _distinct_labels(run_dirs)
    for k, (run_dir, label) in enumerate(zip(run_dirs, labels, strict=True), start=1):
        data = load_run(Path(run_dir))
        figures = _figures(data.run_dir, into_run_folders)
        runs.append(_Run(data, f"run-{k}", figures, _subject_of(data.run_dir), label))
    return runs


def _subject_rows(subject: Mapping) -> list[tuple[str, str]]:
    """Rows (name, text) of the subject's id, description and key anthropometrics."""
    seg = subject.get("segments", {})
    rows = [("id", str(subject.get("id"))), ("description", str(subject.get("description", "")))]
    for key, name, unit in (
        ("sex", "sex", ""),
        ("age", "age", "years"),
        ("height", "height", "m"),
        ("weight_printed", "weight as printed", "kg"),
    ):
        if subject.get(key) is not None:
            rows.append((name, f"{subject[key]} {unit}".strip()))
    rows.append(("hip mass", f"{seg.get('hip_mass')} kg"))
    for part in ("thigh", "shank"):
        s = seg.get(part) or {}
        rows.append(
            (
                f"{part} (each leg)",
                f"mass {s.get('mass')} kg, length {s.get('length')} m, centre of mass at {s.get('com')} of the "
                f"length, inertia {s.get('inertia')} kg m\u00b2",
            )
        )
    return rows


def _words(name: str, units: str | None) -> str:
    """A record field's name in words, without the unit suffix its ``result.json`` key carries (the units
    themselves come from the field's declaration, prosim.analysis.record)."""
    for suffix, unit in _UNITS:
        if units and unit == units and name.endswith(suffix):
            return name[: -len(suffix)].replace("_", " ")
    return name.replace("_", " ")


def _cell(value: Any) -> str:
    items = value if isinstance(value, tuple) else (value,)
    return " / ".join(x if isinstance(x, str) else _num(x, ".4g") for x in items)


def _metric_rows(metrics: GaitMetrics | None) -> list[tuple[str, str]]:
    """Rows (name, value with unit) of a run's metrics (docs/metrics.md), units from the record's fields; a value
    with a per-kilogram twin (``NAME_per_kg``) shows it beside, in parentheses."""
    if metrics is None:
        return []
    rows: list[tuple[str, str]] = []

    def add(record: Any, prefix: str, inherited: str) -> None:
        names = {f.name for f in dataclasses.fields(record)}
        for f in dataclasses.fields(record):
            value, units = getattr(record, f.name), f.metadata.get("units") or inherited
            if value is None or f.name == "robustness" or f.name.endswith("_per_kg"):
                continue
            words = _words(f.name, units) + (" symmetry index" if units == "%" else "")
            if dataclasses.is_dataclass(value):
                add(value, f"{prefix}{words}: ", units)
                continue
            text = f"{_cell(value)} {units}".strip()
            if f"{f.name}_per_kg" in names:
                text += f" ({_cell(getattr(record, f'{f.name}_per_kg'))} {units}/kg)"
            rows.append((f"{prefix}{words}", text))

    add(metrics, "", "")
    if metrics.robustness is not None:
        for f in dataclasses.fields(metrics.robustness):
            margin, unit = getattr(metrics.robustness, f.name), f.metadata.get("units") or ""
            if isinstance(margin, Margin):
                bound = "\u2265 " if margin.at_least else ""
                text = f"{bound}{_num(margin.value, '.4g')} \u00b1 {_num(margin.resolution, '.2g')} {unit}"
                rows.append((f"robustness: {_words(f.name, unit)}", text))
    return rows


# ----------------------------------------------------------------------------------------------------
# Several runs side by side, and sweeps


def _metric(run: _Run, path: Sequence[str]) -> float | None:
    node = run.result.get("metrics") or {}
    for key in path:
        node = node.get(key) if isinstance(node, Mapping) else None
    return node if isinstance(node, int | float) else None


def _comparison_rows(runs: Sequence[_Run]) -> list[tuple[str, list[float | None], str]]:
    """The comparison's numeric rows: (name, one value per run or None, number format)."""
    rows: list[tuple[str, list[float | None], str]] = [
        ("spectral radius", [r.result.get("spectral_radius") for r in runs], ".4f")
    ]
    for stance, words in (("human", "standing on the human leg"), ("prosthesis", "standing on the prosthesis")):
        steps = [next((s for s in r.steps if s.get("stance_leg") == stance), None) for r in runs]
        if any(steps):
            rows.append((f"{words}: duration (s)", [s["duration"] if s else None for s in steps], ".4f"))
            rows.append((f"{words}: length (m)", [s["length"] if s else None for s in steps], ".4f"))
    periods = [sum(s["duration"] for s in r.steps) or None for r in runs]
    speeds = [sum(s["length"] for s in r.steps) / p if p else None for r, p in zip(runs, periods, strict=True)]
    rows.append(("period (s)", periods, ".4f"))
    rows.append(("mean speed (m/s)", speeds, ".3f"))
    rows.append(("peak |prosthetic knee torque| (N m)", [r.peak_prosthetic_knee for r in runs], ".1f"))
    for path, words, fmt in _COMPARED_METRICS:
        values = [_metric(r, path) for r in runs]
        if any(v is not None for v in values):
            rows.append((words, values, fmt))
    return rows


def is_sweep_folder(folder: Path) -> bool:
    """A folder written by ``prosim sweep`` (a ``results.sqlite`` store, no ``result.json``)."""
    return (folder / "results.sqlite").is_file() and not (folder / "result.json").exists()


@dataclass(frozen=True)
class _Sweep:
    """A sweep folder as the report shows it: designs per verdict, the best stable ones, its figures."""

    folder: Path
    anchor: str
    axes: list[str]
    headings: list[str]  # each axis with its units, as the best designs' table heads its columns
    designs: int
    counts: dict[str, int]  # by verdict and reason
    best: tuple[dict[str, Any], ...]  # the ten stable designs with the smallest spectral radius
    figures: tuple[_Figure, ...]


def _sweep(folder: Path, anchor: str) -> _Sweep:
    """A sweep folder's last sweep, read without writing."""
    axes, records = load_last_sweep(folder)
    stable = [r for r in records if r["verdict"] == "stable"]
    best = rank_records(stable, "spectral_radius", n_best=10)
    figures = tuple(_Figure(png.stem, _data_uri(png)) for png in sweep_figure_paths(folder))
    headings = [_axis_heading(path) for path in axes]
    return _Sweep(folder, anchor, axes, headings, len(records), count_verdicts(records, reasons=True), best, figures)


def _axis_heading(path: str) -> str:
    """A sweep axis as a column heading: its dotted path and its units (``prosthesis.knee.kp (N m/rad)``)."""
    try:
        units = axis_field(path).units
    except KeyError:  # a store from another prosim version may hold an axis this one does not know
        units = None
    return f"{path} ({units})" if units else path


# ----------------------------------------------------------------------------------------------------
# The document


def build_report(run_dirs: list[Path], write_run_figures: bool = False) -> str:
    """One self-contained HTML document for the run folders ``run_dirs`` (read, never simulated).

    Per run (labelled by the shortest path suffix that tells it from the others): the verdict in words, the
    fixed point and the steps, the eigenvalues, the figures (embedded as base64 PNGs; drawn from
    ``trajectory.npz`` when the folder has no ``figures/``), the design YAML, the subject and the provenance.
    With several runs, a comparison table comes first. A sweep folder (written by ``prosim sweep``) shows its
    designs per verdict, its best stable designs (numbers to 4 significant digits) and its figure.

    Parameters
    ----------
    run_dirs
        Folders written by ``prosim simulate`` (or ``prosim sweep``).
    write_run_figures
        Draw the figures of a run folder that has none into its ``figures/`` (by default: in a temporary
        folder, leaving the run folder as it is).

    Returns
    -------
    str
        The HTML document (inline CSS, no external address anywhere).

    Raises
    ------
    DesignError
        When a folder is not a run folder (no ``result.json``), or no folder is given.
    """
    if not run_dirs:
        raise DesignError("no run folders given: pass one or more folders written by `prosim simulate`")
    sweep_dirs = [Path(d) for d in run_dirs if is_sweep_folder(Path(d))]
    runs = _load([Path(d) for d in run_dirs if not is_sweep_folder(Path(d))], write_run_figures)
    sweeps = [_sweep(d, f"sweep-{k}") for k, d in enumerate(sweep_dirs, start=1)]
    env, css = _templates()
    return env.get_template("report.html").render(
        title="prosim report: " + ", ".join([*(r.label for r in runs), *(f"sweep {s.folder.name}" for s in sweeps)]),
        css=css,
        runs=runs,
        sweeps=sweeps,
        comparison=_comparison_rows(runs) if len(runs) > 1 else None,
        version=prosim.__version__,
    )


def write_report(run_dirs: list[Path], out: Path, write_run_figures: bool = False) -> Path:
    """Write :func:`build_report` of ``run_dirs`` to the file ``out`` (folder created); return ``out``."""
    out = Path(out)
    text = build_report(run_dirs, write_run_figures)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    return out
