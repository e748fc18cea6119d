"""Reading design and subject files, resolving a design's subject, hashing and writing them back.

Every problem with an input file becomes a :class:`~prosim.errors.DesignError` whose message has one line per
problem, each naming the file and the field, the offending value and what is allowed, e.g.::

    designs/a.yaml: prosthesis.knee.kd = -3.0: must be >= 0 (N m s/rad)
"""

from __future__ import annotations

import difflib
import hashlib
import importlib.resources
import json
import math
import types
import typing
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

import prosim
from prosim.config.design import Design
from prosim.config.subject import Segment, Subject
from prosim.errors import DesignError

__all__ = [
    "ResolvedDesign",
    "design_hash",
    "dump_yaml",
    "load_design",
    "load_subject",
    "parse_design",
    "parse_subject",
    "resolve",
    "resolve_design",
    "resolve_subject_path",
]

_ModelT = TypeVar("_ModelT", bound=BaseModel)

#: The file of a subject inside its folder.
SUBJECT_FILE = "subject.yaml"


# ----------------------------------------------------------------------------------------------------
# YAML


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, except that a key repeated in one mapping is an error (PyYAML keeps the last)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                duplicate = key in seen
            except TypeError:  # an unhashable key; the base class reports it
                break
            if duplicate:
                raise yaml.constructor.ConstructorError(
                    "while constructing a mapping",
                    node.start_mark,
                    f"found duplicate key {key!r} (each key may appear once)",
                    key_node.start_mark,
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _read_mapping(path: str | Path, kind: str) -> dict[str, Any]:
    """Parse a YAML file whose top level must be a mapping; every failure is a ``DesignError``."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError as exc:
        raise DesignError(f"{source}: no such {kind} file", [("", "file not found")]) from exc
    except IsADirectoryError as exc:
        raise DesignError(f"{source}: is a folder, not a {kind} file", [("", "is a folder")]) from exc
    except UnicodeDecodeError as exc:
        raise DesignError(f"{source}: not UTF-8 text ({exc.reason})", [("", "not UTF-8 text")]) from exc
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise DesignError(f"{source}: cannot read the {kind} file: {reason}", [("", reason)]) from exc
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader subclass: no arbitrary objects
    except yaml.YAMLError as exc:
        where, what = "", str(exc)
        if isinstance(exc, yaml.MarkedYAMLError):
            what = exc.problem or what
            mark = exc.problem_mark or exc.context_mark
            if mark is not None:
                where = f"line {mark.line + 1}, column {mark.column + 1}: "
            if exc.context:
                start = exc.context_mark
                on_line = f" that starts on line {start.line + 1}" if start is not None and start != mark else ""
                what += f" ({exc.context}{on_line})"
        hint = (
            "" if isinstance(exc, yaml.constructor.ConstructorError) else "; check the indentation, colons and quotes"
        )
        message = f"{source}: {where}invalid YAML: {what}{hint}"
        raise DesignError(message, [("", f"{where}invalid YAML: {what}")]) from exc
    if data is None:
        message = f"{source}: the file is empty; a {kind} file is a mapping of fields (key: value lines)"
        raise DesignError(message, [("", "empty file")])
    if not isinstance(data, dict):
        found = type(data).__name__
        message = f"{source}: the top level must be a mapping of {kind} fields (key: value lines), not a {found}"
        raise DesignError(message, [("", f"top level is a {found}, not a mapping")])
    return data


# ----------------------------------------------------------------------------------------------------
# Validation errors -> DesignError


@dataclass(frozen=True)
class _Location:
    """Where a pydantic error location points in the models."""

    path: str  # dotted, with list indices as [i] and discriminator tags dropped
    units: str | None  # of the last field on the way, if it declares any
    model: type[BaseModel] | None  # the model in which the last key was looked up
    annotation: Any  # the type at the end of the location (None when unknown)


def _strip_none(annotation: Any) -> Any:
    """``X | None`` -> ``X``; other annotations unchanged."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [arg for arg in typing.get_args(annotation) if arg is not type(None)]
        if len(args) == 1:
            return args[0]
    if typing.get_origin(annotation) is typing.Annotated:
        return _strip_none(typing.get_args(annotation)[0])
    return annotation


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def _union_members(annotation: Any) -> list[type[BaseModel]]:
    """The model members of a union of models (a discriminated union), else []."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        return [arg for arg in typing.get_args(annotation) if _is_model(arg)]
    return []


def _tag(model: type[BaseModel], discriminator: str = "mode") -> str | None:
    """The literal value of ``model``'s discriminator field, if it has one."""
    field = model.model_fields.get(discriminator)
    if field is None or typing.get_origin(field.annotation) is not typing.Literal:
        return None
    (value, *_) = typing.get_args(field.annotation)
    return str(value)


def _locate(root: type[BaseModel], loc: Sequence[int | str]) -> _Location:
    """Turn a pydantic ``loc`` into a readable field path and look up the units of the field it names."""
    parts: list[str] = []
    annotation: Any = root
    units: str | None = None
    model: type[BaseModel] | None = None
    for item in loc:
        annotation = _strip_none(annotation)
        if isinstance(item, int):  # an index into a list or tuple
            if parts:
                parts[-1] += f"[{item}]"
            else:
                parts.append(f"[{item}]")
            args = typing.get_args(annotation)
            annotation = _strip_none(args[0]) if args else None
            continue
        if _is_model(annotation):
            model = annotation
            parts.append(item)
            field = annotation.model_fields.get(item)
            if field is None:
                annotation, units = None, None
            else:
                annotation = field.annotation
                extra = field.json_schema_extra
                found = extra.get("units") if isinstance(extra, dict) else None
                units = str(found) if found is not None else None
            continue
        tagged = [member for member in _union_members(annotation) if _tag(member) == item]
        if tagged:  # pydantic names the member of a discriminated union by its tag: not a key of the file
            annotation = tagged[0]
            continue
        parts.append(str(item))  # a key of a dict field
        args = typing.get_args(annotation)
        annotation = _strip_none(args[1]) if typing.get_origin(annotation) is dict and len(args) == 2 else None
    return _Location(".".join(parts), units, model, _strip_none(annotation))


def _show(value: Any, limit: int = 80) -> str:
    """A value as it would be written in the file (JSON is YAML), shortened if long."""
    if isinstance(value, float) and not math.isfinite(value):
        return ".nan" if math.isnan(value) else (".inf" if value > 0 else "-.inf")
    try:
        text = json.dumps(value, default=str, ensure_ascii=False)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _lookup(data: Any, dotted: str) -> tuple[bool, Any]:
    """The value at ``dotted`` inside nested mappings, and whether it is there."""
    for key in dotted.split(".") if dotted else []:
        if not isinstance(data, Mapping) or key not in data:
            return False, None
        data = data[key]
    return True, data


_BOUNDS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}
_NUMBERS = {
    "float_parsing": "must be a number",
    "float_type": "must be a number",
    "finite_number": "must be a finite number (not inf or nan)",
    "bool_not_number": "must be a number, not true/false",
    "int_parsing": "must be a whole number",
    "int_type": "must be a whole number",
    "int_from_float": "must be a whole number",
}


