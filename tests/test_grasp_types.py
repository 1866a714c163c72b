"""Grasp types (the Feix taxonomy): the templates, the definition check, typed synthesis.

Independent sources: the taxonomy's own table (``reference.FEIX``), closed-form extents, and
grasp documents read back as plain JSON, their definition re-checked here from the link names,
the joint angles by name and the normals, without fivehand's checker.
"""

import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from reference import FEIX
from type_recheck import meets_definition

from fivehand import HandParameters, InvalidParameter, SynthesisJob, UnknownName
from fivehand.document.grasp import Grasp
from fivehand.grasp_types import (
    THUMB_ABDUCTED,
    THUMB_ADDUCTED,
    grasp_type,
    grasp_types,
    link_part,
    shape_class,
    type_mismatch,
)
from fivehand.grasp_types.definition import CIRCLE_DEG, ROW_DEG
from fivehand.grasp_types.template import parse_template
from fivehand.synthesis import synthesize

HAND = HandParameters()


def test_the_templates_name_feix_types_as_the_taxonomy_does():
    types = grasp_types()
    assert len(types) >= 16
    for t in types.values():
        title, power, opposition, thumb = FEIX[t.feix]
        assert (t.title, t.power, t.opposition, t.thumb) == (title, power, opposition, thumb), t.name
        assert t.definition and t.name == t.title.lower().replace(" ", "_")
    assert {t.thumb for t in types.values()} == {"abducted", "adducted"}
    assert {t.opposition for t in types.values()} == {"palm", "pad", "side"}
    assert [t.feix for t in types.values()] == sorted(t.feix for t in types.values())


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("feix", 34, "feix"),
        ("thumb", "sideways", "thumb"),
        ("contacts", {"thumb": "pad", "elbow": "any"}, "contacts"),
        ("contacts", {"thumb": "grip"}, "contacts.thumb"),
        ("objects", {"shapes": ["long"], "width": [0.5, 0.2]}, "width"),
        ("objects", {"shapes": ["torus"], "width": [0.1, 0.2]}, "shapes"),
        ("colour", "red", "field"),
    ],
)
def test_a_wrong_template_field_is_named(field, value, match):
    d = {
        "feix": 14, "title": "Tripod", "definition": "x", "power": "precision", "opposition": "pad",
        "thumb": "abducted", "vf2": ["index", "middle"], "generator": "pads", "arrangement": "circle",
        "objects": {"shapes": ["compact"], "width": [0.05, 0.35]},
        "contacts": {"thumb": "pad", "index": "pad", "middle": "pad"},
    }  # fmt: skip
    parse_template("tripod", d)  # the valid one
    with pytest.raises(InvalidParameter, match=match):
        parse_template("tripod", {**d, field: value})


def test_unknown_type_names_the_types():
    with pytest.raises(UnknownName, match="tripod"):
        grasp_type("tripodd")


@pytest.mark.parametrize(
    ("extents", "shape", "width"),
    [
        ((0.02, 0.02, 0.12), "long", 0.02),  # a rod: across its axis
        ((0.07, 0.07, 0.015), "disk", 0.07),  # a lid: its diameter
        ((0.05, 0.05, 0.05), "compact", 0.05),  # a cube
        ((0.06, 0.06, 0.06), "compact", 0.06),  # a ball
        ((0.1, 0.07, 0.015), "long", 0.07),  # a slab: a / b = 1.43 >= 1.3, across its width
        ((0.12, 0.1, 0.03), "disk", 0.12),  # a plate: a / b = 1.2, c / b = 0.3
    ],
)
def test_shape_class_of_closed_form_extents(extents, shape, width):
    assert shape_class(extents) == (shape, width)


def test_shape_class_refuses_bad_extents():
    with pytest.raises(InvalidParameter, match="extents"):
        shape_class([0.1, 0.0, 0.1])


def test_bad_definition_and_side_inputs_are_named():
    tripod = grasp_type("tripod")
    with pytest.raises(InvalidParameter, match="normals.shape"):
        type_mismatch(tripod, ["thumb_tip", "index_tip"], np.zeros((3, 3)), 0.5)
    with pytest.raises(InvalidParameter, match="radial.shape"):
        type_mismatch(tripod, ["thumb_tip"], np.zeros((1, 3)), 0.5, np.zeros((2, 3)))
    from fivehand import load_hand
    from fivehand.grasp_types import radial_directions

    hand = load_hand()
    data = hand.model.createData()
    import pinocchio as pin

    pin.forwardKinematics(hand.model, data, hand.q_neutral())
    for bad in ("index_midle", "elbow"):
        with pytest.raises(UnknownName, match="index_middle"):
            radial_directions(hand, data, [bad])
    r = radial_directions(hand, data, ["index_middle", "thumb_tip", "wrist"])
    assert np.allclose(r[0], [0, 1, 0], atol=0.3) and not r[1:].any()  # toward the thumb (+y), at rest


