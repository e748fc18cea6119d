"""Tests of prosim.config: the subject files against docs/model.md's tables, every design file, and the errors.

The reference values below are typed in from docs/model.md (sections 2 and 7.1), independently of the subject
files.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import pytest
import yaml

from prosim.config import (
    Design,
    Prosthesis,
    ResolvedDesign,
    Segment,
    Subject,
    design_hash,
    design_json_schema,
    dump_yaml,
    load_design,
    load_subject,
    parse_design,
    parse_subject,
    resolve,
    resolve_design,
    resolve_subject_path,
)
from prosim.errors import DesignError
from tests.tools import readme_design_block

REPO_ROOT = Path(__file__).resolve().parents[1]
# every design file; designs/sweeps/ holds sweep specs (tests/test_sweep.py loads those)
DESIGNS = sorted(p for p in (REPO_ROOT / "designs").glob("**/*.yaml") if "sweeps" not in p.parts)
BROKEN = REPO_ROOT / "tests" / "data" / "broken_designs"
SUBJECT_IDS = ("S1", "S2", "S3", "S4")

#: Algebra tolerance (numbers copied from a table: only float rounding may differ).
ALGEBRA = 1e-12
#: Fig. 2b's masses are printed to 0.1 kg; the sum of five rounded numbers may be off by 0.05 kg.
MASS_SUM = 0.051

# docs/model.md section 2 (Fig. 2b): sex, age, height (cm), printed weight (kg), m_h, m_t, m_c (kg), L_t, L_c (cm)
FIG_2B = {
    "S1": ("M", 22, 169.5, 90.7, 61.5, 9.1, 5.5, 40.1, 43.6),
    "S2": ("F", 23, 165.5, 47.6, 32.3, 4.8, 2.9, 39.2, 37.6),
    "S3": ("F", 19, 163.5, 53.6, 32.3, 4.8, 2.9, 39.2, 37.6),
    "S4": ("M", 30, 170.0, 69.1, 36.3, 5.4, 3.3, 40.3, 38.1),
}
FIG_2B_MASS_SUMS = {"S1": 90.7, "S2": 47.7, "S3": 47.7, "S4": 53.7}

# docs/model.md section 7.1 (Table I): a1..a7 (a1..a4 for th_nsk; None for a blank cell), then COR
TABLE_I = {
    "S1": {
        "p_hip": ((0, 0, 0, 0, 0, 1.177, 0.705), 0.999),
        "m_nsl": ((0, 7.461, -2.453, -0.405, 0, 0, -0.119), 0.999),
        "th_stk": ((0.083, 13.326, 0, 2.503, 4.155, 0, -0.257), 0.993),
        "th_nsk": ((-1.015, 0.243, 0.119, -0.149), 0.993),
    },
    "S2": {
        "p_hip": ((0, 0, 0, 0, 0, 1.192, 0.713), 0.998),
        "m_nsl": ((0, 6.879, -2.388, -0.485, 0, 0, -0.068), 0.999),
        "th_stk": ((0.194, 16.153, 0, 0.384, 4.99, 0, -0.380), 0.956),
        "th_nsk": ((-1.041, 0.239, 0.137, -0.184), 0.989),
    },
    "S3": {
        "p_hip": ((0, 0, 0, 0, 0, 1.532, 0.739), 0.999),
        "m_nsl": ((0, 8.470, -2.100, -0.424, 0, 0, -0.112), 0.999),
        "th_stk": ((0.045, 16.738, 0, 0.894, 2.255, 0, -0.378), 0.986),
        "th_nsk": ((-0.965, 0.179, 0.119, -0.274), 0.993),
    },
    "S4": {
        "p_hip": ((0, 0, 0, 0, 0, 0.946, 0.538), 0.999),
        "m_nsl": ((0, 7.047, -2.476, -0.404, 0, 0, -0.157), 0.999),
        "th_stk": ((0.080, 13.379, 0, 1.081, 1.662, 0, -0.219), 0.981),
        "th_nsk": ((-1.062, 0.259, 0.131, -0.116), 0.995),
    },
}
ROW_TO_FUNCTION = {
    "p_hip": "hip_position",
    "m_nsl": "swing_slope",
    "th_stk": "stance_knee",
    "th_nsk": "swing_knee",
}


def expected_function(row: str, a: dict[str, float]) -> tuple[str, dict[str, float]]:
    """The form and coefficients docs/model.md section 7.2 maps a Table I row onto."""
    if row == "p_hip":
        return "linear", {"c0": a["a7"], "c1": a["a6"]}
    if row == "m_nsl":
        return "sinusoid", {"A": a["a4"], "w": a["a2"], "phi": a["a3"], "c": a["a7"]}
    if row == "th_stk":
        return "sinusoid", {"A": a["a1"], "w": a["a2"], "phi": a["a3"] + math.pi / 2, "c": a["a7"]}
    return "gaussian", {"A": a["a1"], "mu": a["a2"], "sigma": a["a3"], "c": a["a4"]}


def assert_close(got: float, want: float, what: str, tol: float = ALGEBRA) -> None:
    assert math.isclose(got, want, rel_tol=tol, abs_tol=tol), f"{what}: got {got!r}, docs/model.md says {want!r}"


def subject(sid: str) -> Subject:
    return load_subject(REPO_ROOT / "subjects" / sid / "subject.yaml")


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


# ------------------------------------------------------------------------------------------------------------
# Subjects against docs/model.md


@pytest.mark.parametrize("sid", SUBJECT_IDS)
def test_subject_anthropometrics_equal_fig_2b(sid: str) -> None:
    sex, age, height_cm, weight, m_h, m_t, m_c, lt_cm, lc_cm = FIG_2B[sid]
    s = subject(sid)
    assert s.id == sid
    assert (s.sex, s.age) == (sex, age)
    assert_close(s.height, height_cm / 100, f"{sid} height (m)")
    assert_close(s.weight_printed, weight, f"{sid} printed weight (kg)")
    seg = s.segments
    assert_close(seg.hip_mass, m_h, f"{sid} hip mass")
    assert_close(seg.thigh.mass, m_t, f"{sid} thigh mass")
    assert_close(seg.shank.mass, m_c, f"{sid} shank mass")
    assert_close(seg.thigh.length, lt_cm / 100, f"{sid} thigh length (m)")
    assert_close(seg.shank.length, lc_cm / 100, f"{sid} shank length (m)")
    for name, part in (("thigh", seg.thigh), ("shank", seg.shank)):
        assert_close(part.com, 0.5, f"{sid} {name} com (midpoint, docs/model.md section 4)")
        assert_close(part.inertia, 0.0, f"{sid} {name} inertia (point masses, docs/model.md section 4)")


def test_s1_lengths_in_metres() -> None:
    seg = subject("S1").segments
    assert_close(seg.thigh.length, 0.401, "S1 thigh length")
    assert_close(seg.shank.length, 0.436, "S1 shank length")


@pytest.mark.parametrize("sid", SUBJECT_IDS)
def test_subject_mass_sums_match_fig_2b(sid: str) -> None:
    assert_close(subject(sid).total_mass, FIG_2B_MASS_SUMS[sid], f"{sid} total mass", tol=MASS_SUM)


@pytest.mark.parametrize("sid", SUBJECT_IDS)
@pytest.mark.parametrize("row", list(ROW_TO_FUNCTION))
def test_human_functions_equal_table_i(sid: str, row: str) -> None:
    values, cor = TABLE_I[sid][row]
    a = {f"a{i + 1}": float(v) for i, v in enumerate(values)}
    function = getattr(subject(sid).human_functions, ROW_TO_FUNCTION[row])
    form, coefficients = expected_function(row, a)
    assert function.form == form
    assert set(function.coefficients) == set(coefficients)
    for name, want in coefficients.items():
        assert_close(function.coefficients[name], want, f"{sid} {row} {name}")
    assert_close(function.cor, cor, f"{sid} {row} COR")
    assert function.table_row is not None
    assert set(function.table_row) == set(a), f"{sid} {row}: table_row keeps the columns a1..a{len(a)}"
    for name, want in a.items():
        assert_close(function.table_row[name], want, f"{sid} {row} table_row {name}")


def test_spot_checks_of_the_human_functions() -> None:
    """A few values read straight off docs/model.md, as a reader would check them."""
    assert_close(subject("S1").v_hip, 1.177, "S1 v_hip")
    assert_close(subject("S2").human_functions.stance_knee.coefficients["A"], 0.194, "S2 th_stk A")
    assert_close(subject("S3").human_functions.swing_knee.coefficients["sigma"], 0.119, "S3 th_nsk sigma")
    assert_close(subject("S4").human_functions.swing_slope.coefficients["phi"], -2.476, "S4 m_nsl phi")
    assert_close(subject("S2").human_functions.stance_knee.coefficients["phi"], math.pi / 2, "S2 th_stk phi")


def test_stance_knee_note_records_the_unused_columns() -> None:
    for sid in SUBJECT_IDS:
        note = subject(sid).human_functions.stance_knee.note or ""
        assert "a4" in note and "a5" in note and "unused" in note, sid


def test_weight_discrepancy_is_recorded_for_s3_and_s4() -> None:
    for sid in ("S3", "S4"):
        notes = " ".join(subject(sid).notes)
        assert "53.6" in notes and "as printed" in notes, sid
    assert "69.1" in " ".join(subject("S4").notes)
    assert "Sinnet" in subject("S1").source and "Table I" in subject("S1").source


# ------------------------------------------------------------------------------------------------------------
# Subject validation


def subject_data(sid: str = "S1") -> dict:
    return yaml.safe_load((REPO_ROOT / "subjects" / sid / "subject.yaml").read_text(encoding="utf-8"))


@pytest.mark.parametrize(
    ("change", "path"),
    [
        (lambda d: d["human_functions"]["hip_position"].update(form="sinusoid"), "hip_position.form"),
        (
            lambda d: d["human_functions"]["hip_position"]["coefficients"].update(c1=-1.0),
            "hip_position.coefficients.c1",
        ),
        (
            lambda d: d["human_functions"]["hip_position"]["coefficients"].update(c2=0.1),
            "hip_position.coefficients",
        ),
        (
            lambda d: d["human_functions"]["swing_knee"]["coefficients"].update(mu=float("nan")),
            "swing_knee.coefficients.mu",
        ),
        (lambda d: d["segments"]["thigh"].update(com=1.5), "segments.thigh.com"),
        (lambda d: d["segments"].update(hip_mass=0), "segments.hip_mass"),
        (lambda d: d.update(sex="X"), "sex"),
        (lambda d: d.update(weight=90.0), "weight"),
    ],
)
def test_invalid_subject_names_the_field(change, path: str) -> None:
    data = subject_data()
    change(data)
    with pytest.raises(DesignError) as info:
        parse_subject(data, "subjects/S1/subject.yaml")
    assert str(info.value).startswith("subjects/S1/subject.yaml: ")
    assert path in str(info.value)
    assert any(path in field for field, _ in info.value.problems)


def test_subject_round_trips_through_yaml() -> None:
    s = subject("S2")
    assert parse_subject(yaml.safe_load(dump_yaml(s))) == s


# ------------------------------------------------------------------------------------------------------------
# Design files


def test_there_are_design_files() -> None:
    names = {p.relative_to(REPO_ROOT / "designs").as_posix() for p in DESIGNS}
    expected = {f"paper/H{i}.yaml" for i in range(1, 5)} | {f"paper/P{i}.yaml" for i in range(1, 5)}
    expected |= {f"paper-as-printed/P{i}.yaml" for i in range(1, 5)}
    expected |= {"examples/lighter_powered_S1.yaml", "examples/literal_S1.yaml"}
    assert expected <= names


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: p.relative_to(REPO_ROOT / "designs").as_posix())
def test_every_design_loads_and_resolves(path: Path) -> None:
    resolved = resolve_design(path)
    assert isinstance(resolved, ResolvedDesign)
    assert resolved.design_path == path
    assert resolved.subject_path.is_file()
    assert resolved.subject.id == resolved.design.subject
    assert path.read_text(encoding="utf-8").startswith("#"), "every design file starts with a comment header"
    assert load_design(path) == resolved.design
    assert parse_design(yaml.safe_load(dump_yaml(resolved.design))) == resolved.design, "dump_yaml round trip"


@pytest.mark.parametrize("i", [1, 2, 3, 4])
def test_paper_as_printed_is_the_paper_design_without_the_push_off(i: int) -> None:
    """designs/paper-as-printed/Pi is designs/paper/Pi with the hip velocity scale of the paper as printed
    (1, docs/model.md section 8.3) and nothing else changed; Hi is the same subject, healthy."""
    ours = load_design(REPO_ROOT / "designs" / "paper" / f"P{i}.yaml").model_dump()
    printed = load_design(REPO_ROOT / "designs" / "paper-as-printed" / f"P{i}.yaml").model_dump()
    assert printed["controller"]["hip_velocity_scale"] == 1.0 < ours["controller"]["hip_velocity_scale"]
    ours["controller"]["hip_velocity_scale"] = 1.0
    assert printed == ours
    assert load_design(REPO_ROOT / "designs" / "paper" / f"H{i}.yaml").subject == printed["subject"]


@pytest.mark.parametrize("folder", ["paper", "paper-as-printed"])
def test_a_prosthesis_without_segments_is_the_subjects_own_leg(folder: str) -> None:
    """The paper's prosthesis has the human leg's masses and lengths (docs/model.md section 4): its designs omit
    the segments, and resolving fills in the subject's own."""
    resolved = resolve_design(REPO_ROOT / "designs" / folder / "P1.yaml")
    prosthesis = resolved.design.effective_prosthesis()
    assert prosthesis is not None and prosthesis.thigh is None and prosthesis.shank is None
    own = resolved.subject.segments
    assert resolved.effective_prosthesis_segments() == (own.thigh, own.shank)


