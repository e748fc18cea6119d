"""Run folders (docs/architecture.md): writing one from a run, and reading one back (nothing recomputed).

A run folder holds ``result.json`` (the run's record, prosim.analysis.record), ``design.yaml`` and
``subject.yaml`` (the resolved inputs), ``trajectory.npz`` (prosim.analysis.trajectory) and ``figures/``.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
import yaml

from prosim.analysis.record import RunRecord
from prosim.analysis.trajectory import contact_arrays, trajectory_arrays
from prosim.config import Design, Subject, dump_yaml, parse_design, parse_subject
from prosim.errors import DesignError, ProsimError

if TYPE_CHECKING:  # the figure helpers import this module: not the analysis, and scipy.optimize with it
    from prosim.analysis.run import RunResult


def _parsed(text: str, parse):
    try:
        return parse(yaml.safe_load(text) or {}) if text else None
    except (ProsimError, yaml.YAMLError):
        return None


@dataclass(frozen=True)
class RunData:
    """One run as the renderers read it: its record, inputs and trajectory.

    Attributes
    ----------
    run_dir
        The run folder.
    result
        The run's record (``result.json``).
    design_text, subject_text
        ``design.yaml`` and ``subject.yaml`` as text ("" when missing).
    trajectory
        The arrays of ``trajectory.npz`` (see :func:`prosim.analysis.trajectory.trajectory_arrays`), or None when
        the run has none.
    """

    run_dir: Path
    result: RunRecord
    design_text: str
    subject_text: str
    trajectory: Mapping[str, np.ndarray] | None

    @property
    def domain_names(self) -> tuple[str, ...]:
        """Names of the model's domains, ``()`` without a trajectory."""
        if self.trajectory is None:
            return ()
        return tuple(str(n) for n in self.trajectory["domain_names"])

    @property
    def prosthetic(self) -> bool:
        """Whether the walker wears a prosthesis (from the trajectory, else from the steps)."""
        if self.trajectory is not None:
            return str(self.trajectory["kind"]) == "prosthetic"
        return self.result.prosthetic

    @property
    def fell(self) -> bool:
        """Whether the run ends in a fall."""
        return self.result.verdict == "falls"

    @cached_property
    def design(self) -> Design | None:
        """The run's design (``design.yaml``), None when missing or not valid."""
        return _parsed(self.design_text, parse_design)

    @cached_property
    def subject(self) -> Subject | None:
        """The run's subject (``subject.yaml``), None when missing or not valid."""
        return _parsed(self.subject_text, parse_subject)


def default_run_dir(design_path: Path) -> Path:
    """``runs/<path under designs/>/<stem>`` for a design under a ``designs/`` folder, else ``runs/<stem>``."""
    parts = design_path.with_suffix("").parts
    if "designs" in parts:
        i = len(parts) - 1 - parts[::-1].index("designs")
        return Path("runs", *parts[i + 1 :])
    return Path("runs", design_path.stem)


RUN_FILES = ("result.json", "design.yaml", "subject.yaml", "trajectory.npz")
"""The files ``write_run`` writes (and ``figures/`` beside them, drawn after)."""


def out_folder(path: Path) -> Path:
    """``--out`` as a folder to write into: an existing file there is bad input, named with the fix."""
    if path.exists() and not path.is_dir():
        raise DesignError(f"--out {path}: that is a file; give a folder (it is made if it does not exist)")
    return path


@dataclass(frozen=True)
class Earlier:
    """What a folder held before a run is written into it: the design hash of the run there (None if none, or
    it cannot be read) and whether it had figures (``write_run`` removes them: they belong to that run)."""

    design_hash: str | None
    figures: bool


def run_folder_out(path: Path) -> tuple[Path, Earlier]:
    """``--out`` of ``simulate``: a new or empty folder, or a run folder (it holds ``result.json``), whose files
    the run replaces, with what it held; any other folder is refused, since the run would overwrite its
    ``design.yaml`` and ``subject.yaml`` and remove its ``figures/``."""
    folder = out_folder(path)
    if folder.is_dir() and not (folder / "result.json").is_file() and any(folder.iterdir()):
        raise DesignError(
            f"--out {path}: that folder holds files and is not a run folder (no result.json): a run writes "
            f"{', '.join(RUN_FILES)} there and replaces its figures/; give a new or empty folder, or an earlier "
            "run folder"
        )
    try:
        design_hash = str(json.loads((folder / "result.json").read_text(encoding="utf-8"))["design_hash"])
    except (OSError, ValueError, KeyError, TypeError):
        design_hash = None
    return folder, Earlier(design_hash, (folder / "figures").is_dir())


