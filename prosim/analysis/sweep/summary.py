"""A sweep's results as a table (one record per design), its summary, and the CSV export."""

from __future__ import annotations

import csv
import dataclasses
import difflib
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeGuard, get_args, get_type_hints

from prosim.analysis.record import GaitMetrics
from prosim.analysis.sweep.compute import VERDICTS
from prosim.analysis.sweep.plan import SweepPlan
from prosim.analysis.sweep.store import STORE_FILE, SweepStore, last_sweep
from prosim.errors import DesignError
from prosim.simulate.system import DOMAINS, DomainName

__all__ = [
    "StableRange",
    "SweepSummary",
    "count_verdicts",
    "export_csv",
    "load_last_sweep",
    "load_records",
    "match_column",
    "plan_columns",
    "rank_records",
    "resolve_column",
    "summarize",
]

#: The CSV's first columns; then one per axis (its dotted path), the steps and the metrics.
LEADING = (
    "index",
    "design_hash",
    "verdict",
    "reason",
    "spectral_radius",
    "feasible",
    "violations",
    "min_fz_N",
    "max_friction",
)
TRAILING = ("duration_s",)
#: The leading columns that hold numbers.
NUMERIC_LEADING = ("index", "spectral_radius", "min_fz_N", "max_friction")


def _flatten(prefix: str, value: Any, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for key, sub in value.items():
            _flatten(f"{prefix}.{key}" if prefix else str(key), sub, out)
    elif isinstance(value, list):
        out[prefix] = ";".join(str(v) for v in value)
    else:
        out[prefix] = value


def _step_columns(steps: list[dict[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for step in steps:
        for name in ("duration", "length"):
            out[f"steps.{step['domain']}.{name}"] = step[name]
    return out


def load_records(plan: SweepPlan, folder: str | Path) -> list[dict[str, Any]]:
    """One flat record per design of ``plan`` that is in ``folder``'s store, in index order.

    A record holds the leading columns (``index``, ``design_hash``, ``verdict``, ``reason``,
    ``spectral_radius``), one column per axis named by its dotted path, ``steps.<domain>.duration`` and
    ``.length``, the metrics flattened as ``metrics.<name>[.<sub>]``, ``duration_s``, and (not written to the
    CSV) ``key``, ``eigenvalues``, ``fixed_point``.
    """
    path = Path(folder) / STORE_FILE
    if not path.is_file():
        raise DesignError(f"{folder}: no sweep store ({STORE_FILE}) here; run `prosim sweep SPEC --out {folder}`")
    with SweepStore(path) as store:
        rows = store.rows(p.key for p in plan.designs)
    return [
        _record(planned.index, planned.design_hash, planned.params, rows[planned.key])
        for planned in plan.designs
        if planned.key in rows
    ]


def load_last_sweep(folder: str | Path) -> tuple[list[str], list[dict[str, Any]]]:
    """The axes and the records of the last sweep run into ``folder``, read without writing and without the
    spec or its base design (:func:`~prosim.analysis.sweep.store.last_sweep`).

    The records are :func:`load_records`' own, one per stored design of that sweep, in index order; a record's
    ``index`` is the design's index in the sweep that computed it.

    Raises
    ------
    DesignError
        If ``folder`` holds no readable prosim sweep store.
    """
    axes, rows = last_sweep(folder)
    return axes, [_record(row["idx"], row["design_hash"], row["params"], row) for row in rows]


def _record(index: int, digest: str, params: dict[str, Any], row: dict[str, Any]) -> dict[str, Any]:
    """The flat record of a stored row (see :func:`load_records`)."""
    record: dict[str, Any] = {
        "index": index,
        "design_hash": digest,
        "verdict": row["verdict"],
        "reason": row["reason"],
        "spectral_radius": row["spectral_radius"],
    }
    record.update(params)
    record.update(_contact_columns(row))
    record.update(_step_columns(row["steps"]))
    if row["metrics"] is not None:
        _flatten("metrics", row["metrics"], record)
    record["duration_s"] = row["duration_s"]
    record["key"] = row["key"]
    record["eigenvalues"] = row["eigenvalues"]
    record["fixed_point"] = row["fixed_point"]
    return record


def _contact_columns(row: dict[str, Any]) -> dict[str, Any]:
    """Feasibility in columns: ``feasible`` (True, False or None without an orbit), the broken limits' codes,
    the least vertical ground force and the largest required friction over the steps, outside the post-impact
    window (docs/limits.md)."""
    contact = row.get("contact") or []
    fz = [c["min_fz_outside_N"] for c in contact if c.get("min_fz_outside_N") is not None]
    mu = [c["max_friction_outside"] for c in contact if c.get("max_friction_outside") is not None]
    feasible = row.get("feasible")
    return {
        "feasible": None if feasible is None else bool(feasible),
        "violations": " ".join(dict.fromkeys(v["code"] for v in row.get("violations") or [])) or None,
        "min_fz_N": min(fz) if fz else None,
        "max_friction": max(mu) if mu else None,
    }


def _columns(plan: SweepPlan, records: Sequence[dict[str, Any]]) -> list[str]:
    columns = [*LEADING, *plan.spec.axes]
    extra: dict[str, None] = {}
    for record in records:
        for name in record:
            if name.startswith(("steps.", "metrics.")):
                extra.setdefault(name)
    steps = [c for c in extra if c.startswith("steps.")]
    metrics = [c for c in extra if c.startswith("metrics.")]
    return [*columns, *steps, *metrics, *TRAILING]


def export_csv(plan: SweepPlan, records: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """Write ``records`` (:func:`load_records`) as CSV, one row per design, and return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = _columns(plan, records)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        for record in records:
            writer.writerow({c: "" if record.get(c) is None else record.get(c) for c in columns})
    return path


@dataclass(frozen=True)
class StableRange:
    """Where along one axis designs were stable.

    Attributes
    ----------
    path, units
        The axis (dotted path) and its units.
    low, high
        The smallest and largest axis value with a ``stable`` design (numbers); ``None`` if none is stable.
    values
        For text or choice axes, the values with a stable design.
    stable, tried
        How many distinct axis values had a stable design, and how many were tried (have a stored design).
    planned
        How many distinct values the axis has in the plan: more than ``tried`` while a sweep is interrupted.
    """

    path: str
    units: str | None
    low: float | None
    high: float | None
    values: tuple[Any, ...]
    stable: int
    tried: int
    planned: int


@dataclass(frozen=True)
class SweepSummary:
    """The summary a sweep prints.

    Attributes
    ----------
    total, stored
        Designs in the sweep, and how many of them are in the store.
    counts
        Stored designs by verdict.
    ranges
        The stable range of each axis.
    best_column, descending, best
        The ranking column, its order, and the best stable records (or, with none stable, the best of all).
    guess_note
        Where the designs' orbit searches started.
    """

    total: int
    stored: int
    counts: dict[str, int]
    ranges: tuple[StableRange, ...]
    best_column: str
    descending: bool
    best: tuple[dict[str, Any], ...]
    guess_note: str


def plan_columns(plan: SweepPlan) -> list[str]:
    """The numeric columns a sweep's records can have, known from the plan alone (before anything runs): the
    numeric leading columns, the number axes, ``steps.<domain>.duration`` and ``.length`` of every domain, the
    metrics (when the spec computes them; never the robustness margins) and ``duration_s``. A superset: a run
    may leave some of them empty."""
    axes = [f.path for f in plan.axes if f.kind == "number"]
    models = {planned.resolved.design.model for planned in plan.designs} or {plan.base.design.model}
    domains = [d for d in get_args(DomainName) if any(d in DOMAINS[m] for m in models)]
    steps = [f"steps.{d}.{n}" for d in domains for n in ("duration", "length")]
    metrics = _metric_columns() if plan.spec.metrics else []
    return [*NUMERIC_LEADING, *axes, *steps, *metrics, *TRAILING]


def _metric_columns() -> list[str]:
    """The metrics' numeric columns a sweep can fill (never the robustness margins: a sweep does not bisect)."""
    return [m for m in _numeric_fields("metrics", GaitMetrics) if not m.startswith("metrics.robustness.")]


def _numeric_fields(prefix: str, cls: type) -> list[str]:
    """The flattened names (:func:`_flatten`) of a record dataclass's numeric fields, nested ones included."""
    out: list[str] = []
    hints = get_type_hints(cls)
    for item in dataclasses.fields(cls):
        kinds = [k for k in get_args(hints[item.name]) or (hints[item.name],) if k is not type(None)]
        name = f"{prefix}.{item.name}"
        for kind in kinds:
            if dataclasses.is_dataclass(kind) and isinstance(kind, type):
                out.extend(_numeric_fields(name, kind))
            elif kind in (int, float) and name not in out:
                out.append(name)
    return out


def _aliases(column: str) -> list[str]:
    """The names a column answers to: itself and every dotted tail (``metrics.effort.total`` -> ``effort.total``,
    ``total``)."""
    parts = column.split(".")
    return [".".join(parts[i:]) for i in range(len(parts))]


def _words(column: str) -> list[str]:
    """What a misspelling of ``column`` is compared with: its aliases, and each cut before an underscore
    (``speed``, ``speed_m``, ... for ``metrics.speed_m_per_s``)."""
    out: list[str] = []
    for alias in _aliases(column):
        parts = alias.split("_")
        out.extend("_".join(parts[: i + 1]) for i in range(len(parts)))
    return out


def match_column(text: str, numeric: Sequence[str]) -> str:
    """The one column of ``numeric`` that ``text`` names: the column itself, a dotted tail of it (``PR.duration``),
    the tail without its unit suffix (``speed`` for ``metrics.speed_m_per_s``), or, failing those, the only
    column a tail of which starts with ``text``.

    Raises
    ------
    DesignError
        If no column or several match (the message lists the close matches).
    """
    tiers = (
        lambda alias: alias == text,
        lambda alias: alias.startswith(f"{text}_"),  # the name without its unit suffix
        lambda alias: alias.startswith(text),
    )
    for tier in tiers:
        found = [c for c in numeric if any(tier(a) for a in _aliases(c))]
        if len(found) == 1:
            return found[0]
        if found:
            raise DesignError(
                f"--best {text}: ambiguous, matches {', '.join(found)}; give one of them in full",
                [("--best", "ambiguous column")],
            )
    score = {c: max(difflib.SequenceMatcher(None, text, w).ratio() for w in _words(c)) for c in numeric}
    close = sorted((c for c in numeric if score[c] >= 0.6), key=lambda c: -score[c])[:5]  # best first
    if close:
        hint = f"close matches: {', '.join(close)}"
    else:  # the metrics are many (about 150): named as a group, the rest listed
        metrics = [c for c in numeric if c.startswith("metrics.")]
        listed = ", ".join(c for c in numeric if not c.startswith("metrics."))
        more = f", or one of the {len(metrics)} metrics.* columns (docs/metrics.md)" if metrics else ""
        hint = f"choose one of: {listed}{more}"
    raise DesignError(f"--best {text}: no such numeric column; {hint}", [("--best", "unknown column")])


def resolve_column(name: str, records: Sequence[dict[str, Any]], plan: SweepPlan) -> tuple[str, bool]:
    """A ranking column from what a person types: ``spectral_radius``, a metric's name (``speed``, or its
    full ``metrics.`` column), an axis, any unambiguous alias (:func:`match_column`); ``NAME:desc`` for largest
    first. Returns the column and ``descending``.

    The columns are the numeric columns of ``records``; without records, those the plan makes knowable
    (:func:`plan_columns`), so that a misspelt column is refused before a sweep runs.

    Raises
    ------
    DesignError
        If the order is not ``asc`` or ``desc``, or no column or several match (the close matches listed).
    """
    text, _, order = name.partition(":")
    if order not in ("", "asc", "desc"):
        raise DesignError(f"--best {name}: the order after ':' must be asc or desc")
    descending = order == "desc"
    numeric = plan_columns(plan)  # knowable from the plan, even if no design has a value (all fell)
    if records:
        numeric += [
            c
            for c in _columns(plan, records)
            if c not in ("design_hash", "verdict", "reason", *numeric) and any(_is_number(r.get(c)) for r in records)
        ]
    try:
        return match_column(text, numeric), descending
    except DesignError as unknown:
        if plan.spec.metrics:
            raise
        try:  # a metric, but this spec does not compute them: say so, not "no such column"
            metric = match_column(text, _metric_columns())
        except DesignError:
            raise unknown from None
        raise DesignError(
            f"--best {text}: {metric} is a gait metric and this sweep spec has metrics: false; set metrics: true "
            "in the spec to rank by it",
            [("--best", "metrics off")],
        ) from None


def _range(plan: SweepPlan, position: int, records: Sequence[dict[str, Any]]) -> StableRange:
    field = plan.axes[position]
    tried = {r[field.path] for r in records}
    stable = {r[field.path] for r in records if r["verdict"] == "stable"}
    planned = len({_hashable(p.params[field.path]) for p in plan.designs})
    if field.kind == "number" and all(isinstance(v, int | float) for v in tried):
        low = min(stable) if stable else None
        high = max(stable) if stable else None
        return StableRange(field.path, field.units, low, high, (), len(stable), len(tried), planned)
    order = [v for v in dict.fromkeys(r[field.path] for r in records) if v in stable]
    return StableRange(field.path, field.units, None, None, tuple(order), len(stable), len(tried), planned)


def _hashable(value: Any) -> Any:
    """An axis value as a set member (a list-valued axis, such as a vector parameter, as a tuple)."""
    return tuple(value) if isinstance(value, list) else value


def summarize(
    plan: SweepPlan, records: Sequence[dict[str, Any]], best: str = "spectral_radius", n_best: int = 5
) -> SweepSummary:
    """Counts per verdict, the stable range per axis, and the ``n_best`` best designs by ``best``.

    The best are the stable designs ranked by the column (ascending unless ``best`` ends in ``:desc``);
    designs without a value in the column come last.
    """
    column, descending = resolve_column(best, records, plan)
    # stable (and feasible) first; with none, the stable but infeasible orbits; with none either, all
    pool = (
        [r for r in records if r["verdict"] == "stable"]
        or [r for r in records if r["verdict"] == "infeasible"]
        or list(records)
    )
    ranked = tuple(r for r in rank_records(pool, column, descending, n_best) if _finite_number(r.get(column)))
    ranges = tuple(_range(plan, i, records) for i in range(len(plan.axes)))
    return SweepSummary(
        len(plan.designs), len(records), count_verdicts(records), ranges, column, descending, ranked, plan.guess_note
    )


def count_verdicts(records: Sequence[dict[str, Any]], reasons: bool = False) -> dict[str, int]:
    """Records by verdict: every verdict of :data:`VERDICTS` in that order, 0 where none has it.

    With ``reasons``, by verdict and reason instead (``falls (fell_back)``), only those that occur, by name.
    """
    if reasons:
        return dict(
            sorted(Counter(r["verdict"] + (f" ({r['reason']})" if r["reason"] else "") for r in records).items())
        )
    counts = Counter({v: 0 for v in VERDICTS})
    counts.update(r["verdict"] for r in records)
    return dict(counts)


def _is_number(value: Any) -> bool:
    """A number (int or float, not a bool)."""
    return isinstance(value, int | float) and not isinstance(value, bool)


def _finite_number(value: Any) -> TypeGuard[float]:
    return _is_number(value) and math.isfinite(value)


def rank_records(
    records: Sequence[dict[str, Any]], column: str, descending: bool = False, n_best: int = 5
) -> tuple[dict[str, Any], ...]:
    """The ``n_best`` first of ``records`` by ``column`` (ascending unless ``descending``), ties by index;
    records without a finite number in the column come last."""

    def rank(record: dict[str, Any]) -> tuple[int, float, int]:
        value = record.get(column)
        if _finite_number(value):
            return (0, -value if descending else value, record["index"])
        return (1, 0.0, record["index"])

    return tuple(sorted(records, key=rank)[:n_best])
