"""OpenSim's TRC marker files (tab-separated text; ``Units`` in the header; blank cells are gaps).

Layout (OpenSim documentation, "Marker (.trc) Files")::

    PathFileType  4  (X/Y/Z)  name.trc
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
    100  100  250  12  mm  100  1  250
    Frame#  Time  LHEE  <tab>  <tab>  LTOE ...
            X1  Y1  Z1  X2  Y2  Z2 ...
    1  0.000  ...

OpenSim's own convention is X forward and Y up, but files differ; the axes are detected or given afterwards.
TRC has no events and no anthropometrics.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from prosim.analysis.fit.readers.base import Recording, bad_file, check_time


def _cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.rstrip("\r\n").split("\t")]


def read_trc(path: Path) -> Recording:
    """Read an OpenSim TRC file (see the module docstring)."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    if len(lines) < 6 or not lines[0].startswith("PathFileType"):
        raise bad_file(
            path,
            "not a TRC file (its first line is not 'PathFileType ...')",
            "give an OpenSim .trc file, a .c3d file or prosim's sagittal .csv",
        )
    keys, values = _cells(lines[1]), _cells(lines[2])
    header = dict(zip(keys, values, strict=False))
    units = header.get("Units", "").strip().lower() or None
    names = _cells(lines[3])
    if len(names) < 3 or names[0] != "Frame#" or names[1] != "Time":
        raise bad_file(path, "line 4 is not 'Frame#  Time  <marker> ...'", "write the TRC header as OpenSim does")
    labels = [name for name in names[2:] if name]
    rows = []
    for number, line in enumerate(lines[5:], start=6):
        if not line.strip():
            continue
        cells = _cells(line)
        try:
            values_ = [float(cell) if cell and cell.lower() != "nan" else np.nan for cell in cells]
        except ValueError as exc:
            raise bad_file(path, f"line {number}: a cell is not a number ({exc})", "keep only numbers") from exc
        width = 2 + 3 * len(labels)
        if any(np.isfinite(v) for v in values_[width:]):
            raise bad_file(
                path,
                f"line {number}: {len(values_)} cells, more than Frame#, Time and x, y, z of the {len(labels)} "
                "markers of line 4",
                "write one x, y, z triple per marker named on line 4",
            )
        values_ += [np.nan] * (width - len(values_))  # missing trailing cells are blank: gaps, as OpenSim writes
        rows.append(values_[:width])
    if not rows:
        raise bad_file(path, "no samples after the header", "the file must contain marker data")
    data = np.array(rows)
    points = {label: data[:, 2 + 3 * i : 5 + 3 * i] for i, label in enumerate(labels)}
    time = check_time(path, data[:, 1])
    return Recording(path, "trc", time, points, ("x", "y", "z"), units)
