"""A self-contained HTML report of one or more run folders, built from their files only.

The document embeds its figures as base64 data URIs and its CSS inline, and names no external address at all
(the browser never goes to the network to show it). It never simulates: a run folder without figures gets them
drawn from its ``trajectory.npz`` first (:func:`prosim.render.figures.write_figures`).
"""

from __future__ import annotations

import base64
import html
import math
import re
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

import prosim
from prosim.analysis.sweep.store import last_sweep
from prosim.config import load_subject
from prosim.errors import DesignError, ProsimError
from prosim.render.figures import FIGURE_NAMES, JOINTS, write_figures
from prosim.render.run_folder import RunData, load_run
from prosim.render.sweep_figures import sweep_figure_paths

__all__ = ["FIGURE_CAPTIONS", "SECTIONS", "build_report", "write_report"]

#: The sections of each run, in order: (id suffix, heading).
SECTIONS = (
    ("verdict", "Verdict"),
    ("results", "Results"),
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
        "eigenvalues": (
            "Eigenvalues of the Poincare map's Jacobian on the guard (7 reduced coordinates): the complex "
            "plane with the unit circle (all inside: a stable gait) and the moduli on a log scale."
        ),
        "walking": "Animation: the walker repeating its period (or until the fall).",
    }
)

#: Units and names of the 8 state variables.
_ANGLE_UNIT, _RATE_UNIT = "rad", "rad/s"
#: Figures drawn two columns wide: on a phone they keep a legible size and scroll sideways.
_WIDE_FIGURES = frozenset({"tiles", "outputs", "walking"})
#: The leg a step stands on, in words.
_STANCE_WORDS = MappingProxyType({"human": "the human leg", "prosthesis": "the prosthesis"})
_URL = re.compile(r"\b[a-z][a-z0-9+.-]*://", re.IGNORECASE)

_CSS = """
:root { --fg: #1a1a1a; --muted: #5a5a5a; --line: #d8d8d8; --bg: #ffffff; --band: #f5f6f8;
        --ok: #1b7a3a; --warn: #a66300; --bad: #b3261e; --prosthesis: #d62728; }
* { box-sizing: border-box; }
html { -webkit-text-size-adjust: 100%; text-size-adjust: 100%; }
body { margin: 0; color: var(--fg); background: var(--bg); line-height: 1.5;
       font: 16px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif; }
main, header, footer { max-width: 62rem; margin: 0 auto; padding: 0 1.25rem; }
header { padding-top: 1.5rem; }
h1 { font-size: 1.6rem; margin: 0 0 0.25rem; }
h2 { font-size: 1.35rem; margin: 2.5rem 0 0.5rem; padding-top: 1rem; border-top: 2px solid var(--fg); }
h3 { font-size: 1.1rem; margin: 1.75rem 0 0.5rem; }
p { margin: 0.5rem 0; }
.muted, figcaption, .tcap { color: var(--muted); }
nav ul { padding-left: 1.2rem; margin: 0.5rem 0; }
a { color: #0b5cab; }
.scroll { overflow-x: auto; -webkit-overflow-scrolling: touch; margin: 0.5rem 0 1rem; }
table { border-collapse: collapse; font-size: 0.92rem; font-variant-numeric: tabular-nums; }
.tcap { font-size: 0.85rem; margin: 1rem 0 0.25rem; }
th, td { padding: 0.3rem 0.7rem; border-bottom: 1px solid var(--line); text-align: left;
         vertical-align: top; }
tbody th { font-weight: 600; min-width: 7rem; }
thead th { border-bottom: 2px solid var(--fg); white-space: nowrap; }
td.num { text-align: right; white-space: nowrap; }
tbody tr:nth-child(even) { background: var(--band); }
pre { background: var(--band); padding: 0.75rem 1rem; overflow-x: auto; font-size: 0.82rem; line-height: 1.4;
      border-radius: 4px; }
code, pre { font-family: ui-monospace, SFMono-Regular, Menlo, Consolas, "Liberation Mono", monospace; }
.verdict { display: inline-block; font-weight: 700; padding: 0.1rem 0.6rem; border-radius: 1rem;
           color: #fff; }
.verdict-stable { background: var(--ok); }
.verdict-unstable { background: var(--warn); }
.verdict-no_orbit, .verdict-falls { background: var(--bad); }
.explanation { max-width: 48rem; }
figure { margin: 1.25rem 0; }
.figscroll { overflow-x: auto; -webkit-overflow-scrolling: touch; }
figure img { display: block; max-width: 100%; height: auto; border: 1px solid var(--line); }
figcaption { font-size: 0.88rem; margin-top: 0.35rem; max-width: 48rem; }
footer { padding-bottom: 2rem; margin-top: 3rem; font-size: 0.85rem; color: var(--muted); }
@media (max-width: 600px) {
  body { font-size: 15px; }
  main, header, footer { padding: 0 0.75rem; }
  h1 { font-size: 1.35rem; }
  h2 { font-size: 1.2rem; }
  th, td { padding: 0.25rem 0.45rem; }
  table { font-size: 0.85rem; }
  pre { font-size: 0.75rem; padding: 0.5rem; }
  figure.wide img { width: 46rem; max-width: none; }
}
@media print { h2 { break-before: page; } .scroll { overflow: visible; } }
"""