def test_example_designs_are_what_their_names_say() -> None:
    powered = resolve_design(REPO_ROOT / "designs" / "examples" / "lighter_powered_S1.yaml")
    prosthesis = powered.design.effective_prosthesis()
    assert prosthesis is not None and prosthesis.ankle.mode == "powered"
    thigh, shank = powered.effective_prosthesis_segments()
    own = powered.subject.segments
    assert thigh.mass + shank.mass < own.thigh.mass + own.shank.mass, "lighter than the subject's own leg"
    literal = load_design(REPO_ROOT / "designs" / "examples" / "literal_S1.yaml")
    assert literal.controller.construction == "literal" and literal.model == "prosthetic"


def test_a_design_that_sets_nothing_gets_the_engines_defaults() -> None:
    """The solver defaults are declared twice, in the design model and in the engine's SolverSettings; a design
    that sets nothing must run with the engine's. Its prosthesis defaults to the subject's own leg."""
    from prosim.simulate.system import SolverSettings, solver_settings

    design = parse_design({"subject": "S1", "model": "prosthetic"})
    resolved = resolve(design, REPO_ROOT / "designs" / "unsaved.yaml")
    assert solver_settings(resolved) == SolverSettings()
    assert design.effective_prosthesis() == Prosthesis()
    own = resolved.subject.segments
    assert resolved.effective_prosthesis_segments() == (own.thigh, own.shank)
    # explicit 1.0 on a healthy design is the default, not an error
    parse_design({"subject": "S1", "model": "healthy", "controller": {"hip_velocity_scale": 1.0}})


