"""The repository's tools (tools/*.py, scripts rather than a package) as modules, and the README's design
example, for the tests that check what they say."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]
TOOLS = ROOT / "tools"


def load_tool(name: str) -> ModuleType:
    """``tools/<name>.py``, imported under ``name``."""
    spec = importlib.util.spec_from_file_location(name, TOOLS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def readme_design_block() -> str:
    """The YAML of the README's "A design file" section, as a user would copy it."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## A design file") :]
    start = section.index("```yaml\n") + len("```yaml\n")
    return section[start : section.index("```", start)]
