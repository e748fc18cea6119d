"""A design together with its subject: resolving the subject, the content hash, and writing both back as YAML."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import yaml
from pydantic import BaseModel

from prosim.config.design import ROLLOVER_FIELDS, Controller, Design
from prosim.config.loading import load_design, load_subject
from prosim.config.subject import Segment, Subject
from prosim.config.subject_lookup import looks_like_path, resolve_subject_path
from prosim.config.validation import show_value
from prosim.errors import DesignError

__all__ = ["ResolvedDesign", "design_hash", "dump_yaml", "resolve", "resolve_design"]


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
        message = f"{source}: subject = {show_value(ref)}: the subject file {subject_path} is invalid:\n{exc}"
        problems = [("subject", f"{subject_path}: {field or '(file)'}: {what}") for field, what in exc.problems]
        raise DesignError(message, problems) from exc
    if not looks_like_path(ref) and subject.id != ref:
        message = f"the subject file {subject_path} found for this id has id {subject.id!r}; fix one of the two"
        raise DesignError(f"{source}: subject = {show_value(ref)}: {message}", [("subject", message)])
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


_HASHED_ONLY_WHEN_ON = (("controller", "blend"), ("controller", "saturate"))
"""Settings added after the sweep stores' hash was pinned (tests/test_config.py), left out of the hash while they
have their default (off) value, so that a design which does not use them keeps its hash and its stored results."""
_DEFAULT_CONTROLLER = Controller().model_dump(mode="json")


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
        ``{"design": ..., "subject": ...}``, each as ``model_dump(mode="json")`` (defaults filled in, except the
        settings of ``_HASHED_ONLY_WHEN_ON`` while off and the roll-over foot's fields while null).
    """
    design = resolved.design.model_dump(mode="json")
    for section, name in _HASHED_ONLY_WHEN_ON:  # options added after 0.1, off by default: stores stay valid
        if design[section][name] == _DEFAULT_CONTROLLER[name]:
            del design[section][name]
    if design.get("prosthesis") is not None:  # the roll-over foot's fields (added later) are null on a point foot
        foot = design["prosthesis"]["foot"]
        for name in ROLLOVER_FIELDS:
            if foot[name] is None:
                del foot[name]
    subject = resolved.subject.model_dump(mode="json")
    if subject["tuned_from"] is None:  # added after the stores' hash was pinned: hashed only when set
        del subject["tuned_from"]
    payload = {"design": design, "subject": subject}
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
