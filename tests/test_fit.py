"""prosim fit: readers, events, kinematics, the fit and its files (the issue's checks).

- Synthetic recovery: markers generated from Table I's functions (S1, S3; docs/model.md section 7) through the
  model's own chain (section 3), with a heel and a toe on a rigid foot and 0.5 mm of noise, written as a C3D file
  with its events, are fitted back to the same functions: rms difference of the curves < 1e-3 (rad or m),
  COR > 0.99.
- The shipped real trial (Fukuchi et al. 2018): COR >= 0.95 for every function, the fitted subject validates,
  and the shipped subjects/fukuchi2018 is what a fresh fit gives.
- Bad data: no steps, a missing marker, a long NaN gap, a wrong unit -> DesignError naming the problem.
"""

from __future__ import annotations

import json
import math
import struct
import warnings
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydantic import ValidationError
from scipy.optimize import brentq

from prosim.analysis.fit import (
    FitOptions,
    fit_data,
    fit_document,
    parse_forms,
    parse_marker_map,
    subject_document,
    write_fit,
)
from prosim.analysis.fit.events import check_heel_strikes, gait_events, heel_height_events
from prosim.analysis.fit.fitting import fit_form, form_values
from prosim.analysis.fit.kinematics import BEHAVIOURS, lowpass
from prosim.analysis.fit.readers import read_recording
from prosim.analysis.fit.trial import sagittal_trial
from prosim.config import load_subject, parse_subject
from prosim.control import forms
from prosim.errors import DesignError

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "fit"
FUKUCHI = ROOT / "subjects" / "fukuchi2018"
CSV = FUKUCHI / "sagittal.csv"

RECOVERY_RMS = 1e-3
"""The issue's bound on the rms difference between fitted and true curves (rad, m or dimensionless)."""
RECOVERY_COR = 0.99
REAL_COR = 0.95
"""The issue's bound on each function's COR on the real trial."""
SHIPPED = 1e-6
"""Coefficients of the shipped subject against a fresh fit (the file rounds them to 6 decimals)."""
DERIVATIVE = 1e-6
"""Analytic derivatives of the new forms against central differences (step 1e-5)."""

LANDMARK_NAMES = ("hip", "knee", "ankle", "heel", "toe")


# ----------------------------------------------------------------------------------------------------------
# Writing trials in the three formats


def read_csv_columns(path: Path = CSV) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(time, {"L_hip": (n, 2), ...}) of a sagittal CSV, for building test files from the real trial."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    points = {}
    for side in "LR":
        for lm in LANDMARK_NAMES:
            points[f"{side}_{lm}"] = np.column_stack((data[f"{side}_{lm}_x"], data[f"{side}_{lm}_y"]))
    return data["time_s"], points


def write_csv(path: Path, time: np.ndarray, points: dict[str, np.ndarray], scale: float = 1.0) -> Path:
    header = ["time_s"] + [f"{label}_{axis}" for label in points for axis in "xy"]
    rows = np.column_stack([time] + [points[label][:, k] * scale for label in points for k in range(2)])
    np.savetxt(path, rows, delimiter=",", header=",".join(header), comments="", fmt="%.6f")
    return path


def to_lab(p: np.ndarray, lateral: float, frame: str) -> np.ndarray:
    """A sagittal (n, 2) trajectory in metres as lab (n, 3) mm: ``xyz`` = X forward, Y lateral, Z up (Vicon);
    ``opensim`` = X forward, Y up, Z lateral; ``minus_x`` = walking along -X, Z up."""
    x, y, z = 1000 * p[:, 0], np.full(p.shape[0], 1000 * lateral), 1000 * p[:, 1]
    return {
        "xyz": np.column_stack((x, y, z)),
        "opensim": np.column_stack((x, z, y)),
        "minus_x": np.column_stack((-x, -y, z)),
    }[frame]


