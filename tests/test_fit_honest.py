"""Issue 16, items 3 and 4: physiological checks before a subject is written, and honest fits.

- CMC (Kadaba et al. 1989): identical curves 1, a hand-computed pair, unrelated noise about 0, and the shipped
  trial's stance knee 0.96 (the issue's 0.958).
- Winter's dual-pass correction: 2nd-order Butterworth run twice, -3 dB at 0.802 of its design cutoff; prosim's
  filter designed at cutoff / 0.802 has its -3 dB point at the cutoff asked for.
- Rejected forms: a coefficient at its bound, or leaving the data's range over [T, 1.3 T] (hand computation);
  every form rejected is an error naming the fix.
- Physiological checks: a knee on the hip-ankle line (never flexes), a hip marker moved forward (hyperextension),
  a wrong height (segment lengths): errors naming the marker and --allow-implausible, which then warns.
- source: the file's name, sha256 and size, a path relative to the subject folder only.
- Winter's centres of mass and inertias (the issue's 0.333 kg m^2 about the knee).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

from prosim.analysis.fit import FitOptions, fit_data, subject_document
from prosim.analysis.fit.anthropometrics import segment_inertias, segment_masses
from prosim.analysis.fit.events import Events
from prosim.analysis.fit.fitting import EXTRAPOLATION, FormFit, fit_form, fit_function, overshoot
from prosim.analysis.fit.kinematics import DUAL_PASS_CORRECTION, cmc, effective_cutoff, knee_angle, step_curves
from prosim.analysis.fit.output import fit_document
from prosim.analysis.fit.plausibility import check_plausibility
from prosim.cli import app
from prosim.errors import DesignError
from tests.test_fit import CSV, FUKUCHI, read_csv_columns, write_csv
from tests.tolerances import ALGEBRA

runner = CliRunner()

HAND = 1e-4
"""Against a hand computation printed to 4-5 digits."""


@pytest.fixture(scope="module")
def real():
    return fit_data(CSV, FitOptions(mass=70), FUKUCHI)


# ----------------------------------------------------------------------------------------------------------
# CMC and NRMSE


def test_cmc_of_identical_curves_is_one_and_of_a_hand_computed_pair():
    curve = np.sin(np.linspace(0, 2 * np.pi, 50))
    assert_allclose(cmc(np.array([curve, curve, curve])), 1.0, rtol=0, atol=ALGEBRA, err_msg="identical")
    # [[0, 1, 2], [0.2, 1.2, 2.2]]: within = 6 (0.1^2) / 3 = 0.02, total = 4.06 / 5 = 0.812
    expected = np.sqrt(1 - 0.02 / 0.812)
    assert_allclose(cmc(np.array([[0, 1, 2], [0.2, 1.2, 2.2]])), expected, rtol=0, atol=ALGEBRA, err_msg="hand")
    # the spread between curves beyond the total: not a real CMC, reported as 0
    assert cmc(np.array([[1.0, 2.0, 3.0], [3.0, 2.0, 1.0]])) == 0.0


def test_cmc_of_unrelated_noise_is_about_zero():
    rng = np.random.default_rng(3)
    assert cmc(rng.normal(size=(10, 300))) < 0.15


def test_the_shipped_trial_reports_cmc_and_nrmse(real):
    cmc_knee = real.averaged.cmc["stance_knee"]
    assert_allclose(cmc_knee, 0.958, rtol=0, atol=0.005, err_msg="issue 16: between-step CMC of the stance knee")
    for name, fit in real.fits.items():
        y = real.averaged.mean[name]
        rms = np.sqrt(np.mean((fit.best.values(real.averaged.tau) - y) ** 2))
        assert_allclose(fit.best.nrmse, rms / np.ptp(y), rtol=1e-9, atol=0, err_msg=name)
    note = subject_document(real)["human_functions"]["stance_knee"]["note"]
    assert "NRMSE" in note and "CMC between the steps 0.95" in note


# ----------------------------------------------------------------------------------------------------------
# The filter


def test_two_passes_of_a_second_order_butterworth_lose_a_fifth_of_the_cutoff():
    # analytic: (sqrt(2) - 1)^(1/4); a digital filter far below its Nyquist frequency is the analog one
    assert_allclose(DUAL_PASS_CORRECTION, 0.80225, rtol=0, atol=1e-5, err_msg="Winter's 0.802")
    assert_allclose(effective_cutoff(6.0, 10000.0), 6.0 * 0.80225, rtol=1e-3, atol=0, err_msg="uncorrected")
    assert_allclose(effective_cutoff(6.0, 150.0), 4.82, rtol=0, atol=0.01, err_msg="the issue's 4.8 Hz at 150 Hz")


def test_the_filter_is_designed_so_the_two_passes_cut_at_the_cutoff_asked_for(real):
    note = next(n for n in real.notes if n.startswith("low-pass"))
    assert "designed at 7.479 Hz" in note and "at 6.017 Hz" in note, note
    assert_allclose(effective_cutoff(6.0 / DUAL_PASS_CORRECTION, 150.0), 6.0, rtol=0, atol=0.05, err_msg="150 Hz")


def test_a_cutoff_whose_design_frequency_passes_nyquist_is_an_error(tmp_path):
    with pytest.raises(DesignError, match=r"designed at 87.3 Hz .* below the Nyquist frequency 7[45].*below 60.2 Hz"):
        fit_data(CSV, FitOptions(mass=70, cutoff_hz=70.0), tmp_path)


# ----------------------------------------------------------------------------------------------------------
# Rejected forms


T = 0.5
TAU = np.linspace(0.0, T, 76)


def test_a_form_with_a_coefficient_at_its_bound_is_rejected_and_if_all_are_it_is_an_error():
    # an offset of 12 needs c = 12 beyond the bound 10 of every form's offset
    y = 12.0 + 0.2 * np.sin(2 * np.pi * TAU / T)
    fit = fit_form("sinusoid", TAU, y)
    assert "c" in fit.at_bound and "at their bounds" in (fit.rejected or ""), fit
    with pytest.raises(DesignError, match=r"stance_knee: no form fits honestly .*--cutoff.*--forms stance_knee="):
        fit_function("stance_knee", TAU, y, ["sinusoid", "fourier2"])
    ok = fit_function("stance_knee", TAU, y - 12.0, ["sinusoid", "fourier2"])
    assert ok.best.rejected is None and not ok.best.at_bound


def test_the_extrapolation_check_by_hand():
    # sin(pi t / T) on [0, T] spans [0, 1]; over [T, 1.3 T] it falls to sin(1.3 pi) = -0.809, 0.709 beyond
    # the 0.1 rad margin
    y = np.sin(np.pi * TAU / T)
    fit = FormFit("sinusoid", {"A": 1.0, "w": np.pi / T, "phi": 0.0, "c": 0.0}, 1.0, 0.0)
    excess, margin = overshoot("stance_knee", fit, y, T)
    assert margin == 0.1
    assert_allclose(excess, -np.sin(EXTRAPOLATION * np.pi) - 0.1, rtol=0, atol=HAND, err_msg="knee")
    # the slope's margin is 10 % of its range; the hip position is never checked
    assert overshoot("swing_slope", fit, y, T)[1] == pytest.approx(0.1 * np.ptp(y))
    assert overshoot("hip_position", fit, y, T) == (0.0, float("inf"))


def test_the_shipped_trial_chooses_only_honest_forms(real):
    T_ = real.averaged.duration
    t = np.linspace(T_, EXTRAPOLATION * T_, 100)
    for name in ("stance_knee", "swing_knee"):
        best, y = real.fits[name].best, real.averaged.mean[name]
        assert best.rejected is None and not best.at_bound, name
        v = best.values(t)
        assert y.min() - 0.1 <= v.min() and v.max() <= y.max() + 0.1, name
    rejected = {f.form: f.rejected for f in real.fits["swing_knee"].tried}
    assert "at its bound" in rejected["fourier2"], rejected


@pytest.mark.slow
@pytest.mark.parametrize("options", [{"cutoff_hz": 5.5}, {"events": "heel-height"}])
def test_the_issues_fragile_fits_are_now_honest(options, tmp_path):
    """Issue 16: 5.5 Hz or heel-height events flipped the stance knee to fourier3 at its +-10 bound, flexed
    107 deg at 1.25 T. Now every chosen form is inside its bounds and within 0.1 rad of the data's range."""
    result = fit_data(CSV, FitOptions(mass=70, **options), tmp_path)
    T_ = result.averaged.duration
    for name in ("stance_knee", "swing_knee"):
        best, y = result.fits[name].best, result.averaged.mean[name]
        assert not best.at_bound, (name, best)
        v = best.values(np.array([1.25 * T_]))
        assert y.min() - 0.1 <= v[0] <= y.max() + 0.1, (name, v)


