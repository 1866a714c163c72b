"""What a released package has: the licence text, a citation, a changelog, py.typed, a glossary
before first use, links to the tools it builds on, and no internal history in the README."""

from __future__ import annotations

import re
from pathlib import Path

import tomllib
import yaml

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_the_licence_is_the_bsd_3_clause_text_pyproject_names():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "BSD-3-Clause" and project["license-files"] == ["LICENSE"]
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("BSD 3-Clause License") and "the fivehand authors" in text
    # the three clauses of the SPDX text
    for clause in (
        "Redistributions of source code must retain",
        "Redistributions in binary form must reproduce",
        "Neither the name of the copyright holder nor the names of its",
    ):
        assert clause in text


def test_citation_cites_the_software_and_the_seed_paper():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software" and cff["authors"]
    assert cff["license"] == "BSD-3-Clause"
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert cff["version"] == project["version"]
    (paper,) = cff["references"]
    # the title as docs/hand-model.md names the seed paper
    assert f"*{paper['title']}*" in (ROOT / "docs" / "hand-model.md").read_text().replace("\n  ", " ")


def test_changelog_and_py_typed_ship():
    assert (ROOT / "CHANGELOG.md").read_text().startswith("# Changelog")
    assert (ROOT / "fivehand" / "py.typed").is_file()
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    assert "py.typed" in data["fivehand"]


GLOSSARY = ("TM", "CMC", "MCP", "PIP", "DIP", "IP", "fpc", "pcwf", "sfc")


def test_the_glossary_defines_each_abbreviation_before_its_first_use():
    start = README.index("## Glossary")
    table_end = README.index("\n\n", README.index("| term |", start))
    for term in GLOSSARY:
        # any use: the word, or inside a joint name such as index_mcp_flex or dip_pip
        uses = [m.start() for m in re.finditer(rf"(?<![A-Za-z]){term}(?![A-Za-z])", README, flags=re.IGNORECASE)]
        first = min(uses)
        assert start < first < table_end, (term, README[first - 40 : first + 40])


def test_the_tools_it_builds_on_are_linked():
    for name in ("Pinocchio", "MuJoCo", "coal", "ProxSuite", "SynGrasp", "ANSUR II"):
        assert re.search(rf"\[{re.escape(name)}\]\(https?://", README), name


def test_the_readme_holds_no_internal_history():
    assert "fivehand 0.1 " not in README and "fivehand 0.1)" not in README
    assert not re.search(r"#[\w-]*issue-\d", README)  # anchors named after work rounds
    assert "its peer" not in README