def _problems(error: Mapping[str, Any], root: type[BaseModel]) -> Iterator[tuple[str, str, str | None]]:
    """``(field_path, message, shown_value_or_None)`` for one pydantic error (a rule error gives several)."""
    kind, ctx, value = error["type"], error.get("ctx") or {}, error.get("input")
    where = _locate(root, error["loc"])
    path, units = where.path, where.units
    with_units = f" ({units})" if units else ""
    if kind == "rule":  # several fields at once, from a model validator (see subject.rule_error)
        for relative, message in ctx["problems"]:
            full = f"{path}.{relative}" if path else relative
            found, field_value = _lookup(value, relative)
            yield full, message, _show(field_value) if found else None
        return
    if kind in _BOUNDS:
        yield path, f"must be {_BOUNDS[kind]} {_number(next(iter(ctx.values())))}{with_units}", _show(value)
    elif kind == "missing":
        choices = typing.get_args(where.annotation) if typing.get_origin(where.annotation) is Literal else ()
        one_of = f"; one of {', '.join(repr(choice) for choice in choices)}" if choices else ""
        yield path, f"required field is missing{with_units}{one_of}", None
    elif kind == "extra_forbidden":
        key = str(error["loc"][-1])
        allowed = list(where.model.model_fields) if where.model is not None else []
        close = difflib.get_close_matches(key, allowed, n=1)
        hint = f"did you mean '{close[0]}'? " if close else ""
        yield path, f"unknown key; {hint}allowed keys here: {', '.join(allowed)}", _show(value)
    elif kind in ("union_tag_invalid", "union_tag_not_found"):
        discriminator = str(ctx.get("discriminator", "mode")).strip("'\"")
        tags = [tag for tag in map(_tag, _union_members(where.annotation)) if tag is not None]
        listed = ", ".join(f"'{tag}'" for tag in tags) or ctx.get("expected_tags", "")
        full = f"{path}.{discriminator}" if path else discriminator
        if kind == "union_tag_invalid":
            yield full, f"must be one of {listed}", _show(ctx.get("tag"))
        else:
            yield full, f"required field is missing; one of {listed}", None
    elif kind == "literal_error":
        yield path, f"must be {ctx.get('expected', 'one of the allowed values')}", _show(value)
    elif kind in _NUMBERS:
        yield path, f"{_NUMBERS[kind]}{with_units}", _show(value)
    elif kind in ("model_type", "model_attributes_type", "dict_type"):
        yield path, "must be a mapping (key: value lines)", _show(value)
    elif kind == "string_too_short":
        yield path, "must not be empty", _show(value)
    elif kind == "too_short":
        count = f"at least {ctx.get('min_length')} items, not {ctx.get('actual_length')}"
        yield path, f"must have {count}{with_units}", _show(value)
    elif kind == "too_long":
        yield path, f"must have at most {ctx.get('max_length')} items{with_units}", _show(value)
    else:
        message = str(error["msg"]).removeprefix("Value error, ")
        yield path, _lower_first(message), _show(value)


