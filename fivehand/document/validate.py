"""Validate a JSON value against a file model, with fivehand's one-line errors.

The file formats are pydantic models (strict: no string-to-number coercion,
no NaN or infinity, no unknown keys), so that one definition both checks a
file and publishes its JSON Schema (:mod:`.schema`). :func:`validate` turns
the first of pydantic's errors into an :class:`~fivehand.InvalidParameter`
named by the field path as a user writes it (``contacts[1].normal``) with the
allowed values, never pydantic's multi-line report.
"""

from __future__ import annotations

import re
import types
import typing
from typing import Annotated, Any, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError
from pydantic.fields import FieldInfo

from .._util.errors import InvalidParameter
from .._util.input_limits import (
    MAX_COORDINATE,
    MAX_FORCE,
    MAX_GAMMA,
    MAX_INT_DIGITS,
    MAX_MU,
    MAX_NAME_CHARS,
    MAX_TEXT_CHARS,
)
from .read import HugeInteger

M = TypeVar("M", bound=BaseModel)

# Bounded types of the file models: the limits of fivehand._util.input_limits, published in the JSON Schemas too.
#: A coordinate or signed length [m], within ±MAX_COORDINATE.
Coordinate = Annotated[float, Field(ge=-MAX_COORDINATE, le=MAX_COORDINATE, description="[m]")]
#: A force or wrench component [N, N m], within ±MAX_FORCE.
ForceComponent = Annotated[float, Field(ge=-MAX_FORCE, le=MAX_FORCE)]
#: A friction coefficient in [0, MAX_MU].
Mu = Annotated[float, Field(ge=0, le=MAX_MU)]
#: A soft-finger torsion coefficient [m] in [0, MAX_GAMMA].
Gamma = Annotated[float, Field(ge=0, le=MAX_GAMMA, description="soft-finger torsion coefficient [m]")]
#: A name (link, object, metric): 1 to MAX_NAME_CHARS characters.
Name = Annotated[str, Field(min_length=1, max_length=MAX_NAME_CHARS)]
#: Free text (provenance, paths): at most MAX_TEXT_CHARS characters.
Text = Annotated[str, Field(max_length=MAX_TEXT_CHARS)]