# ----------------------------------------------------------------------------------------------------------
# Physiological checks


def _csv_with(tmp_path: Path, change) -> Path:
    time, points = read_csv_columns()
    change(points)
    return write_csv(tmp_path / "walk.csv", time, points)


def _knee_on_the_line(points):
    for side in "LR":
        points[f"{side}_knee"] = 0.5 * (points[f"{side}_hip"] + points[f"{side}_ankle"])


def _hip_forward(points):
    points["R_hip"] = points["R_hip"] + np.array([0.12, 0.0])


def test_a_knee_that_never_flexes_is_an_error_naming_the_knee_marker(tmp_path):
    path = _csv_with(tmp_path, _knee_on_the_line)
    with pytest.raises(DesignError, match=r"left leg: the knee never flexes.*--markers knee=.*--allow-implausible"):
        fit_data(path, FitOptions(mass=70), tmp_path / "out")


def test_a_hip_marker_forward_of_the_hip_is_hyperextension_and_allow_implausible_warns(tmp_path):
    path = _csv_with(tmp_path, _hip_forward)
    with pytest.raises(DesignError, match=r"right leg: the knee is hyperextended \d+ deg at heel strike") as err:
        fit_data(path, FitOptions(mass=70), tmp_path / "out")
    assert "--markers hip=" in str(err.value) and "left leg" not in str(err.value)
    result = fit_data(path, FitOptions(mass=70, allow_implausible=True), tmp_path / "out")
    assert [p.check for p in result.implausible] == ["hyperextension"]
    assert any(n.startswith("IMPLAUSIBLE (--allow-implausible): right leg") for n in result.notes)