def _lower_first(text: str) -> str:
    return text[:1].lower() + text[1:]


def _number(bound: Any) -> str:
    """A bound as a person would write it: 0 rather than 0.0, 1e-14 as it is."""
    if isinstance(bound, float) and bound.is_integer() and abs(bound) < 1e15:
        return str(int(bound))
    return str(bound)


def _design_error(exc: ValidationError, root: type[BaseModel], source: str) -> DesignError:
    """One ``DesignError`` listing every problem of a pydantic ``ValidationError``, one line each."""
    lines: list[str] = []
    problems: list[tuple[str, str]] = []
    errors = exc.errors(include_url=False)
    item_failed = {error["loc"][:-1] for error in errors if error["loc"] and isinstance(error["loc"][-1], int)}
    for error in errors:
        if error["type"] == "too_short" and error["loc"] in item_failed:
            continue  # pydantic counts only the items that validated; the bad item is reported on its own
        for path, message, shown in _problems(error, root):
            field = path or "(top level)"
            lines.append(f"{source}: {field} = {shown}: {message}" if shown else f"{source}: {field}: {message}")
            problems.append((path, f"{message}; got {shown}" if shown else message))
    return DesignError("\n".join(lines), problems)


def _parse(model: type[_ModelT], data: Any, source: str) -> _ModelT:
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise _design_error(exc, model, source) from exc


def parse_design(data: Mapping[str, Any], source: str = "<design>") -> Design:
    """Validate a design given as a mapping (a design file's contents).

    Parameters
    ----------
    data
        The fields, as they would be written in a design file.
    source
        What to call the design in error messages (a file name).

    Returns
    -------
    Design

    Raises
    ------
    DesignError
        One line per invalid field, ``<source>: <field.path> = <value>: <what is allowed>``.
    """
    return _parse(Design, data, source)


def parse_subject(data: Mapping[str, Any], source: str = "<subject>") -> Subject:
    """Validate a subject given as a mapping; errors as in :func:`parse_design`."""
    return _parse(Subject, data, source)


