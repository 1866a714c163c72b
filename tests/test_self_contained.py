"""The repository stands alone: nothing it ships points outside it, and its own links resolve.

Scans every tracked file (``git ls-files``; the working tree without ``.venv`` and build
output when git is unavailable) for paths a user of a clone cannot follow: a parent
directory's ``shared`` folder, design notes that are not in the repository, absolute paths
of the machine it was written on.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Written split so that this file does not match itself.
OUTSIDE = [
    re.compile(r"\.\./" + "shared"),
    re.compile("shared" + r"/design/"),
    re.compile(r"(?<![\w.])/" + "work" + r"/"),
    re.compile("seed-paper" + r"\.txt"),
]
SKIP_DIRS = {".git", ".venv", "build", "dist", "out", "report", "__pycache__", ".pytest_cache", ".hypothesis"}


def tracked_files() -> list[Path]:
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
        files = [ROOT / p for p in listed.decode().split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        files = [p for p in ROOT.rglob("*") if p.is_file() and not SKIP_DIRS & set(p.relative_to(ROOT).parts)]
    return [p for p in files if p.is_file()]


def text_of(path: Path) -> str | None:
    data = path.read_bytes()
    if b"\0" in data[:8192]:
        return None  # binary (PNG, ...)
    return data.decode("utf-8", errors="replace")


def test_no_file_points_outside_the_repository():
    files = tracked_files()
    assert len(files) > 50  # the scan really saw the repository
    hits = []
    for path in files:
        text = text_of(path)
        if text is None:
            continue
        for lineno, line in enumerate(text.splitlines(), 1):
            if any(p.search(line) for p in OUTSIDE):
                hits.append(f"{path.relative_to(ROOT)}:{lineno}: {line.strip()[:120]}")
    assert hits == [], "paths outside the repository:\n" + "\n".join(hits)


def test_the_scan_catches_each_pattern():
    for bad in (
        "see ../" + "sha" + "red/x.md",
        "in shared" + "/design/hand-model.md",
        "/wo" + "rk/main/x",
        "the seed-" + "paper.txt",
    ):
        assert any(p.search(bad) for p in OUTSIDE), bad
    assert not any(p.search("docs/hand-model.md and fivehand/work/x.py") for p in OUTSIDE)


#: The binary files a clone may hold: images and meshes. Anything else binary (a profiler dump, an
#: archive, a compiled file) is a mistake to commit.
BINARY_ALLOWED = {".png", ".jpg", ".jpeg", ".gif", ".stl", ".obj", ".glb", ".ply", ".dae"}
#: ... and the hostile-input corpus, whose files are meant not to be valid text.
BINARY_ALLOWED_DIRS = ("tests/data/hostile/",)


def is_binary(data: bytes) -> bool:
    """True for bytes with a NUL in their first 8 KiB or that are not UTF-8 text."""
    if b"\0" in data[:8192]:
        return True
    try:
        data.decode("utf-8")
    except UnicodeDecodeError:
        return True
    return False


def test_committed_binary_files_are_images_or_meshes():
    files = tracked_files()
    binary = [p for p in files if is_binary(p.read_bytes())]
    assert any(p.suffix == ".png" for p in binary)  # the scan really sees the figures
    bad = [
        rel
        for rel in (p.relative_to(ROOT).as_posix() for p in binary)
        if Path(rel).suffix.lower() not in BINARY_ALLOWED and not rel.startswith(BINARY_ALLOWED_DIRS)
    ]
    assert bad == [], f"binary files outside the allow-list {sorted(BINARY_ALLOWED)}: {bad}"


def test_the_binary_check_catches_a_profiler_dump(tmp_path):
    import cProfile
    import pstats

    dump = tmp_path / "pp.out"
    cProfile.run("sum(range(10))", str(dump))
    assert pstats.Stats(str(dump)).total_calls > 0
    assert is_binary(dump.read_bytes()) and dump.suffix not in BINARY_ALLOWED
    assert not is_binary("a text file, UTF-8: μ ≤ 1\n".encode())


MD_LINK = re.compile(r"\]\(([^)\s]+)\)")
DOC_PATH = re.compile(r"\bdocs/[\w.-]+\.md\b")


@pytest.mark.parametrize("doc", ["README.md", "docs/conventions.md", "docs/hand-model.md", "bench/README.md"])
def test_relative_links_of_the_docs_resolve(doc):
    path = ROOT / doc
    missing = []
    for target in MD_LINK.findall(path.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        if not (path.parent / target.split("#")[0]).exists():
            missing.append(target)
    assert missing == []


def test_every_docs_page_named_in_the_repository_exists():
    named = set()
    for path in tracked_files():
        text = text_of(path)
        if text is not None:
            named |= set(DOC_PATH.findall(text))
    assert {"docs/conventions.md", "docs/hand-model.md"} <= named
    assert sorted(p for p in named if not (ROOT / p).is_file()) == []
