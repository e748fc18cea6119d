"""C3D files, through the pure-Python ``c3d`` library (https://github.com/EmbodiedCognition/py-c3d).

Points come in ``POINT:UNITS`` (usually mm) in the lab's axes; a point whose residual is negative is a gap.
Events are read from the ``EVENT`` group (``LABELS`` such as "Foot Strike" / "Foot Off", ``CONTEXTS``
"Left" / "Right", ``TIMES`` as minutes and seconds), the body mass and height from ``PROCESSING:BODYMASS``
(kg) and ``PROCESSING:HEIGHT`` (mm), where the file has them (Vicon Nexus writes them there). Sample ``i``
is at ``(first_frame - 1 + i) / rate`` s, the time base of the events.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from prosim.analysis.fit.readers.base import FileEvent, Recording, bad_file, check_time

_EVENT_KINDS = {"footstrike": "heel_strike", "heelstrike": "heel_strike", "footoff": "toe_off", "toeoff": "toe_off"}


def _strings(reader, key: str) -> list[str]:
    param = reader.get(key)
    if param is None:
        return []
    values = param.string_array if len(param.dimensions) > 1 else [param.string_value]
    return [str(v).strip() for v in np.ravel(values)]


def _number(reader, key: str) -> float | None:
    param = reader.get(key)
    if param is None or 0 in param.dimensions:
        return None
    try:
        value = float(np.ravel(param.float_array)[0]) if param.dimensions else float(param.float_value)
    except (ValueError, TypeError, IndexError, AssertionError):
        return None
    return value if np.isfinite(value) and value > 0 else None


def _events(reader, path: Path) -> tuple[FileEvent, ...]:
    labels, contexts = _strings(reader, "EVENT:LABELS"), _strings(reader, "EVENT:CONTEXTS")
    times = reader.get("EVENT:TIMES")
    if not labels or times is None or 0 in times.dimensions:
        return ()
    t = np.asarray(times.float_array, dtype=float).reshape(-1, 2)
    seconds = t[:, 0] * 60.0 + t[:, 1]
    if not len(labels) == len(contexts) == len(seconds):
        raise bad_file(
            path,
            f"EVENT:LABELS, EVENT:CONTEXTS and EVENT:TIMES hold {len(labels)}, {len(contexts)} and "
            f"{len(seconds)} entries",
            "fix the events in the motion-capture software, or detect them with --events zeni or heel-height",
        )
    events = []
    for label, context, time in zip(labels, contexts, seconds, strict=True):
        kind = _EVENT_KINDS.get(label.replace(" ", "").replace("_", "").lower())
        side = {"left": "L", "right": "R"}.get(context.lower())
        if kind and side:
            events.append(FileEvent(float(time), side, kind))
    return tuple(sorted(events, key=lambda e: e.time))


def read_c3d(path: Path) -> Recording:
    """Read a C3D file's points, events and anthropometrics (see the module docstring)."""
    import c3d  # a dependency of prosim; imported here so that the other readers do not need it

    try:
        with path.open("rb") as handle, warnings.catch_warnings():
            warnings.simplefilter("ignore")
            reader = c3d.Reader(handle)
            labels = [str(label).strip() for label in reader.point_labels]
            frames = [points[:, :4].copy() for _, points, _ in reader.read_frames()]
            rate, first = float(reader.point_rate), int(reader.first_frame)
            units = (_strings(reader, "POINT:UNITS") or [""])[0].lower() or None
            events = _events(reader, path)
            mass = _number(reader, "PROCESSING:BODYMASS")
            height_mm = _number(reader, "PROCESSING:HEIGHT")
    except (OSError, ValueError, KeyError, AssertionError, EOFError) as exc:
        raise bad_file(
            path,
            f"cannot read it as C3D ({type(exc).__name__}: {exc})",
            "give a valid .c3d file (or export the trial as .trc)",
        ) from exc
    if not frames or not labels:
        raise bad_file(path, "the C3D file has no point data", "export the markers (or joint centres) too")
    data = np.stack(frames)  # (n, points, 4): x, y, z, residual
    xyz = np.where(data[:, :, 3:4] < 0, np.nan, data[:, :, :3]).astype(float)
    points: dict[str, np.ndarray] = {}
    for i, label in enumerate(labels[: xyz.shape[1]]):
        points.setdefault(label, xyz[:, i, :])
    time = check_time(path, (first - 1 + np.arange(xyz.shape[0])) / rate)
    height = height_mm / 1000.0 if height_mm is not None else None
    return Recording(path, "c3d", time, points, ("x", "y", "z"), units, events, mass, height)
