"""The roll-over foot study's numbers (tools/passive_foot_study.py): docs/passive_foot.md's block is rendered from
tests/data/passive_foot_study.json, and each subject's best design exists exactly when the study found one."""

from __future__ import annotations

import json
from pathlib import Path

from tests.tools import load_tool

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    return load_tool("passive_foot_study")


def test_the_docs_block_is_the_json() -> None:
    assert _tool().main(["--check"]) == 0


def test_a_best_design_exists_exactly_where_the_study_found_one() -> None:
    data = json.loads((ROOT / "tests" / "data" / "passive_foot_study.json").read_text())
    for subject, entry in data["subjects"].items():
        path = ROOT / "designs" / "passive_foot" / f"{subject}.yaml"
        assert path.is_file() == (entry["best"] is not None or entry["closest"] is not None), subject
        if entry["best"] is None:
            assert "no design of the\n# study is stable and feasible" in path.read_text(), subject
            assert entry["closest"]["broken"], subject
            assert entry["rollover_blend_off"]["smallest_stable_feasible"] is None
            assert entry["rollover_blend_0.6"]["smallest_stable_feasible"] is None
