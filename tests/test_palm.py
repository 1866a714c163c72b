"""The palm: a carpal block and four metacarpal pads that reach the MCP knuckles; their
inertias against trimesh, the fist resting on them."""

import math
import xml.etree.ElementTree as ET

import coal
import numpy as np
import pinocchio as pin
import pytest
import trimesh
from reference import BASE_POINTS, MCP_CENTRES

import fivehand
from fivehand.hand.poses import pose_q

LONG = ("index", "middle", "ring", "little")
#: hand-model.md radii of the metacarpals and knuckles, fractions of HB
RADIUS = {"index": 0.100, "middle": 0.100, "ring": 0.095, "little": 0.085}


def link_meshes(link: ET.Element) -> list:
    """The link's collision elements as closed, disjoint trimesh solids: the pad box, and the
    capsule (the cylinder and its end spheres) as a cylinder plus two capped hemispheres."""
    out, cyl = [], None
    for c in link.findall("collision"):
        g = c.find("geometry")[0]
        xyz = np.array(c.find("origin").get("xyz").split(), float)
        if g.tag == "cylinder":
            cyl = (float(g.get("radius")), float(g.get("length")))
        elif g.tag == "box":
            m = trimesh.creation.box(np.array(g.get("size").split(), float))
            m.apply_translation(xyz)
            out.append(m)
    r, length = cyl
    body = trimesh.creation.cylinder(radius=r, height=length, sections=512)
    ball = trimesh.creation.icosphere(subdivisions=5, radius=r)
    caps = [ball.slice_plane([0, 0, 0], [0, 0, -1], cap=True), ball.slice_plane([0, 0, 0], [0, 0, 1], cap=True)]
    caps[0].apply_translation([0, 0, -length / 2])
    caps[1].apply_translation([0, 0, length / 2])
    turn = trimesh.transformations.rotation_matrix(math.pi / 2, [0, 1, 0])
    for m in [body, *caps]:
        m.apply_transform(turn)
        m.apply_translation([length / 2, 0, 0])
        out.append(m)
    assert all(m.is_watertight for m in out)
    return out


@pytest.mark.parametrize("kwargs", [{}, {"side": "left", "hl": 0.17, "hb": 0.09}, {"radius_scale": 1.5}])
def test_metacarpal_inertias_equal_trimesh_mass_properties_of_capsule_plus_pad(kwargs):
    """The pad lies under the capsule (touching along a line), so the link is the two solids."""
    params = fivehand.HandParameters(**kwargs)
    root = ET.fromstring(fivehand.render_urdf(params))
    for f in LONG:
        link = root.find(f"link[@name='{f}_metacarpal']")
        solid = trimesh.util.concatenate(link_meshes(link))
        solid.density = params.density
        i = link.find("inertial")
        a = {k: float(v) for k, v in i.find("inertia").attrib.items()}
        inertia = np.array(
            [[a["ixx"], a["ixy"], a["ixz"]], [a["ixy"], a["iyy"], a["iyz"]], [a["ixz"], a["iyz"], a["izz"]]]
        )
        assert float(i.find("mass").get("value")) == pytest.approx(solid.mass, rel=2e-4), f
        np.testing.assert_allclose(
            np.array(i.find("origin").get("xyz").split(), float), solid.center_mass, atol=1e-4 * params.hb, err_msg=f
        )
        np.testing.assert_allclose(inertia, solid.moment_inertia, atol=5e-4 * np.abs(inertia).max(), err_msg=f)


@pytest.mark.parametrize("hl,hb,side", [(0.19, 0.09, "right"), (0.17, 0.09, "left"), (0.30, 0.12, "right")])
def test_pads_run_from_the_base_points_to_the_knuckles_on_one_palmar_face(hl, hb, side):
    hand = fivehand.load_hand(hl=hl, hb=hb, side=side)
    s = 1 if side == "right" else -1
    data, gdata = hand.model.createData(), pin.GeometryData(hand.collision_model)
    pin.updateGeometryPlacements(hand.model, data, hand.collision_model, gdata, hand.q_neutral())
    objs = hand.collision_model.geometryObjects
    for f in LONG:
        k = next(
            k for k, g in enumerate(objs) if g.name.startswith(f"{f}_metacarpal") and isinstance(g.geometry, coal.Box)
        )
        M, half = gdata.oMg[k], np.asarray(objs[k].geometry.halfSide)
        mcp = np.array([MCP_CENTRES[f][0] * hl, s * MCP_CENTRES[f][1] * hb, 0.0])
        base = np.array([BASE_POINTS[f][0] * hl, s * BASE_POINTS[f][1] * hb, 0.0])
        axis = (mcp - base) / np.linalg.norm(mcp - base)
        # proximal face through the base point, distal face 0.01 HB short of the knuckle sphere
        centre = M.translation
        assert np.dot(centre - base, axis) - half[0] == pytest.approx(0.0, abs=1e-12)
        assert np.dot(mcp - centre, axis) - half[0] == pytest.approx((RADIUS[f] + 0.01) * hb, abs=1e-12)
        # palmar face 0.2 HB below the plane of the metacarpals, top on the capsule's underside
        assert centre[2] - half[2] == pytest.approx(-0.2 * hb, abs=1e-12)
        assert centre[2] + half[2] == pytest.approx(-RADIUS[f] * hb, abs=1e-12)


def test_every_long_finger_rests_on_the_palm_in_the_fist(right_hand):
    """At the fist pose each long finger comes within 1 mm of a palm part without entering it."""
    cm = right_hand.collision_model
    links = [g.name.rsplit("_", 1)[0] for g in cm.geometryObjects]
    data, gdata = right_hand.model.createData(), pin.GeometryData(cm)
    pin.computeDistances(right_hand.model, data, cm, gdata, pose_q(right_hand, "fist"))
    palm = {"wrist"} | {f"{f}_metacarpal" for f in LONG}
    for f in LONG:
        d = [
            r.min_distance
            for p, r in zip(cm.collisionPairs, gdata.distanceResults, strict=False)
            for a, b in ((links[p.first], links[p.second]), (links[p.second], links[p.first]))
            if a.startswith(f + "_") and a.split("_")[1] in ("middle", "distal", "tip") and b in palm
        ]
        assert 0.0 < min(d) < 1e-3, (f, min(d))


def test_pads_move_with_the_cmc_arch(right_hand):
    """The ring and little pads ride on their metacarpals: CMC flexion lowers them."""
    data, gdata = right_hand.model.createData(), pin.GeometryData(right_hand.collision_model)
    objs = right_hand.collision_model.geometryObjects
    k = next(
        k for k, g in enumerate(objs) if g.name.startswith("little_metacarpal") and isinstance(g.geometry, coal.Box)
    )
    z = []
    for angle in (0.0, math.radians(30)):
        pin.updateGeometryPlacements(
            right_hand.model,
            data,
            right_hand.collision_model,
            gdata,
            right_hand.q_from_angles({"little_cmc_flex": angle}),
        )
        z.append(gdata.oMg[k].translation[2])
    assert z[1] < z[0] - 0.005