# ----------------------------------------------------------------------------------------------------
# Small HTML helpers


def _text(value: object) -> str:
    """Escaped text with any ``scheme://`` removed, so the report names no address."""
    return html.escape(_URL.sub("", str(value)), quote=True)


def _num(value: float | None, fmt: str = ".4f") -> str:
    """A number for a table cell; None and non-finite numbers as words."""
    if value is None:
        return "&mdash;"
    if isinstance(value, float) and not math.isfinite(value):
        return "inf" if value > 0 else ("-inf" if value < 0 else "nan")
    return format(value, fmt)


def _table(head: Sequence[str], rows: Iterable[Sequence[str]], caption: str = "", numeric: Sequence[bool] = ()) -> str:
    """A table in a horizontally scrolling box, its caption above the box (so it wraps on a phone).

    Cells are HTML already (escape before); the first cell of a row is its header unless ``numeric``
    says it is a number; a head of empty strings is left out.
    """
    numeric = tuple(numeric) or (False,) * len(head)
    parts = [f'<p class="tcap">{caption}</p>'] if caption else []
    parts.append('<div class="scroll"><table>')
    if any(head):
        parts.append("<thead><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr></thead>")
    parts.append("<tbody>")
    for row in rows:
        cells = "".join(
            f'<td class="num">{c}</td>' if n else f"<td>{c}</td>" for c, n in zip(row[1:], numeric[1:], strict=True)
        )
        first = f'<td class="num">{row[0]}</td>' if numeric[0] else f'<th scope="row">{row[0]}</th>'
        parts.append(f"<tr>{first}{cells}</tr>")
    parts.append("</tbody></table></div>")
    return "".join(parts)


def _data_uri(path: Path) -> str:
    kind = "gif" if path.suffix.lower() == ".gif" else "png"
    return f"data:image/{kind};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


# ----------------------------------------------------------------------------------------------------
# One run


@dataclass(frozen=True)
class _Run:
    """A run folder as the report needs it: its files, its figures, its subject, a label and an anchor."""

    data: RunData
    anchor: str
    figures: Mapping[str, str]  # name -> data URI, in the report's order
    subject: Mapping  # subject.yaml validated and dumped ({} when unreadable)

    @property
    def result(self) -> Mapping:
        """The run's record as ``result.json`` writes it."""
        return self.data.result.to_json()

    @property
    def label(self) -> str:
        return self.data.run_dir.name or str(self.data.run_dir)


