"""The sweep spec: a base design, the axes to vary (dotted paths into the design) and how to sample them.

A spec file, every field with its meaning::

    base: ../paper/P1.yaml            # a design file, relative to the sweep spec's folder (or absolute)
    axes:                             # dotted paths into the design; the grid is their product
      prosthesis.knee.kp: {start: 100, stop: 3000, num: 20, scale: log}   # linear (default) or log
      prosthesis.knee.kd: {values: [5, 10, 20, 50]}
    samples: {n: 500, method: lhs, seed: 1}   # optional: Latin-hypercube samples of the axes' ranges
    initial_guess: base               # base (default): every design starts from the base's fixed point
    metrics: true                     # compute the gait and device metrics of each orbit (about 1 ms more)
    engine: compiled                  # compiled (default) or reference

Only the sweep spec's own shape is checked here, and that each axis names a single-valued field of
:class:`~prosim.config.design.Design` (:func:`axis_field`); whether the generated designs validate is checked
when the spec is expanded (``prosim.analysis.sweep``), before anything runs.
"""

from __future__ import annotations

import difflib
import math
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, Field, field_validator, model_validator

from prosim.config.design import Design
from prosim.config.introspect import is_model, strip_none, union_members
from prosim.config.reading import read_mapping
from prosim.config.subject import FrozenModel, Real, rule_error
from prosim.config.validation import parse_model

__all__ = ["Axis", "AxisField", "Samples", "SweepSpec", "axis_field", "load_sweep_spec", "parse_sweep_spec"]

#: Most designs one spec may generate (a guard against a typo such as num: 10000 on three axes).
MAX_DESIGNS = 1_000_000


class Axis(FrozenModel):
    """One axis: a range (``start``, ``stop``, ``num``, ``scale``) or an explicit list of ``values``."""

    start: Real | None = Field(default=None, description="First value of the range (in the field's units)")
    stop: Real | None = Field(default=None, description="Last value of the range, included")
    num: int | None = Field(
        default=None,
        ge=1,
        le=100_000,
        description="Number of grid values from start to stop; not needed with samples (which draw from the range)",
    )
    scale: Literal["linear", "log"] = Field(
        default="linear",
        description="Spacing of the grid and of the samples: linear or log (start, stop > 0); with values, how "
        "the axis is drawn",
    )
    values: list[Real | str] | None = Field(
        default=None,
        min_length=1,
        description="Explicit values instead of a range; strings for text or choice fields (e.g. construction)",
    )

    @model_validator(mode="after")
    def _check_form(self) -> Axis:
        problems: list[tuple[str, str]] = []
        ranged = [name for name in ("start", "stop", "num") if getattr(self, name) is not None]
        if self.values is not None:
            if ranged:
                problems.append((ranged[0], "give either values or start/stop(/num), not both"))
            if self.scale == "log" and any(isinstance(v, str) or v <= 0 for v in self.values):
                problems.append(
                    ("scale", "log needs numbers > 0 (with values, the scale only sets how the axis is drawn)")
                )
        else:
            for name in ("start", "stop"):
                if getattr(self, name) is None:
                    problems.append(
                        (name, "required field is missing; an axis is {start, stop, num} or {values: [...]}")
                    )
            if self.scale == "log":
                for name in ("start", "stop"):
                    value = getattr(self, name)
                    if value is not None and value <= 0:
                        problems.append((name, "must be > 0 on a log scale"))
            if self.num == 1 and self.start is not None and self.stop is not None and self.start != self.stop:
                problems.append(("num", "num: 1 is the single value start; give stop = start, or num >= 2"))
        if problems:
            raise rule_error(problems)
        return self

    def grid(self) -> list[float | str]:
        """The axis's grid values: ``values``, or ``num`` values from ``start`` to ``stop`` on ``scale``."""
        if self.values is not None:
            return list(self.values)
        assert self.start is not None and self.stop is not None and self.num is not None
        if self.num == 1:
            return [float(self.start)]
        fractions = [k / (self.num - 1) for k in range(self.num)]
        return [self.at(f) for f in fractions]

    def at(self, fraction: float) -> float:
        """The value a fraction ``0..1`` of the way from ``start`` to ``stop`` on the axis's scale."""
        assert self.start is not None and self.stop is not None
        if fraction == 0.0:
            return float(self.start)
        if fraction == 1.0:
            return float(self.stop)
        if self.scale == "log":
            lo, hi = math.log(self.start), math.log(self.stop)
            value = math.exp(lo + fraction * (hi - lo))
        else:
            value = self.start + fraction * (self.stop - self.start)
        return float(f"{value:.12g}")  # 1.9, not 1.9000000000000001: clean in files, tables and hashes


