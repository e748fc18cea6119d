"""The ``prosim`` command: parse, load, call, render, exit code. Only this module prints or exits.

One module on purpose (about 475 lines): the seven commands and what they share (the help's labels, ``--out``'s
checks, the failure path that turns every error into a message and an exit code); each command only parses,
calls the analysis and renders."""

from __future__ import annotations

import functools
import json
import sys
import traceback
from pathlib import Path
from typing import Annotated, Any, Literal, NoReturn

import typer
from rich.console import Console
from rich.markup import escape
from typer.core import TyperCommand, TyperGroup

import prosim
from prosim.errors import DesignError, ProsimError


def _type_label(param: Any, ctx: typer.Context) -> str | None:
    """What the help's type column shows for ``param``: nothing for a flag, a word for a value (never a Python
    type name such as ``<bool>``, ``<str>`` or ``<list[Path]>``)."""
    if getattr(param, "is_flag", False):  # typer's own (vendored) click parameters
        return None
    label = type(param).display_type_rich(param, ctx)
    if label is None:
        return None
    many = label.startswith("<list[")
    if many:
        label = "<" + label[len("<list[") : -len("]>")] + ">"
    label = {"<str>": "<text>", "<Path>": "<path>"}.get(label, label)
    return label + "..." if many else label


class _PlainTypes:
    """Help without Python type names (see :func:`_type_label`), for the app and each command."""

    def get_params(self, ctx: typer.Context) -> list[Any]:
        params: list[Any] = super().get_params(ctx)  # type: ignore[misc]  # a mixin before typer's classes
        for param in params:
            param.display_type_rich = functools.partial(_type_label, param)
        return params


class _Command(_PlainTypes, TyperCommand):  # type: ignore[misc]  # typer's vendored click types its params
    """A typer command whose help shows no Python type names."""


class _Group(_PlainTypes, TyperGroup):  # type: ignore[misc]
    """The typer app's group whose help shows no Python type names."""


app = typer.Typer(
    cls=_Group,
    context_settings={"help_option_names": ["-h", "--help"]},
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Try a powered transfemoral prosthesis on a human-inspired hybrid biped in simulation.",
)
out_console = Console()
err_console = Console(stderr=True)

DesignArg = Annotated[Path, typer.Argument(help="A design YAML file (see `prosim schema`).")]


def _fail(exc: BaseException) -> NoReturn:
    """Print the error without a traceback (its text is never read as markup) and exit with its code."""
    if isinstance(exc, OSError) and not isinstance(exc, ProsimError):  # a file we could not write or read
        exc = DesignError(f"{getattr(exc, 'filename', '') or ''}: {exc.strerror or exc}; check the path")
    if isinstance(exc, ProsimError):
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
        raise typer.Exit(exc.exit_code)
    where = traceback.extract_tb(exc.__traceback__)[-1]
    err_console.print(
        f"[bold red]internal error (a bug in prosim {prosim.__version__}):[/] "
        + escape(
            f"{type(exc).__name__}: {exc} at {where.filename}:{where.lineno}. Please report it "
            "with the design file and this message."
        ),
        highlight=False,
        soft_wrap=True,
    )
    raise typer.Exit(3)


def _note(text: str) -> None:
    """A line for the user on stderr, printed as it is (never read as markup)."""
    err_console.print(text, highlight=False, markup=False, soft_wrap=True)


def _out_file(path: Path) -> Path:
    """``--out`` as a file to write: an existing folder there is bad input, named with the fix."""
    if path.is_dir():
        raise DesignError(f"--out {path}: that is a folder; give the file to write, e.g. {path / 'report.html'}")
    return path


def compile_notice() -> str:
    """The line printed before the engine is built (prosim.simulate.build)."""
    from prosim.simulate.build import BUILD_SECONDS

    return (
        f"building the engine with the C compiler: the first run of this engine version on this machine, about "
        f"{BUILD_SECONDS} s, once; later runs, other checkouts and installs of the same version load it"
    )


