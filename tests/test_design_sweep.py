"""Sweep files: expansion, one-line errors naming the field, mesh paths relative to the file, and the
published JSON Schema checked by a second validator (jsonschema)."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import trimesh
import yaml

from fivehand.cli import main
from fivehand.design import SweepFileError, load_sweep
from fivehand.design.anthropometry import PERCENTILES
from fivehand.document.schema import json_schema

EXAMPLE = Path(__file__).parents[1] / "examples" / "design" / "percentile_hands.yaml"
BASE = {"hands": {"percentiles": {}}, "objects": [{"type": "sphere", "radius": 0.03, "mass": 0.1}], "mu": 0.5}


def write(tmp_path, data, name="sweep.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_example_sweep_expands_hand_major_with_three_seeds():
    sweep = load_sweep(EXAMPLE)
    labels = [h.label for h in sweep.hands]
    assert labels == [f"{s}-p{p}" for s in ("female", "male") for p in (5, 50, 95)]
    assert [(round(h.params.hl * 1000), round(h.params.hb * 1000)) for h in sweep.hands] == [
        PERCENTILES[s][p] for s in ("female", "male") for p in (5, 50, 95)
    ]
    assert len(sweep.seeds) >= 3
    n = len(sweep.objects) * len(sweep.mus) * len(sweep.seeds)
    assert len(sweep.jobs) == len(sweep.hands) * n
    first = [c[0].label for c in sweep.cells()][:n]
    assert set(first) == {"female-p5"}  # the first hand's runs come first
    assert len(set(sweep.job_ids)) == len(sweep.jobs)


def test_grid_and_explicit_hands_in_each_proportions(tmp_path):
    sweep = load_sweep(
        write(
            tmp_path,
            {
                **BASE,
                "hands": {
                    "grid": {"hl": {"start": 0.16, "stop": 0.20, "num": 3}, "ratio": [0.42, 0.48]},
                    "explicit": [{"name": "big", "hl": 0.23, "hb": 0.105}],
                },
                "proportions": ["paper", "buchholz"],
            },
        )
    )
    assert len(sweep.hands) == (3 * 2 + 1) * 2
    grid = [h for h in sweep.hands if h.source == "grid" and h.params.proportions == "paper"]
    np.testing.assert_allclose(
        [(h.params.hl, h.ratio) for h in grid], [(hl, r) for hl in (0.16, 0.18, 0.20) for r in (0.42, 0.48)], atol=1e-6
    )
    assert {h.label for h in sweep.hands if h.source == "explicit"} == {"big/paper", "big/buchholz"}
    assert len({h.hand_id for h in sweep.hands}) == len(sweep.hands)


def test_a_mesh_path_is_taken_from_the_sweep_files_folder(tmp_path):
    (tmp_path / "meshes").mkdir()
    trimesh.creation.cylinder(radius=0.03, height=0.08).export(tmp_path / "meshes" / "can.stl")
    data = {**BASE, "objects": [{"name": "can", "type": "mesh", "path": "meshes/can.stl", "density": 500}]}
    sweep = load_sweep(write(tmp_path, data))
    assert sweep.objects[0][1]["path"] == str((tmp_path / "meshes" / "can.stl").resolve())
    data["objects"][0]["path"] = "meshes/none.stl"
    with pytest.raises(SweepFileError, match=r"objects\[0\] \(can\).*none\.stl"):
        load_sweep(write(tmp_path, data))


@pytest.mark.parametrize(
    "change, message",
    [
        (
            {"hands": {"grid": {"hl": [0.19], "ratio": [0.62]}}},
            r"hands\.grid\.ratio\[0\]=0\.62 is invalid: allowed \[0\.38, 0\.58\]",
        ),
        (
            {"hands": {"grid": {"hl": {"start": 0.1, "stop": 0.6, "num": 3}, "ratio": [0.45]}}},
            r"hands\.grid\.hl: the range 0\.1 \.\. 0\.6 leaves",
        ),
        ({"hands": {}}, r"hands: give at least one of grid, percentiles, explicit"),
        (
            {"hands": {"percentiles": {"p": [25]}}},
            r"hands\.percentiles\.p\[0\]=25 is invalid: allowed one of 5 \| 50 \| 95",
        ),
        ({"hands": {"percentiles": {}, "explicit": [{"hl": 0.193, "hb": 0.088}]}}, r"is the same hand as 'male-p50'"),
        (
            {"objects": [{"name": "b", "type": "box", "size": [0.1, 0.1, 0.1], "mass": -1}]},
            r"objects\[0\] \(b\): mass=-1",
        ),
        ({"mu": [0.5, 0.5]}, r"mu: \[0\.5, 0\.5\] repeats a value"),
        ({"seeds": 0}, r"seeds"),
        ({"pareto": ["mass_kg", "speed"]}, r"pareto\[1\]: 'speed' is not a metric of this sweep"),
        ({"optimize": {"hl": [0.2, 0.18]}}, r"optimize\.hl: \[0\.2, 0\.18\] is not a range"),
        ({"optimize": {"points": 4}}, r"optimize\.points: 4 is even"),
        ({"optimize": {"reference": "male-p60"}}, r"optimize\.reference: 'male-p60' is not a percentile hand"),
        ({"grasp_metrics": ["speed"]}, r"grasp_metrics\[0\].*allowed one of hold_rate"),
        ({"colour": "red"}, r"colour='red' is invalid: allowed one of the keys hands, proportions"),
    ],
)
def test_bad_fields_are_named_on_one_line(tmp_path, change, message):
    with pytest.raises(SweepFileError, match=message) as info:
        load_sweep(write(tmp_path, {**BASE, **change}))
    assert "\n" not in str(info.value) and str(info.value).startswith(str(tmp_path / "sweep.yaml"))


def test_the_cli_refuses_a_bad_sweep_with_exit_2_and_writes_nothing(tmp_path, capsys):
    path = write(tmp_path, {**BASE, "mu": 11})
    assert main(["design", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("fivehand design: error:") and "mu" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_the_json_schema_accepts_the_example_and_refuses_what_the_reader_refuses(tmp_path):
    schema = json_schema("design")
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    validator.validate(yaml.safe_load(EXAMPLE.read_text()))
    for bad in (
        {**BASE, "colour": 1},
        {**BASE, "hands": {"grid": {"hl": [0.19], "ratio": [0.7]}}},
        {**BASE, "seeds": 0},
        {k: v for k, v in BASE.items() if k != "objects"},
    ):
        assert not validator.is_valid(bad), bad
        with pytest.raises(SweepFileError):
            load_sweep(write(tmp_path, bad))
    assert main(["schema", "design", "-o", str(tmp_path / "s.json")]) == 0
    assert json.loads((tmp_path / "s.json").read_text()) == schema


def test_the_documented_sweep_format_is_a_valid_sweep():
    """The annotated sweep file of docs/design-study.md passes the schema and the reader (its mesh is the example's)."""
    import re

    from fivehand.design import expand_sweep

    text = (Path(__file__).parents[1] / "docs" / "design-study.md").read_text(encoding="utf-8")
    block = re.search(r"A sweep file .*?```yaml\n(.*?)```", text, flags=re.S).group(1)
    data = yaml.safe_load(block)
    jsonschema.Draft202012Validator(json_schema("design")).validate(data)
    sweep = expand_sweep(data, EXAMPLE)
    assert len(sweep.hands) == (3 * 2 + 6 + 1) * 2 and len(sweep.seeds) == 3
    assert [name for name, _ in sweep.objects] == ["rectangle", "mug"]
