"""The figures of a run folder: every file written, PNGs of a sane size, and the content of each Figure.

Checked for content (axes, labels with units, the prosthesis red, the fall marked), never pixel by pixel
(style.md rule 9).
"""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from prosim.errors import DesignError
from prosim.render import figures, parallel
from prosim.render.figures import (
    FIGURE_NAMES,
    eigenvalues_figure,
    outputs_figure,
    phase_figure,
    tiles_figure,
    torques_figure,
    write_figures,
)
from prosim.render.run_folder import load_run
from prosim.render.style import (
    FALL_COLOR,
    PROSTHESIS_COLOR,
    Margins,
    figure_style,
    fixed_subplots,
    new_figure,
    subplot_params,
)
from tests import tolerances as tol

pytestmark = pytest.mark.images

RUNS = ("healthy_run", "prosthetic_run", "failed_run")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_size(path: Path) -> tuple[int, int]:
    """Width and height (px) from a PNG's IHDR chunk."""
    head = path.read_bytes()[:24]
    assert head[:8] == PNG_SIGNATURE, f"{path} is not a PNG"
    assert head[12:16] == b"IHDR", f"{path}: no IHDR chunk first"
    return struct.unpack(">II", head[16:24])


def red_lines(fig: Figure) -> list:
    return [line for ax in fig.axes for line in ax.lines if to_hex(line.get_color()) == PROSTHESIS_COLOR]


def all_labels(fig: Figure) -> list[str]:
    return [ax.get_xlabel() for ax in fig.axes] + [ax.get_ylabel() for ax in fig.axes]


def all_texts(fig: Figure) -> list[str]:
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    for legend in fig.legends:
        texts += [t.get_text() for t in legend.get_texts()]
    return texts


@pytest.fixture(params=RUNS)
def any_run(request) -> Path:
    return request.getfixturevalue(request.param)


# ----------------------------------------------------------------------------------------------------
# Files


@pytest.mark.slow  # saving a run's PNGs takes 2-5 s; the quick loop checks the figures' content unsaved
@pytest.mark.parametrize("name", RUNS)
def test_write_figures_writes_every_png_at_a_printable_size(name, drawn_runs):
    run_dir, written = drawn_runs(name)  # write_figures on a copy of the run folder, once a session
    periodic = load_run(run_dir).result.contact != ()  # the contact figure needs an orbit's contact forces
    assert [p.name for p in written] == [f"{n}.png" for n in FIGURE_NAMES if n != "contact" or periodic]
    for path in written:
        assert path.parent == run_dir / "figures" and path.is_file()
        width, height = png_size(path)
        assert 600 <= width <= 3000, f"{path.name}: width {width} px"
        assert 200 <= height <= 3000, f"{path.name}: height {height} px"
        assert path.stat().st_size > 5_000, f"{path.name}: suspiciously small ({path.stat().st_size} bytes)"


@pytest.mark.slow
def test_write_figures_with_gif_adds_an_animation(prosthetic_run, run_copy):
    from PIL import Image  # pillow ships with matplotlib

    run_dir = run_copy(prosthetic_run)
    written = write_figures(run_dir, gif=True)
    gif = run_dir / "figures" / "walking.gif"
    assert written[-1] == gif
    assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    with Image.open(gif) as image:
        assert image.n_frames > 30, "three periods at 25 frames per second"
        assert 400 <= image.size[0] <= 1200


def test_write_figures_without_a_trajectory_draws_only_the_eigenvalues(prosthetic_run, run_copy):
    run_dir = run_copy(prosthetic_run)
    (run_dir / "trajectory.npz").unlink()
    assert [p.name for p in write_figures(run_dir)] == ["eigenvalues.png"]


@pytest.mark.slow
def test_write_figures_into_another_folder(healthy_run, run_copy, tmp_path):
    run_dir = run_copy(healthy_run)
    written = write_figures(run_dir, out=tmp_path / "elsewhere")
    assert all(p.parent == tmp_path / "elsewhere" for p in written)
    assert not (run_dir / "figures").exists()


