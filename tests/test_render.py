"""Rendering is deterministic, cached under a hash of its inputs, written atomically."""

import os

import fivehand
from fivehand.hand.parameters import HandParameters
from fivehand.hand.render import cache_dir, cache_key, render_urdf


def test_render_is_deterministic_and_matches_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("FIVEHAND_CACHE_DIR", str(tmp_path))
    p = HandParameters(hl=0.2, hb=0.1)
    fresh1 = render_urdf(p, use_cache=False)
    fresh2 = render_urdf(p, use_cache=False)
    assert fresh1 == fresh2
    assert list(tmp_path.iterdir()) == []  # use_cache=False writes nothing
    cached = render_urdf(p)
    files = list(tmp_path.iterdir())
    assert len(files) == 1 and files[0].read_text() == fresh1 == cached
    assert cache_key(p)[:32] in files[0].name
    assert not [f for f in files if f.name.endswith(".tmp")]


def test_cache_key_changes_with_every_argument():
    base = HandParameters()
    variants = [
        HandParameters(hl=0.2),
        HandParameters(hb=0.085),
        HandParameters(side="left"),
        HandParameters(proportions="buchholz"),
        HandParameters(radius_scale=0.9),
        HandParameters(density=1000.0),
    ]
    keys = {cache_key(base)} | {cache_key(v) for v in variants}
    assert len(keys) == 1 + len(variants)


def test_cache_is_used(tmp_path, monkeypatch):
    monkeypatch.setenv("FIVEHAND_CACHE_DIR", str(tmp_path))
    p = HandParameters(hl=0.18, hb=0.08)
    render_urdf(p)
    (path,) = tmp_path.iterdir()
    path.write_text("<robot name='from-cache'/>")
    assert render_urdf(p) == "<robot name='from-cache'/>"


def test_unwritable_cache_still_renders(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("FIVEHAND_CACHE_DIR", str(blocker / "sub"))
    assert "<robot" in fivehand.urdf_string(hl=0.19, hb=0.09)
    assert cache_dir() == blocker / "sub"


def test_urdf_text_has_no_machine_specific_path():
    text = fivehand.urdf_string()
    assert os.path.dirname(fivehand.__file__) not in text
    assert "HL:=0.19" in text
