"""The one function that turns a file into a JSON/YAML value.

Every file fivehand reads as data goes through :func:`read_value`: grasp
documents, ``--q`` configuration files, job files (and the object specs inside
them), a results folder's job and manifest files. Limits on what an input may
be (size, nesting, YAML aliases, regular files only) therefore belong here and
nowhere else; their numbers live in :mod:`fivehand._util.input_limits`:

* only a regular file is read (a device such as ``/dev/zero``, a FIFO, a
  socket or a directory is refused without reading; a FIFO is opened
  non-blocking, so it cannot hang the reader), and at most ``max_bytes`` of it;
* at most :data:`~fivehand._util.input_limits.MAX_DEPTH` nested lists/objects and
  ``max_values`` values, counted with YAML aliases expanded, without expanding
  them (an alias "bomb" is refused in milliseconds; an alias cycle is refused);
  YAML merge keys (``<<``) count the entries they copy;
* an integer of more than :data:`~fivehand._util.input_limits.MAX_INT_DIGITS` digits is read
  as a :class:`HugeInteger`, which every schema refuses naming its field;
* YAML is read with PyYAML's safe loader (no Python tags), through libyaml when
  it is installed; a YAML file whose text is JSON is read as JSON (PyYAML's
  YAML 1.1 would read ``1e5`` as a string).
"""

from __future__ import annotations

import json
import os
import stat
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from .._util.atomic import file_kind
from .._util.errors import FivehandError, escape, hint_suffix, shorten
from .._util.input_limits import MAX_DEPTH, MAX_DOCUMENT_BYTES, MAX_INT_DIGITS, MAX_VALUES, MiB

#: The syntaxes :func:`read_value` parses.
SYNTAXES: tuple[str, ...] = ("json", "yaml")


class DocumentError(FivehandError, ValueError):
    """A file cannot be read, or does not hold what it should.

    Attributes:
        path: The file.
        reason: What is wrong, and what was expected (one line).
        hint: How to fix it, when known (ends the message whole, see :class:`FivehandError`).
    """

    def __init__(self, path: str | Path, reason: str, hint: str = "") -> None:
        self.path = str(path)
        self.reason = reason
        self.hint = escape(hint)
        name = shorten(self.path, 100) if len(self.path) <= 100 else "..." + shorten(self.path[-97:], 97)
        super().__init__(f"{name}: {shorten(reason, 260)}{hint_suffix(self.hint)}")


class HugeInteger:
    """Stands for an integer literal of more than :data:`~fivehand._util.input_limits.MAX_INT_DIGITS` digits.

    No schema accepts one; it is never converted, so it costs nothing.

    Attributes:
        digits: How many digits it had.
    """

    __slots__ = ("digits",)

    def __init__(self, digits: int) -> None:
        self.digits = digits

    def __repr__(self) -> str:
        return f"<an integer of {self.digits} digits>"


def _megabytes(n: int) -> str:
    return f"{n / MiB:g} MB"


def check_file(path: str | Path, max_bytes: int, what: str = "file") -> None:
    """Check that ``path`` is a regular file of at most ``max_bytes``, without reading it.

    Raises:
        DocumentError: as :func:`read_bytes` does.
    """
    read_bytes(path, max_bytes, what, read=False)


