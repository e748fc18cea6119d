"""Write a run folder (architecture.md): result.json, the resolved design and subject, the trajectory."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from prosim.analysis.run import RunResult, result_document, trajectory_arrays
from prosim.config import dump_yaml


def default_run_dir(design_path: Path) -> Path:
    """``runs/<path under designs/>/<stem>`` for a design under a ``designs/`` folder, else ``runs/<stem>``."""
    parts = design_path.with_suffix("").parts
    if "designs" in parts:
        i = len(parts) - 1 - parts[::-1].index("designs")
        return Path("runs", *parts[i + 1 :])
    return Path("runs", design_path.stem)


def write_run(run: RunResult, out: Path) -> dict:
    """Write the run folder ``out`` and return the result document.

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
    doc = result_document(run)
    (out / "result.json").write_text(json.dumps(doc, indent=2) + "\n")
    (out / "design.yaml").write_text(dump_yaml(run.resolved.design.model_copy(update={"subject": "subject.yaml"})))
    (out / "subject.yaml").write_text(dump_yaml(run.resolved.subject))
    if arrays is not None:
        np.savez_compressed(out / "trajectory.npz", **arrays)  # type: ignore[arg-type]  # numpy's stub: allow_pickle
    return doc