def _figure_files(folder: Path) -> list[Path]:
    """The PNGs (and the GIF) in ``folder``: the known figures in their order, then the others by name."""
    if not folder.is_dir():
        return []
    found = {p.stem: p for p in sorted(folder.glob("*.png"))}
    ordered = [found.pop(name) for name in FIGURE_NAMES if name in found]
    ordered += list(found.values())
    gif = folder / "walking.gif"
    return ordered + ([gif] if gif.is_file() else [])


def _figures(run_dir: Path) -> dict[str, str]:
    """Data URIs of the run's figures, drawing them from the trajectory when the folder has none."""
    files = _figure_files(run_dir / "figures")
    if any(p.suffix == ".png" for p in files):
        return {p.stem: _data_uri(p) for p in files}
    try:
        write_figures(run_dir)
    except OSError:  # a read-only run folder: draw them elsewhere
        with tempfile.TemporaryDirectory() as tmp:
            write_figures(run_dir, out=Path(tmp))
            return {p.stem: _data_uri(p) for p in _figure_files(Path(tmp))}
    return {p.stem: _data_uri(p) for p in _figure_files(run_dir / "figures")}


def _load(run_dirs: Sequence[Path]) -> list[_Run]:
    runs = []
    for k, run_dir in enumerate(run_dirs, start=1):
        data = load_run(Path(run_dir))
        runs.append(_Run(data, f"run-{k}", _figures(data.run_dir), _subject_of(data.run_dir)))
    return runs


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


def _model_of(run: _Run) -> str:
    if run.data.trajectory is not None:
        return str(run.data.trajectory["kind"])
    match = re.search(r"^model:\s*(\w+)", run.data.design_text, re.MULTILINE)
    return match.group(1) if match else "?"


def _peak_prosthetic_knee(run: _Run) -> float | None:
    traj = run.data.trajectory
    if traj is None:
        return None
    torque = np.abs(np.asarray(traj["prosthetic_knee_torque"], dtype=float))
    return None if torque.size == 0 or np.all(np.isnan(torque)) else float(np.nanmax(torque))


def _verdict_badge(result: Mapping) -> str:
    verdict = str(result.get("verdict"))
    reason = result.get("reason")
    words = verdict.replace("_", " ") + (f" ({reason})" if reason else "")
    return f'<span class="verdict verdict-{_text(verdict)}">{_text(words)}</span>'


def _verdict_section(run: _Run) -> str:
    res = run.result
    rows = [
        f"<p>{_verdict_badge(res)}</p>",
        f'<p class="explanation">{_text(res.get("explanation", ""))}</p>',
    ]
    radius = res.get("spectral_radius")
    if radius is not None:
        meaning = (
            "below 1: a perturbation shrinks step by step"
            if radius < 1
            else "1 or more: a perturbation does not die out"
        )
        rows.append(f"<p>Spectral radius of the Poincare map: <strong>{_num(radius)}</strong> ({meaning}).</p>")
    return "".join(rows)


def _state_table(state: Mapping, caption: str) -> str:
    rows = [
        (f"q{i}, {_text(name)}", _num(state["q"][i], "+.6f"), _num(state["dq"][i], "+.6f"))
        for i, name in enumerate(JOINTS)
    ]
    return _table(("coordinate", f"angle ({_ANGLE_UNIT})", f"rate ({_RATE_UNIT})"), rows, caption, (False, True, True))


def _steps_table(steps: Sequence[Mapping]) -> str:
    rows = [
        (
            _text(s["domain"]),
            _text(_STANCE_WORDS.get(s.get("stance_leg", ""), s.get("stance_leg", "?"))),
            _num(s["duration"]),
            _num(s["length"]),
        )
        for s in steps
    ]
    duration = sum(s["duration"] for s in steps)
    length = sum(s["length"] for s in steps)
    rows.append(
        (
            "<strong>period</strong>",
            f"mean speed {_num(length / duration, '.3f')} m/s",
            f"<strong>{_num(duration)}</strong>",
            f"<strong>{_num(length)}</strong>",
        )
    )
    return _table(
        ("domain", "standing on", "duration (s)", "length (m)"),
        rows,
        "Steps of one period",
        (False, False, True, True),
    )


