"""The ``fivehand`` command line.

Each sub-command lives in its own module of this package and exposes
``register(subparsers)``, which adds its parser and sets ``func`` to a callable
``func(args) -> int``. :func:`main` dispatches, and for every command alike:

* turns every :class:`~fivehand.FivehandError` into exit code 2 with a
  one-line message, and Ctrl-C into exit code 130;
* ends quietly with exit code 141 (128 + SIGPIPE, what a shell reports) when
  whoever reads the output stops reading (``fivehand info --json | head -1``);
* shows help as plain text: the reStructuredText markup of the modules'
  docstrings (double back-quotes, ``:mod:`` roles) is removed from every
  description and help string (:func:`plain_text`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
from collections.abc import Sequence

from .._util.errors import FivehandError, one_line

#: Sub-command modules, in the order ``fivehand --help`` lists them.
COMMANDS: tuple[str, ...] = (
    "urdf",
    "mjcf",
    "srdf",
    "mesh",
    "info",
    "view",
    "report",
    "analyze",
    "stiffness",
    "paper",
    "workspace",
    "synthesize",
    "types",
    "plan",
    "simulate",
    "design",
    "schema",
)

#: Exit code when stdout's reader has gone (128 + SIGPIPE, as a shell reports it).
EXIT_BROKEN_PIPE = 141

_ROLE = re.compile(
    r":(?:py:)?(?:mod|func|class|meth|attr|data|obj|exc|const|ref|doc|term):`~?([^`<]*?)(?:\s*<[^>]*>)?`"
)
_LITERAL = re.compile(r"``(.+?)``", re.S)  # a literal may wrap onto the next line
_BOLD = re.compile(r"\*\*(.+?)\*\*", re.S)


def plain_text(text: str | None) -> str | None:
    """``text`` without reStructuredText markup: roles, literals, bold, ``::`` blocks.

    ``:class:`~fivehand.Hand``` becomes ``Hand`` (a leading ``~`` keeps the last
    component, as Sphinx shows it), ``:mod:`fivehand.synthesis.batch``` becomes
    ``fivehand.synthesis.batch``, double back-quoted literals lose their quotes, and a
    paragraph-ending ``::`` becomes ``:``.
    """
    if not text:
        return text

    def role(m: re.Match) -> str:
        target = m.group(1).strip()
        return target.rsplit(".", 1)[-1] if m.group(0).split("`", 1)[1].startswith("~") else target

    text = _ROLE.sub(role, text)
    text = _LITERAL.sub(r"\1", text)
    text = _BOLD.sub(r"\1", text)
    return re.sub(r"(\S)::(\s|$)", r"\1:\2", text)


def _clean(parser: argparse.ArgumentParser) -> None:
    """Apply :func:`plain_text` to a parser, its arguments and its sub-parsers, recursively."""
    parser.description = plain_text(parser.description)
    parser.epilog = plain_text(parser.epilog)
    for action in parser._actions:
        if action.help not in (None, argparse.SUPPRESS):
            action.help = plain_text(action.help)
        if isinstance(action, argparse._SubParsersAction):
            for choice in action._choices_actions:
                choice.help = plain_text(choice.help)
            for sub in dict.fromkeys(action.choices.values()):  # aliases share one parser
                _clean(sub)


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every sub-command registered."""
    from .. import __version__

    parser = argparse.ArgumentParser(
        prog="fivehand",
        description="Design and analyse a parameterised 5-finger, 25-DoF robot hand.",
    )
    parser.add_argument("--version", action="version", version=f"fivehand {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}_cmd").register(sub)
    _clean(parser)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code (0 ok, 2 bad input, 130 Ctrl-C, 141 closed pipe)."""
    try:
        try:
            code = _dispatch(argv)
        finally:  # also after --help / --version (SystemExit): a closed pipe shows here, not at exit
            sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    return code


def _dispatch(argv: Sequence[str] | None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except FivehandError as exc:
        exc = _keep_hint(exc)
        # one line: at most 300 characters of it before fivehand's advice, which is never cut
        print(one_line(f"fivehand {args.command}: error: {exc}", exc.hint), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"fivehand {args.command}: interrupted", file=sys.stderr)
        return 130


def _keep_hint(exc: FivehandError) -> FivehandError:
    """Rebuild a file's error that lost its cause's advice, with the advice as its hint.

    A file's error re-raised from one with advice (``raise DocumentError(path, str(err)) from None``,
    as ``Grasp.load`` does) cuts the advice with the reason.
    """
    from .._util.errors import hint_suffix
    from ..document.read import DocumentError

    cause = exc.__cause__ or exc.__context__
    hint = getattr(cause, "hint", "")
    if type(exc) is not DocumentError or exc.hint or not hint or not exc.reason.endswith(hint_suffix(hint)):
        return exc
    return DocumentError(exc.path, exc.reason[: len(exc.reason) - len(hint_suffix(hint))], hint)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's last flush cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # stdout is not a real file (tests capture it)
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