def replaced_notes(earlier: Earlier, folder: Path, design_hash: str, figures: bool) -> list[str]:
    """What writing a run of ``design_hash`` into ``folder`` replaced that the user may want to know: another
    design's run, or (when no figures are drawn now) the earlier run's figures."""
    notes = []
    if earlier.design_hash is not None and earlier.design_hash != design_hash:
        notes.append(
            f"replaced the run of another design in {folder} (its result.json had design hash "
            f"{earlier.design_hash[:12]}; give --out to keep both)"
        )
    if earlier.figures and not figures:
        notes.append(f"removed the earlier figures of {folder}: they belonged to another run")
    return notes


def write_run(run: RunResult, out: Path) -> RunData:
    """Write the run folder ``out`` and return the run as the renderers read it.

    The folder stands alone: its ``design.yaml`` names the ``subject.yaml`` beside it. What an earlier run
    wrote there and this one may not (its ``figures/``, an animation among them, and ``trajectory.npz``) is
    removed first, so the folder never mixes two runs.
    """
    out.mkdir(parents=True, exist_ok=True)
    if (out / "figures").is_dir():
        shutil.rmtree(out / "figures")
    (out / "trajectory.npz").unlink(missing_ok=True)
    traj = run.orbit.trajectory
    arrays = trajectory_arrays(run.system, traj, run.engine) if traj is not None else None
    if arrays is not None and run.contact is not None:
        arrays.update(contact_arrays(run.contact))
    design_text = dump_yaml(run.resolved.design.model_copy(update={"subject": "subject.yaml"}))
    subject_text = dump_yaml(run.resolved.subject)
    (out / "result.json").write_text(json.dumps(run.record.to_json(), indent=2) + "\n")
    (out / "design.yaml").write_text(design_text)
    (out / "subject.yaml").write_text(subject_text)
    if arrays is not None:
        np.savez_compressed(out / "trajectory.npz", **arrays)  # type: ignore[arg-type]  # numpy's stub: allow_pickle
    return RunData(out, run.record, design_text, subject_text, None if arrays is None else MappingProxyType(arrays))


def load_run(run_dir: Path) -> RunData:
    """Read a run folder written by ``prosim simulate``.

    Parameters
    ----------
    run_dir
        The folder; it must hold ``result.json`` (``trajectory.npz``, ``design.yaml``, ``subject.yaml`` are
        read when present).

    Raises
    ------
    DesignError
        When ``run_dir`` is not a folder or has no ``result.json``, or that file is not a prosim result.
    """
    run_dir = Path(run_dir)
    result_path = run_dir / "result.json"
    if run_dir.is_file():
        raise DesignError(f"{run_dir}: not a run folder: that is a file; give a folder written by `prosim simulate`")
    if not run_dir.is_dir():
        raise DesignError(f"{run_dir}: not a run folder (no such folder); give a folder written by `prosim simulate`")
    if not result_path.is_file():
        raise DesignError(
            f"{run_dir}: not a run folder: result.json is missing; give a folder written by "
            f"`prosim simulate` (it holds {', '.join(RUN_FILES)})"
        )
    try:
        doc = json.loads(result_path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise DesignError(f"{result_path}: not a valid result file ({exc}); re-run `prosim simulate`") from exc
    if not isinstance(doc, dict) or "verdict" not in doc:
        raise DesignError(f"{result_path}: not a prosim result (no verdict); re-run `prosim simulate`")
    try:
        record = RunRecord.from_json(doc, str(result_path))
    except ValueError as exc:
        raise DesignError(str(exc)) from exc
    trajectory = None
    if (run_dir / "trajectory.npz").is_file():
        try:
            with np.load(run_dir / "trajectory.npz", allow_pickle=False) as npz:
                trajectory = MappingProxyType({k: npz[k] for k in npz.files})
        except (OSError, ValueError) as exc:
            raise DesignError(f"{run_dir / 'trajectory.npz'}: unreadable ({exc}); re-run `prosim simulate`") from exc
    return RunData(
        run_dir, record, _read_text(run_dir / "design.yaml"), _read_text(run_dir / "subject.yaml"), trajectory
    )


def _read_text(path: Path) -> str:
    return path.read_text(encoding="utf-8") if path.is_file() else ""
