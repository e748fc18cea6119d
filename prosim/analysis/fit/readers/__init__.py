"""Readers of walking data, each a small module behind one interface (:class:`Recording`).

``read_recording(path)`` picks the reader by the file's suffix: ``.csv`` prosim's sagittal CSV,
``.c3d`` C3D (the ``c3d`` library), ``.trc`` OpenSim TRC.
"""

from __future__ import annotations

from pathlib import Path

from prosim.analysis.fit.readers.base import EVENT_FIX, SIDES, UNIT_SCALE, FileEvent, Reader, Recording, bad_file
from prosim.analysis.fit.readers.c3d_reader import read_c3d
from prosim.analysis.fit.readers.sagittal_csv import read_sagittal_csv
from prosim.analysis.fit.readers.trc import read_trc

READERS: dict[str, Reader] = {".csv": read_sagittal_csv, ".c3d": read_c3d, ".trc": read_trc}
"""Reader by file suffix (lower case)."""


def read_recording(path: str | Path, *, events: bool = True) -> Recording:
    """Read a walking-data file with the reader its suffix names; ``events=False`` leaves the file's events
    unread (``--events zeni`` and ``heel-height`` never look at them).

    Raises
    ------
    DesignError
        If the file does not exist, its format is unknown, or it does not parse.
    """
    path = Path(path)
    if not path.is_file():
        raise bad_file(path, "no such file", "check the path")
    reader = READERS.get(path.suffix.lower())
    if reader is None:
        raise bad_file(
            path,
            f"unknown data format {path.suffix!r}",
            f"give one of {', '.join(READERS)} (prosim's sagittal CSV, C3D, OpenSim TRC)",
        )
    return reader(path, events=events)


__all__ = ["EVENT_FIX", "READERS", "SIDES", "UNIT_SCALE", "FileEvent", "Recording", "bad_file", "read_recording"]
