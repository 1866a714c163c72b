"""Scene building of fivehand.viewer, read back from meshcat's own scene tree."""

from __future__ import annotations

import html.parser
import json
import re

import numpy as np
import pinocchio as pin
import pytest
import umsgpack
from meshcat.servers.tree import find_node

import fivehand
import fivehand.hand.data
from fivehand import Grasp
from fivehand._util.errors import InvalidParameter, ObjectError, UnknownName
from fivehand.document import DocumentError
from fivehand.document.configuration import load_configuration
from fivehand.hand.names import FINGERS, JOINTS
from fivehand.hand.poses import POSE_NAMES, pose_angles, pose_q
from fivehand.viewer import Scene
from fivehand.viewer.clouds import sample_tip_clouds
from fivehand.viewer.markers import HEAD_FRACTION, y_to


def node(scene: Scene, path: str):
    return find_node(scene.vis.window.tree, ["meshcat", "fivehand", *path.split("/")])


def geometry(scene: Scene, path: str) -> dict:
    return umsgpack.unpackb(node(scene, path).object)["object"]["geometries"][0]


def transform(scene: Scene, path: str) -> np.ndarray:
    return np.array(umsgpack.unpackb(node(scene, path).transform)["matrix"]).reshape(4, 4).T


def array(value) -> np.ndarray:
    """A meshcat typed array (msgpack Ext 0x17: Float32Array, 0x12: Uint32Array) as numpy."""
    if isinstance(value, umsgpack.Ext):
        return np.frombuffer(value.data, dtype={0x17: np.float32, 0x12: np.uint32}[value.type])
    return np.asarray(value)


def end(T: np.ndarray, height: float, sign: int) -> np.ndarray:
    """The +y (sign 1) or -y (sign -1) end of a meshcat cylinder of ``height``."""
    return T[:3, 3] + sign * T[:3, 1] * height / 2


# -- force arrows -----------------------------------------------------------
POINTS = np.array([[0.10, 0.01, -0.02], [0.12, -0.03, -0.01], [0.08, 0.0, 0.0]])
FORCES = np.array([[0.0, 0.0, 4.0], [1.0, -2.0, 0.5], [-0.3, 0.0, 0.0]])


def test_arrows_end_at_contacts_with_length_proportional_to_force():
    scene = Scene()
    scene.show_forces(POINTS, FORCES, scale=0.01)
    for i, (p, f) in enumerate(zip(POINTS, FORCES, strict=False)):
        shaft, head = geometry(scene, f"forces/{i}/shaft"), geometry(scene, f"forces/{i}/head")
        Ts, Th = transform(scene, f"forces/{i}/shaft"), transform(scene, f"forces/{i}/head")
        length = 0.01 * np.linalg.norm(f)
        assert shaft["height"] + head["height"] == pytest.approx(length, rel=1e-9)
        assert head["height"] == pytest.approx(HEAD_FRACTION * length)
        assert head["radiusTop"] == 0.0  # the point of the head
        np.testing.assert_allclose(end(Th, head["height"], +1), p, atol=1e-12)  # head at contact
        np.testing.assert_allclose(end(Ts, shaft["height"], -1), p - 0.01 * f, atol=1e-12)  # tail
        np.testing.assert_allclose(Ts[:3, 1], f / np.linalg.norm(f), atol=1e-12)


def test_arrow_lengths_scale_with_magnitude_and_zero_force_draws_nothing():
    scene = Scene()
    forces = np.array([[0, 0, 1.0], [0, 0, 3.0], [0, 0, 0.0]])
    scene.show_forces(POINTS, forces, scale=0.02)
    total = [
        geometry(scene, f"forces/{i}/shaft")["height"] + geometry(scene, f"forces/{i}/head")["height"] for i in range(2)
    ]
    assert total == pytest.approx([0.02, 0.06])
    assert node(scene, "forces/2/shaft").object is None
    with pytest.raises(InvalidParameter, match="forces.shape"):
        scene.show_forces(POINTS, forces[:2])
    with pytest.raises(InvalidParameter, match="scale"):
        scene.show_forces(POINTS, forces, scale=-1)


