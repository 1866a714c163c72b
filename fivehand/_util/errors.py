"""Exceptions raised by fivehand.

Every error that fivehand raises on purpose derives from :class:`FivehandError`,
so a caller can catch the whole family with one ``except``. Errors about input
values also derive from :class:`ValueError`, and carry the offending value and
the allowed range so that the message says how to fix the call.
"""

from __future__ import annotations

import reprlib
from collections.abc import Sequence
from typing import Any

from .input_limits import MAX_HINT_CHARS, MAX_MESSAGE_CHARS, MAX_VALUE_CHARS

#: The escapes of :func:`escape`: every C0 control character, DEL and the C1 controls and line/paragraph separators.
_CONTROL = {c: f"\\x{c:02x}" for c in (*range(0x20), 0x7F, *range(0x80, 0xA0))}
_CONTROL.update({0x09: "\\t", 0x0A: "\\n", 0x0D: "\\r", 0x2028: "\\u2028", 0x2029: "\\u2029"})


def escape(text: Any) -> str:
    r"""``text`` with every control character written as an escape (``\n``, ``\x1b``, ...).

    A message made of it stays on one line, whatever the input held.
    """
    return str(text).translate(_CONTROL)


def shorten(text: Any, limit: int = MAX_MESSAGE_CHARS, middle: bool = False) -> str:
    """``text`` escaped (:func:`escape`) and cut to at most ``limit`` characters.

    Its end is replaced by "...", or with ``middle`` its middle (a message's start names the file and
    the field, its end what is allowed).
    """
    text = escape(text)
    if len(text) <= limit:
        return text
    if middle:
        head = (limit - 3) // 2
        return text[:head] + "..." + text[len(text) - (limit - 3 - head) :]
    return text[: max(0, limit - 3)] + "..."


class _Brief(reprlib.Repr):
    """``repr`` of at most a few levels and items: cost and length bounded whatever the value.

    A YAML alias "bomb" shares its lists, so a full repr would be exponential in its size.
    """

    def __init__(self) -> None:
        super().__init__()
        self.maxlevel, self.maxlist, self.maxtuple, self.maxdict, self.maxset = 3, 4, 4, 4, 4
        self.maxstring, self.maxother = MAX_VALUE_CHARS, MAX_VALUE_CHARS
        self.maxlong = 24

    def repr_int(self, x: int, level: int) -> str:
        if x.bit_length() > 80:  # ~24 digits: say how long, never convert the whole number
            digits = int(x.bit_length() * 0.30103) + 1
            return f"<an integer of ~{digits} digits>"
        return repr(x)

    def repr_ndarray(self, x: Any, level: int) -> str:
        return self.repr1(x.tolist(), level) if x.size <= 12 else f"<array of shape {x.shape}>"


_BRIEF = _Brief()


def brief(value: Any, limit: int = MAX_VALUE_CHARS) -> str:
    """A one-line rendering of ``value`` of at most ``limit`` characters, for messages.

    It shows few items of a list, the start of a long string, control characters escaped.
    """
    if isinstance(value, str):
        if len(value) <= limit:
            return shorten(repr(value), 2 * limit)
        return shorten(repr(value[:limit]), 2 * limit) + f"... ({len(value)} characters)"
    return shorten(_BRIEF.repr(value), limit)


def hint_suffix(hint: str) -> str:
    """How a hint ends a message: `` (hint)``, or nothing."""
    return f" ({shorten(hint, MAX_HINT_CHARS)})" if hint else ""


def one_line(text: str, hint: str = "", limit: int = MAX_MESSAGE_CHARS) -> str:
    """A message of one line: ``text`` cut in its middle to ``limit`` characters.

    ``text`` may end with `` (hint)``; the hint is kept whole after it (the advice is the useful part).
    """
    suffix = hint_suffix(escape(hint)) if hint else ""
    if suffix and text.endswith(suffix):
        return shorten(text[: len(text) - len(suffix)], limit, middle=True) + suffix
    return shorten(text, limit, middle=True)


def _rebuild(cls: type[FivehandError], args: tuple, state: dict) -> FivehandError:
    """Unpickle a :class:`FivehandError` without calling its ``__init__`` (see ``__reduce__``)."""
    exc = cls.__new__(cls)
    BaseException.__init__(exc, *args)
    exc.__dict__.update(state)
    return exc


