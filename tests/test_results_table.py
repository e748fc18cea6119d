"""The README's and docs' result tables come from tools/results_table.py and agree with the designs."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    spec = importlib.util.spec_from_file_location("results_table", ROOT / "tools" / "results_table.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_results_block_matches_the_stored_results():
    tool = _tool()
    data = json.loads(tool.DATA.read_text())
    assert tool.stale_blocks(data) == [], "run python tools/results_table.py"
    readme = (ROOT / "README.md").read_text()
    assert "<!-- results:designs -->" in readme
    assert {r["design"] for r in data["designs"]} == {str(p.relative_to(ROOT)) for p in tool.shipped_designs()}


def test_a_changed_number_makes_a_block_stale():
    tool = _tool()
    data = json.loads(tool.DATA.read_text())
    data["designs"][0]["verdict"] = "wobbles"
    assert "README.md" in tool.stale_blocks(data)


@pytest.mark.slow
def test_the_stored_results_are_what_the_designs_give_now():
    """Every shipped design run again: the same verdicts and numbers (as rounded in the JSON)."""
    tool = _tool()
    stored = {r["design"]: r for r in json.loads(tool.DATA.read_text())["designs"]}
    for path in tool.shipped_designs():
        row = tool.design_row(path)
        assert row == stored[row["design"]], row["design"]
    assert tool.terminal_text() == json.loads(tool.DATA.read_text())["terminal"], "the README's terminal example"
