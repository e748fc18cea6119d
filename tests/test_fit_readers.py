"""Readers that take real lab files (issue 16, item 1): events whose labels carry the side, with or without
EVENT:CONTEXTS; ``--events zeni|heel-height`` never reading the file's events; ``auto`` falling back to the
markers and saying so; TRC headers with runs of tabs; empty and truncated files; the labels in an error; every
recognised label in docs/fit.md.

The fixtures are written in tmp_path: C3D with the ``c3d`` library's own writer (``tests.test_fit.write_c3d``),
TRC by hand, both from the shipped trial (subjects/fukuchi2018).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from numpy.testing import assert_allclose

from prosim.analysis.fit import FitOptions, fit_data
from prosim.analysis.fit.readers import c3d_reader, read_recording
from prosim.analysis.fit.readers.c3d_reader import EVENT_KINDS, event_kind_and_side
from prosim.analysis.fit.trial import DEFAULT_LABELS, MAX_LISTED, sagittal_trial
from prosim.errors import DesignError
from tests.test_fit import MARKERS, _same_fit, real_trial_in_lab, write_c3d, write_trc

ROOT = Path(__file__).resolve().parents[1]

HEEL_STRIKES = [("R", 0.54), ("L", 1.0733), ("R", 1.6133), ("L", 2.1667)]
"""The shipped trial's heel strikes (s), within a frame of its Zeni events (tests/test_fit.py)."""
TOE_OFF = ("L", 0.6867)


@pytest.fixture(scope="module")
def lab_trial():
    """The shipped trial as Vicon-frame markers in mm: (time, points)."""
    return real_trial_in_lab("xyz", MARKERS)


def _events(style: str) -> list[tuple[str, str, float]]:
    """(label, context, time) of the trial's events as a lab's software labels them."""
    side_word = {"L": "Left", "R": "Right"}
    strikes, off = HEEL_STRIKES, [TOE_OFF]
    if style == "qualisys":
        return [(f"{s}HS", "", t) for s, t in strikes] + [(f"{s}TO", "", t) for s, t in off]
    if style == "words":
        return [(f"{side_word[s]} Foot Strike", "", t) for s, t in strikes] + [
            (f"{side_word[s]} Foot Off", "", t) for s, t in off
        ]
    if style == "vicon":
        return [("Foot Strike", side_word[s], t) for s, t in strikes] + [("Foot Off", side_word[s], t) for s, t in off]
    raise ValueError(style)


# ----------------------------------------------------------------------------------------------------------
# Event labels


@pytest.mark.parametrize(
    "label, expected",
    [
        ("Foot Strike", ("heel_strike", None)),
        ("Foot Off", ("toe_off", None)),
        ("LHS", ("heel_strike", "L")),
        ("RHS", ("heel_strike", "R")),
        ("LTO", ("toe_off", "L")),
        ("RTO", ("toe_off", "R")),
        ("RFS", ("heel_strike", "R")),
        ("LFO", ("toe_off", "L")),
        ("LIC", ("heel_strike", "L")),
        ("Left Foot Strike", ("heel_strike", "L")),
        ("Right Foot Off", ("toe_off", "R")),
        ("Left_Heel_Strike", ("heel_strike", "L")),
        ("right-toe-off", ("toe_off", "R")),
        ("HS_L", ("heel_strike", "L")),
        ("Foot Strike Right", ("heel_strike", "R")),
        ("Initial Contact", ("heel_strike", None)),
        ("Event", (None, None)),
        ("General", (None, None)),
        ("LKNEE", (None, None)),
    ],
)
def test_event_labels_give_the_kind_and_the_side_they_carry(label, expected):
    assert event_kind_and_side(label) == expected


