"""Atomic outputs: whole file or nothing, usual permissions, clear error for a missing folder."""

import os
import stat

import pytest

from fivehand._util.atomic import OutputError, write_bytes_atomic, write_text_atomic
from fivehand.paper.grasp_examples import write_paper


def usual_mode():
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def test_text_and_bytes_land_whole_with_usual_mode(tmp_path):
    write_text_atomic(tmp_path / "a.txt", "héllo\n")
    write_bytes_atomic(tmp_path / "b.bin", b"\x89PNG")
    assert (tmp_path / "a.txt").read_text(encoding="utf-8") == "héllo\n"
    assert (tmp_path / "b.bin").read_bytes() == b"\x89PNG"
    for name in ("a.txt", "b.bin"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == usual_mode()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin"]


def test_failed_write_leaves_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "keep.txt"
    target.write_text("old")
    with pytest.raises(TypeError):
        write_bytes_atomic(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["keep.txt"]


def test_missing_folder_is_an_output_error(tmp_path):
    with pytest.raises(OutputError, match="does not exist"):
        write_text_atomic(tmp_path / "nope" / "x.txt", "x")


def test_paper_figures_are_world_readable_pngs(tmp_path):
    paths = write_paper(tmp_path)
    for p in paths:
        assert stat.S_IMODE(p.stat().st_mode) == usual_mode()
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in paths if p.suffix == ".png")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in paths)