@pytest.mark.parametrize("d", [[0, 1, 0], [0, -1, 0], [1, 0, 0], [0.3, -0.4, 0.866]])
def test_y_to_is_a_rotation_onto_the_direction(d):
    R = y_to(np.array(d, float))
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    np.testing.assert_allclose(R[:, 1], np.array(d) / np.linalg.norm(d), atol=1e-12)


# -- friction cones -------------------------------------------------------------
def test_friction_cones_open_away_from_the_object_with_half_angle_atan_mu():
    scene = Scene()
    normals = np.array([[0, 0, 1.0], [0, 2.0, 0], [-1.0, 0, 0]])
    scene.show_friction_cones(POINTS, normals, mu=[0.5, 0.8, 0.3], height=0.03)
    for i, (p, n, mu) in enumerate(zip(POINTS, normals, [0.5, 0.8, 0.3], strict=False)):
        g, T = geometry(scene, f"cones/{i}"), transform(scene, f"cones/{i}")
        assert g["height"] == 0.03 and g["radiusBottom"] == 0.0
        assert g["radiusTop"] / g["height"] == pytest.approx(mu)
        np.testing.assert_allclose(end(T, 0.03, -1), p, atol=1e-12)  # apex at the contact
        np.testing.assert_allclose(T[:3, 1], -n / np.linalg.norm(n), atol=1e-12)
    with pytest.raises(InvalidParameter, match="mu"):
        scene.show_friction_cones(POINTS, normals, mu=-0.1)


def test_force_inside_its_cone_draws_an_arrow_inside_the_drawn_cone():
    scene = Scene()
    p, n, mu = np.zeros(3), np.array([0, 0, 1.0]), 0.5
    f = np.array([0.3, 0.0, 1.0])  # tangential / normal = 0.3 < mu
    scene.show_forces([p], [f], scale=0.01)
    scene.show_friction_cones([p], [n], mu)
    axis = transform(scene, "cones/0")[:3, 1]
    tail = end(transform(scene, "forces/0/shaft"), geometry(scene, "forces/0/shaft")["height"], -1) - p
    angle = np.arccos(tail @ axis / np.linalg.norm(tail))
    assert angle < np.arctan(mu)