def _compile_engine() -> None:
    """Build the compiled engine before the work, announced and with a live spinner and elapsed time, when its
    build is not in the cache; nothing when it loads."""
    import time

    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    from prosim.simulate.engines import compile_forecast, warm_compiled

    if compile_forecast() == "loads":
        return
    _note(compile_notice())
    started = time.perf_counter()
    columns = (SpinnerColumn(), TextColumn("building the engine"), TimeElapsedColumn())
    with Progress(*columns, console=err_console, transient=True):
        warm_compiled()
    err_console.print(f"engine ready in {time.perf_counter() - started:.0f} s", highlight=False)


SIMULATE_HELP = (
    "Find the design's periodic walking orbit, judge its stability, write the run folder.\n\n"
    "Exit 0: a stable orbit within the design's physical limits; 1: any other verdict (unstable, infeasible, "
    "no_orbit, falls); 2: bad input."
)
"""``prosim simulate -h``'s text (typer keeps a docstring's line breaks after its first paragraph)."""


@app.command(cls=_Command, help=SIMULATE_HELP)
def simulate(
    design: DesignArg,
    out: Annotated[Path | None, typer.Option(help="Run folder (default runs/<path under designs/>).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print result.json to stdout instead of tables.")] = False,
    engine: Annotated[
        Literal["compiled", "reference"], typer.Option(help="compiled (C) or reference (scipy, the oracle).")
    ] = "compiled",
    figures: Annotated[bool, typer.Option("--figures/--no-figures", help="Write figures/*.png.")] = True,
    gif: Annotated[bool, typer.Option("--gif", help="Also write an animated figures/walking.gif.")] = False,
    robustness: Annotated[bool, typer.Option("--robustness", help="Also bisect robustness margins (slower).")] = False,
) -> None:
    """Find the design's periodic walking orbit, judge it, write the run folder (the help: SIMULATE_HELP)."""
    from prosim.render.figure_helpers import finish_figures, start_figure_helpers

    # forked first, before this process imports the analysis (about a second, scipy.optimize among it) and loads
    # the engine: they import matplotlib and the figure code meanwhile, on the other core
    helpers = start_figure_helpers(figures)

    from prosim.analysis.run import simulate_design
    from prosim.config import resolve_design
    from prosim.render.run_folder import default_run_dir, replaced_notes, run_folder_out, write_run
    from prosim.render.tables import result_tables

    try:
        resolved = resolve_design(design)
        folder, earlier = run_folder_out(out if out is not None else default_run_dir(design))
        folder.mkdir(parents=True, exist_ok=True)  # fail on an unwritable folder before the work, not after
        if engine == "compiled":
            _compile_engine()
        with err_console.status("finding the periodic orbit") as status:
            run = simulate_design(resolved, engine, lambda msg: status.update(msg), robustness=robustness)
        written = write_run(run, folder)
        for note in replaced_notes(earlier, folder, run.record.design_hash, figures):
            _note(note)
        if figures:
            with err_console.status("drawing the figures"):
                finish_figures(helpers, written.run_dir, gif=gif)
    except KeyboardInterrupt:
        _note(
            "interrupted: nothing more is written (a run folder written before the figures keeps its result); run "
            "the same command again"
        )
        raise typer.Exit(130) from None
    except Exception as exc:  # noqa: BLE001 - every failure becomes a message and an exit code
        _fail(exc)
    finally:
        helpers.close()
    if as_json:
        sys.stdout.write(json.dumps(run.record.to_json(), indent=2) + "\n")
    else:
        for table in result_tables(run):
            out_console.print(table)
        out_console.print(f"run folder: {folder}", highlight=False, markup=False)  # the user's path, as it is
    raise typer.Exit(0 if run.record.verdict == "stable" else 1)


@app.command(cls=_Command)
def report(
    run_dirs: Annotated[
        list[Path],
        typer.Argument(help="Run folders written by `prosim simulate` and sweep folders written by `prosim sweep`."),
    ],
    out: Annotated[Path, typer.Option(help="The HTML file to write.")] = Path("report.html"),
    write_figures: Annotated[
        bool,
        typer.Option(
            "--write-figures",
            help="Draw the figures of a run folder without figures/ into it (default: only into the report).",
        ),
    ] = False,
) -> None:
    """A self-contained HTML report of run folders and sweep folders (it never simulates)."""
    try:
        from prosim.render.report import write_report

        path = write_report(run_dirs, _out_file(out), write_run_figures=write_figures)
    except Exception as exc:  # noqa: BLE001
        _fail(exc)
    out_console.print(f"report: {path}", highlight=False, markup=False)