def test_a_folder_without_result_json_is_a_design_error(tmp_path):
    (tmp_path / "not-a-run").mkdir()
    with pytest.raises(DesignError, match=r"not-a-run.*result\.json"):
        write_figures(tmp_path / "not-a-run")
    with pytest.raises(DesignError, match="no-such-folder"):
        load_run(tmp_path / "no-such-folder")


def test_a_broken_result_json_is_a_design_error(tmp_path):
    (tmp_path / "result.json").write_text("{not json")
    with pytest.raises(DesignError, match="result.json"):
        load_run(tmp_path)


@pytest.mark.slow
def test_drawing_in_parallel_writes_the_same_bytes(prosthetic_run, run_copy, tmp_path):
    run_dir = run_copy(prosthetic_run)
    serial = write_figures(run_dir, out=tmp_path / "serial", workers=1)
    parallel = write_figures(run_dir, out=tmp_path / "parallel", workers=2)
    assert [p.name for p in parallel] == [p.name for p in serial]
    for a, b in zip(serial, parallel, strict=True):
        assert a.read_bytes() == b.read_bytes(), f"{a.name} differs drawn in a helper process"


@pytest.mark.slow
def test_prestarted_helpers_write_the_same_bytes_and_a_dead_one_leaves_all_to_this_process(
    prosthetic_run, run_copy, tmp_path
):
    """``prosim simulate``'s helpers, forked before the run: the same files as ``write_figures`` here; if one
    of them has died before its job, every figure is drawn here (the same bytes again)."""
    from prosim.render.figure_helpers import finish_figures, start_figure_helpers

    here = write_figures(run_copy(prosthetic_run), workers=1)
    expected = {p.name: p.read_bytes() for p in here}
    for kill in (False, True):
        run_dir = Path(shutil.copytree(prosthetic_run, tmp_path / f"kill-{kill}"))
        helpers = start_figure_helpers()
        assert helpers.workers == min(2, os.cpu_count() or 1)
        if kill:  # the first helper, which imports the drawing code and forks the others
            victim = helpers._process
            assert victim is not None
            victim.kill()
            victim.join()
        paths = finish_figures(helpers, run_dir)
        assert [p.name for p in paths] == list(expected), f"kill={kill}"
        for path in paths:
            assert path.parent == run_dir / "figures"
            assert path.read_bytes() == expected[path.name], f"{path.name} (kill={kill})"


def test_share_out_balances_the_figures_and_keeps_their_order():
    groups = parallel.share_out(FIGURE_NAMES, 2, figures.DRAW_COST)
    assert sorted(n for g in groups for n in g) == sorted(FIGURE_NAMES)
    for group in groups:
        assert group == [n for n in FIGURE_NAMES if n in group], "each share in the figures' order"
    cost = [sum(figures.DRAW_COST[n] for n in g) for g in groups]
    assert max(cost) - min(cost) <= max(figures.DRAW_COST[n] for n in FIGURE_NAMES)
    assert parallel.share_out(["eigenvalues"], 2, figures.DRAW_COST) == [["eigenvalues"]], "no empty share"
    assert parallel.share_out(FIGURE_NAMES, 1, figures.DRAW_COST) == [list(FIGURE_NAMES)]


def test_a_failing_helper_process_leaves_its_share_to_this_one(tmp_path):
    parent = os.getpid()

    def write(name: str) -> Path:
        if os.getpid() != parent:
            raise RuntimeError("a helper fails")
        return tmp_path / name

    names = list(FIGURE_NAMES)
    assert parallel.draw_in_parallel(write, names, 2, figures.DRAW_COST) == [tmp_path / n for n in names]


PROBE = """
import os


def prepare():
    os.environ["PROSIM_PROBE"] = f"prepared in {os.getpid()}"


def fail():
    raise RuntimeError("prepare fails")


def report(k, n):
    return [os.environ.get("PROSIM_PROBE"), os.getpid()]
"""


