"""Hip joint centres from the pelvis (issue 16, item 2): Harrington et al. (2007) by default, Davis et al. (1991)
as an option, in 3-D before the sagittal projection, for C3D and TRC files with no hip or trochanter landmark.

- By hand: the regressions' numbers worked out here from the published formulas, on a pelvis with a known
  position and orientation (level in Vicon's axes, then turned by known rotations, with an asymmetric PSIS).
- End to end: a pelvis-only marker set built around known hip centres (the shipped trial's, made rigid) is
  fitted as the file with those hip centres as markers is.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from prosim.analysis.fit import FitOptions, fit_data
from prosim.analysis.fit.pelvis import (
    DAVIS_MARKER_RADIUS,
    davis_hip_centres,
    harrington_hip_centres,
    pelvis_axes,
)
from prosim.analysis.fit.readers import read_recording
from prosim.analysis.fit.trial import sagittal_trial
from prosim.errors import DesignError
from tests.test_fit import LANDMARK_NAMES, read_csv_columns, write_c3d, write_trc
from tests.tolerances import ALGEBRA

MM = 1e-3

# ----------------------------------------------------------------------------------------------------------
# By hand


def _level_pelvis(origin_mm=(1000.0, 200.0, 900.0), width_mm=250.0, depth_mm=160.0, psis_lateral_mm=45.0):
    """A pelvis level in Vicon's axes (x forward, y left, z up), facing +x: the markers (m)."""
    o = np.array(origin_mm)
    left_asis = o + [0.0, width_mm / 2, 0.0]
    right_asis = o + [0.0, -width_mm / 2, 0.0]
    psis_mid = o + [-depth_mm, 0.0, 0.0]
    left_psis, right_psis = psis_mid + [0.0, psis_lateral_mm, 0.0], psis_mid - [0.0, psis_lateral_mm, 0.0]
    return {k: v[None, :] * MM for k, v in dict(la=left_asis, ra=right_asis, lp=left_psis, rp=right_psis).items()}


def test_harrington_by_hand_on_a_level_pelvis():
    """PW = 250 mm, PD = 160 mm: x = -0.24 * 160 - 9.9 = -48.3, y = -0.30 * 250 - 10.9 = -85.9,
    z = 0.33 * 250 + 7.3 = 89.8 mm in the pelvis frame (x anterior, y superior, z right); in Vicon's axes
    (x forward, y left, z up) the right hip is at O + (-48.3, -89.8, -85.9) mm, the left at O + (-48.3, 89.8,
    -85.9) mm."""
    m = _level_pelvis()
    centres = harrington_hip_centres(m["la"], m["ra"], 0.5 * (m["lp"] + m["rp"]))
    origin = np.array([1000.0, 200.0, 900.0])
    assert_allclose(centres.right[0], (origin + [-48.3, -89.8, -85.9]) * MM, rtol=0, atol=ALGEBRA, err_msg="right")
    assert_allclose(centres.left[0], (origin + [-48.3, 89.8, -85.9]) * MM, rtol=0, atol=ALGEBRA, err_msg="left")
    assert centres.dimensions == pytest.approx({"width": 0.25, "depth": 0.16}, abs=ALGEBRA)