# -- objects ------------------------------------------------------------------
def test_objects_of_every_type_keep_their_dimensions_and_pose(tmp_path):
    """The viewer draws the one object schema (fivehand.objects): primitives by their
    dimensions, the pyramid, the prism and meshes by their exact triangles."""
    import trimesh
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat([0.0, 0.0, np.sin(0.3), np.cos(0.3)]).as_matrix()
    T[:3, 3] = [0.1, 0.0, -0.04]
    trimesh.creation.box(extents=(0.01, 0.02, 0.03)).export(tmp_path / "part.stl")
    scene = Scene()
    scene.show_object({"type": "box", "size": [0.05, 0.04, 0.03], "mass": 0.1}, T, name="box")
    scene.show_object({"type": "sphere", "radius": 0.02, "mass": 0.1}, name="sphere")
    scene.show_object({"type": "cylinder", "radius": 0.02, "height": 0.1, "mass": 0.1}, T, name="cyl")
    scene.show_object({"type": "pyramid", "base_side": 0.04, "height": 0.05, "mass": 0.1}, name="pyr")
    scene.show_object({"type": "prism", "sides": [0.03, 0.04, 0.05], "length": 0.06, "mass": 0.1}, name="prism")
    scene.show_object(
        fivehand.make_object({"type": "mesh", "path": "part.stl", "scale": 2, "mass": 0.1}, tmp_path), name="mesh"
    )
    box = geometry(scene, "box")
    assert box["type"] == "BoxGeometry"
    assert [box["width"], box["height"], box["depth"]] == pytest.approx([0.05, 0.04, 0.03])
    np.testing.assert_allclose(transform(scene, "box"), T, atol=1e-12)
    np.testing.assert_allclose(transform(scene, "box")[:3, 0], [np.cos(0.6), np.sin(0.6), 0], atol=1e-9)
    assert geometry(scene, "sphere")["radius"] == 0.02
    cyl, Tc = geometry(scene, "cyl"), transform(scene, "cyl")
    assert (cyl["height"], cyl["radiusTop"]) == pytest.approx((0.1, 0.02))
    np.testing.assert_allclose(Tc[:3, 1], [0, 0, 1], atol=1e-9)  # meshcat y = object z axis

    def vertices(name):
        return array(geometry(scene, name)["data"]["attributes"]["position"]["array"]).reshape(-1, 3)

    # pyramid: base square of side 0.04 in z = 0, apex at (0, 0, 0.05) (the paper's object)
    pyr = vertices("pyr")
    assert pyr[:, 2].max() == pytest.approx(0.05) and pyr[:, 2].min() == 0.0
    base = pyr[pyr[:, 2] == 0.0]
    np.testing.assert_allclose(np.abs(base[:, :2]), 0.02, atol=1e-7)
    # prism: a 3-4-5 right triangle (area 6 cm^2) extruded 6 cm along z
    prism = vertices("prism")
    assert prism[:, 2].min() == pytest.approx(-0.03) and prism[:, 2].max() == pytest.approx(0.03)
    tri = np.unique(np.round(prism[prism[:, 2] > 0][:, :2], 7), axis=0)
    assert len(tri) == 3
    sides = sorted(np.linalg.norm(tri[i] - tri[(i + 1) % 3]) for i in range(3))
    assert sides == pytest.approx([0.03, 0.04, 0.05], abs=1e-7)
    # mesh: the file's box, scaled 2x (metres per file unit)
    mesh = vertices("mesh")
    np.testing.assert_allclose(mesh.max(axis=0) - mesh.min(axis=0), [0.02, 0.04, 0.06], atol=1e-7)


@pytest.mark.parametrize(
    "spec, match",
    [
        ({"type": "torus", "mass": 1}, "object.type='torus'"),
        ({"type": "box", "size": [0.1, 0.1], "mass": 1}, "object.size="),
        ({"type": "box", "size": [0.1, -0.1, 0.1], "mass": 1}, r"object.size\[1\]=-0.1"),
        ({"type": "sphere", "mass": 1}, "object.radius='<missing>'"),
        ({"type": "cylinder", "radius": 0.01, "height": 0, "mass": 1}, "object.height=0"),
        (
            {"type": "pyramid", "size": [0.04, 0.04], "height": 0.05, "mass": 1},
            "object.size=.*allowed one of the keys mass, density, type, base_side, height",
        ),
        ({"type": "sphere", "radius": 0.01}, "mass"),
    ],
)
def test_bad_objects_name_the_value_and_what_is_allowed(spec, match):
    with pytest.raises(InvalidParameter, match=match):
        Scene().show_object(spec)


def test_bad_pose_and_missing_mesh_are_refused():
    with pytest.raises(InvalidParameter, match="rigid"):
        Scene().show_object({"type": "sphere", "radius": 1, "mass": 1}, np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ObjectError, match="no such file"):
        Scene().show_object({"type": "mesh", "path": "/nonexistent/missing.stl", "mass": 1})


# -- hand, poses, clouds ------------------------------------------------------------
def test_hand_geometry_is_placed_by_forward_kinematics(right_hand):
    scene = Scene()
    q = pose_q(right_hand, "fist")
    scene.show_hand(right_hand, q)
    data, gdata = right_hand.model.createData(), right_hand.visual_model.createData()
    pin.forwardKinematics(right_hand.model, data, q)
    pin.updateGeometryPlacements(right_hand.model, data, right_hand.visual_model, gdata)
    objects = right_hand.visual_model.geometryObjects
    assert len(objects) > 30
    for k, g in enumerate(objects):
        np.testing.assert_allclose(transform(scene, f"hand/visuals/{g.name}"), gdata.oMg[k].homogeneous, atol=1e-6)


