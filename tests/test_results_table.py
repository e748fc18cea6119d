"""The README's and docs' result tables come from tools/results_table.py and agree with the designs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.tools import load_tool

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    return load_tool("results_table")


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


def test_the_stored_numbers_are_rounded_once_as_the_tables_print_them():
    """Each stored number is the run's value rounded to the digits printed (``FORMATS``), so printing it again
    changes nothing; a value rounded twice could print another last digit than the command does."""
    tool = _tool()
    assert tool.rounded(2.8498, "peak_torque") == 2.8, "once: 2.8, not 2.85 then 2.9"
    assert tool.rounded(-0.9248, "min_fz_body_weights") == -0.92
    data = json.loads(tool.DATA.read_text())

    def check(key: str, value: float | None, where: str) -> None:
        if value is not None:
            assert float(format(value, tool.FORMATS[key])) == value, f"{where}: {key} = {value!r}"

    for row in data["designs"]:
        for key in tool.FORMATS:
            if key != "peak_torque":
                check(key, row.get(key), row["design"])
        for peaks in ("peak_torque_Nm_per_kg", "peak_torque_outside_Nm_per_kg"):
            for joint, value in (row.get(peaks) or {}).items():
                check("peak_torque", value, f"{row['design']} {peaks}.{joint}")


@pytest.mark.slow
def test_the_stored_results_are_what_the_designs_give_now():
    """Every shipped design run again: the same verdicts and numbers (as rounded in the JSON)."""
    tool = _tool()
    stored = {r["design"]: r for r in json.loads(tool.DATA.read_text())["designs"]}
    for path in tool.shipped_designs():
        row = tool.design_row(path)
        assert row == stored[row["design"]], row["design"]
    assert tool.terminal_text() == json.loads(tool.DATA.read_text())["terminal"], "the README's terminal example"