@pytest.mark.skipif(not parallel._can_fork(), reason="the helpers are forked (Linux)")
def test_prestarted_helpers_run_prepare_once_before_the_fork_and_go_on_if_it_fails(tmp_path, monkeypatch):
    """``Prestarted``'s ``prepare`` runs once, in the first helper, before it forks the others: every helper then
    holds what it set (here an environment variable naming the process that set it); a ``prepare`` that fails
    leaves the helpers working without it."""
    (tmp_path / "prosim_probe.py").write_text(PROBE)
    monkeypatch.syspath_prepend(str(tmp_path))
    with parallel.Prestarted(2, "prosim_probe:report", "prosim_probe:prepare") as helpers:
        answers = helpers.run()
    assert all(a is not None for a in answers)
    (first_value, first_pid), (second_value, second_pid) = answers  # type: ignore[misc]
    assert first_pid != second_pid and os.getpid() not in (first_pid, second_pid)
    assert first_value == second_value == f"prepared in {first_pid}", "set once, by the first helper, before the fork"
    with parallel.Prestarted(2, "prosim_probe:report", "prosim_probe:fail") as helpers:
        answers = helpers.run()
    assert [a[0] if a else "no answer" for a in answers] == [None, None], "without prepare's work, still answering"


def test_saved_pngs_hold_the_pixels_of_pillows_default_level(tmp_path):
    """``save_figure``'s fast zlib level (``PNG_COMPRESS_LEVEL``) is lossless: its file decodes to exactly the
    pixels of the same figure saved at Pillow's default level."""
    from PIL import Image

    from prosim.render.style import DPI, PNG_COMPRESS_LEVEL, figure_style, new_figure, save_figure

    assert 0 <= PNG_COMPRESS_LEVEL <= 9
    with figure_style():
        fig = new_figure(2.0, 1.5, layout="fixed")
        ax = fig.add_subplot()
        ax.plot([0.0, 1.0, 2.0], [1.0, -1.0, 0.5], color="#d62728")
        ax.set_xlabel("τ (s)")
        fig.savefig(tmp_path / "default.png", dpi=DPI, format="png")
    save_figure(fig, tmp_path / "fast.png")
    with Image.open(tmp_path / "fast.png") as fast, Image.open(tmp_path / "default.png") as default:
        assert fast.size == default.size
        np.testing.assert_array_equal(np.asarray(fast), np.asarray(default))


def test_an_error_drawing_a_figure_is_raised_in_this_process():
    def write(name: str) -> Path:
        raise DesignError(f"cannot draw {name}")

    with pytest.raises(DesignError, match="cannot draw"):
        parallel.draw_in_parallel(write, list(FIGURE_NAMES), 2, figures.DRAW_COST)


# ----------------------------------------------------------------------------------------------------
# Fixed layouts


def test_fixed_subplots_put_the_axes_where_the_margins_say():
    margins = Margins(left=0.5, right=0.1, bottom=0.4, top=0.3, wspace=0.55, hspace=0.45)
    width, height = 3.5, 3.3
    with figure_style():
        fig = new_figure(width, height, layout="fixed")
        axes = fixed_subplots(fig, 2, 3, margins)
    assert axes.shape == (2, 3) and fig.get_layout_engine() is None
    box = np.array([[ax.get_position().bounds for ax in row] for row in axes]) * [width, height, width, height]
    axes_width = (width - 0.5 - 0.1 - 2 * 0.55) / 3
    axes_height = (height - 0.4 - 0.3 - 0.45) / 2
    np.testing.assert_allclose(box[..., 2], axes_width, rtol=0, atol=tol.ALGEBRA, err_msg="each axes' width (in)")
    np.testing.assert_allclose(box[..., 3], axes_height, rtol=0, atol=tol.ALGEBRA, err_msg="each axes' height (in)")
    np.testing.assert_allclose(box[:, 0, 0], 0.5, rtol=0, atol=tol.ALGEBRA, err_msg="left margin (in)")
    np.testing.assert_allclose(box[:, -1, 0] + axes_width, width - 0.1, rtol=0, atol=tol.ALGEBRA, err_msg="right")
    np.testing.assert_allclose(box[-1, :, 1], 0.4, rtol=0, atol=tol.ALGEBRA, err_msg="bottom margin (in)")
    np.testing.assert_allclose(box[0, :, 1] + axes_height, height - 0.3, rtol=0, atol=tol.ALGEBRA, err_msg="top")
    np.testing.assert_allclose(
        box[0, 1, 0] - (box[0, 0, 0] + axes_width), 0.55, rtol=0, atol=tol.ALGEBRA, err_msg="space between columns (in)"
    )
    np.testing.assert_allclose(
        box[0, 0, 1] - (box[1, 0, 1] + axes_height), 0.45, rtol=0, atol=tol.ALGEBRA, err_msg="space between rows (in)"
    )