def write_c3d(
    path: Path,
    rate: float,
    points: dict[str, np.ndarray],
    events=(),
    mass: float | None = None,
    units: str = "mm",
    first_frame: int = 1,
    contexts: bool = True,
) -> Path:
    """A C3D file with the ``c3d`` library's own writer: points (n, 3) in ``units``, NaN as gaps (residual -1),
    events ``(label, context, time)`` in the EVENT group (``contexts=False``: no EVENT:CONTEXTS, as Qualisys
    writes), the body mass in PROCESSING:BODYMASS."""
    import c3d

    labels = list(points)
    n = next(iter(points.values())).shape[0]
    writer = c3d.Writer(point_rate=rate, point_units=units.ljust(4))
    writer.set_point_labels(labels)
    writer.set_start_frame(first_frame)
    frames = []
    for i in range(n):
        pts = np.zeros((len(labels), 5), dtype=np.float32)
        for j, label in enumerate(labels):
            p = points[label][i]
            if np.all(np.isfinite(p)):
                pts[j, :3] = p
            else:
                pts[j, 3] = -1.0
        frames.append((pts, np.zeros((0, 0), dtype=np.float32)))
    writer.add_frames(frames)
    if events:
        group = writer.get_create("EVENT")
        columns = {"LABELS": [e[0] for e in events]}
        if contexts:
            columns["CONTEXTS"] = [e[1] for e in events]
        for key, values in columns.items():
            width = max(len(v) for v in values)
            group.add_str(key, "", "".join(v.ljust(width) for v in values), width, len(values))
        times = np.array([[0.0, e[2]] for e in events], dtype=np.float32)  # (minutes, seconds) per event
        group.add_param("TIMES", desc="", bytes_per_element=4, bytes=times.tobytes(), dimensions=[2, len(events)])
        group.add_param("USED", desc="", bytes_per_element=2, bytes=struct.pack("<h", len(events)), dimensions=[])
    if mass is not None:
        group = writer.get_create("PROCESSING")
        group.add_param("BODYMASS", desc="", bytes_per_element=4, bytes=struct.pack("<f", mass), dimensions=[])
    with path.open("wb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the c3d library warns that the file has no analog data
        writer.write(handle)
    return path


def write_trc(path: Path, time: np.ndarray, points: dict[str, np.ndarray], units: str = "mm") -> Path:
    """An OpenSim TRC file by hand (tab-separated; NaN written as blank cells)."""
    labels = list(points)
    rate = (time.size - 1) / (time[-1] - time[0])
    lines = [
        f"PathFileType\t4\t(X/Y/Z)\t{path.name}",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames",
        f"{rate:.2f}\t{rate:.2f}\t{time.size}\t{len(labels)}\t{units}\t{rate:.2f}\t1\t{time.size}",
        "Frame#\tTime\t" + "\t\t\t".join(labels) + "\t\t",
        "\t\t" + "\t".join(f"X{i + 1}\tY{i + 1}\tZ{i + 1}" for i in range(len(labels))),
        "",
    ]
    for i, t in enumerate(time):
        cells = [str(i + 1), f"{t:.5f}"]
        for label in labels:
            cells += ["" if not np.isfinite(v) else f"{v:.4f}" for v in points[label][i]]
        lines.append("\t".join(cells))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def real_trial_in_lab(frame: str, labels: dict[str, str]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The real trial as lab 3-D markers (mm) with the given labels (``{side}`` templates per landmark)."""
    time, pts = read_csv_columns()
    out = {}
    for side, lateral in (("L", -0.09), ("R", 0.09)):
        for lm in LANDMARK_NAMES:
            out[labels[lm].replace("{side}", side)] = to_lab(pts[f"{side}_{lm}"], lateral, frame)
    return time, out


# ----------------------------------------------------------------------------------------------------------
# Synthetic walking from Table I's functions (docs/model.md section 7)


def _chain(q0: float, q1: float, q2: float, q3: float, Lt: float, Lc: float) -> dict[str, np.ndarray]:
    """Joint positions of docs/model.md section 3's chain, the stance ankle at the origin."""

    def u(a):
        return np.array([math.sin(a), math.cos(a)])

    knee = Lc * u(q0)
    hip = knee + Lt * u(q0 + q1)
    phi = q0 + q1 + q2
    nknee = hip + Lt * u(phi)
    return {
        "knee": knee,
        "hip": hip,
        "nknee": nknee,
        "nfoot": nknee + Lc * u(phi - q3),
        "calf_s": q0,
        "calf_w": phi + math.pi - q3,
    }


def _pose(sid_functions, tau: float, Lt: float, Lc: float) -> dict[str, np.ndarray]:
    """The configuration whose outputs equal the human functions at ``tau`` (hip position, knees, slope)."""
    value = {
        name: form_values(fn.form, list(fn.coefficients.values()), np.array([tau]))[0]
        for name, fn in sid_functions.items()
    }
    q1, q3 = value["stance_knee"], value["swing_knee"]
    q0 = brentq(lambda a: Lc * math.sin(a) + Lt * math.sin(a + q1) - value["hip_position"], -1.2, 1.2)

    def slope(q2):
        c = _chain(q0, q1, q2, q3, Lt, Lc)
        return (c["hip"][0] - c["nfoot"][0]) / (c["hip"][1] - c["nfoot"][1]) - value["swing_slope"]

    # the hip-to-foot line turns monotonically with the swing thigh while the foot is below the hip
    grid = -math.pi - q0 - q1 + np.linspace(-1.0, 1.0, 41)
    values = [slope(q2) for q2 in grid]
    i = next(i for i in range(40) if values[i] * values[i + 1] <= 0)
    return _chain(q0, q1, brentq(slope, grid[i], grid[i + 1], xtol=1e-14), q3, Lt, Lc)


def _foot(ankle: np.ndarray, calf: float) -> tuple[np.ndarray, np.ndarray]:
    """Heel and toe of a rigid foot at right angles to the calf (angle from the vertical, upper end forward)."""
    c, s = math.cos(calf), math.sin(calf)

    def rot(v):
        return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1]])

    return ankle + rot(np.array([-0.06, -0.06])), ankle + rot(np.array([0.16, -0.07]))