def test_every_config_model_is_frozen_and_closed() -> None:
    """style.md rule 1, for every pydantic model of prosim.config (a new one included): frozen, unknown keys
    rejected, no inf or nan."""
    import inspect

    from pydantic import BaseModel

    import prosim.config.design
    import prosim.config.subject
    import prosim.config.sweep

    models = {
        cls
        for module in (prosim.config.design, prosim.config.subject, prosim.config.sweep)
        for _, cls in inspect.getmembers(module, inspect.isclass)
        if issubclass(cls, BaseModel) and cls.__module__.startswith("prosim.config")
    }
    assert {Design, Subject, Segment, Prosthesis} <= models
    for cls in models:
        config = cls.model_config
        assert config.get("frozen") is True and config.get("extra") == "forbid", cls.__name__
        assert config.get("allow_inf_nan") is False, cls.__name__


def test_initial_guess() -> None:
    guess = {"q": [-0.376, -0.149, -2.325, -0.272], "dq": [6.157, -11.368, 3.865, -4.434]}
    design = parse_design({"subject": "S1", "model": "healthy", "initial_guess": guess})
    assert design.initial_guess is not None and design.initial_guess.q == tuple(guess["q"])


# ------------------------------------------------------------------------------------------------------------
# Broken designs: each error names the file and the field