def test_margins_that_leave_no_room_are_refused():
    with pytest.raises(ValueError, match="no room"):
        subplot_params(2.0, 2.0, 1, 2, Margins(left=1.0, right=1.0, bottom=0.1, top=0.1))


def test_run_figures_use_fixed_layouts(any_run):
    """Constrained layout measures every label at saving, about half of a figure's time (issue 13)."""
    run = load_run(any_run)
    for name, build in figures.BUILDERS.items():
        if name == "contact" and not figures.has_contact(run):
            continue
        assert build(run).get_layout_engine() is None, f"{name}: a layout engine"


# ----------------------------------------------------------------------------------------------------
# Content of each figure


def test_tiles_one_row_per_domain_prosthesis_red_only_with_a_prosthesis(healthy_run, prosthetic_run):
    healthy, prosthetic = load_run(healthy_run), load_run(prosthetic_run)
    fig_h, fig_p = tiles_figure(healthy), tiles_figure(prosthetic)
    assert len(fig_h.axes) == 1 and len(fig_p.axes) == 2
    assert not red_lines(fig_h), "a healthy walker has no prosthesis"
    assert red_lines(fig_p), "the prosthesis is drawn red"
    for fig in (fig_h, fig_p):
        for ax in fig.axes:
            feet = [line for line in ax.lines if line.get_marker() == "^"]
            assert len(feet) == figures.TILES_PER_ROW, "each tile marks its stance foot"
            ground = [
                line
                for line in ax.lines
                if np.allclose(line.get_ydata(), 0.0) and line.get_marker() in ("None", "", None)
            ]
            assert ground, "the ground is drawn"
    # every colour a prosthetic walker's legs are drawn in has its legend entry
    legend = {to_hex(h.get_color()): h.get_label() for h in fig_p.legends[0].legend_handles}
    drawn = {to_hex(line.get_color()) for ax in fig_p.axes for line in ax.lines if line.get_linewidth() >= 1.5}
    assert drawn <= set(legend), (drawn, legend)
    assert set(legend.values()) == {"prosthesis", "human leg, standing", "human leg, swinging"}


def test_tiles_red_leg_is_the_swing_leg_in_hu_and_the_stance_leg_in_pr(prosthetic_run):
    fig = tiles_figure(load_run(prosthetic_run))
    hu, pr = fig.axes

    # each stick: the swing leg (3 points: hip, knee, foot), then the stance leg (foot, knee, hip)
    def red_legs(ax):
        return [ln for ln in ax.lines if to_hex(ln.get_color()) == PROSTHESIS_COLOR and len(ln.get_xdata()) == 3]

    hu_red, pr_red = red_legs(hu), red_legs(pr)
    assert len(hu_red) == len(pr_red) == figures.TILES_PER_ROW
    assert all(abs(line.get_ydata()[0]) < 1e-9 for line in pr_red), "PR: the red leg stands on the ground"
    assert all(line.get_ydata()[0] > 0.6 for line in hu_red), "HU: the red leg hangs from the hip"