def synthetic_trial(
    subject_id: str, hip_offset: float = -0.3, steps: int = 4, rate: float = 200.0, noise: float = 0.5e-3, seed: int = 1
):
    """Markers (mm, Vicon lab frame) and heel-strike events of a walker whose four behaviours are exactly the
    Table I functions of ``subject_id`` (hip offset in section 3's frame), plus Gaussian noise (m).

    Each step lasts the time at which the swing-slope function is most forward; events fall half a sample
    after a sample, so that every sample belongs to one step (the functions do not join continuously from one
    step to the next, so the markers jump at heel strikes, which no real marker does).
    """
    subject = load_subject(ROOT / "subjects" / subject_id / "subject.yaml")
    fns = {name: getattr(subject.human_functions, name) for name in BEHAVIOURS}
    hip = fns["hip_position"]
    fns["hip_position"] = hip.model_copy(update={"coefficients": {"c0": hip_offset, "c1": hip.coefficients["c1"]}})
    slope = fns["swing_slope"]
    ts = np.linspace(0.2, 1.0, 8001)
    duration = float(ts[np.argmin(form_values(slope.form, list(slope.coefficients.values()), ts))])
    duration = round(duration * rate) / rate
    Lt, Lc = subject.segments.thigh.length, subject.segments.shank.length
    t0 = 0.1 + 0.5 / rate
    time = np.arange(int((t0 + steps * duration + 0.08) * rate)) / rate
    sides = ["R" if k % 2 == 0 else "L" for k in range(steps + 2)]
    step_length = _pose(fns, duration, Lt, Lc)["nfoot"][0]
    rng = np.random.default_rng(seed)
    labels = ("GTR", "KNE", "ANK", "HEE", "TOE")
    points = {f"{side}{label}": np.zeros((time.size, 3)) for side in "LR" for label in labels}
    for i, t in enumerate(time):
        k = int(np.clip(np.floor((t - t0) / duration), -1, steps))
        tau = t - (t0 + k * duration)
        stance = sides[k] if k >= 0 else "L"
        swing = "L" if stance == "R" else "R"
        c = _pose(fns, tau, Lt, Lc)
        base = np.array([k * step_length, 0.08])  # the stance ankle, 8 cm above the ground
        heel_s, toe_s = _foot(base, 0.0)  # the stance foot flat on the ground
        heel_w, toe_w = _foot(base + c["nfoot"], c["calf_w"])
        marks = {
            (stance, "GTR"): base + c["hip"],
            (stance, "KNE"): base + c["knee"],
            (stance, "ANK"): base,
            (stance, "HEE"): heel_s,
            (stance, "TOE"): toe_s,
            (swing, "GTR"): base + c["hip"],
            (swing, "KNE"): base + c["nknee"],
            (swing, "ANK"): base + c["nfoot"],
            (swing, "HEE"): heel_w,
            (swing, "TOE"): toe_w,
        }
        for (side, label), p in marks.items():
            p = p + rng.normal(0.0, noise, 2)
            points[f"{side}{label}"][i] = [1000 * p[0], 90.0 if side == "R" else -90.0, 1000 * p[1]]
    events = [("Foot Strike", "Right" if sides[k] == "R" else "Left", t0 + k * duration) for k in range(steps + 1)]
    return time, points, events, fns, duration


# ----------------------------------------------------------------------------------------------------------
# The forms added for the fit


NEW_FORMS = {
    "cwf": {"A": 0.45, "B": -0.14, "w": 10.4, "z": -0.66, "c": -0.62},
    "fourier2": {"a0": -0.1, "a1": 0.09, "b1": -0.17, "a2": 0.03, "b2": -0.1, "w": 7.1},
    "fourier3": {"a0": -0.18, "a1": 0.05, "b1": -0.08, "a2": 0.09, "b2": -0.01, "a3": 0.03, "b3": -0.002, "w": 8.4},
}


@pytest.mark.parametrize("form", list(NEW_FORMS))
@pytest.mark.parametrize("t", [-0.1, 0.0, 0.17, 0.55, 0.9])
def test_new_forms_derivatives_match_finite_differences(form, t):
    code, c = forms.pack(form, NEW_FORMS[form])
    h = 1e-5
    y, d1, d2 = forms.evaluate(code, c, t)
    yp, d1p, _ = forms.evaluate(code, c, t + h)
    ym, d1m, _ = forms.evaluate(code, c, t - h)
    assert_allclose(d1, (yp - ym) / (2 * h), rtol=DERIVATIVE, atol=DERIVATIVE, err_msg=f"{form} y'")
    assert_allclose(d2, (d1p - d1m) / (2 * h), rtol=DERIVATIVE, atol=DERIVATIVE * 100, err_msg=f"{form} y''")


def test_existing_form_codes_are_unchanged_and_every_form_fits_the_packed_slots():
    assert {n: f.code for n, f in forms.FORMS.items() if f.code < 3} == {"linear": 0, "sinusoid": 1, "gaussian": 2}
    assert max(len(f.coefficients) for f in forms.FORMS.values()) <= forms.N_COEFFS
    assert len({f.code for f in forms.FORMS.values()}) == len(forms.FORMS)


def test_the_fitter_evaluates_every_form_as_the_engine_does():
    """The fitter's vectorised forms are the engine's scalar ``evaluate``, to the bit (one definition)."""
    t = np.linspace(-0.2, 1.2, 57)
    coefficients = {
        "linear": {"c0": -0.3, "c1": 1.1},
        "sinusoid": {"A": 0.4, "w": 7.0, "phi": 0.6, "c": 0.05},
        "gaussian": {"A": -1.0, "mu": 0.24, "sigma": 0.12, "c": -0.15},
        **NEW_FORMS,
    }
    assert set(coefficients) == set(forms.FORMS)
    for name, coeffs in coefficients.items():
        code, c = forms.pack(name, coeffs)
        engine = np.array([forms.evaluate(code, c, ti)[0] for ti in t])
        assert np.array_equal(form_values(name, list(coeffs.values()), t), engine), name
        assert np.array_equal(form_values(name, list(coeffs.values()), t.reshape(3, 19)), engine.reshape(3, 19))


