"""C3D files, through the pure-Python ``c3d`` library (https://github.com/EmbodiedCognition/py-c3d).

Points come in ``POINT:UNITS`` (usually mm) in the lab's axes; a point whose residual is negative is a gap.
The body mass and height come from ``PROCESSING:BODYMASS`` (kg) and ``PROCESSING:HEIGHT`` (mm), where the
file has them (Vicon Nexus writes them there). Sample ``i`` is at ``(first_frame - 1 + i) / rate`` s, the
time base of the events.

Events are read from the ``EVENT`` group, and only when asked (``events=True``): ``LABELS``, ``TIMES`` (minutes
and seconds) and, optionally, ``CONTEXTS`` (``Left`` / ``Right``). A label names the kind of event and may carry
the side itself (:data:`EVENT_KINDS`, :data:`EVENT_SIDES`): Vicon's ``Foot Strike`` with the context ``Left``,
Qualisys' ``LHS`` / ``RTO`` without contexts, ``Left Foot Strike``, ``Right_Heel_Strike`` ... all read. Events
that cannot be used are not an error here: the reason goes into :attr:`Recording.event_problem`, and the
event detection (:mod:`prosim.analysis.fit.events`) decides what to do with it.

An empty file, a file cut short (fewer frames than its header declares) or bytes that are not C3D are errors
naming the file.
"""

from __future__ import annotations

import re
import struct
import warnings
from pathlib import Path

import numpy as np

from prosim.analysis.fit.readers.base import FileEvent, Recording, bad_file, check_time

__all__ = ["EVENT_KINDS", "EVENT_SIDES", "event_kind_and_side", "read_c3d"]

EVENT_KINDS: dict[str, str] = {
    "footstrike": "heel_strike",
    "heelstrike": "heel_strike",
    "footcontact": "heel_strike",
    "initialcontact": "heel_strike",
    "hs": "heel_strike",
    "fs": "heel_strike",
    "ic": "heel_strike",
    "footoff": "toe_off",
    "toeoff": "toe_off",
    "to": "toe_off",
    "fo": "toe_off",
}
"""Event label (lower case, letters only) -> kind; ``Foot Strike``, ``HS``, ``Toe_Off`` ... (docs/fit.md)."""

EVENT_SIDES: dict[str, str] = {"left": "L", "right": "R", "l": "L", "r": "R"}
"""A side written before or after the kind in an event label (``LHS``, ``Left Foot Strike``, ``HS_R``), or as the
event's ``EVENT:CONTEXTS`` entry (``Left``, ``Right``)."""


def event_kind_and_side(label: str) -> tuple[str | None, str | None]:
    """``(kind, side)`` of an event label, each None when the label does not give it.

    ``"Foot Strike"`` -> ``("heel_strike", None)``, ``"LHS"`` -> ``("heel_strike", "L")``, ``"Right Foot Off"``
    -> ``("toe_off", "R")``, ``"HS_L"`` -> ``("heel_strike", "L")``, ``"Event"`` -> ``(None, None)``.
    """
    word = re.sub(r"[^a-z]", "", label.lower())
    if word in EVENT_KINDS:
        return EVENT_KINDS[word], None
    for name, side in sorted(EVENT_SIDES.items(), key=lambda item: -len(item[0])):  # "left" before "l"
        if word.startswith(name) and word[len(name) :] in EVENT_KINDS:
            return EVENT_KINDS[word[len(name) :]], side
        if word.endswith(name) and word[: -len(name)] in EVENT_KINDS:
            return EVENT_KINDS[word[: -len(name)]], side
    return None, None


def _strings(reader, key: str) -> list[str]:
    param = reader.get(key)
    if param is None or 0 in param.dimensions:
        return []
    values = param.string_array if len(param.dimensions) > 1 else [param.string_value]
    return [str(v).strip() for v in np.ravel(values)]


def _number(reader, key: str) -> float | None:
    param = reader.get(key)
    if param is None or 0 in param.dimensions:
        return None
    try:
        value = float(np.ravel(param.float_array)[0]) if param.dimensions else float(param.float_value)
    except (ValueError, TypeError, IndexError, AssertionError, struct.error):
        return None
    return value if np.isfinite(value) and value > 0 else None


def _count(reader, key: str) -> int | None:
    """An integer parameter such as ``EVENT:USED`` (None when absent or unreadable)."""
    param = reader.get(key)
    if param is None:
        return None
    try:
        return int(param.int16_value) if param.bytes_per_element == 2 else int(param.float_value)
    except (ValueError, TypeError, AssertionError, struct.error):
        return None


