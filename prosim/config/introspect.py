"""Reading the models' type annotations: optional fields, nested models and discriminated unions.

Shared by the error messages (:mod:`prosim.config.validation`), the sweep spec's axis check
(:mod:`prosim.config.sweep`) and the sweep planner, which all walk a dotted path through the models.
"""

from __future__ import annotations

import types
import typing
from typing import Any

from pydantic import BaseModel

__all__ = ["discriminator_tag", "is_model", "strip_none", "union_members"]


def strip_none(annotation: Any) -> Any:
    """``X | None`` -> ``X``; other annotations unchanged."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [arg for arg in typing.get_args(annotation) if arg is not type(None)]
        if len(args) == 1:
            return strip_none(args[0])  # Real | None is Annotated[float, ...] | None
    if typing.get_origin(annotation) is typing.Annotated:
        return strip_none(typing.get_args(annotation)[0])
    return annotation


def is_model(annotation: Any) -> bool:
    """Whether ``annotation`` is a pydantic model class."""
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def union_members(annotation: Any) -> list[type[BaseModel]]:
    """The model members of a union of models (a discriminated union), else []."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        return [arg for arg in typing.get_args(annotation) if is_model(arg)]
    return []


def discriminator_tag(model: type[BaseModel], discriminator: str = "mode") -> str | None:
    """The literal value of ``model``'s discriminator field, if it has one."""
    field = model.model_fields.get(discriminator)
    if field is None or typing.get_origin(field.annotation) is not typing.Literal:
        return None
    (value, *_) = typing.get_args(field.annotation)
    return str(value)


#: pydantic's own names of a number's bounds where it cannot put them in JSON Schema's words (a bound on an
#: optional number, ``Real | None = Field(gt=0)``, comes out as ``{"gt": 0, ...}`` inside ``anyOf``).
_BOUND_KEYWORDS = {"gt": "exclusiveMinimum", "ge": "minimum", "lt": "exclusiveMaximum", "le": "maximum"}


def standard_bounds(node: Any) -> Any:
    """A JSON Schema (or part of one) with every number's bounds under JSON Schema's keywords
    (``exclusiveMinimum``, ``minimum``, ``exclusiveMaximum``, ``maximum``), so that an editor sees them."""
    if isinstance(node, list):
        return [standard_bounds(item) for item in node]
    if not isinstance(node, dict):
        return node
    number = node.get("type") in ("number", "integer")
    return {(_BOUND_KEYWORDS[k] if number and k in _BOUND_KEYWORDS else k): standard_bounds(v) for k, v in node.items()}
