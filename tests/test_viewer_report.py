"""``fivehand report``: the demo page, its files, and its screenshot."""

from __future__ import annotations

import html.parser
import json

import numpy as np
import pytest
from PIL import Image

from fivehand import cli
from fivehand.report import page as report
from fivehand.viewer.browser import chromium_path


class _Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.cells = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag in ("a", "img", "iframe"):
            self.links.append(a.get("href") or a.get("src"))

    def handle_data(self, data):
        self.cells.append(data.strip())


def test_report_links_only_files_it_wrote_and_shows_the_info_table(right_hand, tmp_path):
    index = report.write_report(tmp_path / "rep", right_hand, figures=False)
    parser = _Links()
    parser.feed(index.read_text())
    assert "hand.html" in parser.links and "fivehand_right.urdf" in parser.links and "info.json" in parser.links
    for link in parser.links:
        assert (index.parent / link).is_file(), link
    info = json.loads((index.parent / "info.json").read_text())
    assert info["dof_total"] == 25
    assert (index.parent / "fivehand_right.urdf").read_text() == right_hand.urdf
    # every joint and its limits appear in the table
    for j in info["joints"]:
        i = parser.cells.index(j["name"])
        assert parser.cells[i + 1 : i + 3] == [f"{j['lower_deg']:.1f}", f"{j['upper_deg']:.1f}"]
    assert "<script" in (index.parent / "hand.html").read_text()


def test_missing_or_failing_sections_are_skipped_with_a_note(right_hand, tmp_path, monkeypatch):
    def broken(out):
        raise ImportError("no module named fivehand.paper.workspace_figures")

    def fine(out):
        (out / "f.png").write_bytes(b"png")
        (out / "summary.json").write_text("{}")
        return "A caption.", [out / "f.png", out / "summary.json"]

    monkeypatch.setattr(report, "SECTIONS", (("Workspace", broken), ("Grasp analysis", fine)))
    page = report.write_report(tmp_path, right_hand).read_text()
    assert "<h2>Workspace</h2><p class='note'>Skipped: no module named fivehand.paper.workspace_figures.</p>" in page
    assert "<img src='f.png'" in page and "<a href='summary.json'>" in page and "A caption." in page


def test_report_cli_exit_2_when_out_cannot_be_created(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cli, "COMMANDS", ("report",))
    (tmp_path / "file").write_text("")
    assert cli.main(["report", "--out", str(tmp_path / "file" / "sub"), "--no-figures"]) == 2
    assert "cannot create output directory" in capsys.readouterr().err


@pytest.mark.skipif(chromium_path() is None, reason="needs /usr/bin/chromium")
def test_report_screenshot_is_small_and_shows_the_hand(right_hand, tmp_path):
    index = report.write_report(tmp_path, right_hand, figures=False)
    png = report.screenshot_report(index, tmp_path / "report.png")
    assert png.stat().st_size < 300_000
    img = np.asarray(Image.open(png).convert("RGB"), dtype=int)
    assert img.shape == (700, 1000, 3)
    # The embedded 3-D view (left column) holds skin-coloured pixels: WebGL drew the hand.
    view = img[130:520, 20:530].reshape(-1, 3)
    skin = (view[:, 0] > view[:, 1] + 15) & (view[:, 1] > view[:, 2] + 15)
    assert skin.sum() > 3000
