"""Designs and subjects from mappings and files: validation with errors a person can act on.

Every problem with an input becomes a :class:`~prosim.errors.DesignError` whose message has one line per
problem, each naming the file and the field, the offending value and what is allowed (see
:mod:`prosim.config.validation`); reading the file is :mod:`prosim.config.reading`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from prosim.config.design import Design
from prosim.config.reading import read_mapping
from prosim.config.subject import Subject
from prosim.config.validation import parse_model

__all__ = ["load_design", "load_subject", "parse_design", "parse_subject"]


def parse_design(data: Mapping[str, Any], source: str = "<design>") -> Design:
    """Validate a design given as a mapping (a design file's contents).

    Parameters
    ----------
    data
        The fields, as they would be written in a design file.
    source
        What to call the design in error messages (a file name).

    Returns
    -------
    Design

    Raises
    ------
    DesignError
        One line per invalid field, ``<source>: <field.path> = <value>: <what is allowed>``.
    """
    return parse_model(Design, data, source)


def parse_subject(data: Mapping[str, Any], source: str = "<subject>") -> Subject:
    """Validate a subject given as a mapping; errors as in :func:`parse_design`."""
    return parse_model(Subject, data, source)


def load_design(path: str | Path) -> Design:
    """Read and validate a design file.

    Parameters
    ----------
    path
        The YAML file. It is named as given in error messages.

    Returns
    -------
    Design
        The validated design (its subject is not resolved: see :func:`resolve_design`).

    Raises
    ------
    DesignError
        If the file is missing or unreadable, is not valid YAML (the message gives the line), is not a mapping
        at the top level, or does not validate (one line per problem, with the field's path and units).
    """
    return parse_design(read_mapping(path, "design"), str(path))


def load_subject(path: str | Path) -> Subject:
    """Read and validate a subject file; errors as in :func:`load_design`."""
    return parse_subject(read_mapping(path, "subject"), str(path))