class FileModel(BaseModel):
    """Base of every file model: strict types, finite numbers, no unknown keys, frozen."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


def validate(model: type[M], data: Any, prefix: str = "", root: str = "document") -> M:
    """``model.model_validate(data)``, raising InvalidParameter naming the first bad field.

    ``prefix`` (e.g. ``"object"``) starts every field path; ``root`` names the
    whole value when it is itself wrong (e.g. not an object).
    """
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        err = as_invalid_parameter(exc, model, data, prefix)
        if not err.name:
            err = err.renamed(root)
        raise err from None


def join(prefix: str, key: Any) -> str:
    """``prefix.key`` or ``prefix[i]``."""
    if isinstance(key, int):
        return f"{prefix}[{key}]"
    return f"{prefix}.{key}" if prefix else str(key)


def as_invalid_parameter(exc: ValidationError, model: type[BaseModel], data: Any, prefix: str = "") -> InvalidParameter:
    """The first error of ``exc`` as an InvalidParameter (see module doc)."""
    errors = exc.errors(include_url=False)
    # Of a union's errors (e.g. mu: a number, or a list of numbers) the deepest in the data is the useful one.
    err = max(errors, key=lambda e: (_depth(e["loc"], data), not e["type"].endswith("_type")))
    # pydantic's loc also names union members and validators: keep the steps that exist in the data.
    path, node, found = prefix, data, True
    keys: list[Any] = []
    for step in err["loc"]:
        if isinstance(node, dict) and step in node:
            node = node[step]
        elif isinstance(node, list) and isinstance(step, int) and 0 <= step < len(node):
            node = node[step]
        elif err["type"] in ("missing", "extra_forbidden") and step == err["loc"][-1]:
            found = False
        else:
            continue
        path = join(path, step)
        keys.append(step)
    kind, ctx = err["type"], err.get("ctx") or {}
    value: Any = err.get("input") if found else "<missing>"
    if isinstance(value, HugeInteger):
        return InvalidParameter(path, value, f"a number of at most {MAX_INT_DIGITS} digits")
    if kind == "union_tag_invalid":
        return InvalidParameter(join(path, "type"), ctx.get("tag"), "one of " + _tags(ctx.get("expected_tags", "")))
    if kind == "extra_forbidden":
        allowed = _field_names(model, data, keys[:-1] if found else keys)
        return InvalidParameter(path, value, "one of the keys " + ", ".join(allowed) if allowed else "no such key")
    if kind == "missing":
        return InvalidParameter(path, "<missing>", "a required key (see `fivehand schema`)")
    if kind in _BOUNDS:
        ranged = _range(_leaf_metadata(model, data, keys), value)
        if ranged is not None:
            return InvalidParameter(path, value, *ranged)
    return InvalidParameter(path, value, _allowed(kind, ctx, err["msg"]))


_BOUNDS = ("greater_than", "greater_than_equal", "less_than", "less_than_equal")
#: A field's unit, from its description ("hand length HL [m]", "[kg]; give mass or density").
_UNIT = re.compile(r"\[([A-Za-z][A-Za-z0-9/^ ]{0,7})\]")


def _range(metadata: list[Any], value: Any) -> tuple[str, str] | None:
    """``(allowed, hint)`` of a number out of its bounds, or None without two bounds.

    ``allowed`` is both bounds and the unit, e.g. ``"[0.05, 0.5] m"``; for a length that is
    in range once divided by 1000 (millimetres given for metres) the hint is
    ``"did you mean 0.19 m?"``.
    """
    lo = hi = None
    lo_open = hi_open = False
    unit = ""
    for m in metadata:
        if isinstance(m, FieldInfo):
            found = _UNIT.search(m.description or "")
            unit = unit or (found.group(1) if found else "")
            metadata = metadata + list(m.metadata)
    for m in metadata:
        if getattr(m, "ge", None) is not None:
            lo, lo_open = m.ge, False
        if getattr(m, "gt", None) is not None:
            lo, lo_open = m.gt, True
        if getattr(m, "le", None) is not None:
            hi, hi_open = m.le, False
        if getattr(m, "lt", None) is not None:
            hi, hi_open = m.lt, True
    if lo is None or hi is None:
        return None
    allowed = f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}" + (f" {unit}" if unit else "")
    hint = ""
    if unit == "m" and isinstance(value, (int, float)) and not isinstance(value, bool):
        x = value / 1000
        if (lo < x if lo_open else lo <= x) and (x < hi if hi_open else x <= hi):
            hint = f"did you mean {x:g} m? lengths are in metres"
    return allowed, hint


def _follow(model: type[BaseModel], data: Any, keys: list[Any]) -> tuple[Any, Any, list[Any]] | None:
    """Walk ``keys`` down ``data`` validated by ``model``.

    Args:
        model: The pydantic model of ``data``.
        data: The parsed file.
        keys: The path, field names and list indices.

    Returns:
        ``(type, value, metadata)`` at the end of the path: the annotated type there, the value
        of ``data`` there and the ``FieldInfo`` of the last field (``[]`` after a list index);
        ``None`` when the path cannot be followed.
    """
    tp: Any = model
    node = data
    meta: list[Any] = []
    for key in keys:
        tp, _ = _unwrap(tp, node)
        try:
            child = node[key]
        except (KeyError, IndexError, TypeError):
            return None
        if isinstance(key, int):
            if typing.get_origin(tp) not in (list, tuple) or not typing.get_args(tp):
                return None
            tp, meta = typing.get_args(tp)[0], []
        else:
            cls = _model_of(tp, node)
            field = cls.model_fields.get(key) if cls is not None else None
            if field is None:
                return None
            tp, meta = field.annotation, [field]
        node = child
    return tp, node, meta


def _leaf_metadata(model: type[BaseModel], data: Any, keys: list[Any]) -> list[Any]:
    """The Field metadata of the value at ``keys`` inside ``data`` validated by ``model``.

    The metadata are ``FieldInfo``s and ``annotated_types`` bounds; [] when the path
    cannot be followed.
    """
    found = _follow(model, data, keys)
    if found is None:
        return []
    tp, node, meta = found
    return meta + _unwrap(tp, node)[1]


def _unwrap(tp: Any, node: Any) -> tuple[Any, list[Any]]:
    """``tp`` without its Annotated layers, with the metadata of the layers removed.

    For a union, the member that fits ``node`` (a list for a list, a number for a number).
    """
    meta: list[Any] = []
    for _ in range(8):
        origin = typing.get_origin(tp)
        if origin is typing.Annotated:
            tp, *extra = typing.get_args(tp)
            meta += extra
        elif origin in (typing.Union, types.UnionType) and not isinstance(node, dict):  # models: _model_of
            members = [a for a in typing.get_args(tp) if a is not type(None)]
            fits = [a for a in members if _fits(a, node)]
            if not fits:
                break
            tp = fits[0]
        else:
            break
    return tp, meta


def _fits(tp: Any, node: Any) -> bool:
    base = tp
    while typing.get_origin(base) is typing.Annotated:
        base = typing.get_args(base)[0]
    origin = typing.get_origin(base) or base
    if isinstance(node, list):
        return origin in (list, tuple)
    if isinstance(node, (int, float)) and not isinstance(node, bool):
        return origin in (float, int)
    return True


def _depth(loc: tuple, data: Any) -> int:
    """How many steps of ``loc`` exist in ``data``."""
    depth, node = 0, data
    for step in loc:
        if isinstance(node, dict) and step in node:
            node, depth = node[step], depth + 1
        elif isinstance(node, list) and isinstance(step, int) and 0 <= step < len(node):
            node, depth = node[step], depth + 1
    return depth


def _tags(text: str) -> str:
    return " | ".join(t.strip().strip("'") for t in str(text).split(","))


_TYPE_WORDS = {
    "float_type": "a number",
    "int_type": "an integer",
    "bool_type": "true | false",
    "string_type": "a string",
    "list_type": "a list",
    "dict_type": "an object",
    "model_type": "an object",
    "model_attributes_type": "an object",
    "finite_number": "a finite number",
    "int_from_float": "an integer",
    "none_required": "null",
}


def _allowed(kind: str, ctx: dict, msg: str) -> str:
    if kind in _TYPE_WORDS:
        return _TYPE_WORDS[kind]
    if kind == "literal_error":
        return "one of " + _tags(str(ctx.get("expected", "")).replace(" or ", ", "))
    bounds = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}
    if kind in bounds:
        bound = next(iter(ctx.values()))
        return f"a number {bounds[kind]} {bound:g}" if isinstance(bound, (int, float)) else msg
    if kind in ("too_short", "too_long"):
        lo, hi = ctx.get("min_length"), ctx.get("max_length")
        return (
            f"a list of {lo if kind == 'too_short' else hi} {'or more ' if kind == 'too_short' else 'or fewer '}items"
        )
    if kind in ("string_too_short", "string_too_long"):
        lo, hi = ctx.get("min_length"), ctx.get("max_length")
        return f"a string of {'at least ' + str(lo) if kind == 'string_too_short' else 'at most ' + str(hi)} characters"
    if kind == "string_pattern_mismatch":
        return "a string without NUL or other control characters"
    if kind in ("value_error", "assertion_error"):
        return str(ctx.get("error", msg))
    return msg[0].lower() + msg[1:] if msg else kind


def _field_names(model: type[BaseModel], data: Any, keys: list[Any]) -> list[str]:
    """Keys allowed at ``keys`` inside ``data`` validated by ``model`` ([] when unknown)."""
    found = _follow(model, data, keys)
    if found is None:
        return []
    tp, node, _ = found
    cls = _model_of(_unwrap(tp, node)[0], node)
    return list(cls.model_fields) if cls is not None else []


def _model_of(tp: Any, node: Any) -> Any:
    """The BaseModel class ``tp`` stands for at ``node``, or None.

    Optional and unions (by ``type``) are unwrapped; None when it is no model (a list, a
    number) or cannot be told.
    """
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return tp
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _model_of(typing.get_args(tp)[0], node)
    if origin in (typing.Union, types.UnionType):
        members = [m for m in (_model_of(a, node) for a in typing.get_args(tp)) if m is not None]
        if isinstance(node, dict) and "type" in node:
            for m in members:
                f = m.model_fields.get("type")
                if f is not None and any(node["type"] == t for t in typing.get_args(f.annotation)):
                    return m
        return members[0] if len(members) == 1 else None
    return None