def _results_section(run: _Run) -> str:
    res = run.result
    parts = []
    if res.get("fixed_point"):
        first = run.data.domain_names[0] if run.data.domain_names else "the period"
        parts.append(
            _state_table(res["fixed_point"], f"Fixed point on the section (post-impact, start of {_text(first)})")
        )
    elif res.get("fall") and res["fall"].get("state"):
        parts.append(_state_table(res["fall"]["state"], "No fixed point. State at the fall"))
    else:
        parts.append("<p>No fixed point was found.</p>")
    if res.get("steps"):
        parts.append(_steps_table(res["steps"]))
    newton = res.get("newton") or {}
    message = f" ({_text(newton['message'])})" if newton.get("message") else ""
    parts.append(
        f'<p class="muted">Search: {_text(newton.get("forward_maps", "?"))} forward maps, '
        f"{_text(newton.get('iterations', '?'))} Newton iterations, residual "
        f"{_num(newton.get('residual'), '.2e')}{message}; initial guess: "
        f"{_text(res.get('initial_guess', '?'))}.</p>"
    )
    return "".join(parts)


def _eigen_section(run: _Run) -> str:
    eig = run.result.get("eigenvalues") or []
    if not eig:
        return "<p>No eigenvalues: the run has no periodic orbit.</p>"
    rows = [
        (str(k), f"{_num(real, '+.6g')} {_num(imag, '+.3g')}j", _num(abs(complex(real, imag)), ".6g"))
        for k, (real, imag) in enumerate(eig, start=1)
    ]
    return _table(
        ("#", "eigenvalue", "modulus"),
        rows,
        "Eigenvalues of dP/dz on the guard (7 reduced coordinates), by modulus; the tiny ones are at "
        "the level of the finite-difference error",
        (True, True, True),
    )


def _figures_section(run: _Run) -> str:
    if not run.figures:
        return "<p>No figures: the run folder has no trajectory to draw.</p>"
    parts = []
    for name, uri in run.figures.items():
        caption = FIGURE_CAPTIONS.get(name, name)
        wide = " wide" if name in _WIDE_FIGURES else ""
        parts.append(
            f'<figure id="{run.anchor}-fig-{_text(name)}" class="plot{wide}"><div class="figscroll">'
            f'<img src="{uri}" alt="{_text(name)}: {_text(caption)}" loading="lazy"></div>'
            f"<figcaption><strong>{_text(name)}.</strong> {_text(caption)}</figcaption></figure>"
        )
    return "".join(parts)


def _design_section(run: _Run) -> str:
    text = run.data.design_text or "(design.yaml is missing from the run folder)"
    return f'<p class="muted">design.yaml, as resolved (defaults filled in):</p><pre>{_text(text)}</pre>'


def _subject_section(run: _Run) -> str:
    subject = run.subject
    if not subject:
        return f"<pre>{_text(run.data.subject_text or '(subject.yaml is missing from the run folder)')}</pre>"
    seg = subject.get("segments", {})
    rows = [("id", _text(subject.get("id"))), ("description", _text(subject.get("description", "")))]
    for key, name, unit in (
        ("sex", "sex", ""),
        ("age", "age", "years"),
        ("height", "height", "m"),
        ("weight_printed", "weight as printed", "kg"),
    ):
        if subject.get(key) is not None:
            rows.append((name, _text(f"{subject[key]} {unit}".strip())))
    rows.append(("hip mass", _text(f"{seg.get('hip_mass')} kg")))
    for part in ("thigh", "shank"):
        s = seg.get(part) or {}
        rows.append(
            (
                f"{part} (each leg)",
                _text(
                    f"mass {s.get('mass')} kg, length {s.get('length')} m, "
                    f"centre of mass at {s.get('com')} of the length, "
                    f"inertia {s.get('inertia')} kg m\u00b2"
                ),
            )
        )
    notes = "".join(f"<li>{_text(n)}</li>" for n in subject.get("notes", []))
    return _table(("", ""), rows, "Subject and key anthropometrics") + (
        f'<ul class="muted">{notes}</ul>' if notes else ""
    )


