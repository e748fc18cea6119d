"""The repository's promises: the README's two commands, and CI running exactly the README's test command."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text().splitlines()
    start = text.index("```bash")
    end = text.index("```", start + 1)
    return text[start + 1 : end]


def test_readme_opens_with_exactly_two_setup_commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert lines[0].startswith("# ") and lines[2] == "```bash", "the set-up commands come first"
    commands = _readme_commands()
    assert len(commands) == 2
    assert "prosim simulate designs/" in commands[0] and "pytest" in commands[1]
    design = commands[0].split("prosim simulate ")[1].split()[0]
    assert (ROOT / design).exists(), design


def test_ci_runs_the_readme_test_command_verbatim():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert _readme_commands()[1] in ci
