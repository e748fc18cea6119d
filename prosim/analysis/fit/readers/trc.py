"""OpenSim's TRC marker files (tab-separated text; ``Units`` in the header; blank cells are gaps).

Layout (OpenSim documentation, "Marker (.trc) Files")::

    PathFileType  4  (X/Y/Z)  name.trc
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
    100  100  250  12  mm  100  1  250
    Frame#  Time  LHEE  <tab>  <tab>  LTOE ...
            X1  Y1  Z1  X2  Y2  Z2 ...
    1  0.000  ...

Lines 2 and 3 (the header's keys and values) may separate their cells by any run of tabs (OpenSim's own
files use two in places): they are matched by position after the runs are collapsed (or, when that leaves
different counts, one tab a cell, for a header with an empty value). The marker names of
line 4 and the data rows stay positional (one tab a cell, an empty cell a gap). A file that holds fewer rows
than its ``NumFrames`` was cut short: an error.

OpenSim's own convention is X forward and Y up, but files differ; the axes are detected or given afterwards.
TRC has no events and no anthropometrics.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from prosim.analysis.fit.readers.base import Recording, bad_file, check_time


def _cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.rstrip("\r\n").split("\t")]


def _header_cells(line: str) -> list[str]:
    """Cells of header lines 2-3: separated by any run of tabs (or spaces), none of them empty."""
    return [cell for cell in re.split(r"[\t ]+", line.strip()) if cell]


def read_trc(path: Path, *, events: bool = True) -> Recording:
    """Read an OpenSim TRC file (see the module docstring); ``events`` is ignored (TRC has none)."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    if not any(line.strip() for line in lines):
        raise bad_file(path, "the file is empty", "give the TRC file OpenSim (or the lab's software) wrote")
    if not lines[0].startswith("PathFileType"):
        raise bad_file(
            path,
            "not a TRC file (its first line is not 'PathFileType ...')",
            "give an OpenSim .trc file, a .c3d file or prosim's sagittal .csv",
        )
    if len(lines) < 5:
        raise bad_file(
            path,
            f"the file ends after {len(lines)} line(s), inside the header (a TRC file has 5 header lines, then "
            "the samples)",
            "copy or export the file again (it was cut short)",
        )
    keys, values = _header_cells(lines[1]), _header_cells(lines[2])
    if len(keys) != len(values):  # a value cell left empty: the single-tab layout, by position
        keys, values = _cells(lines[1].rstrip("\t")), _cells(lines[2].rstrip("\t"))
    if len(keys) != len(values):
        raise bad_file(
            path,
            f"header line 2 names {len(keys)} fields ({', '.join(keys)}) but line 3 holds {len(values)} values "
            f"({', '.join(values)})",
            "give one value per field, e.g. line 2 'DataRate  CameraRate  NumFrames  NumMarkers  Units ...' and "
            "line 3 '100  100  250  12  mm ...'",
        )
    header = dict(zip(keys, values, strict=True))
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
    try:
        declared = int(float(header.get("NumFrames", "nan")))
    except (ValueError, OverflowError):
        declared = 0
    if declared > len(rows):
        raise bad_file(
            path,
            f"the file is truncated: line 3 declares NumFrames = {declared} but it holds {len(rows)} samples",
            "copy or export the file again (it was cut short)",
        )
    data = np.array(rows)
    points = {label: data[:, 2 + 3 * i : 5 + 3 * i] for i, label in enumerate(labels)}
    time = check_time(path, data[:, 1])
    return Recording(path, "trc", time, points, ("x", "y", "z"), units)