BROKEN_CASES = {
    "unknown_key.yaml": ["controler", "unknown key", "did you mean 'controller'"],
    "negative_mass.yaml": ["prosthesis.thigh.mass = -1", "must be > 0 (kg)"],
    "missing_subject.yaml": ["subject", "S9", "S1, S2, S3, S4", "Searched"],
    "bad_yaml.yaml": ["line 6", "invalid YAML"],
    "wrong_type.yaml": ['prosthesis.knee.kp = "stiff"', "must be a number (N m/rad)"],
    "prosthesis_on_healthy.yaml": ["prosthesis", "model: prosthetic"],
    "powered_without_alpha.yaml": ["prosthesis.ankle.alpha", "missing"],
    "alpha_on_passive.yaml": [
        "prosthesis.ankle.alpha",
        "applies only to mode: powered; remove it, or set mode: powered",
    ],
    "partial_segment.yaml": ["prosthesis.shank.length", "given whole", "left out for the subject's own"],
    "scale_on_healthy.yaml": ["controller.hip_velocity_scale = 2.5", 'controller.construction = "literal"'],
    "unknown_ankle_mode.yaml": ["prosthesis.ankle.mode", "springy", "'passive', 'powered'"],
    "short_initial_guess.yaml": ["initial_guess.q", "4 items"],
    "duplicate_key.yaml": ["line 4", "duplicate key 'model'"],
    "not_a_mapping.yaml": ["mapping"],
    "bad_model.yaml": ["model", "'healthy' or 'prosthetic'", "solver.method", "solver.rtol"],
    "rollover_powered.yaml": ["prosthesis.ankle", "roll-over foot", "mode: passive", "foot.shape: point"],
    "radius_on_point_foot.yaml": ["prosthesis.foot.radius", "shape: rollover"],
}