def _provenance_section(run: _Run) -> str:
    res = run.result
    solver = res.get("solver") or {}
    solver_text = ", ".join(f"{k} {v}" for k, v in solver.items())
    rows = [
        ("run folder", _text(run.data.run_dir)),
        ("prosim version", _text(res.get("prosim_version"))),
        ("design hash", f"<code>{_text(res.get('design_hash'))}</code>"),
        ("engine", _text(res.get("engine"))),
        ("solver", _text(solver_text)),
        ("created (UTC)", _text(res.get("created"))),
        ("result schema", _text(res.get("schema"))),
    ]
    return _table(("", ""), rows)


def _metric_rows(metrics: Mapping) -> list[list[str]]:
    """Rows (name, value with unit) of a result's metrics object (docs/metrics.md)."""
    units = {
        "_Nm": "N m",
        "_W": "W",
        "_J": "J",
        "_s": "s",
        "_m": "m",
        "_rad_per_s": "rad/s",
        "_rad": "rad",
        "_pct": "%",
        "_m_per_s": "m/s",
    }

    def label(key: str) -> tuple[str, str]:
        for suffix in sorted(units, key=len, reverse=True):
            if key.endswith(suffix):
                return key[: -len(suffix)].replace("_", " "), units[suffix]
        return key.replace("_", " "), ""

    rows = []
    for group, value in metrics.items():
        if isinstance(value, Mapping) and group != "robustness":
            group_name, group_unit = label(group)
            for key, v in value.items():
                name, unit = label(key)
                unit = unit or group_unit
                if key.endswith("_pct"):
                    name += " symmetry index"
                if isinstance(v, list):
                    cell = " / ".join(_text(x) if isinstance(x, str) else _num(x, ".4g") for x in v)
                else:
                    cell = _text(v) if isinstance(v, str) else _num(v, ".4g")
                rows.append([f"{_text(group_name)}: {_text(name)}", f"{cell} {unit}".strip()])
        elif not isinstance(value, Mapping):
            name, unit = label(group)
            rows.append([_text(name), f"{_num(value, '.4g')} {unit}".strip()])
    robust = metrics.get("robustness")
    if robust:
        for key, v in robust.items():
            if isinstance(v, Mapping):
                name, unit = label(key)
                bound = "&ge; " if v.get("at_least") else ""
                rows.append(
                    [
                        f"robustness: {_text(name)}",
                        f"{bound}{_num(v['value'], '.4g')} &plusmn; {_num(v['resolution'], '.2g')} {unit}",
                    ]
                )
    return rows


def _metrics_section(run: _Run) -> str:
    metrics = run.result.get("metrics")
    if not metrics:
        return "<p>No metrics: they are computed on a periodic orbit.</p>"
    caption = (
        "Over one period of the orbit; definitions, units and signs in prosim's docs/metrics.md. The peaks "
        "occur in the controller's transient right after each impact."
    )
    return _table(("metric", "value"), _metric_rows(metrics), caption, (False, True))


_SECTION_BODIES = MappingProxyType(
    {
        "verdict": _verdict_section,
        "results": _results_section,
        "metrics": _metrics_section,
        "eigenvalues": _eigen_section,
        "figures": _figures_section,
        "design": _design_section,
        "subject": _subject_section,
        "provenance": _provenance_section,
    }
)


def _run_section(run: _Run) -> str:
    subject = run.subject.get("id", "?")
    parts = [
        f'<section class="run" id="{run.anchor}"><h2>{_text(run.label)}: {_text(subject)}, {_text(_model_of(run))}</h2>'
    ]
    for key, heading in SECTIONS:
        parts.append(f'<section id="{run.anchor}-{key}"><h3>{heading}</h3>{_SECTION_BODIES[key](run)}</section>')
    parts.append("</section>")
    return "".join(parts)


