"""``prosim tune``: human functions nearest a subject's fitted ones for which a design walks stably and
feasibly (docs/fit.md, "Tuning a subject that falls")."""

from prosim.analysis.tune.driver import BLEND_FRACTION, TUNE_FILE, TuneOptions, TuneResult, tune_design
from prosim.analysis.tune.problem import FIT_FILE, FitData, Parameter, TuneProblem, load_fit_data
from prosim.analysis.tune.search import Evaluation, TuneOutcome, evaluate, run_search

__all__ = [
    "BLEND_FRACTION",
    "TUNE_FILE",
    "TuneOptions",
    "TuneResult",
    "tune_design",
    "FIT_FILE",
    "Evaluation",
    "FitData",
    "Parameter",
    "TuneOutcome",
    "TuneProblem",
    "evaluate",
    "load_fit_data",
    "run_search",
]