def test_every_broken_design_is_tested() -> None:
    assert {p.name for p in BROKEN.glob("*.yaml")} == set(BROKEN_CASES)


@pytest.mark.parametrize("name", sorted(BROKEN_CASES))
def test_broken_design_raises_design_error(name: str) -> None:
    path = BROKEN / name
    with pytest.raises(DesignError) as info:
        resolve_design(path)
    message = str(info.value)
    assert message.startswith(str(path)), message
    for line in message.splitlines():
        assert line.startswith(str(path)) or line.startswith("    "), f"each problem names the file: {line!r}"
    for expected in BROKEN_CASES[name]:
        assert expected in message, f"{expected!r} not in {message!r}"
    assert info.value.problems
    assert info.value.exit_code == 2


def test_error_lists_one_line_per_problem() -> None:
    data = {"subject": "S1", "model": "prosthetic", "prosthesis": {"knee": {"kp": 0, "kd": -3.0}}}
    with pytest.raises(DesignError) as info:
        parse_design(data, "designs/a.yaml")
    lines = str(info.value).splitlines()
    assert "designs/a.yaml: prosthesis.knee.kd = -3.0: must be >= 0 (N m s/rad)" in lines
    assert "designs/a.yaml: prosthesis.knee.kp = 0: must be > 0 (N m/rad)" in lines
    assert [field for field, _ in info.value.problems] == ["prosthesis.knee.kp", "prosthesis.knee.kd"]