def test_links_map_to_digits_segments_and_the_palm():
    assert link_part("index_tip") == ("index", "pad")
    assert link_part("thumb_proximal") == ("thumb", "proximal")
    assert link_part("middle_metacarpal")[0] == "palm" and link_part("wrist")[0] == "palm"
    assert link_part("thumb_metacarpal") == ("thumb", "metacarpal")


def _unit(deg):
    r = math.radians(deg)
    return [math.cos(r), math.sin(r), 0.0]


def test_type_mismatch_reasons():
    tripod = grasp_type("tripod")
    links = ["thumb_tip", "index_tip", "middle_tip"]
    spread = np.array([[-1.0, 0, 0], _unit(60), _unit(-60)])
    ok = math.radians(30)
    assert type_mismatch(tripod, links, spread, ok) is None
    assert type_mismatch(tripod, links[:2], spread[:2], ok) == "middle_missing"
    assert type_mismatch(tripod, ["thumb_tip", "index_tip", "middle_distal"], spread, ok) == "middle_not_pad"
    assert type_mismatch(tripod, [*links, "ring_tip"], np.vstack([spread, _unit(0)]), ok) == "ring_touches"
    assert type_mismatch(tripod, [*links, "wrist"], np.vstack([spread, [0, 0, 1.0]]), ok) == "palm_touches"
    assert type_mismatch(tripod, links, spread, THUMB_ABDUCTED - 1e-3) == "thumb_not_abducted"
    narrow = np.array([[-1.0, 0, 0], _unit(CIRCLE_DEG / 2 - 1), _unit(-CIRCLE_DEG / 2 + 1)])
    assert type_mismatch(tripod, links, narrow, ok) == "not_circle"
    row = grasp_type("prismatic_2_finger")
    tight = np.array([[-1.0, 0, 0], _unit(ROW_DEG / 2 - 1), _unit(-ROW_DEG / 2 + 1)])
    assert type_mismatch(row, links, tight, ok) is None
    wide = np.array([[-1.0, 0, 0], _unit(ROW_DEG / 2 + 1), _unit(-ROW_DEG / 2 - 1)])
    assert type_mismatch(row, links, wide, ok) == "not_row"
    hook = grasp_type("fixed_hook")
    wrap = ["index_middle", "middle_middle", "ring_distal", "middle_metacarpal"]
    n = np.tile([0, 0, 1.0], (4, 1))
    assert type_mismatch(hook, wrap, n, THUMB_ADDUCTED) is None
    assert type_mismatch(hook, wrap, n, THUMB_ADDUCTED + 1e-3) == "thumb_not_adducted"
    assert type_mismatch(hook, [*wrap, "thumb_distal"], np.vstack([n, n[:1]]), 0.0) == "thumb_touches"
    assert type_mismatch(hook, wrap[1:], n[1:], 0.0) == "too_few_fingers"
    assert type_mismatch(hook, wrap[:3], n[:3], 0.0) == "palm_missing"


def test_the_side_rule_needs_a_contact_pressing_along_the_segments_radial_direction():
    lateral = grasp_type("lateral")
    links = ["thumb_tip", "index_middle", "index_proximal"]
    normals = np.array([[0, -1.0, 0], [0, 1.0, 0], [0, 1.0, 0]])
    radial = np.array([[0, 0, 0], [0, 1.0, 0], [0, 1.0, 0]])
    adducted = THUMB_ADDUCTED
    assert type_mismatch(lateral, links, normals, adducted, radial) is None
    assert type_mismatch(lateral, links, normals, adducted, None) == "index_not_side"
    tilted = np.array([[0, -1.0, 0], _unit(90 - 44), _unit(90 - 44)])  # 44 degrees off the radial y
    assert type_mismatch(lateral, links, tilted, adducted, radial) is None
    off = np.array([[0, -1.0, 0], _unit(90 - 46), _unit(90 - 46)])
    assert type_mismatch(lateral, links, off, adducted, radial) == "index_not_side"
    pads_only = ["thumb_tip", "index_tip"]
    assert type_mismatch(lateral, pads_only, normals[:2], adducted, radial[:2]) == "index_not_side"