@pytest.mark.parametrize("form", ["sinusoid", "gaussian", "cwf", "fourier2", "fourier3"])
def test_fit_form_recovers_a_noise_free_curve_of_its_own_form(form):
    truth = {
        "sinusoid": {"A": 0.405, "w": 7.461, "phi": 0.689, "c": -0.119},
        "gaussian": {"A": -1.015, "mu": 0.243, "sigma": 0.119, "c": -0.149},
        **NEW_FORMS,
    }[form]
    tau = np.linspace(0.0, 0.54, 82)
    y = form_values(form, list(truth.values()), tau)
    fit = fit_form(form, tau, y)
    assert fit.rms < 1e-6 and fit.cor > 1 - 1e-9, (form, fit)


# ----------------------------------------------------------------------------------------------------------
# Synthetic recovery


@pytest.mark.slow
@pytest.mark.parametrize("sid", ["S1", "S2", "S3", "S4"])
def test_synthetic_markers_from_table_i_are_fitted_back_to_table_i(sid, tmp_path):
    time, points, events, truth, duration = synthetic_trial(sid)
    path = write_c3d(tmp_path / f"{sid}.c3d", 200.0, points, events)
    # Unfiltered: the synthetic markers jump at each heel strike (module docstring), a filter would smear that.
    result = fit_data(path, FitOptions(mass=70.0, cutoff_hz=0.0))
    assert result.events.method == "file" and len(result.averaged.steps) == 4
    tau = np.linspace(0.0, duration, 301)
    for name in BEHAVIOURS:
        best, fn = result.fits[name].best, truth[name]
        assert best.form == fn.form, f"{sid} {name}: chose {best.form}, the truth is {fn.form}"
        rms = float(
            np.sqrt(np.mean((best.values(tau) - form_values(fn.form, list(fn.coefficients.values()), tau)) ** 2))
        )
        assert rms < RECOVERY_RMS, f"{sid} {name}: rms {rms:.2e}"
        assert best.cor > RECOVERY_COR, f"{sid} {name}: COR {best.cor}"
    subject = load_subject(ROOT / "subjects" / sid / "subject.yaml")
    assert_allclose(result.lengths["thigh"]["mean"], subject.segments.thigh.length, rtol=0, atol=2e-3)
    assert_allclose(result.lengths["shank"]["mean"], subject.segments.shank.length, rtol=0, atol=2e-3)


def test_zeni_events_on_synthetic_markers_fall_within_two_samples_of_the_truth(tmp_path):
    time, points, events, _, _ = synthetic_trial("S1")
    trial = sagittal_trial(read_recording(write_c3d(tmp_path / "s.c3d", 200.0, points, events)))
    found = gait_events(trial, "zeni").heel_strikes
    assert len(found) >= 3
    truth = [(e[2], e[1][0]) for e in events]
    for event in found:
        nearest = min(truth, key=lambda x: abs(x[0] - event.time))
        assert abs(nearest[0] - event.time) <= 2 / 200.0 and nearest[1] == event.side, event


# ----------------------------------------------------------------------------------------------------------
# The real trial


@pytest.fixture(scope="module")
def real():
    return fit_data(CSV, FitOptions(mass=70.0), FUKUCHI)


def test_real_trial_every_function_has_cor_at_least_095(real):
    chosen = {name: (fit.best.form, round(fit.best.cor, 4)) for name, fit in real.fits.items()}
    for fit in real.fits.values():
        assert fit.best.cor >= REAL_COR, chosen
    # What fits best (the report's table): a linear hip, a sinusoidal slope; the knees need more than the
    # paper's sinusoid and Gaussian (docs/model.md section 7.2), whose COR on the stance knee is below 0.9.
    assert chosen["hip_position"][0] == "linear" and chosen["swing_slope"][0] == "sinusoid", chosen
    spec_forms = {f.form: f.cor for f in real.fits["stance_knee"].tried}
    assert spec_forms["sinusoid"] < REAL_COR and spec_forms["gaussian"] < REAL_COR
    assert chosen["stance_knee"][0] not in ("sinusoid", "gaussian")


def test_real_trial_three_steps_and_the_output_says_so(real):
    assert len(real.averaged.steps) == 3
    assert [s.stance for s in real.averaged.steps] == ["R", "L", "R"]
    assert "3 steps averaged" in real.step_summary and "1 full stride of the left leg" in real.step_summary


def test_real_trial_hip_function_is_in_section_3_frame(real):
    c = real.fits["hip_position"].best.coefficients
    assert -0.4 < c["c0"] < -0.2, "section 3's frame: the hip starts behind the stance ankle (docs/model.md 7.2)"
    assert 0.9 < c["c1"] < 1.3, "v_hip of a person walking at about 1.26 m/s"