def test_booleans_are_not_numbers() -> None:
    with pytest.raises(DesignError, match=r"controller\.eps = true: must be a number"):
        parse_design({"subject": "S1", "model": "healthy", "controller": {"eps": True}})


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DesignError, match="no such design file") as info:
        load_design(tmp_path / "nowhere.yaml")
    assert str(tmp_path / "nowhere.yaml") in str(info.value)


def test_empty_file(tmp_path: Path) -> None:
    with pytest.raises(DesignError, match="empty"):
        load_design(write(tmp_path / "empty.yaml", "# nothing\n"))


# ------------------------------------------------------------------------------------------------------------
# Schema


def test_json_schema_carries_units_and_bounds() -> None:
    schema = design_json_schema()
    kp = schema["$defs"]["KneePD"]["properties"]["kp"]
    assert kp["units"] == "N m/rad" and kp["exclusiveMinimum"] == 0
    assert schema["$defs"]["Segment"]["properties"]["mass"]["units"] == "kg"
    assert schema["additionalProperties"] is False
    # an optional number's bounds in JSON Schema's words too (pydantic writes them as gt/le inside anyOf)
    heel = schema["$defs"]["ProsthesisFoot"]["properties"]["heel"]
    number = next(alt for alt in heel["anyOf"] if alt.get("type") == "number")
    assert number == {"type": "number", "exclusiveMinimum": 0, "maximum": 0.5}

    def keys(node):
        if isinstance(node, dict):
            yield from node
            for value in node.values():
                yield from keys(value)
        elif isinstance(node, list):
            for value in node:
                yield from keys(value)

    assert not {"gt", "ge", "lt", "le"} & set(keys(schema)), "every bound under a JSON Schema keyword"


@pytest.mark.parametrize("model", [Design, Subject])
def test_every_numeric_field_has_units_and_a_description(model) -> None:
    schema = model.model_json_schema()
    for name, definition in {model.__name__: schema, **schema.get("$defs", {})}.items():
        for field, prop in definition.get("properties", {}).items():
            types = {prop.get("type")} | {alt.get("type") for alt in prop.get("anyOf", [])}
            if types & {"number", "integer"}:
                assert "units" in prop, f"{name}.{field} has no units"
                assert prop.get("description"), f"{name}.{field} has no description"


# ------------------------------------------------------------------------------------------------------------
# Hash


def test_design_hash_is_stable_and_sensitive() -> None:
    path = REPO_ROOT / "designs" / "paper" / "P1.yaml"
    first, again = resolve_design(path), resolve_design(path)
    digest = design_hash(first)
    assert re.fullmatch(r"[0-9a-f]{64}", digest)
    assert design_hash(again) == digest
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    data["prosthesis"]["knee"]["kp"] = 1001.0
    changed = resolve(parse_design(data), path)
    assert design_hash(changed) != digest
    other_subject = ResolvedDesign(first.design, subject("S2"), first.design_path, first.subject_path)
    assert design_hash(other_subject) != digest, "the subject's content is part of the hash"