class Samples(FrozenModel):
    """Latin-hypercube samples of the axes instead of their grid."""

    n: int = Field(ge=1, le=MAX_DESIGNS, description="Number of designs to sample")
    method: Literal["lhs"] = Field(default="lhs", description="Sampling method: lhs (Latin hypercube)")
    seed: int = Field(default=0, ge=0, description="Seed of the random generator (numpy's default_rng)")


class SweepSpec(FrozenModel):
    """A sweep: a base design and the axes to vary."""

    base: str = Field(min_length=1, description="The base design file, relative to the spec's folder or absolute")
    axes: dict[str, Axis] = Field(
        min_length=1,
        description="Dotted paths into the design (e.g. prosthesis.knee.kp) and their values; the grid is "
        "their product (or, with samples, the space they span)",
    )
    samples: Samples | None = Field(default=None, description="Latin-hypercube samples instead of the grid")
    initial_guess: Literal["base", "own"] = Field(
        default="base",
        description="Where each design's orbit search starts: 'base', the base design's fixed point, solved "
        "once and written into every generated design's initial_guess (fast; part of each design and so of "
        "its hash); 'own', each design's own rule (the base's initial_guess if it has one, else the healthy "
        "gait of the subject, a few ms more per design)",
    )
    metrics: bool = Field(
        default=True,
        description="Compute the gait and device metrics of each orbit (peak torques, work, cost of transport); "
        "about a millisecond per design",
    )
    engine: Literal["compiled", "reference"] = Field(
        default="compiled", description="compiled (C, default) or reference (scipy, the oracle; slow)"
    )

    @field_validator("axes")
    @classmethod
    def _check_paths(cls, axes: dict[str, Axis]) -> dict[str, Axis]:
        problems = []
        for path, axis in axes.items():
            try:
                field = axis_field(path)
            except KeyError as exc:
                problems.append((path, str(exc.args[0])))
                continue
            if field.kind == "number" and axis.values is not None:
                texts = [v for v in axis.values if isinstance(v, str)]
                if texts:
                    problems.append(
                        (
                            f"{path}.values",
                            f"{field.path} is a number ({field.units or 'no units'}); got the text {texts[0]!r}",
                        )
                    )
            if field.kind == "choice":
                if axis.values is None:
                    problems.append(
                        (
                            path,
                            f"{field.path} is a choice ({', '.join(map(repr, field.choices))}): "
                            "give values: [...], not a range",
                        )
                    )
                else:
                    bad = [v for v in axis.values if v not in field.choices]
                    if bad:
                        problems.append(
                            (f"{path}.values", f"{bad[0]!r} is not one of {', '.join(map(repr, field.choices))}")
                        )
            if field.kind == "text" and axis.values is None:
                problems.append((path, f"{field.path} is text: give values: [...], not a range"))
        if problems:
            raise rule_error(problems)
        return axes

    @model_validator(mode="after")
    def _check_size(self) -> SweepSpec:
        problems = []
        if self.samples is None:
            count = 1
            for path, axis in self.axes.items():
                if axis.values is None and axis.num is None:
                    problems.append(
                        (
                            f"axes.{path}.num",
                            "required field is missing: a grid axis needs num "
                            "(or give samples: {n: ...} to sample the range)",
                        )
                    )
                count *= len(axis.values) if axis.values is not None else axis.num or 1
            if not problems and count > MAX_DESIGNS:
                problems.append(
                    ("axes", f"the grid has {count} designs, more than {MAX_DESIGNS}; use fewer values or samples")
                )
        else:
            for path, axis in self.axes.items():
                if axis.num is not None:
                    problems.append(
                        (f"axes.{path}.num", "samples draw from start..stop: remove num (or remove samples for a grid)")
                    )
        if problems:
            raise rule_error(problems)
        return self

    def grid_size(self) -> int:
        """How many designs the spec generates."""
        if self.samples is not None:
            return self.samples.n
        return math.prod(len(axis.grid()) for axis in self.axes.values())

    def base_path(self, spec_path: str | Path | None) -> Path:
        """The base design file: ``base`` taken relative to the spec file's folder (or the current folder)."""
        base = Path(self.base).expanduser()
        if base.is_absolute() or spec_path is None:
            return base
        return Path(spec_path).parent / base