@app.command(cls=_Command)
def sweep(
    spec: Annotated[Path, typer.Argument(help="A sweep spec YAML file (see docs/sweep.md).")],
    out: Annotated[Path | None, typer.Option(help="Output folder (default runs/sweeps/<spec stem>).")] = None,
    workers: Annotated[int, typer.Option(min=0, help="Worker processes; 0: all cores.")] = 0,
    dask: Annotated[str | None, typer.Option(help="'local' (a LocalCluster) or a Dask scheduler address.")] = None,
    best: Annotated[
        str, typer.Option(help="Rank stable designs by this column; COLUMN:desc for largest first.")
    ] = "spectral_radius",
) -> None:
    """Run a design sweep in parallel into a resumable store; write results.csv, a stability map, a summary."""
    from prosim.analysis.sweep import export_csv, load_records, load_sweep, run_sweep, summarize
    from prosim.analysis.sweep.summary import resolve_column
    from prosim.render.run_folder import out_folder
    from prosim.render.sweep_figures import write_sweep_figure
    from prosim.render.sweep_terminal import SweepProgress, summary_tables

    run = None
    try:
        plan = load_sweep(spec)
        resolve_column(best, [], plan)  # a bad column or order fails now, from the columns the plan makes known
        folder = out_folder(out if out is not None else Path("runs") / "sweeps" / spec.stem)
        with SweepProgress(err_console) as bar:

            def compiling(stage: str) -> None:  # the parent builds once; its workers then load the build
                if stage == "compiles":
                    bar.note(compile_notice(), "building the engine")
                else:
                    bar.note("engine ready; starting the workers", None)

            run = run_sweep(plan, folder, workers or None, dask, bar.update, compiling=compiling)
        records = load_records(run.plan, folder)
        paths = [export_csv(run.plan, records, folder / "results.csv"), write_sweep_figure(run.plan, records, folder)]
        summary = summarize(run.plan, records, best)  # after the exports: a bad --best loses nothing
    except Exception as exc:  # noqa: BLE001
        if run is not None and run.interrupted:
            err_console.print("interrupted: every stored design stays; run the same command again to resume")
        _fail(exc)
    for part in summary_tables(summary, run):
        out_console.print(part, highlight=False)
    names = ", ".join(p.name for p in [run.store_path, *paths] if p)
    out_console.print(f"sweep folder: {folder} ({names})", highlight=False, markup=False)
    if run.interrupted:
        err_console.print("interrupted: every stored design stays; run the same command again to resume")
    raise typer.Exit(1 if run.interrupted else 0)


