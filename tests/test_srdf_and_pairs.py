"""The self-collision pair rules, and the SRDF that carries them to MoveIt and Pinocchio."""

import itertools
import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from conftest import random_q
from reference import HAND_SIZES

import fivehand
from fivehand.export.srdf import srdf_string
from fivehand.hand.poses import POSE_NAMES, pose_q
from fivehand.hand.self_collision import PALM_LINKS, REASONS, DisabledPair, KinematicTree


def geometry_links(gm):
    return [g.name.rsplit("_", 1)[0] for g in gm.geometryObjects]


@pytest.mark.parametrize("side", ["right", "left"])
def test_srdf_removes_from_all_pairs_exactly_what_the_hand_does_not_check(side):
    hand = fivehand.load_hand(side=side)
    srdf = srdf_string(side=side)
    gm = pin.buildGeomFromUrdfString(hand.model, hand.urdf, pin.GeometryType.COLLISION)
    gm.addAllCollisionPairs()
    n_all = len(gm.collisionPairs)
    pin.removeCollisionPairsFromXML(hand.model, gm, srdf)
    from_srdf = {(p.first, p.second) for p in gm.collisionPairs}
    assert from_srdf == {(p.first, p.second) for p in hand.collision_model.collisionPairs}
    assert len(from_srdf) < n_all
    # ... and with them the neutral pose is free of collision (all pairs: 117 collide at neutral)
    data, gdata = hand.model.createData(), pin.GeometryData(gm)
    assert not pin.computeCollisions(hand.model, data, gm, gdata, hand.q_neutral(), False)
    full = pin.buildGeomFromUrdfString(hand.model, hand.urdf, pin.GeometryType.COLLISION)
    full.addAllCollisionPairs()
    gfull = pin.GeometryData(full)
    pin.computeCollisions(hand.model, data, full, gfull, hand.q_neutral(), False)
    assert sum(r.isCollision() for r in gfull.collisionResults) > 50


def test_srdf_lists_groups_poses_and_reasoned_pairs():
    hand = fivehand.load_hand()
    root = ET.fromstring(srdf_string())
    assert root.get("name") == "fivehand_right"
    chains = {g.get("name"): g.find("chain").attrib for g in root.findall("group") if g.find("chain") is not None}
    assert chains == {f: {"base_link": "wrist", "tip_link": f"{f}_tip"} for f in fivehand.FINGERS}
    disabled = root.findall("disable_collisions")
    assert {d.get("reason") for d in disabled} == set(REASONS)
    assert len(disabled) == len(hand.disabled_pairs)
    model = pin.Model(hand.model)
    pin.loadReferenceConfigurationsFromXML(model, srdf_string())
    for name in POSE_NAMES:
        np.testing.assert_allclose(model.referenceConfigurations[name], pose_q(hand, name), atol=1e-15)


def test_rules_by_kinematic_distance(right_hand):
    """Adjacent = one joint apart or through a zero-length knuckle; other pairs more than two
    joints apart are disabled only inside the palm."""
    tree = KinematicTree.from_urdf(right_hand.urdf)
    dist = tree.distances()
    disabled = {p.links: p for p in right_hand.disabled_pairs}
    for a, b in itertools.combinations(tree.links, 2):
        pair = disabled.get(frozenset((a, b)))
        if dist[a][b] == 1:
            assert pair is not None and pair.reason == "Adjacent", (a, b)
        elif dist[a][b] >= 3 and not (a in PALM_LINKS and b in PALM_LINKS):
            assert pair is None, (a, b)
        elif (
            dist[a][b] == 2
            and not tree.between(a, b).endswith("_knuckle")
            and not (a in PALM_LINKS and b in PALM_LINKS)
        ):
            assert pair is None, (a, b)  # e.g. proximal and distal phalanx: checked (default proportions)
    # the thumb metacarpal crosses the palm: its pairs with the far palm parts are checked
    assert frozenset(("thumb_metacarpal", "little_metacarpal")) not in disabled
    assert disabled[frozenset(("index_metacarpal", "index_proximal"))].reason == "Adjacent"
    assert disabled[frozenset(("index_metacarpal", "middle_metacarpal"))].reason == "Default"
    with pytest.raises(fivehand.InvalidParameter):
        DisabledPair("a", "b", "Sometimes", "")


@pytest.mark.parametrize("hl,hb", [HAND_SIZES[0], HAND_SIZES[3], HAND_SIZES[4]])
def test_never_pairs_never_collide_and_default_pairs_overlap_at_rest(hl, hb):
    """The claims behind the reasons, checked with coal on every pair of geometries: 'Never'
    pairs apart at 600 random configurations within the limits, 'Default' pairs overlapping
    (or rigidly joined) at the neutral pose."""
    hand = fivehand.load_hand(hl=hl, hb=hb)
    gm = pin.buildGeomFromUrdfString(hand.model, hand.urdf, pin.GeometryType.COLLISION)
    links = geometry_links(gm)
    reasons = {p.links: p.reason for p in hand.disabled_pairs}
    for a, b in itertools.combinations(range(len(links)), 2):
        if (
            reasons.get(frozenset((links[a], links[b]))) in ("Never", "Default")
            and gm.geometryObjects[a].parentJoint != gm.geometryObjects[b].parentJoint
        ):
            gm.addCollisionPair(pin.CollisionPair(a, b))
    data, gdata = hand.model.createData(), pin.GeometryData(gm)
    pin.computeCollisions(hand.model, data, gm, gdata, hand.q_neutral(), False)
    at_rest = {
        frozenset((links[p.first], links[p.second]))
        for p, r in zip(gm.collisionPairs, gdata.collisionResults, strict=False)
        if r.isCollision()
    }
    for pair, reason in reasons.items():
        rigid = len({gm.geometryObjects[k].parentJoint for k, link in enumerate(links) if link in pair}) == 1
        if reason == "Default":
            assert pair in at_rest or rigid, sorted(pair)
    rng = np.random.default_rng(7)
    for q in random_q(hand, rng, 600):
        pin.computeCollisions(hand.model, data, gm, gdata, q, False)
        for p, r in zip(gm.collisionPairs, gdata.collisionResults, strict=False):
            pair = frozenset((links[p.first], links[p.second]))
            assert not (r.isCollision() and reasons[pair] == "Never"), sorted(pair)


def test_srdf_cli_writes_the_file(tmp_path):
    from fivehand.cli import main

    out = tmp_path / "hand.srdf"
    assert main(["srdf", "--hl", "0.17", "--hb", "0.08", "--side", "left", "-o", str(out)]) == 0
    assert out.read_text() == srdf_string(hl=0.17, hb=0.08, side="left")
    assert main(["srdf", "--side", "up"]) == 2
    assert math.isfinite(float(ET.fromstring(out.read_text()).find("group_state/joint").get("value")))