#: The hashes of two shipped designs. Sweep stores are keyed by this hash, so a change of the hashing (not of the
#: design or subject files) silently orphans every stored result: change these only together with the files, or
#: on purpose. Changed on purpose with result schema 2: every resolved design carries its limits (with their
#: defaults) and prosthetic foot, and the subjects' notes refer to docs/model.md.
PINNED_HASHES = {
    "designs/paper/P1.yaml": "9cfe7be4c1e587bfaefa1b87aa101f3fbc0f03c19eca79d5c490b328e638bd55",
    "designs/paper/H1.yaml": "88fee91e49e2f2c70fae743a4cca1bdb400a5658d71485603325db96d1c00e16",
}


@pytest.mark.parametrize("name", sorted(PINNED_HASHES))
def test_design_hash_is_unchanged(name: str) -> None:
    assert design_hash(resolve_design(REPO_ROOT / name)) == PINNED_HASHES[name]


# ------------------------------------------------------------------------------------------------------------
# Subject lookup


def test_subject_id_found_in_a_subjects_folder_above_the_design(tmp_path: Path) -> None:
    copied = tmp_path / "project" / "subjects" / "S1" / "subject.yaml"
    copied.parent.mkdir(parents=True)
    shutil.copy(REPO_ROOT / "subjects" / "S1" / "subject.yaml", copied)
    design = write(tmp_path / "project" / "designs" / "deep" / "x.yaml", "subject: S1\nmodel: healthy\n")
    resolved = resolve_design(design)
    assert resolved.subject_path == copied
    assert resolve_subject_path("S1", design) == copied
    assert resolved.subject == subject("S1")


def test_subject_id_falls_back_to_the_shipped_subjects(tmp_path: Path) -> None:
    design = write(tmp_path / "x.yaml", "subject: S3\nmodel: healthy\n")
    resolved = resolve_design(design)
    assert resolved.subject == subject("S3")


def test_subject_path_reference(tmp_path: Path) -> None:
    copied = tmp_path / "people" / "me.yaml"
    copied.parent.mkdir()
    shutil.copy(REPO_ROOT / "subjects" / "S2" / "subject.yaml", copied)
    relative = write(tmp_path / "designs" / "a.yaml", "subject: ../people/me.yaml\nmodel: prosthetic\n")
    assert resolve_design(relative).subject_path.resolve() == copied.resolve()
    absolute = write(tmp_path / "designs" / "b.yaml", f"subject: {copied.as_posix()}\nmodel: healthy\n")
    assert resolve_design(absolute).subject.id == "S2"
    missing = write(tmp_path / "designs" / "c.yaml", "subject: ../people/nobody.yaml\nmodel: healthy\n")
    with pytest.raises(DesignError, match="no subject file") as info:
        resolve_design(missing)
    assert str(missing) in str(info.value) and "subject" in str(info.value)


def test_subject_id_must_match_its_folder(tmp_path: Path) -> None:
    copied = tmp_path / "subjects" / "S7" / "subject.yaml"
    copied.parent.mkdir(parents=True)
    shutil.copy(REPO_ROOT / "subjects" / "S2" / "subject.yaml", copied)
    design = write(tmp_path / "a.yaml", "subject: S7\nmodel: healthy\n")
    with pytest.raises(DesignError, match="has id 'S2'"):
        resolve_design(design)


def test_invalid_subject_file_is_reported_with_the_design(tmp_path: Path) -> None:
    data = subject_data()
    data["segments"]["shank"]["mass"] = -5.5
    bad = write(tmp_path / "subjects" / "S1" / "subject.yaml", yaml.safe_dump(data))
    design = write(tmp_path / "a.yaml", "subject: S1\nmodel: healthy\n")
    with pytest.raises(DesignError) as info:
        resolve_design(design)
    message = str(info.value)
    assert message.startswith(f'{design}: subject = "S1"')
    assert f"{bad}: segments.shank.mass = -5.5: must be > 0 (kg)" in message


