"""How accurate the reported dominant eigenvalue is (tools/eigen_accuracy.py): docs/model.md's block is rendered
from tests/data/eigen_accuracy.json, and the JSON's rows are what the tool measures."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.tools import load_tool

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    return load_tool("eigen_accuracy")


def _data() -> dict:
    return json.loads((ROOT / "tests" / "data" / "eigen_accuracy.json").read_text())


def test_the_docs_block_is_the_json() -> None:
    assert _tool().main(["--check"]) == 0


def test_the_paper_walkers_eigenvalues_are_good_to_1e_7_and_every_shipped_design_is_measured() -> None:
    """The claim docs/model.md makes of the point-foot walkers, on the JSON; and no shipped design with an orbit
    is left out (the designs of the five folders, by name)."""
    rows = {r["design"]: r for r in _data()["shipped"]}
    for name in ("H1", "H2", "H3", "H4", "P1", "P2", "P3", "P4"):
        assert rows[f"paper/{name}"]["integration"] < 1e-7 and rows[f"paper/{name}"]["path"] < 1e-7, name
    assert {"walking/S1", "examples/rollover_under_ankle_S1", "passive_foot/S1"} <= set(rows)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper/H1", "walking/S1"])
def test_the_json_is_what_the_tool_measures(name: str) -> None:
    """Recomputed here: the same modulus to 1e-9; the integration and path errors within a factor 3 or 1e-10 (they
    are differences of nearly equal numbers at the noise)."""
    from prosim.analysis.run import simulate_design
    from prosim.config import resolve_design

    expected = {r["design"]: r for r in _data()["shipped"]}[name]
    got = _tool().measure(simulate_design(resolve_design(ROOT / "designs" / f"{name}.yaml"), metrics=False))
    assert abs(got["modulus"] - expected["modulus"]) < 1e-9
    for key in ("integration", "path"):
        assert got[key] <= 3 * expected[key] + 1e-10 and expected[key] <= 3 * got[key] + 1e-10, (key, got, expected)
