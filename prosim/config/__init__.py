"""prosim.config: the design and subject models, loading them from YAML, hashing and writing them back.

Imports only :mod:`prosim.errors`, pydantic and PyYAML (the bottom layer above ``errors``).
"""

from prosim.config.design import (
    Ankle,
    Controller,
    Design,
    InitialGuess,
    KneePD,
    PassiveAnkle,
    PoweredAnkle,
    Prosthesis,
    Solver,
    design_json_schema,
)
from prosim.config.loading import load_design, load_subject, parse_design, parse_subject
from prosim.config.resolution import ResolvedDesign, design_hash, dump_yaml, resolve, resolve_design
from prosim.config.subject import Anthropometrics, HumanFunction, HumanFunctions, Segment, Subject
from prosim.config.subject_lookup import resolve_subject_path
from prosim.config.sweep import SweepSpec, load_sweep_spec, parse_sweep_spec

__all__ = [
    "Ankle",
    "Anthropometrics",
    "Controller",
    "Design",
    "HumanFunction",
    "HumanFunctions",
    "InitialGuess",
    "KneePD",
    "PassiveAnkle",
    "PoweredAnkle",
    "Prosthesis",
    "ResolvedDesign",
    "Segment",
    "Solver",
    "Subject",
    "SweepSpec",
    "design_hash",
    "design_json_schema",
    "dump_yaml",
    "load_design",
    "load_subject",
    "load_sweep_spec",
    "parse_design",
    "parse_subject",
    "parse_sweep_spec",
    "resolve",
    "resolve_design",
    "resolve_subject_path",
]