# ----------------------------------------------------------------------------------------------------
# Several runs side by side


def _step_of(run: _Run, stance: str) -> Mapping | None:
    return next((s for s in run.result.get("steps") or [] if s.get("stance_leg") == stance), None)


def _comparison_section(runs: Sequence[_Run]) -> str:
    head = ["", *(f'<a href="#{r.anchor}">{_text(r.label)}</a>' for r in runs)]
    rows: list[list[str]] = [
        ["subject", *(_text(r.subject.get("id", "?")) for r in runs)],
        ["model", *(_text(_model_of(r)) for r in runs)],
        ["verdict", *(_verdict_badge(r.result) for r in runs)],
        ["spectral radius", *(_num(r.result.get("spectral_radius")) for r in runs)],
    ]
    for stance, words in (("human", "step on the human leg"), ("prosthesis", "step on the prosthesis")):
        steps = [_step_of(r, stance) for r in runs]
        if any(steps):
            rows.append([f"{words}: duration (s)", *(_num(s["duration"]) if s else "&mdash;" for s in steps)])
            rows.append([f"{words}: length (m)", *(_num(s["length"]) if s else "&mdash;" for s in steps)])
    periods = [sum(s["duration"] for s in r.result.get("steps") or []) or None for r in runs]
    speeds = [
        sum(s["length"] for s in r.result.get("steps") or []) / p if p else None
        for r, p in zip(runs, periods, strict=True)
    ]
    rows.append(["period (s)", *(_num(p) for p in periods)])
    rows.append(["mean speed (m/s)", *(_num(v, ".3f") for v in speeds)])
    rows.append(["peak |prosthetic knee torque| (N m)", *(_num(_peak_prosthetic_knee(r), ".1f") for r in runs)])

    def metric(r, *path):
        node = r.result.get("metrics") or {}
        for key in path:
            node = node.get(key) if isinstance(node, Mapping) else None
        return node if isinstance(node, int | float) else None

    for path, words, fmt in (
        (("prosthetic_knee", "rms_torque_Nm"), "prosthetic knee rms torque (N m)", ".1f"),
        (("prosthetic_knee", "energy_without_regeneration_J"), "prosthetic knee energy per stride (J)", ".2f"),
        (("symmetry", "step_duration_pct"), "step-duration symmetry index (%)", "+.1f"),
        (("symmetry", "step_length_pct"), "step-length symmetry index (%)", "+.1f"),
        (("effort", "total_cost_of_transport"), "mechanical cost of transport", ".3f"),
    ):
        values = [metric(r, *path) for r in runs]
        if any(v is not None for v in values):
            rows.append([words, *(_num(v, fmt) for v in values)])
    numeric = (False, *(True,) * len(runs))
    table = _table(
        head,
        rows,
        "The runs side by side (a step's domain is named by the leg it stands on; a "
        "failed run has no steps; its peak torque is until the fall)",
        numeric,
    )
    return f'<section id="comparison"><h2>Comparison</h2>{table}</section>'


def _nav(runs: Sequence[_Run]) -> str:
    items = ['<li><a href="#comparison">Comparison</a></li>'] if len(runs) > 1 else []
    for r in runs:
        subs = " &middot; ".join(f'<a href="#{r.anchor}-{key}">{heading.lower()}</a>' for key, heading in SECTIONS)
        items.append(
            f'<li><a href="#{r.anchor}">{_text(r.label)}</a> '
            f'({_text(str(r.result.get("verdict")))}): <span class="muted">{subs}</span></li>'
        )
    return f"<nav><ul>{''.join(items)}</ul></nav>"


def is_sweep_folder(folder: Path) -> bool:
    """A folder written by ``prosim sweep`` (a ``results.sqlite`` store, no ``result.json``)."""
    return (folder / "results.sqlite").is_file() and not (folder / "result.json").exists()