@pytest.mark.parametrize("style", ["qualisys", "words", "vicon"])
def test_c3d_events_with_the_side_in_the_label_or_the_context_are_read(tmp_path, lab_trial, style):
    time, points = lab_trial
    path = write_c3d(tmp_path / f"{style}.c3d", 150.0, points, _events(style), contexts=style == "vicon")
    recording = read_recording(path)
    assert recording.event_problem is None
    expected = sorted(
        [(t, s, "heel_strike") for s, t in HEEL_STRIKES] + [(TOE_OFF[1], TOE_OFF[0], "toe_off")],
    )
    got = [(e.time, e.side, e.kind) for e in recording.events]
    assert [(s, k) for _, s, k in got] == [(s, k) for _, s, k in expected], got
    assert_allclose([t for t, _, _ in got], [t for t, _, _ in expected], rtol=0, atol=1e-6, err_msg=style)


def test_a_qualisys_c3d_fits_with_its_own_events_as_the_vicon_one_does(tmp_path, lab_trial):
    """Qualisys writes LHS / RTO and no EVENT:CONTEXTS (the issue: the file could not be read at all)."""
    time, points = lab_trial
    qualisys = fit_data(
        write_c3d(tmp_path / "q.c3d", 150.0, points, _events("qualisys"), mass=70.0, contexts=False), FitOptions()
    )
    vicon = fit_data(write_c3d(tmp_path / "v.c3d", 150.0, points, _events("vicon"), mass=70.0), FitOptions())
    assert qualisys.events.method == vicon.events.method == "file", qualisys.notes
    assert qualisys.events.heel_strikes == vicon.events.heel_strikes
    expected = {name: (fit.best.form, list(fit.best.coefficients.values())) for name, fit in vicon.fits.items()}
    _same_fit(qualisys, expected, atol=1e-12)


def test_labels_without_a_side_and_no_contexts_fall_back_to_the_markers_and_say_so(tmp_path, lab_trial):
    time, points = lab_trial
    events = [("Foot Strike", "", t) for _, t in HEEL_STRIKES]
    path = write_c3d(tmp_path / "nosides.c3d", 150.0, points, events, mass=70.0, contexts=False)
    recording = read_recording(path)
    assert recording.events == () and "names no side" in str(recording.event_problem)
    assert "EVENT:CONTEXTS holds 0 entries for 4 labels" in str(recording.event_problem)
    result = fit_data(path, FitOptions())
    assert result.events.method == "zeni"
    note = next(n for n in result.notes if n.startswith("events:"))
    assert "cannot be used" in note and "names no side" in note and "from the markers" in note, note
    unusable = rf"{re.escape(str(path))}: the file's events cannot be used: .*--events zeni"
    with pytest.raises(DesignError, match=unusable):
        fit_data(path, FitOptions(events="file"))


def test_a_label_side_contradicting_its_context_is_a_problem_not_a_guess(tmp_path, lab_trial):
    time, points = lab_trial
    events = [("LHS", "Right", 0.54), ("RHS", "Right", 1.0733)]
    recording = read_recording(write_c3d(tmp_path / "c.c3d", 150.0, points, events))
    assert recording.events == () and "has the context 'Right'" in str(recording.event_problem)


@pytest.mark.parametrize("method", ["zeni", "heel-height"])
def test_zeni_and_heel_height_never_read_the_files_events(tmp_path, lab_trial, monkeypatch, method):
    """With the event reader made to fail, ``--events zeni|heel-height`` still fit (it is never called);
    ``auto`` calls it."""
    time, points = lab_trial
    events = [("Foot Strike", "", t) for _, t in HEEL_STRIKES]
    path = write_c3d(tmp_path / "broken.c3d", 150.0, points, events, mass=70.0, contexts=False)

    class EventsRead(Exception):
        pass

    def fail(reader):
        raise EventsRead

    monkeypatch.setattr(c3d_reader, "_events", fail)
    result = fit_data(path, FitOptions(events=method))
    assert result.events.method == method
    assert not any("file" in n for n in result.notes if n.startswith("events:")), result.notes
    with pytest.raises(EventsRead):
        fit_data(path, FitOptions())