def _rotation(axis, angle: float) -> np.ndarray:
    """Rodrigues' formula: the rotation by ``angle`` (rad) about ``axis``."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


ROTATIONS = [
    _rotation([0, 0, 1], 0.0),
    _rotation([0, 0, 1], math.radians(30)),  # turned (yaw)
    _rotation([0, 1, 0], math.radians(-12)),  # tilted anteriorly
    _rotation([1, 2, 3], 2.0),  # any orientation
    _rotation([-3, 1, 0.5], math.radians(170)),
]


def test_harrington_by_hand_on_turned_and_tilted_pelvises():
    """Each frame a pelvis turned by its own rotation R and moved by T: the markers are T + R p_local, with the
    pelvis frame's axes x anterior, y superior, z right written in the columns of R's argument (the local
    frame here); the hips must be T + R h_local with h_local from Harrington's formulas by hand. The PSIS are
    asymmetric (10 mm to the right), so PD is the full distance from the ASIS midpoint, sqrt(160^2 + 10^2)."""
    PW, P_x, P_z = 230.0, -160.0, 10.0  # mm
    PD = math.hypot(P_x, P_z)
    local = {
        "la": np.array([0.0, 0.0, -PW / 2]),
        "ra": np.array([0.0, 0.0, PW / 2]),
        "lp": np.array([P_x, 0.0, P_z - 40.0]),
        "rp": np.array([P_x, 0.0, P_z + 40.0]),
    }
    hip = {"L": np.array([-0.24 * PD - 9.9, -0.30 * PW - 10.9, -(0.33 * PW + 7.3)])}
    hip["R"] = hip["L"] * [1, 1, -1]
    shift = [np.array([100.0 * k, -50.0 * k, 900.0 + 3 * k]) for k in range(len(ROTATIONS))]
    poses = list(zip(ROTATIONS, shift, strict=True))
    markers = {name: np.array([(t + R @ p) * MM for R, t in poses]) for name, p in local.items()}
    centres = harrington_hip_centres(markers["la"], markers["ra"], 0.5 * (markers["lp"] + markers["rp"]))
    for side, got in (("L", centres.left), ("R", centres.right)):
        expected = np.array([(t + R @ hip[side]) * MM for R, t in poses])
        assert_allclose(got, expected, rtol=0, atol=ALGEBRA, err_msg=side)
    origin, x, y, z = pelvis_axes(markers["la"], markers["ra"], 0.5 * (markers["lp"] + markers["rp"]))
    for k, R in enumerate(ROTATIONS):
        assert_allclose(np.column_stack((x[k], y[k], z[k])), R, rtol=0, atol=ALGEBRA, err_msg=f"frame {k}")


def test_davis_by_hand():
    """Davis et al. (1991) for a 900 mm leg, PW 250 mm, 7 mm markers: C = 0.115 * 900 - 15.3 = 88.2 mm,
    d = 0.1288 * 900 - 48.56 = 67.36 mm; in the pelvis frame x = C cos 28.4 sin 18 - (d + 7) cos 18,
    y = -C cos 28.4 cos 18 - (d + 7) sin 18, z = +-(125 - C sin 28.4) (about -46.7, -96.8, +-83.0 mm)."""
    m = _level_pelvis()
    C, d, r = 88.2, 67.36, 7.0
    th, be = math.radians(28.4), math.radians(18.0)
    x = C * math.cos(th) * math.sin(be) - (d + r) * math.cos(be)
    y = -C * math.cos(th) * math.cos(be) - (d + r) * math.sin(be)
    z = 125.0 - C * math.sin(th)
    assert (round(x, 1), round(y, 1), round(z, 1)) == (-46.7, -96.8, 83.0)
    assert DAVIS_MARKER_RADIUS == r * MM
    centres = davis_hip_centres(m["la"], m["ra"], 0.5 * (m["lp"] + m["rp"]), {"L": 0.9, "R": 0.9})
    origin = np.array([1000.0, 200.0, 900.0])
    # pelvis frame (x anterior, y superior, z right) in Vicon's axes: x -> +x, y -> +z, z -> -y
    assert_allclose(centres.right[0], (origin + [x, -z, y]) * MM, rtol=0, atol=ALGEBRA, err_msg="right")
    assert_allclose(centres.left[0], (origin + [x, z, y]) * MM, rtol=0, atol=ALGEBRA, err_msg="left")


# ----------------------------------------------------------------------------------------------------------
# End to end: a pelvis-only marker set around known hip centres

HIP_SEPARATION = 0.2
"""Distance (m) between the known hip centres, kept constant so that one rigid pelvis carries them."""
PELVIS_DEPTH = 0.16


def _known_hips_and_pelvis():
    """The shipped trial in Vicon's axes (x forward, y left, z up; mm), with known hip centres (each leg's hip
    of the trial, placed laterally so that they stay HIP_SEPARATION apart) and the pelvis markers that
    Harrington's regression puts around them: (time, leg markers, hips, pelvis)."""
    time, pts = read_csv_columns()
    lateral = {"L": 0.09, "R": -0.09}
    labels = {"knee": "KNE", "ankle": "ANK", "heel": "HEE", "toe": "TOE"}
    legs = {}
    for side in "LR":
        for lm, label in labels.items():
            p = pts[f"{side}_{lm}"]
            legs[f"{side}{label}"] = np.column_stack((p[:, 0], np.full(len(p), lateral[side]), p[:, 1]))
    dx, dy = (pts["L_hip"] - pts["R_hip"]).T
    s = np.sqrt(HIP_SEPARATION**2 - dx**2 - dy**2)
    left = np.column_stack((pts["L_hip"][:, 0], s / 2, pts["L_hip"][:, 1]))
    right = np.column_stack((pts["R_hip"][:, 0], -s / 2, pts["R_hip"][:, 1]))
    # the pelvis frame: z from the left hip to the right one, x forward (perpendicular to z), y = z x x (up)
    z = (right - left) / HIP_SEPARATION
    forward = np.array([1.0, 0.0, 0.0])
    x = forward - (z @ forward)[:, None] * z
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    y = np.cross(z, x)
    # Harrington, by hand: z = 0.33 PW + 7.3 mm is half the separation
    PW = (HIP_SEPARATION / 2 / MM - 7.3) / 0.33 * MM
    hx, hy = (-0.24 * PELVIS_DEPTH / MM - 9.9) * MM, (-0.30 * PW / MM - 10.9) * MM
    origin = 0.5 * (left + right) - hx * x - hy * y
    psis = origin - PELVIS_DEPTH * x
    pelvis = {
        "LASI": origin - PW / 2 * z,
        "RASI": origin + PW / 2 * z,
        "LPSI": psis - 0.045 * z,
        "RPSI": psis + 0.045 * z,
    }
    hips = {"LHJC": left, "RHJC": right}
    return time, *({k: v / MM for k, v in group.items()} for group in (legs, hips, pelvis))