def _sweep_section(folder: Path, anchor: str) -> str:
    """A sweep folder: designs per verdict, the ten best stable ones, the stability map (read-only)."""
    axes, rows = last_sweep(folder)
    records = [(r["idx"], r["params"], r["verdict"], r["reason"], r["spectral_radius"]) for r in rows]
    counts: dict[str, int] = {}
    for _, _, verdict, reason, _ in records:
        key = verdict + (f" ({reason})" if reason else "")
        counts[key] = counts.get(key, 0) + 1
    parts = [
        f'<section class="run" id="{anchor}"><h2>Sweep: {_text(folder.name)}</h2>',
        f"<p>{len(records)} designs over {_text(', '.join(axes) or 'no axis')}.</p>",
        _table(
            ("verdict", "designs"),
            [[_text(k), str(n)] for k, n in sorted(counts.items())],
            "Designs per verdict (and fall reason)",
            (False, True),
        ),
    ]
    stable = sorted((r for r in records if r[2] == "stable"), key=lambda r: r[4])[:10]
    if stable:
        head = ("#", *(_text(a) for a in axes), "spectral radius")
        body = [[str(i), *(_text(p[a]) for a in axes), _num(sr)] for i, p, _, _, sr in stable]
        parts.append(
            _table(
                head,
                body,
                "The ten stable designs with the smallest spectral radius",
                (True, *(True,) * len(axes), True),
            )
        )
    for png in sweep_figure_paths(folder):
        parts.append(
            f'<figure><img alt="{_text(png.stem)}" src="{_data_uri(png)}">'
            f"<figcaption>{_text(png.stem.replace('_', ' '))}</figcaption></figure>"
        )
    parts.append("</section>")
    return "".join(parts)


def build_report(run_dirs: list[Path]) -> str:
    """One self-contained HTML document for the run folders ``run_dirs`` (read, never simulated).

    Per run: the verdict in words, the fixed point and the steps, the eigenvalues, the figures (embedded as
    base64 PNGs; drawn from ``trajectory.npz`` when the folder has no ``figures/``), the design YAML, the
    subject and the provenance. With several runs, a comparison table comes first.

    Parameters
    ----------
    run_dirs
        Folders written by ``prosim simulate``.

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
    sweeps = [Path(d) for d in run_dirs if is_sweep_folder(Path(d))]
    runs = _load([Path(d) for d in run_dirs if not is_sweep_folder(Path(d))])
    title = "prosim report: " + ", ".join([*(r.label for r in runs), *(f"sweep {d.name}" for d in sweeps)])
    body = [
        f'<header><h1>{_text(title)}</h1><p class="muted">Simulated walking of a human-inspired hybrid '
        f"biped (planar, knees, point feet), healthy or with a transfemoral prosthesis. {len(runs)} run "
        f"folder{'s' if len(runs) != 1 else ''}, {len(sweeps)} sweep{'s' if len(sweeps) != 1 else ''}; "
        f"built with prosim {_text(prosim.__version__)} from the "
        "folders' files alone.</p>",
        _nav(runs),
        "</header><main>",
    ]
    if len(runs) > 1:
        body.append(_comparison_section(runs))
    body.extend(_run_section(r) for r in runs)
    body.extend(_sweep_section(d, f"sweep-{k}") for k, d in enumerate(sweeps, start=1))
    body.append(
        "</main><footer><p>Angles in rad, rates in rad/s, torques in N m, lengths in m, durations in s. "
        "Stance ankle q0, stance knee q1, hip q2, swing knee q3 (knees negative when flexed).</p>"
        "</footer>"
    )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{_text(title)}</title><style>{_CSS}</style></head><body>" + "".join(body) + "</body></html>\n"
    )


def write_report(run_dirs: list[Path], out: Path) -> Path:
    """Write :func:`build_report` of ``run_dirs`` to the file ``out`` (folder created); return ``out``."""
    out = Path(out)
    text = build_report(run_dirs)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    return out