def test_the_hyperextension_check_by_hand_on_the_knee_angle(tmp_path):
    result = fit_data(_csv_with(tmp_path, _hip_forward), FitOptions(mass=70, allow_implausible=True), tmp_path)
    knee = knee_angle(result.trial, "R")
    at_hs = np.mean(np.interp([e.time for e in result.events.heel_strikes if e.side == "R"], result.trial.time, knee))
    assert at_hs > 0.1
    message = result.implausible[0].message
    assert f"{at_hs:+.3f} rad" in message


def test_a_prosthetic_side_is_checked_against_its_own_ranges(tmp_path):
    result = fit_data(_csv_with(tmp_path, _hip_forward), FitOptions(mass=70, allow_implausible=True), tmp_path)
    hyper = float(
        np.mean(
            np.interp(
                [e.time for e in result.events.heel_strikes if e.side == "R"],
                result.trial.time,
                knee_angle(result.trial, "R"),
            )
        )
    )
    assert 0.1 < hyper < 0.3, "the constructed hyperextension lies between the human and the prosthetic limit"
    assert check_plausibility(result.trial, result.events, None, prosthetic_side="R") == []
    assert [p.side for p in check_plausibility(result.trial, result.events, None, prosthetic_side="L")] == ["R"]


def test_segment_lengths_are_checked_against_the_height(real):
    assert check_plausibility(real.trial, real.events, 1.6) == []
    problems = check_plausibility(real.trial, real.events, 1.0)
    assert {(p.side, p.check) for p in problems} == {(s, c) for s in "LR" for c in ("thigh_length", "shank_length")}
    assert "Winter's 0.245 x height" in problems[0].message