def read_bytes(path: str | Path, max_bytes: int = MAX_DOCUMENT_BYTES, what: str = "file", read: bool = True) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them (see module doc).

    Raises:
        DocumentError: not a regular file, larger than ``max_bytes``, a NUL in the path, unreadable.
    """
    path = Path(path).expanduser()
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | getattr(os, "O_NOCTTY", 0))
    except ValueError:  # "embedded null byte"
        raise DocumentError(str(path), "the path contains a NUL byte") from None
    except OSError as exc:
        raise DocumentError(path, f"cannot read: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = file_kind(st.st_mode)
            raise DocumentError(path, f"cannot read: {kind}, not a regular {what}")
        if st.st_size > max_bytes:
            raise DocumentError(path, f"{what} too large: {st.st_size} bytes (at most {_megabytes(max_bytes)})")
        if not read:
            return b""
        chunks, size = [], 0
        while True:  # read to the end, but never more than max_bytes + 1 (a file that grows meanwhile)
            chunk = os.read(fd, min(1 << 20, max_bytes + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
            if size > max_bytes:
                raise DocumentError(path, f"{what} too large: more than {_megabytes(max_bytes)}")
        return b"".join(chunks)
    except OSError as exc:
        raise DocumentError(path, f"cannot read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


def read_value(
    path: str | Path, syntax: str = "json", *, max_bytes: int = MAX_DOCUMENT_BYTES, max_values: int = MAX_VALUES
) -> Any:
    """The JSON (or YAML, a superset of JSON) value stored in the file ``path``.

    JSON's non-standard ``NaN`` / ``Infinity`` are read as floats, which every
    validator then refuses naming the field. The limits of the module doc apply
    (``max_bytes`` and ``max_values`` default to a document's).

    Raises:
        DocumentError: the file is not a regular file, too large, too deep or too
            big, unreadable, not UTF-8, or not valid JSON / YAML.
    """
    if syntax not in SYNTAXES:
        raise ValueError(f"syntax {syntax!r}: expected one of {SYNTAXES}")
    path = Path(path).expanduser() if "\0" not in str(path) else Path(path)
    data = read_bytes(path, max_bytes)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DocumentError(path, f"cannot read: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    del data
    if syntax == "json" or text.lstrip()[:1] in ("{", "["):
        try:
            value = _json(path, text, max_values)
        except json.JSONDecodeError as exc:
            if syntax == "json":
                raise DocumentError(path, f"not valid JSON: {exc}") from None
            value = _yaml(path, text, max_values)  # YAML flow style, e.g. {objects: [...]}
    else:
        value = _yaml(path, text, max_values)
    check_structure(path, value, max_values)
    return value


def check_structure(path: str | Path, value: Any, max_values: int = MAX_VALUES, max_depth: int = MAX_DEPTH) -> int:
    """The number of values in ``value``, shared lists/objects (YAML aliases) counted each time.

    Computed once per shared node (no expansion). Returns it.

    Raises:
        DocumentError: deeper than ``max_depth``, more than ``max_values`` values, or a cycle.
    """
    if not isinstance(value, (list, dict)):
        return 1
    sizes: dict[int, int] = {}  # id -> expanded size of a finished node
    active: set[int] = set()  # ids on the current path (a cycle if met again)
    stack: list[list] = [[value, _children(value), 1]]  # node, iterator over its items, size so far
    active.add(id(value))
    while stack:
        frame = stack[-1]
        child = next(frame[1], _END)
        if child is _END:
            stack.pop()
            active.discard(id(frame[0]))
            sizes[id(frame[0])] = frame[2]
            if frame[2] > max_values:
                raise DocumentError(path, f"too many values (more than {max_values}, YAML aliases expanded)")
            if stack:
                stack[-1][2] += frame[2]
            continue
        if not isinstance(child, (list, dict)):
            frame[2] += 1
            continue
        key = id(child)
        if key in sizes:
            frame[2] += sizes[key]
            if frame[2] > max_values:
                raise DocumentError(path, f"too many values (more than {max_values}, YAML aliases expanded)")
        elif key in active:
            raise DocumentError(path, "a YAML alias refers to a list or mapping that contains it (a cycle)")
        elif len(stack) >= max_depth:
            raise DocumentError(path, f"nested deeper than {max_depth} levels")
        else:
            active.add(key)
            stack.append([child, _children(child), 1])
    return sizes[id(value)]


_END = object()


def _children(node: Any) -> Iterator[Any]:
    if isinstance(node, dict):
        return iter([*node.keys(), *node.values()])
    return iter(node)


_STRING = None


def _json(path: Path, text: str, max_values: int) -> Any:
    """json.loads after two linear scans: the number of values and the bracket depth.

    At most one value per comma or bracket, and the bracket depth outside strings (so a
    deep or huge input is refused before it is built).
    """
    global _STRING
    import re

    if text.count(",") + text.count("[") + text.count("{") > max_values:
        raise DocumentError(path, f"too many values (at most {max_values})")
    if text.count("[") + text.count("{") > MAX_DEPTH:
        _STRING = _STRING or re.compile(r'"(?:[^"\\\n]|\\.)*"')
        brackets = re.sub(r"[^\[\]{}]", "", _STRING.sub("", text))
        depth = 0
        for ch in brackets:
            depth += 1 if ch in "[{" else -1
            if depth > MAX_DEPTH:
                raise DocumentError(path, f"nested deeper than {MAX_DEPTH} levels")
    try:
        return json.loads(text, parse_constant=float, parse_int=_json_int)
    except RecursionError:
        raise DocumentError(path, f"nested deeper than {MAX_DEPTH} levels") from None


def _json_int(text: str) -> int | HugeInteger:
    digits = len(text) - (text[:1] == "-")
    return int(text) if digits <= MAX_INT_DIGITS else HugeInteger(digits)


_LOADER = None


def _yaml_loader() -> type:
    """A safe YAML loader (libyaml's when installed) whose integers and merge keys are bounded."""
    global _LOADER
    if _LOADER is not None:
        return _LOADER
    import yaml

    base = getattr(yaml, "CSafeLoader", None) or yaml.SafeLoader

    class Loader(base):  # type: ignore[misc, valid-type]  # the base is chosen at run time (libyaml's or not)
        def construct_yaml_int(self, node: yaml.ScalarNode) -> int | HugeInteger:
            text = str(node.value).replace("_", "")
            digits = len(text.lstrip("+-"))
            if digits > MAX_INT_DIGITS:
                return HugeInteger(digits)
            return super().construct_yaml_int(node)

        def flatten_mapping(self, node: yaml.MappingNode) -> None:
            super().flatten_mapping(node)
            self.merged = getattr(self, "merged", 0) + len(node.value)  # a merge key copies entries: count them
            if self.merged > MAX_VALUES:
                raise yaml.constructor.ConstructorError(
                    None, None, "too many entries copied by merge keys (<<)", node.start_mark
                )

    Loader.add_constructor("tag:yaml.org,2002:int", Loader.construct_yaml_int)
    _LOADER = Loader
    return Loader


def _yaml(path: Path, text: str, max_values: int) -> Any:
    """yaml.load after a streaming pass over the parser's events.

    The pass stops at the first level beyond MAX_DEPTH or value beyond ``max_values``
    (aliases counted once here).
    """
    import yaml

    loader = _yaml_loader()
    try:
        depth = count = 0
        for event in yaml.parse(text, Loader=loader):
            if isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                depth += 1
                if depth > MAX_DEPTH:
                    raise DocumentError(path, f"nested deeper than {MAX_DEPTH} levels")
            elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                depth -= 1
                continue
            elif not isinstance(event, (yaml.ScalarEvent, yaml.AliasEvent)):
                continue
            count += 1
            if count > max_values:
                raise DocumentError(path, f"too many values (at most {max_values})")
        return yaml.load(text, Loader=loader)  # noqa: S506 - a SafeLoader subclass
    except RecursionError:
        raise DocumentError(path, f"nested deeper than {MAX_DEPTH} levels") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "invalid syntax"
        raise DocumentError(path, f"not valid YAML/JSON{where}: {shorten(problem, 120)}") from None