def test_collision_geometry_is_drawn_in_its_own_colour(right_hand):
    scene = Scene()
    scene.show_hand(right_hand, geometry="collision")
    g = right_hand.collision_model.geometryObjects[0]
    mat = umsgpack.unpackb(node(scene, f"hand/visuals/{g.name}").object)["object"]["materials"][0]
    assert mat["color"] == int(0.55 * 255) * 65536 + int(0.7 * 255) * 256 + int(0.9 * 255)
    with pytest.raises(InvalidParameter, match="geometry"):
        scene.show_hand(right_hand, geometry="mesh")


def test_named_poses_lie_within_the_joint_limits(right_hand):
    for name in POSE_NAMES:
        q = pose_q(right_hand, name)
        assert np.all(q >= right_hand.lower) and np.all(q <= right_hand.upper), name
        assert set(pose_angles(name)) <= set(JOINTS)
    with pytest.raises(UnknownName, match="open, fist, pinch, power"):
        pose_q(right_hand, "wave")


def test_named_poses_do_what_their_names_say(right_hand):
    tips = {n: right_hand.tip_positions(pose_q(right_hand, n)) for n in POSE_NAMES}
    # A fist pulls every fingertip at least 6 cm back toward the wrist.
    for f in ("index", "middle", "ring", "little"):
        assert tips["open"][f][0] - tips["fist"][f][0] > 0.06, f
    # The pinch puts the thumb pad on the index pad: centres one pad radius each apart, within 1 mm.
    hb = right_hand.params.hb
    pads = fivehand.hand.data.hand_data()["radius"]
    gap = np.linalg.norm(tips["pinch"]["thumb"] - tips["pinch"]["index"]) - hb * (pads["thumb"][-1] + pads["index"][-1])
    assert 0.0 <= gap < 1e-3
    assert np.linalg.norm(tips["open"]["thumb"] - tips["open"]["index"]) > 0.1


def test_workspace_clouds_keep_points_and_get_one_colour_per_finger(right_hand):
    clouds = sample_tip_clouds(right_hand, n=50, seed=1)
    assert set(clouds) == set(FINGERS) and all(c.shape == (50, 3) for c in clouds.values())
    scene = Scene()
    scene.show_workspace(clouds)
    colours = set()
    for f in FINGERS:
        attrs = geometry(scene, f"workspace/{f}")["data"]["attributes"]
        pos = array(attrs["position"]["array"]).reshape(-1, 3)
        np.testing.assert_allclose(pos, clouds[f], atol=1e-6)
        col = array(attrs["color"]["array"]).reshape(-1, 3)
        assert np.all(col == col[0])
        colours.add(tuple(col[0]))
    assert len(colours) == 5
    with pytest.raises(UnknownName):
        scene.show_workspace({"pinky": clouds["little"]})


