"""Run folders shared by the figure and report tests, simulated once per test session.

- ``healthy_run``: designs/paper/H1.yaml (one domain, stable; about 8 s);
- ``prosthetic_run``: designs/paper/P1.yaml started at its fixed point (docs/model.md section 10.2), so Newton
  converges at once and only the eigenvalues' finite differences cost time;
- ``failed_run``: designs/paper-as-printed/P1.yaml (the paper as printed; falls back in PR).

Each is written with :func:`prosim.render.run_folder.write_run` and never touched afterwards: a test that
draws figures copies the folder first (``run_copy``). Drawing a folder's figures costs about a second, so
``drawn_runs`` draws each of the three once, for the figure tests and the report (which embeds a folder's
figures as they are); ``drawn_copy`` gives a test its own copy of one.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from prosim.analysis.run import simulate_design
from prosim.config import parse_design, resolve, resolve_design
from prosim.render.figures import write_figures
from prosim.render.run_folder import write_run

DESIGNS = Path(__file__).resolve().parents[1] / "designs"

#: P1's fixed point (docs/model.md section 10.2), as the prosthetic run's initial guess.
P1_GUESS = {
    "q": [-0.374952, -0.149106, -2.354013, -0.312116],
    "dq": [8.298474, -15.351593, 5.364306, -5.443827],
}


def _write(resolved, out: Path) -> Path:
    write_run(simulate_design(resolved), out)
    return out


@pytest.fixture(scope="session")
def healthy_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A stable healthy run folder (H1)."""
    return _write(resolve_design(DESIGNS / "paper" / "H1.yaml"), tmp_path_factory.mktemp("runs") / "H1")


@pytest.fixture(scope="session")
def prosthetic_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A stable prosthetic run folder (P1, started at its fixed point)."""
    path = DESIGNS / "paper" / "P1.yaml"
    data = resolve_design(path).design.model_dump(mode="json")
    data["initial_guess"] = P1_GUESS
    resolved = resolve(parse_design(data, str(path)), path)
    return _write(resolved, tmp_path_factory.mktemp("runs") / "P1")


@pytest.fixture(scope="session")
def failed_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A run folder that falls (the paper as printed, P1: fell_back in PR)."""
    path = DESIGNS / "paper-as-printed" / "P1.yaml"
    return _write(resolve_design(path), tmp_path_factory.mktemp("runs") / "P1-as-printed")


@pytest.fixture
def run_copy(tmp_path: Path) -> Callable[[Path], Path]:
    """Copy a session run folder into this test's tmp_path (so drawing figures leaves the original alone)."""

    def copy(run_dir: Path) -> Path:
        return Path(shutil.copytree(run_dir, tmp_path / run_dir.name))

    return copy


@pytest.fixture(scope="session")
def drawn_runs(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], tuple]:
    """``drawn_runs(name)``: a copy of the session run folder of that fixture name (e.g. ``"prosthetic_run"``)
    with its figures drawn, and the files ``write_figures`` returned. Each is drawn once, on first use, and never
    touched afterwards (use ``drawn_copy``)."""
    base = tmp_path_factory.mktemp("drawn")
    drawn: dict[str, tuple[Path, list[Path]]] = {}

    def get(name: str) -> tuple[Path, list[Path]]:
        if name not in drawn:
            run_dir = request.getfixturevalue(name)
            folder = Path(shutil.copytree(run_dir, base / run_dir.name))
            drawn[name] = (folder, write_figures(folder))
        return drawn[name]

    return get


@pytest.fixture
def drawn_copy(drawn_runs: Callable[[str], tuple], tmp_path: Path) -> Callable[[str], Path]:
    """Copy a drawn run folder (by its fixture name, e.g. ``"prosthetic_run"``) into this test's tmp_path."""

    def copy(name: str) -> Path:
        folder = drawn_runs(name)[0]
        return Path(shutil.copytree(folder, tmp_path / folder.name))

    return copy