@app.command(cls=_Command)
def fit(
    data: Annotated[Path, typer.Argument(help="Walking data: prosim's sagittal .csv, .c3d or OpenSim .trc.")],
    out: Annotated[Path, typer.Option(help="Folder for subject.yaml, fit.json and fit.png.")],
    mass: Annotated[float | None, typer.Option(help="Body mass (kg); segments by Winter's fractions.")] = None,
    height: Annotated[float | None, typer.Option(help="Body height (m), recorded in the subject.")] = None,
    markers: Annotated[
        str | None,
        typer.Option(help='Marker labels, comma-separated, e.g. "hip={side}FEP, knee={side}FEO" (docs/fit.md).'),
    ] = None,
    subject_id: Annotated[str | None, typer.Option(help="Subject id (default: the --out folder's name).")] = None,
    source: Annotated[str | None, typer.Option(help="Citation of the data, for the subject file.")] = None,
    segment_masses: Annotated[
        str | None, typer.Option(help='Segment masses in kg, e.g. "hip=50, thigh=7, shank=4".')
    ] = None,
    forward: Annotated[str | None, typer.Option(help="Forward axis of the file, e.g. x or -y.")] = None,
    vertical: Annotated[str | None, typer.Option(help="Vertical axis of the file, e.g. z.")] = None,
    units: Annotated[str | None, typer.Option(help="Length unit of the file: m, cm or mm.")] = None,
    treadmill_speed: Annotated[float, typer.Option(help="Belt speed (m/s) added to treadmill data.")] = 0.0,
    cutoff: Annotated[float | None, typer.Option(help="Low-pass cutoff (Hz; default 6); 0 = unfiltered.")] = None,
    events: Annotated[
        Literal["auto", "file", "zeni", "heel-height"] | None,
        typer.Option(help="Heel strikes from: auto (default: the file's, else zeni), file, zeni, heel-height."),
    ] = None,
    max_gap: Annotated[
        float | None, typer.Option(min=0.0, help="Longest gap (s) filled by interpolation (default 0.1).")
    ] = None,
    forms: Annotated[
        str | None, typer.Option(help='Forms to try, as function=form|form, e.g. "swing_knee=gaussian" (docs/fit.md).')
    ] = None,
    hip_point: Annotated[
        Literal["leg", "midpoint"] | None, typer.Option(help="leg (default: each leg's own hip) or midpoint.")
    ] = None,
    hip_centre: Annotated[
        Literal["harrington", "davis"] | None,
        typer.Option(help="Hip centres from the pelvis, for files without hip markers: harrington (default), davis."),
    ] = None,
    anthropometrics: Annotated[
        Literal["winter", "deleva-male", "deleva-female"] | None,
        typer.Option(help="Segment table: winter (default), deleva-male, deleva-female (de Leva 1996)."),
    ] = None,
    side: Annotated[
        Literal["left", "right", "both"] | None,
        typer.Option(help="Average the steps standing on the left, right or both (default) legs."),
    ] = None,
    allow_implausible: Annotated[
        bool,
        typer.Option(
            "--allow-implausible", help="Write the subject even if a leg fails the physiological checks (warns)."
        ),
    ] = False,
    prosthetic_side: Annotated[
        Literal["left", "right"] | None,
        typer.Option(help="The prosthetic leg, checked against prosthetic ranges (its knee may hyperextend)."),
    ] = None,
) -> None:
    """Fit the human functions to walking data and write a subject (the paper's eq. 8, Table I, Fig. 3)."""
    from prosim.analysis import fit as fitting
    from prosim.render.fit_figure import fit_tables, write_fit_figure
    from prosim.render.run_folder import out_folder

    try:
        out_folder(out)
        _compile_engine()  # the fit evaluates the forms in the compiled engine: a first build is announced
        # given, or FitOptions' own (one source)
        defaults: dict[str, Any] = {
            "cutoff_hz": cutoff,
            "max_gap": max_gap,
            "events": events,
            "hip_point": hip_point,
            "hip_centre": hip_centre,
            "anthropometrics": anthropometrics,
            "side": side,
        }
        options = fitting.FitOptions(
            **{name: value for name, value in defaults.items() if value is not None},
            mass=mass,
            height=height,
            segment_masses=fitting.parse_segment_masses(segment_masses),
            markers=fitting.parse_marker_map(markers),
            subject_id=subject_id,
            source=source,
            forward=forward,
            vertical=vertical,
            units=units,
            treadmill_speed=treadmill_speed,
            forms=fitting.parse_forms(forms),
            allow_implausible=allow_implausible,
            prosthetic_side=prosthetic_side,
        )
        with err_console.status("fitting the human functions"):
            result = fitting.fit_data(data, options, out)
            paths = fitting.write_fit(result, out)
            paths["figure"] = write_fit_figure(result, out / "fit.png")
    except Exception as exc:  # noqa: BLE001
        _fail(exc)
    for table in fit_tables(result):
        out_console.print(table)
    for problem in result.implausible:
        err_console.print(
            f"warning: implausible (--allow-implausible): {problem.message}", highlight=False, markup=False
        )
    for note in result.notes:  # notes and paths hold the user's file names and labels: no markup
        out_console.print(f"note: {note}", highlight=False, markup=False)
    out_console.print("wrote " + ", ".join(str(p) for p in paths.values()), highlight=False, markup=False)


TUNE_HELP = (
    "Find the human functions nearest the subject's fitted ones for which DESIGN walks (stable, feasible).\n\n"
    "Exit 0: found (DIR/subject.yaml, DIR/design.yaml); 1: none found (the best attempt written as such, also "
    "after Ctrl-C); 2: bad input, e.g. a subject without fit.json. A rerun resumes from DIR/tune.json."
)
"""``prosim tune -h``'s text."""