def test_the_cli_exits_2_on_implausible_data_and_warns_with_allow_implausible(tmp_path):
    path = _csv_with(tmp_path, _hip_forward)
    out = tmp_path / "me"
    result = runner.invoke(app, ["fit", str(path), "--mass", "70", "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and "--allow-implausible" in result.output
    assert not (out / "subject.yaml").exists()
    result = runner.invoke(app, ["fit", str(path), "--mass", "70", "--out", str(out), "--allow-implausible"])
    assert result.exit_code == 0, result.output
    assert "warning: implausible" in result.output and (out / "subject.yaml").exists()


# ----------------------------------------------------------------------------------------------------------
# Source, segments


def test_source_is_name_hash_size_and_a_path_relative_to_the_subject_folder(real, tmp_path):
    src = real.source
    assert src.name == "sagittal.csv" and src.relative_path == "sagittal.csv"
    assert src.sha256 == hashlib.sha256(CSV.read_bytes()).hexdigest() and src.bytes == CSV.stat().st_size
    doc = subject_document(real)
    assert "sagittal.csv" in doc["notes"][0] and str(CSV.parent) not in "\n".join(doc["notes"])
    elsewhere = fit_data(CSV, FitOptions(mass=70), tmp_path / "a" / "b")
    assert elsewhere.source.relative_path is not None and not Path(elsewhere.source.relative_path).is_absolute()
    plain = subject_document(elsewhere)["source"]
    assert plain == f"sagittal.csv ({src.bytes} bytes, sha256 {src.sha256})"


def test_winter_centres_of_mass_and_inertias_by_hand():
    # thigh: 0.433 L from the hip, I = m (0.323 L)^2; shank + foot about the knee: the issue's 0.333 kg m^2
    # (leg 3.255 kg at 0.433 L with rho 0.302 L, foot 1.015 kg at the ankle, L = 0.4165 m)
    out = segment_inertias({"thigh": 7.0, "shank": 4.27}, {"thigh": 0.3898, "shank": 0.4165})
    assert out["thigh"]["com"] == 0.433
    assert_allclose(out["thigh"]["inertia"], 7.0 * (0.323 * 0.3898) ** 2, rtol=0, atol=ALGEBRA, err_msg="thigh")
    c = out["shank"]["com"] * 0.4165
    assert_allclose(c, (3.255 * 0.433 * 0.4165 + 1.015 * 0.4165) / 4.27, rtol=0, atol=ALGEBRA, err_msg="com")
    assert_allclose(out["shank"]["inertia"] + 4.27 * c**2, 0.333, rtol=0, atol=1e-3, err_msg="about the knee")


def test_the_fitted_subject_carries_winters_segments(real):
    seg = subject_document(real)["segments"]
    assert seg["thigh"]["com"] == 0.433 and seg["shank"]["com"] == pytest.approx(0.5678, abs=1e-4)
    assert seg["thigh"]["inertia"] > 0 and seg["shank"]["inertia"] > 0


def test_de_leva_masses_and_inertias_by_hand(tmp_path):
    # de Leva 1996, Table 4, males: thigh 14.16 %, com 0.4095, r 0.329; leg 4.33 %, 0.4459, 0.255; foot 1.37 %
    m = segment_masses(70.0, table="deleva-male")
    assert_allclose([m["thigh"], m["shank"]], [9.912, 3.99], rtol=0, atol=ALGEBRA, err_msg="de Leva masses")
    assert_allclose(m["hip"], 70.0 - 2 * (9.912 + 3.99), rtol=0, atol=ALGEBRA, err_msg="the rest at the hip")
    out = segment_inertias({"thigh": 9.912, "shank": 3.99}, {"thigh": 0.39, "shank": 0.42}, "deleva-male")
    assert out["thigh"]["com"] == 0.4095
    assert_allclose(out["thigh"]["inertia"], 9.912 * (0.329 * 0.39) ** 2, rtol=0, atol=ALGEBRA, err_msg="thigh")
    m_leg, m_foot = 70 * 0.0433, 70 * 0.0137
    c = (m_leg * 0.4459 * 0.42 + m_foot * 0.42) / 3.99
    about_knee = m_leg * (0.4459**2 + 0.255**2) * 0.42**2 + m_foot * 0.42**2
    assert_allclose(out["shank"]["com"] * 0.42, c, rtol=0, atol=ALGEBRA, err_msg="shank com")
    assert_allclose(out["shank"]["inertia"] + 3.99 * c**2, about_knee, rtol=0, atol=ALGEBRA, err_msg="about knee")
    result = fit_data(CSV, FitOptions(mass=70, anthropometrics="deleva-female"), tmp_path)
    assert_allclose(result.masses["thigh"], 70 * 0.1478, rtol=0, atol=ALGEBRA, err_msg="de Leva females")
    assert subject_document(result)["segments"]["thigh"]["com"] == 0.3612
    assert "de Leva" in str(result.masses["how"])


def test_side_averages_only_the_steps_standing_on_that_leg(real, tmp_path):
    left = fit_data(CSV, FitOptions(mass=70, side="left"), tmp_path)
    right = fit_data(CSV, FitOptions(mass=70, side="right"), tmp_path)
    assert [s.stance for s in left.averaged.steps] == ["L"]
    assert [s.stance for s in right.averaged.steps] == ["R", "R"]
    both = {(s.stance, s.start) for s in real.averaged.steps}
    assert {(s.stance, s.start) for s in (*left.averaged.steps, *right.averaged.steps)} == both
    doc = fit_document(left)  # one step: no CMC, and fit.json stays JSON (no NaN)
    assert doc["functions"]["stance_knee"]["cmc_between_steps"] is None
    assert "NaN" not in json.dumps(doc)


def test_side_with_no_step_on_that_leg_is_an_error_naming_side(real):
    first = real.events.steps()[0]  # stance R
    events = Events(first, (), "zeni")
    with pytest.raises(DesignError, match=r"no complete step standing on the left leg; use --side both"):
        step_curves(real.trial, events, stance=("L",))


def test_step_length_is_checked_against_the_leg_length(real):
    # the whole left leg 0.3 m back: lengths and knee angles unchanged, steps onto the left leg 0.3 m shorter
    # (0.37 leg lengths, below 0.5) and onto the right 0.3 m longer (still inside 0.5-1.2)
    back = {key: p - np.array([0.3, 0.0]) if key[0] == "L" else p for key, p in real.trial.landmarks.items()}
    trial = real.trial.replace_landmarks(back, "left leg moved back")
    problems = check_plausibility(trial, real.events, None)
    assert [(p.side, p.check) for p in problems] == [("L", "step_length")], problems
    leg = sum(
        np.mean(np.hypot(*(real.trial.point("L", a) - real.trial.point("L", b)).T))
        for a, b in (("hip", "knee"), ("knee", "ankle"))
    )
    hs = [e.time for e in real.events.heel_strikes if e.side == "L"]
    gap = np.interp(hs, trial.time, trial.point("L", "ankle")[:, 0] - trial.point("R", "ankle")[:, 0])
    assert f"{np.mean(gap) / leg:.2f} leg lengths" in problems[0].message
