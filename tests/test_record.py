"""The run record (prosim.analysis.record): result.json round trips, schemas it refuses, declared units; and the
packed arrays' layouts the generator emits."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from prosim.analysis.record import (
    Effort,
    GaitMetrics,
    JointMetrics,
    RunRecord,
    Symmetry,
    units_of,
)
from prosim.errors import DesignError
from prosim.model import _generated as gen
from prosim.render.run_folder import load_run

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("fixture", ["healthy_run", "prosthetic_run", "failed_run"])
def test_a_run_record_survives_json_unchanged(fixture, request):
    """to_json -> JSON text -> from_json gives the same record, and writing it again the same text."""
    record = load_run(request.getfixturevalue(fixture)).result
    text = json.dumps(record.to_json(), indent=2)
    again = RunRecord.from_json(json.loads(text))
    assert again == record
    assert json.dumps(again.to_json(), indent=2) == text
    assert text == (request.getfixturevalue(fixture) / "result.json").read_text().rstrip("\n")


def test_the_record_reads_like_the_run(prosthetic_run):
    record = load_run(prosthetic_run).result
    assert record.verdict == "infeasible" and record.reason == "ground_pull" and record.prosthetic
    assert [s.domain for s in record.steps] == ["HU", "PR"]
    assert isinstance(record.eigenvalues[0], complex)
    assert record.spectral_radius == pytest.approx(abs(record.eigenvalues[0]), rel=1e-15)
    assert record.metrics is not None and record.metrics.joints.prosthetic_knee is not None
    assert record.metrics.joints.prosthetic_ankle is None  # a passive ankle: left out of result.json, not null
    assert "prosthetic_ankle" not in record.to_json()["metrics"]["joints"]


def test_a_newer_or_broken_result_is_refused_with_the_file_and_the_fix(healthy_run, tmp_path):
    doc = json.loads((healthy_run / "result.json").read_text())
    with pytest.raises(ValueError, match=r"x/result.json: result schema 99 .*re-run `prosim simulate`"):
        RunRecord.from_json({**doc, "schema": 99}, "x/result.json")
    with pytest.raises(ValueError, match="missing field 'newton'"):
        RunRecord.from_json({k: v for k, v in doc.items() if k != "newton"})
    with pytest.raises(ValueError, match="'wobbles' is not one of"):
        RunRecord.from_json({**doc, "verdict": "wobbles"})
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "result.json").write_text(json.dumps({**doc, "spectral_radius": "small"}))
    with pytest.raises(DesignError, match=r"result.json: not a prosim result of schema 2 \(.small. is not a float\)"):
        load_run(folder)


SCHEMA_1_METRICS = {
    "period_s": 0.61,
    "distance_m": 0.71,
    "speed_m_per_s": 1.16,
    "peak_torque_Nm": {"ankle": 1799.8, "stance_knee": 743.5, "hip": 1212.5, "swing_knee": 512.0},
    "effort": {"net_joint_work_J": 32.9, "total_cost_of_transport": 0.667},
    "symmetry": {"sides": ["left", "right"], "step_duration_s": [0.61, 0.61]},
}
"""A schema-1 (prosim 0.1) ``metrics`` in part: joints by role, the cost of transport from absolute work."""


def test_a_schema_1_result_reads_without_its_role_metrics(healthy_run):
    """A schema-1 file still reads (READABLE_SCHEMAS): its metrics by role have no schema-2 reading, so they read
    as None rather than under names that now mean something else (docs/metrics.md, schema 2)."""
    doc = json.loads((healthy_run / "result.json").read_text())
    old = {k: v for k, v in doc.items() if k not in ("feasible", "judged", "violations", "contact", "body_weight_N")}
    old.update(schema=1, verdict="stable", metrics=SCHEMA_1_METRICS)
    record = RunRecord.from_json(old)
    assert record.schema == 1 and record.metrics is None and record.contact == ()
    with pytest.raises(
        ValueError, match="missing field 'body_mass_kg' of GaitMetrics"
    ):  # the same metrics under schema 2: refused
        RunRecord.from_json({**doc, "metrics": SCHEMA_1_METRICS})


def test_units_are_declared_on_the_fields_not_parsed_from_names():
    assert units_of(GaitMetrics, "speed_m_per_s") == "m/s"
    assert units_of(Symmetry, "peak_swing_knee_flexion_rad") == "rad"
    with pytest.raises(KeyError):
        units_of(GaitMetrics, "no_such_field")
    assert units_of(JointMetrics, "peak_torque_Nm_per_kg") == "N m/kg"
    assert units_of(Effort, "net_joint_work_J_per_kg") == "J/kg"
    # every numeric metric field says its units (an empty string: dimensionless)
    for cls in (GaitMetrics, Symmetry, JointMetrics, Effort):
        for f in dataclasses.fields(cls):
            if f.type in ("float", "tuple[float, ...]"):
                assert "units" in f.metadata, (cls.__name__, f.name)


def test_the_emitted_layout_constants_are_the_generators():
    """prosim/model/_generated.py's P_*, LINK_*, T_* and N_* constants against tools/generate_model.py's own
    definitions, and the closed-loop terms' layout against the terms' order there."""
    pytest.importorskip("sympy", reason="sympy is a development dependency")
    spec = importlib.util.spec_from_file_location("generate_model", ROOT / "tools" / "generate_model.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    constants = module.layout_constants()
    assert constants, "the generator defines layouts"
    for name, value in constants.items():
        assert getattr(gen, name) == value, name
    sizes = dict(module.CLOSED_LOOP_TERMS)
    for name, where in gen.CLOSED_LOOP_LAYOUT.items():
        start = where if isinstance(where, int) else where[0]
        assert start == getattr(gen, f"T_{name.upper()}")
        assert (1 if isinstance(where, int) else where[1] - where[0]) == sizes[name]
    # the parameter vector as packed by prosim.model.parameters puts each quantity where the constants say
    from prosim.model.parameters import LegParameters, SegmentParameters, pack_parameters

    stance = LegParameters(SegmentParameters(1.0, 2.0, 0.3, 0.01), SegmentParameters(3.0, 4.0, 0.4, 0.02))
    swing = LegParameters(SegmentParameters(5.0, 6.0, 0.6, 0.03), SegmentParameters(7.0, 8.0, 0.7, 0.04))
    p = pack_parameters(stance, swing, hip_mass=60.0, gravity=9.0)
    assert p.size == gen.N_PARAMS and p[gen.P_HIP_MASS] == 60.0 and p[gen.P_GRAVITY] == 9.0
    assert p[gen.P_STANCE_CALF + gen.LINK_LENGTH] == 4.0 and p[gen.P_STANCE_THIGH + gen.LINK_COM] == 0.3
    assert p[gen.P_SWING_CALF + gen.LINK_INERTIA] == 0.04 and p[gen.P_SWING_THIGH + gen.LINK_MASS] == 5.0
    assert np.isfinite(p).all()