def test_real_trial_marker_events_agree_with_the_data_folder(real):
    meta = json.loads((FUKUCHI / "meta.json").read_text())["events_marker_based_zeni"]
    assert real.events.method == "zeni"
    frame = 1.0 / meta_rate()
    for event in real.events.heel_strikes:
        nearest = min(meta[event.side]["heel_strike_s"], key=lambda t: abs(t - event.time))
        assert abs(nearest - event.time) <= frame + 1e-4, event  # one frame; the files round times to 1e-4 s
    other = heel_height_events(real.trial).heel_strikes
    assert not check_heel_strikes(other), other
    for event in other:
        same_side = [e for e in real.events.heel_strikes if e.side == event.side]
        nearest = min(same_side, key=lambda e: abs(e.time - event.time))
        assert abs(nearest.time - event.time) < 0.04, (event, nearest)


def meta_rate() -> float:
    return float(json.loads((FUKUCHI / "meta.json").read_text())["sampling_rate_hz"])


def test_real_trial_anthropometrics(real):
    assert_allclose(real.lengths["thigh"]["mean"], 0.39, rtol=0, atol=0.01, err_msg="data README: thigh ~0.39 m")
    assert_allclose(real.lengths["shank"]["mean"], 0.42, rtol=0, atol=0.01, err_msg="data README: shank ~0.42 m")
    m = real.masses
    assert_allclose([m["thigh"], m["shank"], m["hip"]], [7.0, 4.27, 47.46], rtol=0, atol=1e-9, err_msg="Winter")
    assert_allclose(m["hip"] + 2 * (m["thigh"] + m["shank"]), 70.0, rtol=0, atol=1e-9)


def test_the_shipped_subject_is_what_a_fresh_fit_gives(real):
    shipped = load_subject(FUKUCHI / "subject.yaml")
    fresh = parse_subject(subject_document(real))
    assert shipped.id == "fukuchi2018"
    for name in BEHAVIOURS:
        a, b = getattr(shipped.human_functions, name), getattr(fresh.human_functions, name)
        assert a.form == b.form, name
        assert a.coefficients.keys() == b.coefficients.keys(), name
        assert_allclose(
            [a.coefficients[k] for k in a.coefficients],
            [b.coefficients[k] for k in a.coefficients],
            rtol=0,
            atol=SHIPPED,
            err_msg=f"subjects/fukuchi2018 is stale: rerun the command in its README ({name})",
        )
    assert shipped.segments == fresh.segments
    fit = json.loads((FUKUCHI / "fit.json").read_text())
    assert fit["source"]["sha256"] == real.source.sha256
    assert fit["steps"]["count"] == 3 and set(fit["functions"]) == set(BEHAVIOURS)


def test_write_fit_writes_a_valid_subject_and_fit_json(real, tmp_path):
    paths = write_fit(real, tmp_path / "out")
    subject = load_subject(paths["subject"])
    assert subject.id == "fukuchi2018" and subject.human_functions.hip_position.form == "linear"
    assert subject.total_mass == pytest.approx(70.0, abs=1e-3)
    assert any(real.source.sha256 in note for note in subject.notes), "provenance: the source's hash"
    doc = json.loads(paths["fit"].read_text())
    assert doc == json.loads(json.dumps(fit_document(real)))
    for name, fn in doc["functions"].items():
        assert len(fn["coefficients"]) == len(forms.FORMS[fn["form"]].coefficients) == len(fn["coefficient_names"])
        assert 0.95 <= fn["cor"] <= 1.0, name
        assert fn["form"] == getattr(subject.human_functions, name).form
    assert doc["source"]["name"] == CSV.name and doc["steps"]["count"] == 3


# ----------------------------------------------------------------------------------------------------------
# Readers: C3D, TRC, the CSV; axes, units, labels, treadmill


def test_c3d_fixture_points_gaps_events_and_mass():
    rec = read_recording(DATA / "tiny.c3d")
    assert rec.format == "c3d" and rec.units == "mm" and rec.mass == pytest.approx(71.5)
    assert list(rec.points) == ["Subject:LTOE", "LFEP"]
    assert_allclose(rec.time, (10 + np.arange(12)) / 100.0, rtol=0, atol=1e-12, err_msg="first frame 11")
    assert np.isnan(rec.points["Subject:LTOE"][4:6]).all() and np.isfinite(rec.points["LFEP"]).all()
    assert [(round(e.time, 6), e.side, e.kind) for e in rec.events] == [
        (0.13, "L", "heel_strike"),
        (0.15, "R", "toe_off"),
    ]


def test_trc_fixture_points_and_gaps():
    rec = read_recording(DATA / "tiny.trc")
    assert rec.format == "trc" and rec.units == "mm" and rec.axes == ("x", "y", "z")
    assert list(rec.points) == ["RHEE", "R.Knee.Lat"]
    assert_allclose(rec.points["RHEE"][:, 0], 10.0 * np.arange(12), rtol=0, atol=1e-12)
    assert np.isnan(rec.points["R.Knee.Lat"][3, 2]) and np.isfinite(rec.points["R.Knee.Lat"][4]).all()


@pytest.fixture(scope="module")
def coefficients_of_the_csv(real):
    return {name: (fit.best.form, list(fit.best.coefficients.values())) for name, fit in real.fits.items()}


PIG_JOINT_CENTRES = {
    "hip": "{side}FEP",
    "knee": "{side}FEO",
    "ankle": "{side}TIO",
    "heel": "{side}HEE",
    "toe": "{side}TOE",
}
MARKERS = {"hip": "{side}GTR", "knee": "{side}KNE", "ankle": "{side}ANK", "heel": "{side}HEE", "toe": "{side}TOE"}


