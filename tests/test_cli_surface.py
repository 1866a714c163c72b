"""The command line's surface: the synopsis of docs/cli.md against argparse, plain-text help,
``--version``, closed pipes, progress output in logs, the hand flags on every hand command.

The synopsis test parses the "Synopsis" block of docs/cli.md and walks the real parsers, so a
command or flag added later is checked as soon as it exists.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import io
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from fivehand._util.progress import ProgressBar
from fivehand.cli import build_parser, plain_text

ROOT = Path(__file__).resolve().parents[1]
FLAG = re.compile(r"(?<![\w-])(--?[A-Za-z][\w-]*)")


def synopsis() -> dict[str, set[str]]:
    """``{command: flags}`` of the "Synopsis" block of docs/cli.md (``""``: the top level)."""
    text = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    block = re.search(r"## Synopsis\n\n```sh\n(.*?)```", text, re.S)
    assert block, "docs/cli.md has no Synopsis block"
    variables, commands, current = {}, {}, None
    for line in block.group(1).splitlines():
        if m := re.match(r'^([A-Z_]+)="(.*)"$', line):
            variables[m.group(1)] = m.group(2)
            continue
        for name, value in variables.items():
            line = line.replace(f"${name}", value)
        if line.startswith("fivehand"):
            words = line.split()
            current = words[1] if len(words) > 1 and not words[1].startswith("-") else ""
            assert current not in commands, f"{current!r} listed twice"
            commands[current] = set()
        elif not line.startswith(" ") or current is None:
            continue
        commands[current] |= set(FLAG.findall(line))
    return commands


def parsers() -> dict[str, argparse.ArgumentParser]:
    top = build_parser()
    out = {"": top}
    for action in top._actions:
        if isinstance(action, argparse._SubParsersAction):
            out.update(action.choices)
    return out


def flags_of(parser: argparse.ArgumentParser) -> list[tuple[str, ...]]:
    """The option strings of each optional argument but ``-h/--help``."""
    return [
        tuple(a.option_strings) for a in parser._actions if a.option_strings and not isinstance(a, argparse._HelpAction)
    ]


def test_the_synopsis_parser_reads_flags_variables_and_continuations():
    assert FLAG.findall("[--pose open|fist | --q FILE] [-o x.urdf] tcp://HOST:PORT a-b") == ["--pose", "--q", "-o"]
    commands = synopsis()
    assert {"--hl", "--density", "-o"} <= commands["urdf"]  # from $HAND and the line itself
    assert "--html" in commands["view"]  # a continuation line


def test_the_synopsis_lists_every_command_and_flag_and_nothing_else():
    listed, real = synopsis(), parsers()
    assert sorted(listed) == sorted(real), "commands in docs/cli.md vs in argparse"
    problems = []
    for name, parser in real.items():
        known = {s for strings in flags_of(parser) for s in strings}
        for strings in flags_of(parser):
            if not set(strings) & listed[name]:
                problems.append(f"fivehand {name}: {'/'.join(strings)} is missing from docs/cli.md")
        for flag in sorted(listed[name] - known):
            problems.append(f"fivehand {name}: docs/cli.md lists {flag}, which does not exist")
    assert problems == []


ROLE = re.compile(r"``|:(mod|func|class|meth|attr|data|obj|exc|ref):`|\*\*")


def test_every_help_text_is_plain():
    for name, parser in parsers().items():
        text = parser.format_help()
        assert ROLE.search(text) is None, f"fivehand {name} --help:\n{text}"
    assert "fivehand.synthesis.batch.jobfile" in parsers()["synthesize"].format_help()  # the role's target stays


@pytest.mark.parametrize(
    "rst, plain",
    [
        (
            "see :mod:`fivehand.synthesis.batch.jobfile` and ``--out DIR``",
            "see fivehand.synthesis.batch.jobfile and --out DIR",
        ),
        (":class:`~fivehand.viewer.Scene` draws", "Scene draws"),
        (":py:func:`load_hand <fivehand.hand.load_hand>`", "load_hand"),
        ("**bold** and a block::\n\n    x", "bold and a block:\n\n    x"),
        ("a plain sentence: 1 < 2", "a plain sentence: 1 < 2"),
    ],
)
def test_plain_text_removes_the_markup(rst, plain):
    assert plain_text(rst) == plain


def test_version_is_the_installed_package_version(capsys):
    with pytest.raises(SystemExit) as exit_:
        build_parser().parse_args(["--version"])
    assert exit_.value.code == 0
    version = re.search(r'^version = "([^"]+)"', (ROOT / "pyproject.toml").read_text(), re.M).group(1)
    assert capsys.readouterr().out.strip() == f"fivehand {version}"
    assert importlib.metadata.version("fivehand") == version


@pytest.mark.parametrize("argv", [["info", "--json"], ["urdf"], ["--help"], ["info", "--bad-flag"]])
def test_a_closed_pipe_ends_quietly(argv):
    """The reader is gone before anything is written: exit 0 or 141, no traceback."""
    read, write = os.pipe()
    os.close(read)
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "fivehand", *argv], stdout=write, stderr=subprocess.PIPE, timeout=120
        )
    finally:
        os.close(write)
    err = proc.stderr.decode()
    assert "Traceback" not in err and "BrokenPipe" not in err and "Exception ignored" not in err, err
    assert proc.returncode in ((2,) if "--bad-flag" in argv else (0, 141)), (proc.returncode, err)


def test_head_of_a_long_output_ends_quietly():
    proc = subprocess.run(
        f"{shlex.quote(sys.executable)} -m fivehand urdf | head -c 100 >/dev/null; echo ${{PIPESTATUS[0]}}",
        shell=True,
        executable="/bin/bash",
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.stdout.strip() in ("0", "141") and "Traceback" not in proc.stderr, proc


# -- progress ---------------------------------------------------------------------
def test_progress_in_a_log_is_one_plain_line_per_stage():
    log = io.StringIO()  # not a terminal
    bar = ProgressBar("sampling", "configurations", stream=log)
    for _ in range(10):
        bar.update(100, 1000)
    bar.close()
    bar.close()
    assert "\r" not in log.getvalue()
    lines = log.getvalue().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sampling: 1,000 of 1,000 configurations in ")


def test_progress_on_a_terminal_redraws_in_place():
    tty = io.StringIO()
    tty.isatty = lambda: True
    bar = ProgressBar("synthesis", "jobs", stream=tty)
    for _ in range(4):
        bar.update(1, 4)
    bar.close()
    out = tty.getvalue()
    assert out.count("\r") == 4 and out.endswith("100% of 4 jobs\n") and out.count("\n") == 1


def test_the_batch_runner_writes_plain_lines_into_a_log(tmp_path, capsys):
    from batch_fakes import fake_synthesize  # noqa: F401  (a picklable stand-in synthesiser)

    from fivehand import HandParameters
    from fivehand.synthesis import SynthesisJob
    from fivehand.synthesis.batch.runner import run_jobs

    jobs = [
        SynthesisJob(HandParameters(), {"type": "sphere", "radius": r, "mass": 0.1}, mu=0.5, n_grasps=1)
        for r in (0.02, 0.03)
    ]
    run_jobs(jobs, tmp_path / "out", synthesize_fn=fake_synthesize, workers=1)
    err = capsys.readouterr().err
    assert "\r" not in err and re.fullmatch(r"synthesis: 2 of 2 jobs in [\d.]+ s\n", err), repr(err)


# -- the hand flags --------------------------------------------------------------------
HAND_FLAGS = {"--hl", "--hb", "--side", "--proportions", "--radius-scale", "--density"}


def test_every_command_with_hand_flags_has_all_of_them():
    with_hand = {n: p for n, p in parsers().items() if "--hl" in {s for f in flags_of(p) for s in f}}
    assert {"urdf", "info", "view", "report", "workspace"} <= set(with_hand)
    for name, parser in with_hand.items():
        assert HAND_FLAGS <= {s for f in flags_of(parser) for s in f}, name


def test_density_and_radius_scale_reach_the_hand(capsys, tmp_path):
    """Mass is linear in density (bar the five nominal 1e-6 kg tip links); radii scale the URDF."""
    import json
    import xml.etree.ElementTree as ET

    from fivehand.cli import main

    masses = []
    for density in ("1100", "2750"):
        assert main(["info", "--json", "--density", density]) == 0
        masses.append(json.loads(capsys.readouterr().out)["total_mass_kg"])
    tips = 5e-6
    assert (masses[1] - tips) == pytest.approx(2.5 * (masses[0] - tips), rel=1e-9)
    radii = []
    for scale in ("1", "0.5"):
        assert main(["urdf", "--radius-scale", scale]) == 0
        urdf = ET.fromstring(capsys.readouterr().out)
        radii.append([float(s.get("radius")) for s in urdf.iter("sphere")])
    assert len(radii[0]) > 20
    assert radii[1] == pytest.approx([0.5 * r for r in radii[0]], rel=1e-9)
    assert main(["view", "--density", "5", "--html", str(tmp_path / "v.html")]) == 2
    assert "density" in capsys.readouterr().err