def test_tiles_of_a_fall_mark_the_fall(failed_run):
    fig = tiles_figure(load_run(failed_run))
    last = fig.axes[-1]
    crosses = [line for line in last.lines if line.get_marker() == "x" and to_hex(line.get_color()) == FALL_COLOR]
    assert len(crosses) == 1
    assert "falls: fell_back" in all_texts(fig)


def test_phase_portraits_four_joints_with_units_impacts_and_fixed_point(any_run, request):
    run = load_run(any_run)
    fig = phase_figure(run)
    assert len(fig.axes) == 4
    for i, ax in enumerate(fig.axes):
        assert ax.get_xlabel().endswith("(rad)") and f"q_{i}" in ax.get_xlabel()
        assert ax.get_ylabel().endswith("(rad/s)")
    n_segments = len(np.unique(run.trajectory["segment"]))
    periodic = run.result.fixed_point is not None
    impacts = n_segments - 1 + (1 if periodic else 0)
    for ax in fig.axes:
        dashed = [line for line in ax.lines if line.get_linestyle() not in ("-", "None") and len(line.get_xdata()) == 2]
        assert len(dashed) == impacts, "each impact a dashed jump"
        fixed = [line for line in ax.lines if line.get_marker() == "o"]
        assert len(fixed) == (1 if periodic else 0)
        crosses = [line for line in ax.lines if line.get_marker() == "x"]
        assert len(crosses) == (1 if run.fell else 0)


def test_phase_fixed_point_is_the_result_fixed_point(prosthetic_run):
    run = load_run(prosthetic_run)
    fig = phase_figure(run)
    q, dq = run.result.fixed_point.q, run.result.fixed_point.dq
    for i, ax in enumerate(fig.axes):
        (marker,) = [line for line in ax.lines if line.get_marker() == "o"]
        np.testing.assert_allclose(
            [marker.get_xdata()[0], marker.get_ydata()[0]],
            [q[i], dq[i]],
            rtol=0,
            atol=1e-12,
            err_msg="the marked fixed point",
        )


def test_outputs_rows_domains_columns_outputs_with_units(healthy_run, prosthetic_run):
    for run_dir, domains in ((healthy_run, 1), (prosthetic_run, 2)):
        fig = outputs_figure(load_run(run_dir))
        assert len(fig.axes) == 4 * domains
        units = ["(m/s)", "(rad)", "(-)", "(rad)"] * domains
        for ax, unit in zip(fig.axes, units, strict=True):
            assert ax.get_ylabel().endswith(unit), ax.get_ylabel()
            assert ax.get_xlabel().endswith("(s)")
            styles = {line.get_linestyle() for line in ax.lines}
            assert {"-", "--"} <= styles, "actual solid, desired dashed"


def test_outputs_prosthetic_knee_red_in_its_column(prosthetic_run, healthy_run):
    fig = outputs_figure(load_run(prosthetic_run))
    red = [k for k, ax in enumerate(fig.axes) if any(to_hex(line.get_color()) == PROSTHESIS_COLOR for line in ax.lines)]
    assert red == [3, 5], "HU: the swing knee is the prosthesis; PR: the stance knee"
    assert not red_lines(outputs_figure(load_run(healthy_run)))


def test_torques_four_panels_in_n_m_prosthetic_joints_red(healthy_run, prosthetic_run):
    fig_h, fig_p = torques_figure(load_run(healthy_run)), torques_figure(load_run(prosthetic_run))
    for fig in (fig_h, fig_p):
        assert len(fig.axes) == 4
        assert all("(N m)" in ax.get_ylabel() for ax in fig.axes)
        assert fig.axes[-1].get_xlabel() == "time (s)"
    assert not red_lines(fig_h)
    fig_p.canvas.draw()  # the labels line up in one column, whatever each panel's tick labels (-500 against 0)
    assert len({round(ax.yaxis.label.get_window_extent().x0, 1) for ax in fig_p.axes}) == 1
    red_panels = [k for k, ax in enumerate(fig_p.axes) for line in ax.lines if line in red_lines(fig_p)]
    assert red_panels == [0, 1, 3], "PR: the prosthetic ankle and stance knee; HU: the prosthetic swing knee"