@app.command(cls=_Command, help=TUNE_HELP)
def tune(
    design: DesignArg,
    out: Annotated[Path, typer.Option(help="Folder for subject.yaml, design.yaml, tune.json and tune.png.")],
    max_radius: Annotated[
        float, typer.Option(help="Largest spectral radius accepted (0 < r <= 1).")
    ] = 0.8,  # TuneOptions' defaults (a test checks), not imported: the analysis loads only when needed
    max_evaluations: Annotated[
        int, typer.Option(help="Designs to evaluate at most (a rerun resumes and counts them all).")
    ] = 600,
    free_hip_speed: Annotated[bool, typer.Option("--free-hip-speed", help="Also tune the hip speed c1.")] = False,
    blend: Annotated[
        bool, typer.Option("--blend", help="Position-only impact blending over 0.6 of the step (docs/model.md 8.4).")
    ] = False,
    phzd: Annotated[
        bool,
        typer.Option("--phzd", help="Also require partial hybrid zero dynamics (Ames 2014), within a tolerance."),
    ] = False,
) -> None:
    """Tune a fitted subject's human functions until DESIGN walks (the help: TUNE_HELP)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from prosim.analysis.tune import TuneOptions, tune_design
    from prosim.render.run_folder import out_folder
    from prosim.render.tune_figure import tune_table, write_tune_figure

    try:
        out_folder(out)
        options = TuneOptions(
            max_radius=max_radius,
            max_evaluations=max_evaluations,
            free_hip_speed=free_hip_speed,
            blend=blend,
            phzd=phzd,
        )
        _compile_engine()
        columns = (
            TextColumn("tuning"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[best]}"),
            TimeElapsedColumn(),
        )  # fmt: skip
        with Progress(*columns, console=err_console, transient=True) as bar:
            task = bar.add_task("tune", total=max_evaluations, best="")

            def show(e, outcome) -> None:
                best = outcome.best
                text = "no walking design yet" if best is None else f"best distance {best.objective:.3f}"
                bar.update(task, completed=len(outcome.evaluations), best=text)

            result = tune_design(design, out, options, show)
        if result.best is not None:
            result.paths["figure"] = write_tune_figure(result, out / "tune.png")
    except Exception as exc:  # noqa: BLE001
        _fail(exc)
    out_console.print(tune_table(result))
    out_console.print("wrote " + ", ".join(str(p) for p in result.paths.values()), highlight=False, markup=False)
    if result.outcome.interrupted:
        err_console.print(
            "interrupted: the best point so far is written as best_attempt_*.yaml; run the same command again to "
            "finish (tune.json keeps every evaluation)",
            highlight=False,
        )
        raise typer.Exit(1)
    if not result.found:
        err_console.print(
            "no stable, contact-feasible walker found: the best attempt is written as best_attempt_*.yaml"
        )
        raise typer.Exit(1)


@app.command(cls=_Command)
def validate(design: DesignArg) -> None:
    """Check a design file (and its subject) without simulating."""
    from prosim.config import resolve_design

    try:
        resolved = resolve_design(design)
        from prosim.analysis.initial import design_guess
        from prosim.simulate.system import build_system

        design_guess(resolved, build_system(resolved))  # its initial_guess on the section, as simulate checks
    except Exception as exc:  # noqa: BLE001
        _fail(exc)
    out_console.print(
        f"{design}: valid ({resolved.design.model}, subject {resolved.subject.id} from {resolved.subject_path})",
        highlight=False,
        markup=False,
    )


@app.command(cls=_Command)
def schema() -> None:
    """Print the design file's JSON Schema (with units and bounds), for editors."""
    from prosim.config import design_json_schema

    sys.stdout.write(json.dumps(design_json_schema(), indent=2) + "\n")


@app.callback(invoke_without_command=True)
def _root(version: Annotated[bool, typer.Option("--version", help="Print the version and exit.")] = False):
    if version:
        out_console.print(f"prosim {prosim.__version__}")
        raise typer.Exit(0)


def main() -> None:
    app()