# ----------------------------------------------------------------------------------------------------------
# Empty and truncated files


def test_an_empty_c3d_is_an_error_naming_the_file(tmp_path):
    path = tmp_path / "empty.c3d"
    path.write_bytes(b"")
    with pytest.raises(DesignError, match=rf"^{re.escape(str(path))}: the file is empty \(0 bytes\)"):
        read_recording(path)


def test_every_truncation_of_a_c3d_is_an_error_naming_the_file_or_loses_nothing(tmp_path, lab_trial):
    """The shipped trial as C3D, cut through its header, its parameters and its data: a DesignError naming the
    file each time (the issue: exit 3 from inside the library), unless the cut removed only the padding of
    the last 512-byte block, after the last frame, and the recording is whole."""
    time, points = lab_trial
    whole_path = write_c3d(tmp_path / "whole.c3d", 150.0, points, _events("vicon"), mass=70.0)
    whole = whole_path.read_bytes()
    reference = read_recording(whole_path)
    data_end = 6 * 512 + time.size * len(points) * 4 * 4  # header + 5 parameter blocks, then float x, y, z, residual
    assert data_end < len(whole) <= data_end + 512, "the writer's layout changed: recompute data_end"
    cuts = {*range(1, 1100, 37), 511, 512, 513, 1023, 1024, 1025, *range(1100, len(whole), 1777)}
    cuts |= {data_end - 1, data_end, len(whole) - 1}
    path = tmp_path / "cut.c3d"
    errors = 0
    for cut in sorted(cuts):
        path.write_bytes(whole[:cut])
        try:
            recording = read_recording(path)
        except DesignError as exc:
            assert str(exc).startswith(f"{path}: ") and exc.exit_code == 2, (cut, str(exc))
            errors += 1
            continue
        assert cut >= data_end, f"cut at byte {cut} of {len(whole)} read as {recording.time.size} frames"
        for label, p in reference.points.items():
            assert_allclose(recording.points[label], p, rtol=0, atol=0, err_msg=label)
    assert errors == sum(1 for cut in cuts if cut < data_end)