class FivehandError(Exception):
    """Base class of every exception raised by fivehand.

    Every subclass pickles (its message and attributes, whatever its ``__init__`` takes), so an
    error raised in a worker process of a pool reaches the parent as itself.

    Attributes:
        hint: fivehand's own advice on how to fix the input ("" when there is none). It ends
            the message, in parentheses, and is never shortened: only echoed input is (the
            command line cuts a long message before its hint, :func:`one_line`).
    """

    hint: str = ""

    def __reduce__(self) -> tuple[Any, ...]:
        return _rebuild, (type(self), self.args, dict(self.__dict__))


class InvalidParameter(FivehandError, ValueError):
    """A parameter has a value outside its allowed set or range.

    Attributes:
        name: Name of the parameter, as the caller spelled it.
        value: The value received.
        allowed: Human-readable allowed range or set, e.g. ``"[0.05, 0.5] m"``.
    """

    def __init__(self, name: str, value: Any, allowed: str, hint: str = "") -> None:
        self.name = name
        self.value = value
        self.allowed = allowed
        self.hint = escape(hint)
        self.head = f"{shorten(name, 80)}={brief(value)} is invalid: allowed {shorten(allowed, 150)}"
        super().__init__(self.head + hint_suffix(self.hint))

    def renamed(self, name: str) -> InvalidParameter:
        """The same error under another field name (e.g. with its file's prefix), hint kept."""
        return InvalidParameter(name, self.value, self.allowed, self.hint)


#: Most names an :class:`UnknownName` message lists.
MAX_LISTED = 12


class UnknownName(FivehandError, KeyError):
    """A name (finger, joint, frame, object type, ...) that does not exist.

    Attributes:
        kind: What was looked up, e.g. ``"finger"``.
        name: The name received.
        valid: The names that do exist.
    """

    def __init__(self, kind: str, name: Any, valid: Sequence[str]) -> None:
        self.kind = kind
        self.name = name
        self.valid = tuple(valid)
        listed: list[str] = []  # whole names, as many as fit in 200 characters with the count after them
        for v in self.valid[:MAX_LISTED]:
            if len(", ".join([*listed, escape(v)])) > 180:
                break
            listed.append(escape(v))
        more = f", ... ({len(self.valid)} names)" if len(listed) < len(self.valid) else ""
        super().__init__(f"unknown {kind} {brief(name)}: expected one of {shorten(', '.join(listed), 200)}{more}")

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0])


class RenderError(FivehandError):
    """The xacro template could not be rendered into a URDF."""


class ModelError(FivehandError):
    """A URDF could not be turned into a consistent kinematic model."""


class NotWithinJointLimits(FivehandError, ValueError):
    """A joint angle lies outside its limits.

    Attributes:
        joint: Joint name.
        value: The angle received [rad].
        lower: Lower limit [rad].
        upper: Upper limit [rad].
    """

    def __init__(self, joint: str, value: float, lower: float, upper: float) -> None:
        self.joint = joint
        self.value = float(value)
        self.lower = float(lower)
        self.upper = float(upper)
        super().__init__(
            f"{joint}={self.value:.6g} rad is outside its limits [{self.lower:.6g}, {self.upper:.6g}] rad"
            " (clip the configuration with fivehand.kinematics.clip_to_limits)"
        )


class ObjectError(FivehandError):
    """An object model (e.g. a mesh file) cannot be used.

    Attributes:
        path: The mesh file (or other source) concerned.
        reason: What is wrong with it, and how to fix it where known.
    """

    def __init__(self, path: str, reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"object {brief(self.path, 120)} cannot be used: {shorten(reason, 200)}")


class MissingDependency(FivehandError, ImportError):
    """An optional dependency is not installed.

    Attributes:
        package: The missing package.
        extra: The fivehand extra that installs it.
    """

    def __init__(self, package: str, extra: str, purpose: str) -> None:
        self.package, self.extra = package, extra
        super().__init__(f"{purpose} needs {package}, which is not installed: pip install fivehand[{extra}]")