def test_contact_figure_draws_the_swing_foot_and_marks_where_it_goes_too_deep(healthy_run, prosthetic_run):
    """H1's swing foot passes 2.1 cm below the ground (limit 1 cm, foot_through_ground): the fourth panel draws
    its height in cm against the ground and the limit, and marks the violation's deepest point; P1's stays
    above the limit, unmarked."""
    from prosim.render.contact_figure import contact_figure

    run = load_run(healthy_run)
    fig = contact_figure(run)
    assert len(fig.axes) == 4 and fig.axes[3].get_ylabel() == "swing foot height\n(cm, limit -1)"
    curve, marker = fig.axes[3].lines[0], fig.axes[3].lines[-1]
    assert run.trajectory is not None
    np.testing.assert_array_equal(curve.get_ydata(), 100 * run.trajectory["contact_swing_height"])
    (through,) = [v for v in run.result.violations if v.code == "foot_through_ground"]
    assert marker.get_marker() == "x"
    np.testing.assert_allclose([marker.get_xdata()[0], marker.get_ydata()[0]], [through.time, -100 * through.value])
    assert min(curve.get_ydata()) == pytest.approx(-100 * through.value)  # the deepest point is on the curve
    p1_run = load_run(prosthetic_run)
    p1 = contact_figure(p1_run)
    assert not [line for line in p1.axes[3].lines if line.get_marker() == "x"]
    # a violation in P1's second step (PR) is marked at that step's start on the period's time axis plus its time
    from dataclasses import replace

    from prosim.analysis.record import Violation

    assert p1_run.trajectory is not None and [s.domain for s in p1_run.result.steps] == ["HU", "PR"]
    deep = Violation(code="foot_through_ground", domain="PR", time=0.05, value=0.02, limit=0.01, units="m")
    marked = contact_figure(replace(p1_run, result=replace(p1_run.result, violations=(deep,))))
    (x_mark,) = [line for line in marked.axes[3].lines if line.get_marker() == "x"]
    t, k = p1_run.trajectory["contact_time"], p1_run.trajectory["contact_segment"]
    pr_start = float(t[k == 1][0])
    assert pr_start > 0.1, "PR starts after HU's step"
    np.testing.assert_allclose([x_mark.get_xdata()[0], x_mark.get_ydata()[0]], [pr_start + 0.05, -2.0])


def test_torques_red_curves_are_the_prosthetic_joints_torques(prosthetic_run):
    """The red curves in the knee panels are prosthetic_knee_torque, HU then PR; the one in the ankle panel is the
    passive prosthetic ankle's (zero) torque in PR."""
    run = load_run(prosthetic_run)
    fig = torques_figure(run)
    ankle, stance_knee, _, swing_knee = fig.axes
    red = red_lines(fig)
    knee = [line for ax in (stance_knee, swing_knee) for line in ax.lines if line in red]
    drawn = np.concatenate([line.get_ydata() for line in sorted(knee, key=lambda ln: ln.get_xdata()[0])])
    pk = run.trajectory["prosthetic_knee_torque"]
    np.testing.assert_allclose(drawn, pk, rtol=0, atol=1e-9, err_msg="the red knee curves are prosthetic_knee_torque")
    (ankle_line,) = [line for line in ankle.lines if line in red]
    np.testing.assert_allclose(ankle_line.get_ydata(), 0.0, rtol=0, atol=1e-12, err_msg="passive prosthetic ankle")