# -- typed synthesis, each grasp re-checked from its document as plain JSON ---------------------------

CYL60 = {"type": "cylinder", "radius": 0.03, "height": 0.14, "mass": 0.2}
CYL20 = {"type": "cylinder", "radius": 0.01, "height": 0.12, "mass": 0.05}
BALL = {"type": "sphere", "radius": 0.03, "mass": 0.1}
CUBE = {"type": "box", "size": [0.05, 0.05, 0.05], "mass": 0.12}
DISK = {"type": "cylinder", "radius": 0.035, "height": 0.015, "mass": 0.05}
PEN = {"type": "cylinder", "radius": 0.005, "height": 0.14, "mass": 0.02}


@pytest.mark.parametrize(
    ("name", "obj"),
    [
        ("tripod", BALL),
        ("quadpod", CUBE),
        ("prismatic_2_finger", CUBE),
        ("large_diameter", CYL60),
        ("adducted_thumb", CYL60),
        ("fixed_hook", CYL20),
        ("power_sphere", BALL),
        ("lateral", DISK),
        ("writing_tripod", PEN),
    ],
)
def test_typed_grasps_meet_their_definition_read_from_the_document(name, obj, tmp_path):
    job = SynthesisJob(HAND, obj, 0.8, count=1, grasp_type=name, max_attempts=150)
    result = synthesize(job)
    assert len(result.grasps) == 1, result.reason
    g = result.grasps[0]
    g.save(tmp_path / "g.json")
    doc = json.loads((tmp_path / "g.json").read_text())
    assert doc["grasp_type"] == name and doc["kind"] == grasp_type(name).kind
    assert meets_definition(doc, name)
    assert Grasp.load(tmp_path / "g.json").grasp_type == name
    # verified like any grasp: force closure and a plan predicted to hold
    assert g.metrics["force_closure"] is True and g.metrics["plan_holds"] is True


def test_an_untyped_job_is_what_it_was():
    job = SynthesisJob(HAND, BALL, 0.8, count=2, max_attempts=60)
    assert "grasp_type" not in job.to_dict()
    assert job.job_id == replace(job, grasp_type=None).job_id
    typed = replace(job, grasp_type="tripod")
    assert typed.job_id != job.job_id and SynthesisJob.from_dict(typed.to_dict()) == typed
    assert all(g.grasp_type is None for g in synthesize(job).grasps)


def test_job_refuses_an_unknown_type_and_a_kind_beside_a_type():
    with pytest.raises(UnknownName, match="grasp type"):
        SynthesisJob(HAND, BALL, 0.8, grasp_type="tripodd")
    with pytest.raises(InvalidParameter, match="kind"):
        SynthesisJob(HAND, BALL, 0.8, kind="power", grasp_type="tripod")


def test_a_document_with_an_unknown_type_is_refused(tmp_path):
    g = synthesize(SynthesisJob(HAND, BALL, 0.8, count=1, grasp_type="tripod", max_attempts=100)).grasps[0]
    d = g.to_dict()
    d["grasp_type"] = "telekinesis"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d))
    with pytest.raises(Exception, match="grasp type"):
        Grasp.load(path)


