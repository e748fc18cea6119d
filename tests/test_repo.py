"""The repository's promises: the README's two commands, CI running exactly the README's test command, and a
repository that explains itself (no reference to documents outside it; docs/model.md references that resolve)."""

from __future__ import annotations

import re
from pathlib import Path

from tests.tools import readme_design_block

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


OUTSIDE_REFERENCE = re.compile(r"\bspec (section )?\d|\bspec\ssection|\bthe\sspec's|\.\./shared")
"""A reference to a document outside the repository: the model specification prosim was written from (its place
is docs/model.md now) or the shared folder beside the repository."""
SELF_EXPLAINING = ("prosim", "tests", "tools", "docs")
KEPT = {
    ("prosim/config/sweep.py", "relative to the spec's folder or absolute"),
}
"""Known exceptions, each a string literal that reaches users as it is and so is changed by its module's owner,
not by a documentation pass: the sweep spec's own folder in sweep.py (no outside document). Remove an entry when
its string is fixed."""


def _text_files():
    for folder in SELF_EXPLAINING:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                try:
                    yield path, path.read_text(encoding="utf-8")
                except UnicodeDecodeError:  # binary data (PNG, C3D, NPZ)
                    continue


def test_no_file_refers_to_documents_outside_the_repository():
    found, kept = [], set()
    for path, text in _text_files():
        name = path.relative_to(ROOT).as_posix()
        if name == "tests/test_repo.py":  # this file names the exceptions
            continue
        for number, line in enumerate(text.splitlines(), start=1):
            if not OUTSIDE_REFERENCE.search(line):
                continue
            exception = next(((f, s) for f, s in KEPT if f == name and s in line), None)
            if exception is None:
                found.append(f"{name}:{number}: {line.strip()}")
            else:
                kept.add(exception)
    assert not found, "refer to docs/model.md sections instead:\n" + "\n".join(found)
    assert kept == KEPT, f"fixed, remove from KEPT: {sorted(KEPT - kept)}"


def test_every_reference_to_docs_model_md_names_one_of_its_sections():
    model = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    sections = set(re.findall(r"^#{2,3} (\d+(?:\.\d+)?)\.? ", model, flags=re.MULTILINE))
    assert {str(n) for n in range(1, 13)} <= sections, "docs/model.md has its twelve numbered sections"
    reference = re.compile(r"docs/model\.md(?:'s)? (?:sections? )?(\d+(?:\.\d+)?)")
    missing = [
        f"{path.relative_to(ROOT).as_posix()}: section {n}"
        for path, text in _text_files()
        for n in reference.findall(text)
        if n.rstrip(".") not in sections
    ]
    assert not missing, missing


def test_the_readmes_design_file_is_walking_s1_written_out_and_walks(tmp_path):
    """The README's "A design file" block, saved as a file: valid, the same design as designs/walking/S1.yaml
    field for field (its segments the subject's own), and stable as the README says (its earlier block fell)."""
    import yaml

    from prosim.analysis.run import simulate_design
    from prosim.config import resolve_design

    block = readme_design_block()
    path = tmp_path / "readme_design.yaml"
    path.write_text(block)
    assert yaml.safe_load(block)["subject"] == "S1"
    shipped = resolve_design(ROOT / "designs" / "walking" / "S1.yaml")
    readme = resolve_design(path)
    mine, theirs = readme.design.prosthesis, shipped.design.prosthesis
    assert mine is not None and theirs is not None
    assert (mine.thigh, mine.shank) == (shipped.subject.segments.thigh, shipped.subject.segments.shank)
    assert (mine.ankle, mine.knee, mine.foot) == (theirs.ankle, theirs.knee, theirs.foot)
    assert readme.design.controller == shipped.design.controller and readme.design.limits == shipped.design.limits
    run = simulate_design(readme, metrics=False)
    assert run.record.verdict == "stable"
    assert run.record.spectral_radius == simulate_design(shipped, metrics=False).record.spectral_radius