def test_eigenvalues_on_the_unit_circle_dominant_annotated(prosthetic_run):
    run = load_run(prosthetic_run)
    fig = eigenvalues_figure(run)
    plane = fig.axes[0]
    assert plane.get_aspect() == 1.0, "equal aspect"
    circle = max(plane.lines, key=lambda line: len(line.get_xdata()))
    np.testing.assert_allclose(
        np.hypot(circle.get_xdata(), circle.get_ydata()), 1.0, rtol=0, atol=1e-12, err_msg="the unit circle"
    )
    assert any(f"{run.result.spectral_radius:.3f}" in t for t in all_texts(fig))
    assert "Re" in plane.get_xlabel() and "Im" in plane.get_ylabel()


def test_eigenvalues_of_a_fall_say_no_orbit(failed_run):
    fig = eigenvalues_figure(load_run(failed_run))
    assert len(fig.axes) == 1
    assert any("no orbit" in t for t in all_texts(fig))


def test_figures_of_a_fall_draw_the_run_until_the_fall(failed_run):
    run = load_run(failed_run)
    for build in (outputs_figure, torques_figure):
        fig = build(run)
        crosses = [line for ax in fig.axes for line in ax.lines if line.get_marker() == "x"]
        assert crosses, f"{build.__name__}: the fall is marked"
        assert "falls: fell_back" in all_texts(fig)


def test_result_is_read_from_the_files_only(prosthetic_run, run_copy):
    """Editing result.json changes the figure: nothing is recomputed."""
    run_dir = run_copy(prosthetic_run)
    doc = json.loads((run_dir / "result.json").read_text())
    doc["eigenvalues"] = [[0.5, 0.5], [0.1, 0.0]]
    (run_dir / "result.json").write_text(json.dumps(doc))
    fig = eigenvalues_figure(load_run(run_dir))
    assert any(f"{abs(complex(0.5, 0.5)):.3f}" in t for t in all_texts(fig))


def test_building_figures_leaves_matplotlib_settings_alone(prosthetic_run):
    before = dict(matplotlib.rcParams)
    figures.phase_figure(load_run(prosthetic_run))
    assert dict(matplotlib.rcParams) == before


@pytest.mark.slow
def test_the_render_layer_never_imports_pyplot(healthy_run):
    code = (
        "import sys; from pathlib import Path; import prosim.render.report; "
        "import prosim.render.figures as f; "
        f"f.eigenvalues_figure(f.load_run(Path({str(healthy_run)!r}))); "
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


@pytest.mark.slow
def test_a_run_without_an_orbit_draws_without_a_fixed_point(prosthetic_run, run_copy):
    """verdict no_orbit (Newton failed): the last trajectory is drawn, no fixed point, no eigenvalues."""
    run_dir = run_copy(prosthetic_run)
    doc = json.loads((run_dir / "result.json").read_text())
    doc.update(
        verdict="no_orbit",
        reason="newton_failed",
        fixed_point=None,
        eigenvalues=[],
        steps=[],
        spectral_radius=None,
    )
    (run_dir / "result.json").write_text(json.dumps(doc))
    written = write_figures(run_dir)
    assert [p.stem for p in written] == list(FIGURE_NAMES)
    run = load_run(run_dir)
    assert not [ln for ax in phase_figure(run).axes for ln in ax.lines if ln.get_marker() == "o"]
    assert any("no orbit" in t for t in all_texts(eigenvalues_figure(run)))


def test_contact_figure_leaves_friction_blank_where_the_ground_would_pull(prosthetic_run):
    """P1's ground would pull on the human stance foot for part of HU: |Fx|/Fz is undefined there (inf in
    trajectory.npz) and the friction panel leaves a gap, not a curve at its top."""
    from prosim.render.contact_figure import FRICTION_TOP, contact_figure

    run = load_run(prosthetic_run)
    assert run.trajectory is not None
    pulled = run.trajectory["contact_fz"] <= 0.0
    assert pulled.any()
    fig = contact_figure(run)
    drawn = np.concatenate([line.get_ydata() for line in fig.axes[1].lines if len(line.get_ydata()) > 2])
    assert np.isnan(drawn).sum() == pulled.sum() and np.nanmax(drawn) <= FRICTION_TOP