# -- self-contained HTML --------------------------------------------------------
class _Refs(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs, self.scripts = [], 0

    def handle_starttag(self, tag, attrs):
        self.scripts += tag == "script"
        self.refs += [(tag, k, v) for k, v in attrs if k in ("src", "href", "data")]


def test_static_html_embeds_everything(right_hand):
    scene = Scene()
    scene.show_hand(right_hand, pose_q(right_hand, "power"))
    scene.show_object({"type": "cylinder", "radius": 0.02, "height": 0.1, "mass": 0.1})
    page = scene.static_html()
    refs = _Refs()
    refs.feed(page)
    assert refs.scripts >= 2 and refs.refs == []  # inline scripts only, nothing loaded
    assert len(page) > 500_000  # the viewer's JavaScript is inside
    urls = set(re.findall(r"https?://[^\s\"'<>)]+", page))
    assert all(u.startswith("http://www.w3.org/") for u in urls), urls
    # One drawing command per geometry (+ its transform) is embedded.
    assert page.count("handle_command") >= 2 * len(right_hand.visual_model.geometryObjects)
    iframe = scene.iframe(300)
    assert iframe.startswith("<iframe srcdoc=") and "<script>" not in iframe  # escaped


# -- grasp and q files --------------------------------------------------------------
def test_q_by_name_and_as_a_list_with_its_order_are_the_same(right_hand, tmp_path):
    angles = {j: 0.01 * (k % 7) for k, j in enumerate(JOINTS)}
    order = list(reversed(JOINTS))  # any order, as long as it is named
    (tmp_path / "list.json").write_text(json.dumps({"order": order, "q": [angles[j] for j in order]}))
    (tmp_path / "dict.json").write_text(json.dumps({"q": angles}))
    (tmp_path / "bare.json").write_text(json.dumps(angles))
    q_list, q_dict, q_bare = (load_configuration(right_hand, tmp_path / f"{n}.json") for n in ("list", "dict", "bare"))
    np.testing.assert_array_equal(q_list, q_dict)
    np.testing.assert_array_equal(q_bare, q_dict)
    for j, a in angles.items():
        assert q_list[right_hand.q_index[j]] == a


@pytest.mark.parametrize(
    "content, match",
    [
        ("[0.0, 0.1]", "a bare list is ambiguous"),
        (json.dumps({"q": [0.0] * 25}), "a bare list is ambiguous"),
        (json.dumps({"order": ["index_mcp_flex"], "q": [0.1, 0.2]}), "len(q)=2 is invalid: allowed len(order) = 1"),
        (json.dumps({"order": ["index_knuckle"], "q": [0.1]}), "unknown joint 'index_knuckle'"),
        ('{"index_mcp_flex": 2.0}', r"q.index_mcp_flex=2.0 is invalid: allowed [-0.523599, 1.5708] rad"),
        ('{"index_knuckle": 0.1}', "unknown joint 'index_knuckle'"),
        ("{not json", "not valid JSON"),
        ('"q"', "q='q'"),
    ],
)
def test_bad_q_files_raise_naming_file_and_value(right_hand, tmp_path, content, match):
    path = tmp_path / "q.json"
    path.write_text(content)
    with pytest.raises(DocumentError) as err:
        load_configuration(right_hand, path)
    assert match in str(err.value) and str(err.value).startswith(str(path))


def test_a_grasp_document_draws_object_contacts_forces_and_cones(right_hand):
    grasp = Grasp.from_dict(
        {
            "hand": {},
            "q": {"index_mcp_flex": 0.5},
            "mu": 0.4,
            "object": {"type": "sphere", "radius": 0.03, "mass": 0.1},
            "object_pose": {"position": [0.1, 0, -0.05], "quaternion_xyzw": [0, 0, 0, 1]},
            "contacts": [
                {"position": [0.1, 0, -0.02], "normal": [0, 0, -2], "force": [0, 0, -1.5]},
                {"position": [0.13, 0, -0.05], "normal": [-1, 0, 0], "force": [0, 0, 0], "mu": 0.9},
            ],
        }
    )
    assert [c.loaded for c in grasp.contacts] == [True, False]
    np.testing.assert_allclose(grasp.contacts[0].normal, [0, 0, -1])
    scene = Scene()
    scene.show_hand(grasp.load_hand(), grasp.q)
    scene.show_grasp(grasp)
    np.testing.assert_allclose(transform(scene, "object")[:3, 3], [0.1, 0, -0.05])
    assert node(scene, "cones/1").object is not None
    g1 = geometry(scene, "cones/1")
    assert g1["radiusTop"] / g1["height"] == pytest.approx(0.9)  # the contact's own mu
    assert node(scene, "forces/0/head").object is not None and node(scene, "forces/1/head").object is None
