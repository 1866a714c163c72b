"""One convention for every command that writes files: stdout carries only the data, each file
written is one ``wrote PATH`` line on stderr, and ``--quiet`` leaves those lines out."""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile_check import run_cli

from fivehand.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
TRIPOD = str(ROOT / "examples" / "grasps" / "box_tripod.json")
OUTPUT_FLAGS = {"-o", "--output", "--out", "--html"}


def _subcommands():
    parser = build_parser()
    (sub,) = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    return sub.choices


def test_every_command_that_writes_files_takes_quiet():
    writers = {name: {s for a in p._actions for s in a.option_strings} for name, p in _subcommands().items()}
    writers = {name: flags for name, flags in writers.items() if flags & OUTPUT_FLAGS}
    assert {
        "urdf",
        "mjcf",
        "srdf",
        "mesh",
        "analyze",
        "stiffness",
        "schema",
        "paper",
        "view",
        "report",
        "workspace",
        "synthesize",
        "design",
    } <= set(writers)
    assert [name for name, flags in writers.items() if "--quiet" not in flags] == []


CASES = {
    "urdf": (["urdf", "-o", "{d}/h.urdf"], ["h.urdf"]),
    "mjcf": (["mjcf", "-o", "{d}/h.xml", "--scene"], ["h.xml", "scene_h.xml"]),
    "srdf": (["srdf", "-o", "{d}/h.srdf"], ["h.srdf"]),
    "schema": (["schema", "job", "-o", "{d}/job.json"], ["job.json"]),
    "analyze": (["analyze", TRIPOD, "--json", "-o", "{d}/a.json"], ["a.json"]),
    "mesh": (["mesh", "--format", "obj", "-o", "{d}/h.obj"], ["h.obj"]),
}


@pytest.mark.parametrize("quiet", [False, True])
@pytest.mark.parametrize("case", list(CASES))
def test_a_file_written_is_one_line_on_stderr_unless_quiet(tmp_path, case, quiet):
    argv, files = CASES[case]
    argv = [a.format(d=tmp_path) for a in argv] + (["--quiet"] if quiet else [])
    rc, out, err, _ = run_cli(argv)
    assert rc == 0, err
    assert out == ""
    assert err == ("" if quiet else "".join(f"wrote {tmp_path / f}\n" for f in files))
    assert all((tmp_path / f).stat().st_size > 0 for f in files)


def test_data_on_stdout_is_not_announced(tmp_path):
    rc, out, err, _ = run_cli(["urdf"])
    assert rc == 0 and out.startswith("<?xml") and err == ""
    rc, out, err, _ = run_cli(["stiffness", TRIPOD])  # refused: the error still shows with --quiet
    rc2, out2, err2, _ = run_cli(["stiffness", TRIPOD, "--quiet"])
    assert rc == rc2 == 2 and err == err2 and err.startswith("fivehand stiffness: error: ")


def test_paper_reports_each_file(tmp_path):
    rc, out, err, _ = run_cli(["paper", "--out", str(tmp_path)])
    assert rc == 0 and out == ""
    lines = err.splitlines()
    assert lines and all(line.startswith(f"wrote {tmp_path}") for line in lines)
    assert {Path(line[len("wrote ") :]).name for line in lines} >= {"report.md"}
    assert all(Path(line[len("wrote ") :]).is_file() for line in lines)