CROSS_FORMAT = 5e-4
"""Fitted curves of the same trial read from different formats (rad, m): the CSV rounds its times to 0.1 ms,
the C3D and TRC files here have exact time bases, which moves the curves by about 1.5e-4."""


def _same_fit(result, expected, atol=CROSS_FORMAT):
    """The same forms as the CSV's fit and curves within ``atol`` over the step (coefficients such as a
    frequency move more than the curves do)."""
    tau = np.linspace(0.0, result.averaged.duration, 101)
    for name, fit in result.fits.items():
        form, coefficients = expected[name]
        assert fit.best.form == form, name
        assert_allclose(fit.best.values(tau), form_values(form, coefficients, tau), rtol=0, atol=atol, err_msg=name)


def test_c3d_vicon_axes_markers_mm_events_and_mass_give_the_csv_fit(tmp_path, coefficients_of_the_csv):
    time, points = real_trial_in_lab("xyz", MARKERS)
    events = [
        ("Foot Strike", "Right", 0.54),
        ("Foot Strike", "Left", 1.0733),
        ("Foot Strike", "Right", 1.6133),
        ("Foot Strike", "Left", 2.1667),
        ("Foot Off", "Left", 0.6867),
    ]
    path = write_c3d(tmp_path / "trial.c3d", 150.0, points, events, mass=70.0)
    result = fit_data(path, FitOptions())
    assert result.trial.axes == ("+x", "+z") and result.events.method == "file"
    assert result.masses["thigh"] == pytest.approx(7.0)
    _same_fit(result, coefficients_of_the_csv)


def test_c3d_with_implausible_file_events_falls_back_to_the_markers(tmp_path, coefficients_of_the_csv):
    """gaitkit's annotated left heel strikes 163 and 177 are near-duplicates (the data README)."""
    time, points = real_trial_in_lab("minus_x", MARKERS)
    frames = {"Left": [13, 163, 177, 340], "Right": [83, 246]}
    events = [("Foot Strike", side, f / 150.0) for side, fs in frames.items() for f in fs]
    path = write_c3d(tmp_path / "trial.c3d", 150.0, points, events, mass=70.0)
    result = fit_data(path, FitOptions())
    assert result.events.method == "zeni" and result.trial.axes == ("-x", "+z"), "walking along -x detected"
    assert any("were not used" in note and "in a row" in note for note in result.notes), result.notes
    _same_fit(result, coefficients_of_the_csv)
    with pytest.raises(DesignError, match="events are implausible"):
        fit_data(path, FitOptions(events="file"))


def test_trc_opensim_axes_and_plug_in_gait_joint_centres_give_the_csv_fit(tmp_path, coefficients_of_the_csv):
    time, points = real_trial_in_lab("opensim", PIG_JOINT_CENTRES)
    result = fit_data(write_trc(tmp_path / "trial.trc", time, points), FitOptions(mass=70.0))
    assert result.trial.axes == ("+x", "+y") and result.trial.labels[("L", "hip")] == "LFEP"
    _same_fit(result, coefficients_of_the_csv)


def test_unknown_labels_need_markers_and_then_work(tmp_path, coefficients_of_the_csv):
    odd = {
        "hip": "hipjc_{side}x",
        "knee": "kneejc_{side}x",
        "ankle": "anklejc_{side}x",
        "heel": "heel_{side}x",
        "toe": "toe_{side}x",
    }
    time, points = real_trial_in_lab("opensim", odd)
    path = write_trc(tmp_path / "odd.trc", time, points)
    with pytest.raises(DesignError, match=r"missing landmark\(s\): left hip .*--markers"):
        fit_data(path, FitOptions(mass=70.0))
    mapping = parse_marker_map(",".join(f"{k}={v}" for k, v in odd.items()))
    _same_fit(fit_data(path, FitOptions(mass=70.0, markers=mapping)), coefficients_of_the_csv)


def test_treadmill_speed_adds_the_belt(tmp_path, coefficients_of_the_csv):
    time, pts = read_csv_columns()
    belt = 1.258
    on_belt = {k: p - np.column_stack((belt * (time - time[0]), np.zeros_like(time))) for k, p in pts.items()}
    path = write_csv(tmp_path / "treadmill.csv", time, on_belt)
    with pytest.raises(DesignError, match="--treadmill-speed"):
        fit_data(path, FitOptions(mass=70.0))
    result = fit_data(path, FitOptions(mass=70.0, treadmill_speed=belt))
    assert any("treadmill" in note for note in result.notes)
    _same_fit(result, coefficients_of_the_csv, atol=1e-3)


# ----------------------------------------------------------------------------------------------------------
# Bad data: each a DesignError naming the problem (the CLI's exit 2 is tested in test_fit_cli.py)


def test_a_trial_with_no_step_is_an_error(tmp_path):
    time, pts = read_csv_columns()
    keep = time < 0.8
    path = write_csv(tmp_path / "short.csv", time[keep], {k: p[keep] for k, p in pts.items()})
    with pytest.raises(DesignError, match="no steps: a step runs from one leg's heel strike to the other's"):
        fit_data(path, FitOptions(mass=70.0))


def test_a_missing_marker_is_an_error_naming_it(tmp_path):
    time, pts = read_csv_columns()
    del pts["L_knee"]
    with pytest.raises(DesignError, match=r"missing landmark\(s\): left knee"):
        fit_data(write_csv(tmp_path / "no_knee.csv", time, pts), FitOptions(mass=70.0))


