"""Finding the subject file a design names: by path, or by id in the ``subjects/`` folders.

An id is looked up as ``subjects/<ID>/subject.yaml`` in the design file's folder and each folder above it, then
among the subjects installed with prosim (package data of the wheel), then in the checkout of an editable
install. A path is taken relative to the design file's folder.
"""

from __future__ import annotations

import importlib.resources
from collections.abc import Sequence
from pathlib import Path

import prosim
from prosim.config.validation import show_value
from prosim.errors import DesignError

__all__ = ["SUBJECT_FILE", "looks_like_path", "resolve_subject_path"]

#: The file of a subject inside its folder.
SUBJECT_FILE = "subject.yaml"


def looks_like_path(ref: str) -> bool:
    """Whether a design's ``subject`` is a path (with ``/`` or ``\\``, or ending in ``.yaml``/``.yml``), not an id."""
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
    if looks_like_path(ref):
        candidate = Path(ref).expanduser()
        candidate = candidate if candidate.is_absolute() else base / candidate
        if candidate.is_file():
            return candidate
        hint = f" (a folder; did you mean {Path(ref) / SUBJECT_FILE}?)" if candidate.is_dir() else ""
        message = f"no subject file at {candidate}{hint}; a relative path is taken from the design file's folder"
        raise DesignError(f"{source}: subject = {show_value(ref)}: {message}", [("subject", message)])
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
    raise DesignError(f"{source}: subject = {show_value(ref)}: {message}. Searched:{searched}", [("subject", message)])