def load_design(path: str | Path) -> Design:
    """Read and validate a design file.

    Parameters
    ----------
    path
        The YAML file. It is named as given in error messages.

    Returns
    -------
    Design
        The validated design (its subject is not resolved: see :func:`resolve_design`).

    Raises
    ------
    DesignError
        If the file is missing or unreadable, is not valid YAML (the message gives the line), is not a mapping
        at the top level, or does not validate (one line per problem, with the field's path and units).
    """
    return parse_design(_read_mapping(path, "design"), str(path))


def load_subject(path: str | Path) -> Subject:
    """Read and validate a subject file; errors as in :func:`load_design`."""
    return parse_subject(_read_mapping(path, "subject"), str(path))


# ----------------------------------------------------------------------------------------------------
# Subjects: by id or by path


def _looks_like_path(ref: str) -> bool:
    return "/" in ref or "\\" in ref or ref.lower().endswith((".yaml", ".yml"))


def _installed_subjects() -> Path | None:
    """The subjects folder shipped inside an installed wheel (``prosim/_data/subjects``), if on disk."""
    try:
        folder = importlib.resources.files("prosim") / "_data" / "subjects"
    except (ModuleNotFoundError, TypeError):  # pragma: no cover - prosim is always importable here
        return None
    # A zipped install has no real path; prosim is installed as files, so only paths are considered.
    return folder if isinstance(folder, Path) else None


def _subject_folders(design_path: Path | None) -> list[Path]:
    """The ``subjects/`` folders to search for an id, in order, without repeats."""
    start = (design_path.parent if design_path is not None else Path.cwd()).resolve()
    folders = [folder / "subjects" for folder in (start, *start.parents)]
    installed = _installed_subjects()
    if installed is not None:
        folders.append(installed)
    folders.append(Path(prosim.__file__).resolve().parents[1] / "subjects")  # an editable install's checkout
    unique: list[Path] = []
    for folder in folders:
        if folder not in unique:
            unique.append(folder)
    return unique


def _available_ids(folders: Sequence[Path]) -> list[str]:
    ids: set[str] = set()
    for folder in folders:
        if folder.is_dir():
            ids.update(child.name for child in folder.iterdir() if (child / SUBJECT_FILE).is_file())
    return sorted(ids)


def resolve_subject_path(ref: str, design_path: Path | None) -> Path:
    """Find the subject file a design's ``subject`` field refers to.

    Parameters
    ----------
    ref
        The design's ``subject``: a path (it contains ``/`` or ``\\`` or ends in ``.yaml``/``.yml``), taken
        relative to the design file's folder, or an id such as ``S1``.
    design_path
        The design file, or ``None`` for a design made in code (then the current folder stands in for its
        folder).

    Returns
    -------
    Path
        The subject file. An id is looked up as ``subjects/<ID>/subject.yaml`` in the design file's folder and
        each folder above it, then among the subjects installed with prosim, then in the checkout of an
        editable install.

    Raises
    ------
    DesignError
        If there is no such file; for an id, the message lists the places searched and the ids available.
    """
    source = str(design_path) if design_path is not None else "<design>"
    base = design_path.parent if design_path is not None else Path.cwd()
    if _looks_like_path(ref):
        candidate = Path(ref).expanduser()
        candidate = candidate if candidate.is_absolute() else base / candidate
        if candidate.is_file():
            return candidate
        hint = f" (a folder; did you mean {Path(ref) / SUBJECT_FILE}?)" if candidate.is_dir() else ""
        message = f"no subject file at {candidate}{hint}; a relative path is taken from the design file's folder"
        raise DesignError(f"{source}: subject = {_show(ref)}: {message}", [("subject", message)])
    folders = _subject_folders(design_path)
    valid_id = ref not in (".", "..") and not ref.startswith(".")
    if valid_id:
        for folder in folders:
            candidate = folder / ref / SUBJECT_FILE
            if candidate.is_file():
                return candidate
    available = ", ".join(_available_ids(folders)) or "none"
    searched = "".join(f"\n    {folder / ref / SUBJECT_FILE}" for folder in folders)
    message = (
        f"no subject with the id {ref!r}; ids available: {available}. Use one of them, or a path to a subject file"
    )
    raise DesignError(f"{source}: subject = {_show(ref)}: {message}. Searched:{searched}", [("subject", message)])


