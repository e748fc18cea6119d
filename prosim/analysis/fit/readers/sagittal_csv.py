"""prosim's sagittal CSV: ``time_s`` and ``<label>_x``, ``<label>_y`` columns, metres, x forward, y up.

This is the layout of ``subjects/fukuchi2018/sagittal.csv`` (``time_s, {L,R}_{hip,knee,ankle,heel,toe}_{x,y}``);
any other labels may appear as long as each has both an ``_x`` and a ``_y`` column. Empty cells and ``nan`` are gaps.
The layout has no events and no anthropometrics.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from prosim.analysis.fit.readers.base import Recording, bad_file, check_time


def read_sagittal_csv(path: Path, *, events: bool = True) -> Recording:
    """Read a sagittal CSV file (see the module docstring); ``events`` is ignored (the layout has none)."""
    with path.open(newline="", encoding="utf-8-sig") as handle:
        reader = csv.reader(handle)
        numbered = [(reader.line_num, row) for row in reader if row and any(cell.strip() for cell in row)]
    rows = [row for _, row in numbered]
    if not rows:
        raise bad_file(path, "the file is empty", "give a header line and one line per sample")
    header = [cell.strip() for cell in rows[0]]
    if header[0] != "time_s":
        raise bad_file(
            path,
            f"the first column is {header[0]!r}, not 'time_s'",
            "use prosim's sagittal CSV layout: time_s, then <label>_x, <label>_y columns in metres",
        )
    if len(rows) < 2:
        raise bad_file(path, "the file has a header but no samples", "give one line per sample after the header")
    for k, (number, row) in enumerate(numbered[1:], start=2):  # number: the file's line, as an editor shows it
        if len(row) != len(header):
            last = " (the last line: the file may have been cut short)" if k == len(rows) else ""
            raise bad_file(
                path,
                f"line {number} has {len(row)} cells where the header has {len(header)}{last}",
                "give every line one cell per header column (an empty cell is a gap)",
            )
        for cell, name in zip(row, header, strict=True):
            try:
                float(cell) if cell.strip() else None
            except ValueError:
                raise bad_file(
                    path,
                    f"line {number}, column {name!r}: {cell.strip()!r} is not a number",
                    "keep only numbers (or empty cells for gaps)",
                ) from None
    data = np.array([[float(cell) if cell.strip() else np.nan for cell in row] for row in rows[1:]])
    columns = {name: data[:, i] for i, name in enumerate(header)}
    labels = []
    for name in header[1:]:
        stem, _, axis = name.rpartition("_")
        if axis not in ("x", "y") or not stem:
            raise bad_file(
                path,
                f"column {name!r} is not <label>_x or <label>_y",
                "name each coordinate column <label>_x (forward) or <label>_y (up)",
            )
        if stem not in labels:
            labels.append(stem)
    points = {}
    for label in labels:
        if f"{label}_x" not in columns or f"{label}_y" not in columns:
            raise bad_file(path, f"label {label!r} lacks its _x or _y column", "give both coordinates")
        points[label] = np.column_stack((columns[f"{label}_x"], columns[f"{label}_y"]))
    time = check_time(path, columns["time_s"])
    return Recording(path, "csv", time, points, ("x", "y"), "m", layout_axes=("x", "y"))