def test_a_truncated_c3d_says_how_many_frames_it_holds(tmp_path, lab_trial):
    time, points = lab_trial
    whole = write_c3d(tmp_path / "whole.c3d", 150.0, points).read_bytes()
    path = tmp_path / "cut.c3d"
    path.write_bytes(whole[: len(whole) // 2])
    with pytest.raises(DesignError, match=rf"truncated: its header declares {time.size} frames but it holds \d+"):
        read_recording(path)


def test_empty_and_truncated_trc_files_are_errors_naming_the_file(tmp_path, lab_trial):
    time, points = real_trial_in_lab("opensim", MARKERS)
    whole, n = write_trc(tmp_path / "whole.trc", time, points).read_text(), time.size
    cases = {
        "empty": ("", "the file is empty"),
        "header": ("\n".join(whole.splitlines()[:3]), "the file ends after 3 line"),
        "rows": ("\n".join(whole.splitlines()[:100]), f"the file is truncated: line 3 declares NumFrames = {n}"),
    }
    for name, (text, match) in cases.items():
        path = tmp_path / f"{name}.trc"
        path.write_text(text)
        with pytest.raises(DesignError, match=rf"^{re.escape(str(path))}: {match}"):
            read_recording(path)


# ----------------------------------------------------------------------------------------------------------
# TRC headers


def _retab(line: str, run: str) -> str:
    return run.join(line.split("\t"))


@pytest.mark.parametrize("run", ["\t\t", "\t\t\t", " \t"])
def test_trc_header_lines_2_and_3_may_use_any_run_of_tabs(tmp_path, run):
    """OpenSim's own files separate header lines 2-3 by double tabs; the unit used to be read as the frame count
    (the issue: ``unknown length unit '238'``)."""
    time, points = real_trial_in_lab("opensim", MARKERS)
    plain = write_trc(tmp_path / "plain.trc", time, points)
    lines = plain.read_text().splitlines()
    lines[1], lines[2] = _retab(lines[1], run), _retab(lines[2], run)
    doubled = tmp_path / "doubled.trc"
    doubled.write_text("\n".join(lines) + "\n")
    a, b = read_recording(plain), read_recording(doubled)
    assert b.units == "mm" and list(b.points) == list(a.points)
    for label in a.points:
        assert_allclose(b.points[label], a.points[label], rtol=0, atol=0, err_msg=label)


def test_a_trc_header_with_an_empty_value_cell_stays_positional(tmp_path):
    time, points = real_trial_in_lab("opensim", MARKERS)
    path = write_trc(tmp_path / "t.trc", time, points)
    lines = path.read_text().splitlines()
    cells = lines[2].split("\t")
    cells[0] = ""  # DataRate left blank: Units is still the fifth cell
    lines[2] = "\t".join(cells)
    path.write_text("\n".join(lines) + "\n")
    assert read_recording(path).units == "mm"


def test_a_trc_header_whose_counts_differ_is_an_error_naming_both_lines(tmp_path):
    time, points = real_trial_in_lab("opensim", MARKERS)
    path = write_trc(tmp_path / "t.trc", time, points)
    lines = path.read_text().splitlines()
    lines[2] = "\t".join(lines[2].split("\t")[:4])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(DesignError, match="header line 2 names 8 fields .* line 3 holds 4 values"):
        read_recording(path)


# ----------------------------------------------------------------------------------------------------------
# Labels: the error lists them all; docs/fit.md lists every recognised one


def test_a_missing_landmark_error_lists_every_label_of_the_file(tmp_path):
    time, points = real_trial_in_lab("opensim", MARKERS)
    points = {k: v for k, v in points.items() if not k.endswith("KNE")}
    extra = {f"EXTRA{i:03d}": points["LHEE"] for i in range(60)}
    path = write_trc(tmp_path / "many.trc", time, {**points, **extra})
    with pytest.raises(DesignError) as info:
        fit_data(path, FitOptions(mass=70.0))
    message = str(info.value)
    for label in [*points, *extra]:
        assert label in message, label
    assert "(and" not in message
    many = {f"EXTRA{i:03d}": points["LHEE"] for i in range(MAX_LISTED + 5)}
    path = write_trc(tmp_path / "more.trc", time, {**points, **many})
    with pytest.raises(DesignError, match=r"EXTRA19\d \(and 13 more\)"):
        sagittal_trial(read_recording(path))


def test_the_tried_labels_are_all_named(tmp_path):
    time, points = real_trial_in_lab("opensim", MARKERS)
    points = {k: v for k, v in points.items() if k != "LANK"}
    with pytest.raises(DesignError) as info:
        sagittal_trial(read_recording(write_trc(tmp_path / "t.trc", time, points)))
    tried = ", ".join(t.replace("{side}", "L") for t in DEFAULT_LABELS["ankle"])
    assert f"left ankle (tried {tried})" in str(info.value)


def _documented() -> str:
    return (ROOT / "docs" / "fit.md").read_text()


def test_docs_list_every_recognised_landmark_label():
    text = _documented()
    for landmark, templates in DEFAULT_LABELS.items():
        for template in templates:
            assert f"`{template}`" in text, (landmark, template)


def test_docs_list_every_recognised_pelvis_label():
    from prosim.analysis.fit.pelvis import PELVIS_LABELS

    text = _documented()
    for marker, templates in PELVIS_LABELS.items():
        for template in templates:
            assert f"`{template}`" in text, (marker, template)


def test_docs_list_every_recognised_event_label():
    text = _documented()
    for word in EVENT_KINDS:
        assert f"`{word}`" in text, word