def test_a_long_nan_gap_is_an_error_naming_the_marker_and_a_short_one_is_filled(tmp_path, coefficients_of_the_csv):
    time, pts = read_csv_columns()
    long_gap = {k: p.copy() for k, p in pts.items()}
    long_gap["L_knee"][150:180] = np.nan  # 0.2 s
    with pytest.raises(DesignError, match=r"NaN gap.* L_knee 1\.000-1\.193 s \(30 frames, 0\.200 s\).*--max-gap"):
        fit_data(write_csv(tmp_path / "long.csv", time, long_gap), FitOptions(mass=70.0))
    short_gap = {k: p.copy() for k, p in pts.items()}
    short_gap["L_knee"][150:157] = np.nan  # 0.047 s
    result = fit_data(write_csv(tmp_path / "short.csv", time, short_gap), FitOptions(mass=70.0))
    assert any("gaps filled" in n and "L_knee 1.000-1.040 s (7 frames" in n for n in result.notes), result.notes
    _same_fit(result, coefficients_of_the_csv, atol=2e-2)


def test_a_wrong_unit_is_an_error_that_says_which(tmp_path, coefficients_of_the_csv):
    time, pts = read_csv_columns()
    path = write_csv(tmp_path / "mm.csv", time, pts, scale=1000.0)
    with pytest.raises(DesignError, match=r"wrong unit: with m .* pass --units mm"):
        fit_data(path, FitOptions(mass=70.0))
    _same_fit(fit_data(path, FitOptions(mass=70.0, units="mm")), coefficients_of_the_csv, atol=1e-3)
    # a thigh no unit makes plausible is not called a wrong unit: the axes or the markers are named
    with pytest.raises(DesignError, match=r"implausible thigh: .* no unit brings it inside.*--vertical.*--markers"):
        fit_data(CSV, FitOptions(mass=70.0, markers={"hip": "{side}_knee"}))


def test_missing_mass_and_bad_options_are_errors(tmp_path):
    with pytest.raises(DesignError, match="no body mass.*--mass"):
        fit_data(CSV, FitOptions())
    with pytest.raises(DesignError, match="--markers"):
        parse_marker_map("hip:LFEP")
    # one marker for both legs would fit the right leg's steps to the left leg's marker: refused, with the fix
    with pytest.raises(DesignError, match=r"hip=LGTR has no \{side\}.*e\.g\. hip=\{side\}GTR"):
        parse_marker_map("hip=LGTR,knee={side}KNE")
    assert parse_marker_map("hip={side}GTR") == {"hip": "{side}GTR"}
    with pytest.raises(DesignError, match="--forms"):
        parse_forms("stance_knee=cubic")
    assert parse_forms("stance_knee=cwf|fourier3") == {"stance_knee": ("cwf", "fourier3")}
    for options, match in (
        (FitOptions(mass=70.0, cutoff_hz=100.0), "Nyquist"),
        (FitOptions(mass=70.0, vertical="q"), "--vertical"),
        (FitOptions(mass=70.0, subject_id="a b"), "--subject-id"),
        (FitOptions(mass=70.0, segment_masses={"hip": 47.5, "thigh": 7.0, "shank": 4.3}), "give one"),
        (FitOptions(forms={"knee": ("cwf",)}), "the functions are"),
    ):
        with pytest.raises(DesignError, match=match):
            fit_data(CSV, options)
    with pytest.raises(DesignError, match="not a subject id.*--subject-id"):  # the folder would name it
        fit_data(CSV, FitOptions(mass=70.0), out_dir=tmp_path / "my subject")


@pytest.mark.parametrize(
    "given, line",
    [
        ({"events": "guess"}, "prosim fit: --events = \"guess\": must be 'auto', 'file', 'zeni' or 'heel-height'"),
        ({"hip_point": "pelvis"}, "prosim fit: --hip-point = \"pelvis\": must be 'leg' or 'midpoint'"),
        ({"mass": 5.0}, "prosim fit: --mass = 5.0: must be >= 20 (kg)"),
        ({"mass": 301.0}, "prosim fit: --mass = 301.0: must be <= 300 (kg)"),
        ({"height": 170.0}, "prosim fit: --height = 170.0: must be <= 2.5 (m); in cm? give --height 1.7"),
        ({"cutoff_hz": -1.0}, "prosim fit: --cutoff = -1.0: must be >= 0 (Hz)"),
        ({"max_gap": -0.1}, "prosim fit: --max-gap = -0.1: must be >= 0 (s)"),
        ({"treadmill_speed": float("nan")}, "prosim fit: --treadmill-speed = .nan: must be a finite number"),
        ({"segment_masses": {"hip": 47.5}}, 'prosim fit: --segment-masses = {"hip": 47.5}: give all of hip'),
        (
            {"segment_masses": {"hip": 47.5, "thigh": 0.0, "shank": 4.3}},
            "prosim fit: --segment-masses (thigh) = 0.0: must be > 0",
        ),
        (
            {"segment_masses": {"hip": 1.0, "thigh": 1.0, "shank": 1.0, "foot": 1.0}},
            'prosim fit: --segment-masses = {"hip": 1.0, "thigh": 1.0, "shank": 1.0, "foot": 1.0}: give all',
        ),
        ({"cutof_hz": 8.0}, "prosim fit: cutof_hz = 8.0: unknown key; did you mean 'cutoff_hz'?"),
    ],
)
def test_a_bad_option_is_a_one_line_design_error_naming_it(given, line):
    with pytest.raises(DesignError) as info:
        FitOptions(**given)
    message = str(info.value)
    assert "\n" not in message and message.startswith(line), message
    from prosim.analysis.fit.options import flag

    field = line.removeprefix("prosim fit: ").split(" = ")[0]  # the option as the command line names it
    assert info.value.exit_code == 2 and [flag(name) for name, _ in info.value.problems] == [field], info.value.problems