@pytest.fixture(scope="module")
def pelvis_trial():
    return _known_hips_and_pelvis()


def _write(fmt: str, path, time, points):
    if fmt == "c3d":
        return write_c3d(path.with_suffix(".c3d"), 150.0, points)
    return write_trc(path.with_suffix(".trc"), time, points)


POSITION = 2e-6
"""Predicted hip positions (m) against the known ones: the files store mm as float32 (C3D, ~1e-4 mm at 2 m) or
with 4 decimals (TRC)."""
CURVES = 2e-5
"""Fitted curves (rad, m) of the pelvis-only file against the file with the known hips: the hips differ by
POSITION, and the fit's least squares move the coefficients a little more than the data."""


@pytest.mark.parametrize("fmt", ["c3d", "trc"])
def test_a_pelvis_only_file_gets_the_known_hips_and_fits_as_the_file_with_them(tmp_path, pelvis_trial, fmt):
    time, legs, hips, pelvis = pelvis_trial
    with_hips = _write(fmt, tmp_path / "hips", time, {**legs, **hips})
    pelvis_only = _write(fmt, tmp_path / "pelvis", time, {**legs, **pelvis})
    trial = sagittal_trial(read_recording(pelvis_only))
    known = sagittal_trial(read_recording(with_hips))
    assert trial.labels[("L", "hip")] == "LHJC (Harrington 2007)", trial.labels
    note = next(n for n in trial.notes if n.startswith("hip joint centres"))
    assert "LASI, RASI, LPSI, RPSI" in note and "Harrington et al. (2007), J Biomech 40:595-602" in note, note
    for side in "LR":
        assert_allclose(trial.point(side, "hip"), known.point(side, "hip"), rtol=0, atol=POSITION, err_msg=side)
    result = fit_data(pelvis_only, FitOptions(mass=70.0))
    reference = fit_data(with_hips, FitOptions(mass=70.0))
    tau = np.linspace(0.0, reference.averaged.duration, 101)
    for name, fit in reference.fits.items():
        assert result.fits[name].best.form == fit.best.form, name
        assert_allclose(result.fits[name].best.values(tau), fit.best.values(tau), rtol=0, atol=CURVES, err_msg=name)


