"""The rendered URDF is valid, every link has collision geometry and a sane inertia."""

import io
import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from reference import HAND_SIZES, TABLES

import fivehand


@pytest.mark.parametrize("hl,hb", HAND_SIZES[:3])
@pytest.mark.parametrize("side", ["right", "left"])
def test_yourdfpy_validates(hl, hb, side):
    robot = yourdfpy.URDF.load(io.StringIO(fivehand.urdf_string(hl=hl, hb=hb, side=side)), load_meshes=False)
    assert robot.validate()
    assert len(robot.actuated_joint_names) == 25


def test_every_link_has_collision_and_positive_definite_inertia(right_hand):
    root = ET.fromstring(right_hand.urdf)
    links = root.findall("link")
    assert len(links) == len({link.get("name") for link in links})
    for link in links:
        name = link.get("name")
        assert link.findall("collision"), f"{name} has no collision geometry"
        mass = float(link.find("inertial/mass").get("value"))
        assert mass > 0, name
        i = link.find("inertial/inertia").attrib
        inertia = np.array(
            [
                [float(i["ixx"]), float(i["ixy"]), float(i["ixz"])],
                [float(i["ixy"]), float(i["iyy"]), float(i["iyz"])],
                [float(i["ixz"]), float(i["iyz"]), float(i["izz"])],
            ]
        )
        eig = np.linalg.eigvalsh(inertia)
        assert np.all(eig > 0), name
        # Triangle inequality of principal moments (physically realisable bodies).
        a, b, c = eig
        assert a + b >= c * (1 - 1e-9), name


def test_segment_mass_is_a_solid_capsule(right_hand):
    """Mass of a segment = density * (pi r^2 L + 4/3 pi r^3), r from its collision cylinder."""
    rho = right_hand.params.density
    root = ET.fromstring(right_hand.urdf)
    hl, hb = right_hand.params.hl, right_hand.params.hb
    for finger, table in TABLES.items():
        link = root.find(f"link[@name='{finger}_proximal']")
        cyl = link.find("collision/geometry/cylinder")
        r, L = float(cyl.get("radius")), float(cyl.get("length"))
        assert L == pytest.approx(table(hl, hb)[1], abs=1e-12)
        mass = float(link.find("inertial/mass").get("value"))
        assert mass == pytest.approx(rho * (math.pi * r**2 * L + 4 / 3 * math.pi * r**3), rel=1e-12)


def test_total_mass_is_plausible(right_hand):
    # A 0.19 m human hand weighs ~0.4 kg (0.6 % of body mass); solid primitives at 1100 kg/m^3.
    assert 0.2 < right_hand.total_mass < 0.6
    big = fivehand.load_hand(hl=0.38, hb=0.18)
    # Solid links scale as L^3; the five tip frames carry a fixed nominal 1e-6 kg each.
    nominal = 5e-6
    assert big.total_mass - nominal == pytest.approx(8 * (right_hand.total_mass - nominal), rel=1e-12)


def test_no_self_collision_at_neutral_pose(right_hand, left_hand):
    for hand in (right_hand, left_hand):
        data, gdata = hand.model.createData(), pin.GeometryData(hand.collision_model)
        assert len(hand.collision_model.collisionPairs) > 100
        pin.computeCollisions(hand.model, data, hand.collision_model, gdata, hand.q_neutral(), False)
        hits = [k for k, r in enumerate(gdata.collisionResults) if r.isCollision()]
        assert hits == []


def test_crossed_fingers_are_reported_in_collision(right_hand):
    """The registered pairs include finger-finger: index and middle abducted into each other."""
    q = right_hand.q_from_angles({"index_mcp_abd": math.radians(-20), "middle_mcp_abd": math.radians(15)})
    tips = right_hand.tip_positions(q)
    assert tips["index"][1] < tips["middle"][1]  # the two fingers really cross
    data, gdata = right_hand.model.createData(), pin.GeometryData(right_hand.collision_model)
    pin.computeCollisions(right_hand.model, data, right_hand.collision_model, gdata, q, False)
    geoms = right_hand.collision_model.geometryObjects
    pairs = [
        {geoms[p.first].name.rsplit("_", 2)[0], geoms[p.second].name.rsplit("_", 2)[0]}
        for p, r in zip(right_hand.collision_model.collisionPairs, gdata.collisionResults, strict=False)
        if r.isCollision()
    ]
    assert {"index", "middle"} in pairs