@pytest.mark.parametrize(
    ("data", "line"),
    [
        ({"subject": "S1"}, "x.yaml: model: required field is missing; one of 'healthy', 'prosthetic'"),
        ({"subject": "", "model": "healthy"}, 'x.yaml: subject = "": must not be empty'),
        (
            {"subject": "S1", "model": "healthy", "controller": {"eps": float("nan")}},
            "x.yaml: controller.eps = .nan: must be a finite number (not inf or nan) (s)",
        ),
        (
            {
                "subject": "S1",
                "model": "prosthetic",
                "prosthesis": {"ankle": {"mode": "powered", "alpha": 2.5}},
            },
            "x.yaml: prosthesis.ankle.alpha = 2.5: must be <= 2 (fraction of the healthy ankle torque)",
        ),
        (
            {
                "subject": "S1",
                "model": "healthy",
                "initial_guess": {"q": [0, 0, -3, 0], "dq": [1, 2, 3, "x"]},
            },
            'x.yaml: initial_guess.dq[3] = "x": must be a number (rad/s)',
        ),
        (
            {"subject": "S1", "model": "prosthetic", "prosthesis": 5},
            "x.yaml: prosthesis = 5: must be a mapping",
        ),
    ],
)
def test_error_lines(data: dict, line: str) -> None:
    with pytest.raises(DesignError) as info:
        parse_design(data, "x.yaml")
    assert any(got.startswith(line) for got in str(info.value).splitlines()), str(info.value)


# ------------------------------------------------------------------------------------------------------------
# The package's shape


#: Longest hand-written module in prosim.config (lines): one job a module.
MAX_MODULE_LINES = 450


@pytest.mark.parametrize("module", sorted((REPO_ROOT / "prosim" / "config").glob("*.py")), ids=lambda p: p.name)
def test_config_modules_are_short(module: Path) -> None:
    lines = len(module.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_MODULE_LINES, f"{module.name} has {lines} lines; split it by job"


def test_the_readme_design_file_is_a_valid_design() -> None:
    """The README's "A design file" block, as a user would copy it (unquoted `cop: off` included)."""
    design = parse_design(yaml.safe_load(readme_design_block()))
    assert design.limits.cop == "off" and design.controller.blend.fraction == 0.8


@pytest.mark.parametrize(
    "fields, words",
    [
        (  # a misspelt joint: no literal "[key]" in the path, and the joint meant
            {"limits": {"torque": {"prostetic_knee": {"value": 3, "units": "N m/kg"}}}},
            "limits.torque.prostetic_knee = \"prostetic_knee\": must be 'ankle', 'knee', 'hip', 'prosthetic_knee' or "
            "'prosthetic_ankle'; did you mean 'prosthetic_knee'?",
        ),
        (  # a number where a mapping goes: its keys named
            {"limits": {"torque": {"prosthetic_knee": 3}}},
            "limits.torque.prosthetic_knee = 3: must be a mapping (key: value lines) with keys value, units",
        ),
    ],
)
def test_a_misspelt_torque_joint_or_a_bare_limit_gets_the_fix(fields, words):
    with pytest.raises(DesignError) as caught:
        parse_design({"subject": "S1", "model": "prosthetic", **fields}, "d.yaml")
    assert words in str(caught.value) and "[key]" not in str(caught.value)


def test_a_sweep_axis_key_that_starts_a_known_one_is_suggested(tmp_path):
    """`n: 3` for `num: 3`: too short for a close match, so its completion is suggested."""
    from prosim.config import parse_sweep_spec

    axes = {"prosthesis.knee.kp": {"start": 500, "stop": 1000, "n": 3}}
    with pytest.raises(DesignError, match="n = 3: unknown key; did you mean 'num'"):
        parse_sweep_spec({"base": "P1.yaml", "axes": axes}, "s.yaml")