def test_the_sacrum_stands_in_for_the_psis_and_undeclared_units_are_found(tmp_path, pelvis_trial):
    time, legs, hips, pelvis = pelvis_trial
    sacrum = {"LASI": pelvis["LASI"], "RASI": pelvis["RASI"], "SACR": 0.5 * (pelvis["LPSI"] + pelvis["RPSI"])}
    path = write_trc(tmp_path / "sacr.trc", time, {**legs, **sacrum}, units="")
    recording = read_recording(path)
    assert recording.units is None
    trial = sagittal_trial(recording)
    known = sagittal_trial(read_recording(write_trc(tmp_path / "hips.trc", time, {**legs, **hips})))
    assert trial.units == "mm" and any("LASI, RASI, SACR" in n for n in trial.notes), trial.notes
    for side in "LR":
        assert_allclose(trial.point(side, "hip"), known.point(side, "hip"), rtol=0, atol=POSITION, err_msg=side)


def test_davis_is_the_option_and_puts_the_hips_elsewhere(tmp_path, pelvis_trial):
    time, legs, hips, pelvis = pelvis_trial
    path = write_trc(tmp_path / "pelvis.trc", time, {**legs, **pelvis})
    davis = sagittal_trial(read_recording(path), hip_centre="davis")
    harrington = sagittal_trial(read_recording(path))
    assert davis.labels[("R", "hip")] == "RHJC (Davis 1991)"
    assert any("Davis et al. (1991), Hum Mov Sci 10:575-587" in n and "leg length" in n for n in davis.notes)
    offset = np.linalg.norm(davis.point("L", "hip") - harrington.point("L", "hip"), axis=1)
    assert 0.002 < np.median(offset) < 0.05, np.median(offset)  # centimetres apart, as the literature says
    result = fit_data(path, FitOptions(mass=70.0, hip_centre="davis"))
    assert result.options.hip_centre == "davis" and result.fits["hip_position"].best.coefficients["c1"] > 0


def test_a_hip_or_trochanter_landmark_is_used_rather_than_the_pelvis(tmp_path, pelvis_trial):
    time, legs, hips, pelvis = pelvis_trial
    gtr = {"LGTR": hips["LHJC"] + [0.0, 0.0, 20.0], "RGTR": hips["RHJC"] + [0.0, 0.0, 20.0]}
    trial = sagittal_trial(read_recording(write_trc(tmp_path / "t.trc", time, {**legs, **pelvis, **gtr})))
    assert trial.labels[("L", "hip")] == "LGTR" and not any("hip joint centres" in n for n in trial.notes)


def test_no_hip_and_an_incomplete_pelvis_is_an_error_naming_the_pelvis_markers(tmp_path, pelvis_trial):
    time, legs, hips, pelvis = pelvis_trial
    partial = {k: v for k, v in pelvis.items() if k != "RPSI"}
    with pytest.raises(DesignError, match=r"missing landmark\(s\): left hip .*both ASIS and both PSIS .*\{side\}ASI"):
        sagittal_trial(read_recording(write_trc(tmp_path / "t.trc", time, {**legs, **partial})))


def test_swapped_pelvis_sides_are_an_error_not_hips_above_the_pelvis(tmp_path, pelvis_trial):
    time, legs, hips, pelvis = pelvis_trial
    swapped = {"LASI": pelvis["RASI"], "RASI": pelvis["LASI"], "LPSI": pelvis["RPSI"], "RPSI": pelvis["LPSI"]}
    with pytest.raises(DesignError, match="upside down.*swapped"):
        sagittal_trial(read_recording(write_trc(tmp_path / "t.trc", time, {**legs, **swapped})))


def test_the_leg_markers_of_the_fixture_are_the_trials(pelvis_trial):
    """The fixture keeps the trial's legs: every leg landmark but the hip, for both sides."""
    time, legs, hips, pelvis = pelvis_trial
    assert len(legs) == 2 * (len(LANDMARK_NAMES) - 1) and time.size == legs["LKNE"].shape[0]