def test_fit_options_are_frozen_and_defaults_are_the_modules_own():
    options = FitOptions()
    with pytest.raises(ValidationError):
        options.mass = 70.0
    assert (options.cutoff_hz, options.max_gap, options.events, options.hip_point) == (6.0, 0.1, "auto", "leg")
    assert FitOptions(segment_masses={}).as_dict()["segment_masses"] is None, "no masses given is None"
    schema = FitOptions.model_json_schema()["properties"]
    for name in ("mass", "height", "segment_masses", "treadmill_speed", "cutoff_hz", "max_gap"):
        assert "units" in schema[name] and schema[name]["description"], name


def test_unreadable_files_are_errors(tmp_path):
    with pytest.raises(DesignError, match="no such file"):
        read_recording(tmp_path / "nothing.csv")
    (tmp_path / "x.json").write_text("{}")
    with pytest.raises(DesignError, match="unknown data format"):
        read_recording(tmp_path / "x.json")
    (tmp_path / "bad.csv").write_text("t,L_hip_x\n0,1\n")
    with pytest.raises(DesignError, match="not 'time_s'"):
        read_recording(tmp_path / "bad.csv")
    lines = (DATA / "tiny.trc").read_text().splitlines()
    lines[6] += "\t1.0\t2.0\t3.0"  # a seventh line with a marker more than line 4 names
    (tmp_path / "extra.trc").write_text("\n".join(lines) + "\n")
    with pytest.raises(DesignError, match="line 7: .* more than"):
        read_recording(tmp_path / "extra.trc")
    (tmp_path / "bad.c3d").write_bytes(b"not a c3d file at all" * 40)
    with pytest.raises(DesignError, match="cannot read it as C3D"):
        read_recording(tmp_path / "bad.c3d")


def test_lowpass_has_no_lag_and_removes_noise(real):
    """A zero-lag filter: a 1 Hz sine through the 6 Hz Butterworth keeps its phase and amplitude, and a 30 Hz
    component added to it is cut to a few percent."""
    trial = real.trial
    sine = np.sin(2 * np.pi * 1.0 * trial.time)
    noise = 0.2 * np.sin(2 * np.pi * 30.0 * trial.time)
    landmarks = {key: np.column_stack((sine + noise, sine)) for key in trial.landmarks}
    filtered = lowpass(trial.replace_landmarks(landmarks, "test"), 6.0)
    inner = slice(40, -40)
    assert_allclose(filtered.point("L", "hip")[inner, 1], sine[inner], rtol=0, atol=2e-3)
    left = filtered.point("L", "hip")[inner, 0] - sine[inner]  # what remains of the 30 Hz component
    assert np.abs(left).max() < 0.05 * 0.2, np.abs(left).max()


def test_the_default_initial_guess_of_the_fitted_subject_uses_the_first_minimum_of_its_slope():
    """prosim's default guess takes the instant the slope function is most forward in [0.05, 1.5] s
    (prosim.analysis.initial). The fitted sinusoid has two equal minima there (0.59 s and 1.50 s); the first
    wins by 2.5e-8 on the search grid. If a refit flips that, the guess starts from the wrong step."""
    from prosim.analysis.initial import human_strike_time
    from prosim.config import resolve_design
    from prosim.simulate.system import build_system

    domain = build_system(resolve_design(ROOT / "designs" / "examples" / "fukuchi2018-healthy.yaml")).domains[0]
    assert human_strike_time(domain) < 1.0, "the guess would start a period late: give the designs an initial_guess"


def test_a_cut_or_broken_csv_names_the_line(tmp_path):
    """A CSV cut mid-line, a cell that is not a number, and a header without samples: each named by its line
    (and column) with the fix, not numpy's shape message."""
    text = CSV.read_text()
    cut = tmp_path / "cut.csv"
    cut.write_text(text[:30000])
    lines = text[:30000].count("\n") + 1
    with pytest.raises(DesignError, match=rf"line {lines} has \d+ cells where the header has 21 \(the last line: the "):
        fit_data(cut, FitOptions(mass=70.0))
    rows = text.splitlines()
    cells = rows[3].split(",")
    cells[2] = "x1"
    broken = tmp_path / "broken.csv"
    broken.write_text("\n".join([*rows[:3], ",".join(cells), *rows[4:]]) + "\n")
    with pytest.raises(DesignError, match=r"line 4, column 'L_hip_y': 'x1' is not a number"):
        fit_data(broken, FitOptions(mass=70.0))
    header = tmp_path / "header.csv"
    header.write_text(rows[0] + "\n")
    with pytest.raises(DesignError, match="a header but no samples"):
        fit_data(header, FitOptions(mass=70.0))