# ----------------------------------------------------------------------------------------------------
# A design with its subject


@dataclass(frozen=True)
class ResolvedDesign:
    """A design together with the subject it names.

    Attributes
    ----------
    design
        The validated design.
    subject
        The validated subject of ``design.subject``.
    design_path
        The design file, or ``None`` for a design made in code.
    subject_path
        The subject file that was loaded.
    """

    design: Design
    subject: Subject
    design_path: Path | None
    subject_path: Path

    def effective_prosthesis_segments(self) -> tuple[Segment, Segment]:
        """The prosthetic leg's ``(thigh, shank)``, the subject's own segments where the design gives none.

        For a healthy design (no prosthesis) these are the subject's own thigh and shank.
        """
        own = self.subject.segments
        prosthesis = self.design.effective_prosthesis()
        if prosthesis is None:
            return own.thigh, own.shank
        thigh = prosthesis.thigh if prosthesis.thigh is not None else own.thigh
        shank = prosthesis.shank if prosthesis.shank is not None else own.shank
        return thigh, shank


def resolve(design: Design, design_path: str | Path | None = None) -> ResolvedDesign:
    """Find and load the subject of a design already in memory.

    Parameters
    ----------
    design
        The design.
    design_path
        The file it came from (subject references are relative to it), or ``None``.

    Returns
    -------
    ResolvedDesign

    Raises
    ------
    DesignError
        If the subject cannot be found, does not validate, or (looked up by id) carries another id; the
        message names the design file and its field ``subject``.
    """
    path = Path(design_path) if design_path is not None else None
    source = str(design_path) if design_path is not None else "<design>"
    ref = design.subject
    subject_path = resolve_subject_path(ref, path)
    try:
        subject = load_subject(subject_path)
    except DesignError as exc:
        message = f"{source}: subject = {_show(ref)}: the subject file {subject_path} is invalid:\n{exc}"
        problems = [("subject", f"{subject_path}: {field or '(file)'}: {what}") for field, what in exc.problems]
        raise DesignError(message, problems) from exc
    if not _looks_like_path(ref) and subject.id != ref:
        message = f"the subject file {subject_path} found for this id has id {subject.id!r}; fix one of the two"
        raise DesignError(f"{source}: subject = {_show(ref)}: {message}", [("subject", message)])
    return ResolvedDesign(design=design, subject=subject, design_path=path, subject_path=subject_path)


def resolve_design(path: str | Path) -> ResolvedDesign:
    """Load a design file and the subject it names.

    Parameters
    ----------
    path
        The design file.

    Returns
    -------
    ResolvedDesign

    Raises
    ------
    DesignError
        As :func:`load_design` and :func:`resolve`.
    """
    return resolve(load_design(path), path)


# ----------------------------------------------------------------------------------------------------
# Hash and dump


def design_hash(resolved: ResolvedDesign) -> str:
    """Content hash of a resolved design, the subject's content included.

    Parameters
    ----------
    resolved
        The design and its subject.

    Returns
    -------
    str
        sha256, 64 hex digits, of the canonical JSON (sorted keys, no spaces) of
        ``{"design": ..., "subject": ...}``, each as ``model_dump(mode="json")`` (defaults filled in).
    """
    payload = {
        "design": resolved.design.model_dump(mode="json"),
        "subject": resolved.subject.model_dump(mode="json"),
    }
    canonical = json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


def dump_yaml(model: BaseModel) -> str:
    """A model as YAML, every field written out (defaults filled in), in the models' field order.

    Parameters
    ----------
    model
        A ``Design`` or ``Subject`` (any pydantic model).

    Returns
    -------
    str
        YAML text that loads back to an equal model.
    """
    return yaml.safe_dump(
        model.model_dump(mode="json"),
        sort_keys=False,
        allow_unicode=True,
        default_flow_style=False,
        width=110,
    )