@dataclass(frozen=True)
class AxisField:
    """The design field an axis path names.

    Attributes
    ----------
    path
        The dotted path, e.g. ``prosthesis.knee.kp``.
    kind
        ``number``, ``choice`` (a literal: one of ``choices``) or ``text``.
    units
        The field's ``units`` (its ``json_schema_extra``), or ``None``.
    description
        The field's description.
    choices
        The allowed values of a ``choice`` field.
    """

    path: str
    kind: Literal["number", "choice", "text"]
    units: str | None
    description: str
    choices: tuple[Any, ...] = ()


def _member_models(annotation: Any) -> list[type[BaseModel]]:
    annotation = strip_none(annotation)
    if is_model(annotation):
        return [annotation]
    return union_members(annotation)


def axis_field(path: str, root: type[BaseModel] = Design) -> AxisField:
    """The single-valued field that the dotted ``path`` names in ``root`` (a :class:`Design` by default).

    Optional sub-models (``prosthesis``, ``prosthesis.thigh``) and the members of a union (the ankle's modes)
    are looked into.

    Raises
    ------
    KeyError
        With a message saying which part names no field (and the fields there), or that the field is not a
        single number or choice (a sub-model, a list).
    """
    parts = path.split(".")
    models: list[type[BaseModel]] = [root]
    done: list[str] = []
    for i, part in enumerate(parts):
        where = ".".join(done) or "the design's top level"
        found = [model.model_fields[part] for model in models if part in model.model_fields]
        if not found:
            allowed = sorted({name for model in models for name in model.model_fields})
            close = difflib.get_close_matches(part, allowed, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise KeyError(f"{part!r} names no field in {where}; {hint}fields there: {', '.join(allowed)}")
        done.append(part)
        field = found[0]
        sub = [m for f in found for m in _member_models(f.annotation)]
        if i < len(parts) - 1:
            if not sub:
                raise KeyError(f"{'.'.join(done)} is a single value; it has no field {parts[i + 1]!r}")
            models = sub
            continue
        if sub:
            leaves = sorted({name for model in sub for name in model.model_fields})
            raise KeyError(
                f"{path} is a group of fields, not one value; sweep one of its fields: "
                f"{', '.join(f'{path}.{leaf}' for leaf in leaves)}"
            )
        annotation = strip_none(field.annotation)
        extra = field.json_schema_extra if isinstance(field.json_schema_extra, dict) else {}
        units = extra.get("units")
        units = units if isinstance(units, str) else None
        description = field.description or ""
        if typing.get_origin(annotation) is Literal:  # the union of the choices where the path is ambiguous
            choices = tuple(dict.fromkeys(c for f in found for c in typing.get_args(strip_none(f.annotation))))
            return AxisField(path, "choice", units, description, choices)
        if annotation is str:
            return AxisField(path, "text", units, description)
        if annotation in (float, int):
            return AxisField(path, "number", units, description)
        raise KeyError(f"{path} is not a single number or choice (it is a list or mapping); it cannot be an axis")
    raise KeyError(f"{path!r}: an empty path")  # pragma: no cover - split always gives one part


def parse_sweep_spec(data: dict[str, Any], source: str = "<sweep spec>") -> SweepSpec:
    """Validate a sweep spec given as a mapping; errors as :func:`~prosim.config.parse_design`'s.

    Raises
    ------
    DesignError
        One line per problem, ``<source>: <field.path> = <value>: <what is allowed>``.
    """
    return parse_model(SweepSpec, data, source)


def load_sweep_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec file (see the module docstring for its fields).

    Raises
    ------
    DesignError
        If the file is missing or unreadable, not YAML, not a mapping, or does not validate.
    """
    return parse_sweep_spec(read_mapping(path, "sweep spec"), str(path))
