"""Sweeps: a spec expanded into designs, run in parallel into a resumable SQLite store, summarized.

    plan = load_sweep("designs/sweeps/P1_knee_gains.yaml")     # validates every design before anything runs
    run = run_sweep(plan, "runs/sweeps/P1_knee_gains", workers=2, progress=callback)
    records = load_records(run.plan, run.folder)                # one flat record per stored design
    export_csv(run.plan, records, run.folder / "results.csv")
    summary = summarize(run.plan, records, best="spectral_radius")

Progress is reported through ``progress(done, total, counts)``; nothing here prints (the CLI and
``prosim.render.sweep_terminal`` draws the bar and the tables, ``prosim.render.sweep_figures`` the stability map).
"""

from prosim.analysis.sweep.compute import VERDICTS, compute_design, run_chunk, solve_base_guess
from prosim.analysis.sweep.execute import SweepRun, run_sweep
from prosim.analysis.sweep.plan import PlannedDesign, SweepPlan, load_sweep, plan_sweep, store_key
from prosim.analysis.sweep.store import STORE_FILE, SweepStore, last_sweep
from prosim.analysis.sweep.summary import StableRange, SweepSummary, export_csv, load_records, summarize

__all__ = [
    "STORE_FILE",
    "VERDICTS",
    "PlannedDesign",
    "StableRange",
    "SweepPlan",
    "SweepRun",
    "SweepStore",
    "SweepSummary",
    "compute_design",
    "export_csv",
    "last_sweep",
    "load_records",
    "load_sweep",
    "plan_sweep",
    "run_chunk",
    "run_sweep",
    "solve_base_guess",
    "store_key",
    "summarize",
]