def _events(reader) -> tuple[tuple[FileEvent, ...], str | None]:
    """The file's events, and why they cannot be used (None when they can, or when there are none)."""
    labels, contexts = _strings(reader, "EVENT:LABELS"), _strings(reader, "EVENT:CONTEXTS")
    times = reader.get("EVENT:TIMES")
    if not labels or times is None or 0 in times.dimensions:
        return (), None
    seconds = list(np.asarray(times.float_array, dtype=float).reshape(-1, 2) @ np.array([60.0, 1.0]))
    used = _count(reader, "EVENT:USED")
    if used is not None and 0 <= used <= min(len(labels), len(seconds)):
        labels, seconds, contexts = labels[:used], seconds[:used], contexts[:used]
    if len(seconds) != len(labels):
        return (), f"EVENT:LABELS and EVENT:TIMES hold {len(labels)} and {len(seconds)} entries"
    parsed = [event_kind_and_side(label) for label in labels]
    with_contexts = len(contexts) == len(labels)
    events, problems = [], []
    for i, ((kind, side), label, time) in enumerate(zip(parsed, labels, seconds, strict=True)):
        if kind is None:
            continue  # an event prosim does not use ("General", a custom label)
        context = EVENT_SIDES.get(contexts[i].lower()) if with_contexts and contexts[i] else None
        if side is not None and context is not None and side != context:
            problems.append(f"event {i + 1} ({label!r} at {time:.3f} s) has the context {contexts[i]!r}")
            continue
        side = side or context
        if side is None:
            where = (
                f"its context {contexts[i]!r} is not Left or Right"
                if with_contexts
                else (f"EVENT:CONTEXTS holds {len(contexts)} entries for {len(labels)} labels")
            )
            problems.append(f"event {i + 1} ({label!r} at {time:.3f} s) names no side and {where}")
            continue
        events.append(FileEvent(float(time), side, kind))
    if problems:
        shown = "; ".join(problems[:5]) + (f"; and {len(problems) - 5} more" if len(problems) > 5 else "")
        return (), f"the file's events cannot be used: {shown}"
    return tuple(sorted(events, key=lambda e: e.time)), None


def read_c3d(path: Path, *, events: bool = True) -> Recording:
    """Read a C3D file's points, anthropometrics and, if ``events``, its events (see the module docstring)."""
    import c3d  # a dependency of prosim; imported here so that the other readers do not need it

    size = path.stat().st_size
    if size == 0:
        raise bad_file(path, "the file is empty (0 bytes)", "give the C3D file the motion-capture software exported")
    try:
        with path.open("rb") as handle, warnings.catch_warnings():
            warnings.simplefilter("ignore")
            reader = c3d.Reader(handle)
            labels = [str(label).strip() for label in reader.point_labels]
            frames = [points[:, :4].copy() for _, points, _ in reader.read_frames()]
            declared = int(reader.frame_count)
            rate, first = float(reader.point_rate), int(reader.first_frame)
            units = (_strings(reader, "POINT:UNITS") or [""])[0].lower() or None
            file_events, event_problem = _events(reader) if events else ((), None)
            mass = _number(reader, "PROCESSING:BODYMASS")
            height_mm = _number(reader, "PROCESSING:HEIGHT")
    except (OSError, ValueError, KeyError, IndexError, TypeError, AssertionError, EOFError, struct.error) as exc:
        short = isinstance(exc, struct.error | EOFError) or "buffer" in str(exc)
        problem = (
            f"the file ends too early ({size} bytes; the C3D library: {exc})"
            if short
            else f"cannot read it as C3D ({type(exc).__name__}: {exc})"
        )
        raise bad_file(
            path, problem, "give a complete, valid .c3d file (export it again, or export the trial as .trc)"
        ) from exc
    if not labels:
        raise bad_file(path, "the C3D file has no point labels", "export the markers (or joint centres) too")
    if not frames:
        raise bad_file(
            path,
            f"the C3D file has no point data (its header declares {declared} frames; {size} bytes)",
            "export the markers (or joint centres) too; if the file was cut short, export it again",
        )
    if len(frames) < declared:
        raise bad_file(
            path,
            f"the file is truncated: its header declares {declared} frames but it holds {len(frames)} ({size} bytes)",
            "copy or export the file again (it was cut short)",
        )
    data = np.stack(frames)  # (n, points, 4): x, y, z, residual
    xyz = np.where(data[:, :, 3:4] < 0, np.nan, data[:, :, :3]).astype(float)
    points: dict[str, np.ndarray] = {}
    for i, label in enumerate(labels[: xyz.shape[1]]):
        points.setdefault(label, xyz[:, i, :])
    time = check_time(path, (first - 1 + np.arange(xyz.shape[0])) / rate)
    height = height_mm / 1000.0 if height_mm is not None else None
    return Recording(
        path,
        "c3d",
        time,
        points,
        ("x", "y", "z"),
        units,
        file_events,
        mass,
        height,
        events_read=events,
        event_problem=event_problem,
    )