def test_type_all_in_a_job_file_gives_several_types_in_results_csv(tmp_path):
    import csv

    jobs = tmp_path / "jobs.yaml"
    jobs.write_text(
        "objects:\n  - {name: ball, type: sphere, radius: 0.03, mass: 0.1}\n"
        "mu: 0.8\ngrasps: {type: all, count: 1, max_attempts: 80}\n"
    )
    out = tmp_path / "out"
    run = subprocess.run(
        [sys.executable, "-m", "fivehand", "synthesize", str(jobs), "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((out / "results.csv").open()))
    types = {r["grasp_type"] for r in rows}
    applicable = {t.name for t in grasp_types().values() if t.applies_to("compact", 0.06, HAND.hl)}
    assert len(types) >= 3 and types <= applicable
    assert {r["type_wanted"] for r in rows} == {"all"}
    for r in rows:
        doc = json.loads((out / r["grasp_file"]).read_text())
        assert doc["grasp_type"] == r["grasp_type"] and meets_definition(doc, r["grasp_type"])


def test_cli_types_lists_every_type_with_its_definition():
    run = subprocess.run([sys.executable, "-m", "fivehand", "types"], capture_output=True, text=True)
    assert run.returncode == 0
    for t in grasp_types().values():
        assert t.name in run.stdout and t.definition in run.stdout
    js = subprocess.run([sys.executable, "-m", "fivehand", "types", "tripod", "--json"], capture_output=True, text=True)
    (one,) = json.loads(js.stdout)
    assert one["feix"] == 14 and one["contacts"]["middle"] == "pad"
    bad = subprocess.run([sys.executable, "-m", "fivehand", "types", "nope"], capture_output=True, text=True)
    assert bad.returncode == 2 and "unknown grasp type 'nope'" in bad.stderr and "Traceback" not in bad.stderr
    assert f"({len(grasp_types())} names)" in bad.stderr


def test_the_docs_page_defines_every_type():
    text = (Path(__file__).parents[1] / "docs" / "grasp-types.md").read_text()
    for t in grasp_types().values():
        assert f"### {t.feix} {t.title}" in text


# -- the design study's types_achieved ------------------------------------------------------------------------


def test_types_achieved_counts_distinct_types_over_the_object_set_per_seed():
    from fivehand.design.outputs import summarize
    from fivehand.design.sweep import expand_sweep
    from fivehand.design.table import TYPES_ACHIEVED, DesignTable

    sweep = expand_sweep(
        {
            "hands": {"grid": {"hl": [0.17, 0.2], "ratio": [0.45]}},
            "objects": [BALL, CYL60],
            "mu": 0.8,
            "seeds": 2,
            "grasps": {"type": "all", "count": 1},
        }
    )
    assert all(job.grasp_type == "all" for *_, job in sweep.cells())
    small, large = sweep.hands
    found = {  # (hand, object, seed) -> the types its run found
        (small, "sphere0", 0): "tripod;power_sphere",
        (small, "cylinder1", 0): "large_diameter;tripod",
        (small, "sphere0", 1): "tripod",
        (small, "cylinder1", 1): "",
        (large, "sphere0", 0): "quadpod",
        (large, "cylinder1", 0): "fixed_hook",
        (large, "sphere0", 1): "quadpod;tripod",
        (large, "cylinder1", 1): "adducted_thumb",
    }
    info = {(h.hand_id, o, 0.8, s): {"types": t} for (h, o, s), t in found.items()}
    table = DesignTable(sweep, {}, {}, info)
    assert table.types_achieved(small) == [{"tripod", "power_sphere", "large_diameter"}, {"tripod"}]
    assert table.hand_values(TYPES_ACHIEVED, small) == [3.0, 1.0]
    assert table.hand_values(TYPES_ACHIEVED, large) == [2.0, 3.0]
    assert table.direction(TYPES_ACHIEVED) == "max" and TYPES_ACHIEVED in table.metric_names
    partial = DesignTable(sweep, {}, {}, {k: v for k, v in list(info.items())[1:]})
    assert partial.types_achieved(small) is None and partial.hand_values(TYPES_ACHIEVED, small) == []
    hands = {h["hand_id"]: h for h in summarize(table)["hands"]}
    s = hands[small.hand_id]
    assert s["types"] == ["large_diameter", "power_sphere", "tripod"] and s["types_every_seed"] == ["tripod"]
    assert s[TYPES_ACHIEVED]["mean"] == 2.0 and s[TYPES_ACHIEVED]["n"] == 2


def test_the_percentile_types_example_sweep_asks_for_every_type():
    from fivehand.design.sweep import load_sweep

    sweep = load_sweep(Path(__file__).parents[1] / "examples" / "design" / "percentile_types.yaml")
    assert sweep.grasp_type == "all" and len(sweep.hands) == 6
    assert {job.grasp_type for *_, job in sweep.cells()} == {"all"}


def test_an_unknown_name_lists_whole_names_and_their_count():
    valid = [f"a_rather_long_type_name_{i}" for i in range(40)]
    text = str(UnknownName("grasp type", "nope", valid))
    listed, more = text.split("expected one of ")[1].rsplit(", ... ", 1)
    assert more == "(40 names)"
    assert all(name in valid for name in listed.split(", "))
    assert str(UnknownName("grasp type", "nope", valid[:3])).endswith(", ".join(valid[:3]))
