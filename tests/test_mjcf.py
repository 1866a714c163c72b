"""The MJCF export checked in MuJoCo: it compiles, matches the URDF read by Pinocchio and by
its own XML, rests without contact, holds its keyframes under gravity, and filters exactly
the pairs Hand.collision_model does not check."""

import io
import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

mujoco = pytest.importorskip("mujoco")

from conftest import random_q  # noqa: E402
from reference import HAND_SIZES  # noqa: E402

import fivehand  # noqa: E402
from fivehand.export.mjcf import MjcfOptions, actuator_index, build_mjcf, joint_qpos_index, mjcf_string, scene_string  # noqa: E402
from fivehand.hand.names import FINGERS, JOINTS  # noqa: E402
from fivehand.hand.poses import POSE_NAMES, pose_q  # noqa: E402

KEYS = ("open", "fist", "pinch", "power")


def compiled(xml: str):
    model = mujoco.MjModel.from_xml_string(xml)
    return model, mujoco.MjData(model)


@pytest.fixture(scope="module", params=["right", "left"])
def side_model(request):
    hand = fivehand.load_hand(side=request.param)
    model, data = compiled(mjcf_string(side=request.param))
    return hand, model, data


def urdf_links(urdf: str) -> dict:
    """{link: (mass, com (3,), inertia (3, 3))} read from the URDF's XML alone."""
    out = {}
    for link in ET.fromstring(urdf).findall("link"):
        i = link.find("inertial")
        a = {k: float(v) for k, v in i.find("inertia").attrib.items()}
        inertia = np.array(
            [[a["ixx"], a["ixy"], a["ixz"]], [a["ixy"], a["iyy"], a["iyz"]], [a["ixz"], a["iyz"], a["izz"]]]
        )
        com = np.array([float(v) for v in i.find("origin").get("xyz").split()])
        out[link.get("name")] = (float(i.find("mass").get("value")), com, inertia)
    return out


def contact_body_pairs(model, data) -> set:
    return {
        frozenset((model.body(model.geom_bodyid[c.geom1]).name, model.body(model.geom_bodyid[c.geom2]).name))
        for c in data.contact[: data.ncon]
    }


def set_q(model, data, hand, q):
    for name, adr in joint_qpos_index(model).items():
        data.qpos[adr] = q[hand.q_index[name]]


def test_compiles_with_menagerie_structure(side_model):
    hand, model, _ = side_model
    assert (model.nq, model.nv, model.nu, model.nkey) == (25, 25, 25, 4)
    assert [model.key(k).name for k in range(model.nkey)] == list(KEYS)
    assert [model.actuator(k).name for k in range(model.nu)] == [f"{j}_act" for j in JOINTS]
    assert [model.joint(k).name for k in range(model.njnt)] == list(JOINTS)
    # one body per URDF link, same names
    links = [link.get("name") for link in ET.fromstring(hand.urdf).findall("link")]
    assert sorted(model.body(b).name for b in range(1, model.nbody)) == sorted(links)
    groups = {int(g) for g in model.geom_group}
    assert groups == {2, 3}
    for g in range(model.ngeom):  # visuals never collide, collision geoms do
        visual = model.geom_group[g] == 2
        assert (model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0) == visual
    types = {mujoco.mjtGeom(t).name for t, grp in zip(model.geom_type, model.geom_group, strict=False) if grp == 3}
    assert types == {"mjGEOM_CAPSULE", "mjGEOM_SPHERE", "mjGEOM_BOX"}
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC


def test_bodies_masses_and_inertias_equal_the_urdf(side_model):
    hand, model, _ = side_model
    links = urdf_links(hand.urdf)
    assert model.body_subtreemass[0] == pytest.approx(sum(m for m, _, _ in links.values()), rel=1e-12)
    assert model.body_subtreemass[0] == pytest.approx(hand.total_mass, rel=1e-12)
    for name, (mass, com, inertia) in links.items():
        b = model.body(name)
        assert b.mass[0] == pytest.approx(mass, rel=1e-12), name
        np.testing.assert_allclose(b.ipos, com, atol=1e-15, err_msg=name)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, b.iquat)
        R = R.reshape(3, 3)
        np.testing.assert_allclose(
            R @ np.diag(b.inertia) @ R.T, inertia, atol=1e-12 * np.abs(inertia).max(), err_msg=name
        )


def test_body_frames_and_fingertips_equal_pinocchio_at_50_random_configurations(side_model, rng):
    hand, model, data = side_model
    pdata = hand.model.createData()
    worst = 0.0
    for q in random_q(hand, rng, 50):
        set_q(model, data, hand, q)
        mujoco.mj_kinematics(model, data)
        pin.framesForwardKinematics(hand.model, pdata, q)
        for f in FINGERS:
            worst = max(worst, np.abs(data.site(f"{f}_tip").xpos - pdata.oMf[hand.tip_frame_ids[f]].translation).max())
        for b in range(1, model.nbody):
            M = pdata.oMf[hand.model.getFrameId(model.body(b).name, pin.BODY)]
            np.testing.assert_allclose(data.xpos[b], M.translation, atol=1e-12)
            np.testing.assert_allclose(data.xmat[b].reshape(3, 3), M.rotation, atol=1e-12)
    assert worst <= 1e-9


@pytest.mark.parametrize("hl,hb", HAND_SIZES)
def test_no_contact_at_neutral_and_at_every_keyframe(hl, hb):
    for side in ("right", "left"):
        model, data = compiled(mjcf_string(hl=hl, hb=hb, side=side))
        mujoco.mj_forward(model, data)
        assert data.ncon == 0, (side, "neutral", contact_body_pairs(model, data))
        for k in range(model.nkey):
            mujoco.mj_resetDataKeyframe(model, data, k)
            mujoco.mj_forward(model, data)
            assert data.ncon == 0, (side, model.key(k).name, contact_body_pairs(model, data))


def test_keyframes_are_the_named_poses_on_the_default_hand(side_model):
    hand, model, _ = side_model
    for k, name in enumerate(KEYS):
        q = pose_q(hand, name)
        expected = [q[hand.q_index[j]] for j in JOINTS]
        np.testing.assert_allclose(model.key_qpos[k], expected, atol=1e-15)
        np.testing.assert_allclose(model.key_ctrl[k], expected, atol=1e-15)


@pytest.mark.parametrize(
    "coupling,size", [(None, {}), ("dip_pip", {}), (None, {"hl": 0.5, "hb": 0.25, "density": 3000.0})]
)
def test_two_seconds_under_gravity_hold_every_keyframe_within_a_degree(coupling, size):
    """The gains scale with the hand's weight: a 2.6x larger, 2.7x denser hand (150 x the
    gravity torques) holds as well, given the torque (tau_max scaled the same way)."""
    p = fivehand.HandParameters(**size)
    tau = (p.density / 1100) * (p.hb / 0.09) ** 2 * (p.hl / 0.19) ** 2
    model, data = compiled(mjcf_string(p.hl, p.hb, density=p.density, coupling=coupling, tau_max=tau))
    assert model.opt.gravity[2] == pytest.approx(-9.81)
    steps = int(round(2.0 / model.opt.timestep))
    for k in range(model.nkey):
        mujoco.mj_resetDataKeyframe(model, data, k)
        for _ in range(steps):
            mujoco.mj_step(model, data)
        assert np.all(np.isfinite(data.qpos))
        err = np.degrees(np.abs(data.qpos - model.key_qpos[k]))
        assert err.max() < 1.0, (model.key(k).name, JOINTS[int(np.argmax(err))], err.max())
        assert np.abs(data.qvel).max() < 1e-3  # settled, not oscillating
        assert data.ncon == 0


def test_actuator_gains_limits_damping_and_armature_follow_the_drive_model():
    from fivehand.hand.actuators import joint_gains

    hand = fivehand.load_hand()
    model, _ = compiled(mjcf_string(tau_max=0.7))
    gains = joint_gains(hand.params)
    act = actuator_index(model)
    for j in JOINTS:
        a, jid = act[j], model.joint(j).id
        # MuJoCo's position actuator: force = kp (ctrl - q) - kv qdot
        assert model.actuator_gainprm[a, 0] == pytest.approx(gains.kp[j], rel=1e-12)
        assert model.actuator_biasprm[a, 1] == pytest.approx(-gains.kp[j], rel=1e-12)
        assert model.actuator_biasprm[a, 2] == pytest.approx(-gains.kv[j], rel=1e-12)
        np.testing.assert_allclose(model.actuator_ctrlrange[a], model.jnt_range[jid])
        np.testing.assert_allclose(model.jnt_range[jid], [hand.lower[hand.q_index[j]], hand.upper[hand.q_index[j]]])
        np.testing.assert_allclose(model.actuator_forcerange[a], [-0.7, 0.7])
        assert model.dof_damping[model.jnt_dofadr[jid]] == pytest.approx(gains.damping[j], rel=1e-12)
        assert model.dof_armature[model.jnt_dofadr[jid]] == pytest.approx(gains.armature[j], rel=1e-12)


def test_excludes_filter_exactly_the_pairs_pinocchio_does_not_check(rng):
    """At random configurations MuJoCo reports a contact for every checked pair that coal finds
    overlapping, and for no pair that is disabled or apart."""
    hand = fivehand.load_hand()
    model, data = compiled(mjcf_string())
    excludes = {frozenset((p.link1, p.link2)) for p in hand.disabled_pairs}
    assert {
        frozenset((model.body(b1).name, model.body(b2).name))
        for b1, b2 in zip(model.exclude_signature >> 16, model.exclude_signature & 0xFFFF, strict=False)
    } == excludes
    cm = hand.collision_model
    links = [g.name.rsplit("_", 1)[0] for g in cm.geometryObjects]
    pdata, gdata = hand.model.createData(), pin.GeometryData(cm)
    seen_contacts = 0
    for q in random_q(hand, rng, 25):
        set_q(model, data, hand, q)
        mujoco.mj_forward(model, data)
        mj = contact_body_pairs(model, data)
        pin.computeDistances(hand.model, pdata, cm, gdata, q)
        overlapping, touching = set(), set()
        for cp, r in zip(cm.collisionPairs, gdata.distanceResults, strict=False):
            pair = frozenset((links[cp.first], links[cp.second]))
            if r.min_distance < -1e-6:
                overlapping.add(pair)
            if r.min_distance < 1e-6:
                touching.add(pair)
        # The MJCF's distal capsule ends in the cap that the URDF gives the {f}_tip sphere (the
        # same points): a contact there may be reported for the distal body instead of the tip.
        touching |= {
            frozenset((x.replace("_tip", "_distal"), y))
            for pair in touching
            for x, y in (tuple(pair), tuple(pair)[::-1])
            if x.endswith("_tip")
        }
        assert overlapping <= mj <= touching, (
            sorted(map(sorted, overlapping - mj)),
            sorted(map(sorted, mj - touching)),
        )
        assert not mj & excludes
        seen_contacts += len(mj)
    assert seen_contacts > 25  # random configurations do collide


def test_dip_pip_coupling_is_an_equality_with_its_ratio():
    ratio = 0.6
    model, data = compiled(mjcf_string(coupling="dip_pip", coupling_ratio=ratio))
    assert model.neq == 4 and model.nu == 21
    assert "index_dip_flex" not in actuator_index(model)
    qi = joint_qpos_index(model)
    mujoco.mj_resetDataKeyframe(model, data, KEYS.index("fist"))
    for f in ("index", "middle", "ring", "little"):
        assert data.qpos[qi[f"{f}_dip_flex"]] == pytest.approx(ratio * data.qpos[qi[f"{f}_pip_flex"]], abs=1e-12)
    mujoco.mj_resetDataKeyframe(model, data, KEYS.index("open"))
    data.ctrl[actuator_index(model)["index_pip_flex"]] = 1.2
    for _ in range(1000):
        mujoco.mj_step(model, data)
    assert data.ncon == 0
    assert data.qpos[qi["index_pip_flex"]] == pytest.approx(1.2, abs=math.radians(1))
    assert data.qpos[qi["index_dip_flex"]] == pytest.approx(ratio * data.qpos[qi["index_pip_flex"]], abs=2e-3)


@pytest.mark.parametrize(
    "kwargs", [{"coupling": "dip"}, {"coupling_ratio": 0.9}, {"tau_max": 0}, {"timestep": 0.5}, {"friction": -1}]
)
def test_bad_options_are_refused(kwargs):
    with pytest.raises(fivehand.InvalidParameter):
        MjcfOptions(**kwargs)


def test_scene_includes_the_hand_over_a_floor(tmp_path):
    (tmp_path / "hand.xml").write_text(mjcf_string())
    (tmp_path / "scene_hand.xml").write_text(scene_string("hand.xml"))
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "scene_hand.xml"))
    data = mujoco.MjData(model)
    floor = model.geom("floor")
    assert floor.type[0] == mujoco.mjtGeom.mjGEOM_PLANE and floor.pos[2] == pytest.approx(-0.19)
    assert model.nlight >= 1 and model.nu == 25
    for k in range(model.nkey):
        mujoco.mj_resetDataKeyframe(model, data, k)
        mujoco.mj_forward(model, data)
        assert data.ncon == 0


def test_lower_level_tree_takes_a_free_object_and_keeps_the_index_maps():
    """What a simulation builds on: a free body added to the tree, options changed."""
    root = build_mjcf()
    body = ET.SubElement(root.find("worldbody"), "body", name="ball", pos="0.1 0 -0.05")
    ET.SubElement(body, "freejoint")
    ET.SubElement(body, "geom", type="sphere", size="0.02", mass="0.05")
    root.find("option").set("timestep", "0.001")
    model = mujoco.MjModel.from_xml_string(
        ET.tostring(root, encoding="unicode")
        .replace("<keyframe>", "<keyframe_>")
        .replace("</keyframe>", "</keyframe_>")
        .replace("<keyframe_>", "<!--")
        .replace("</keyframe_>", "-->")
    )
    assert model.nq == 32 and model.opt.timestep == 0.001
    assert joint_qpos_index(model) == {j: k for k, j in enumerate(JOINTS)}
    assert actuator_index(model) == {j: k for k, j in enumerate(JOINTS)}


def test_the_urdf_loads_in_mujocos_compiler_with_its_mass_and_other_readers_still_read_it():
    hand = fivehand.load_hand()
    assert ET.fromstring(hand.urdf).find("mujoco/compiler").get("fusestatic") == "false"
    model = mujoco.MjModel.from_xml_string(hand.urdf)
    assert model.nbody == 1 + len(ET.fromstring(hand.urdf).findall("link"))  # no link fused away
    assert model.body_subtreemass[0] == pytest.approx(hand.total_mass, rel=1e-12)
    assert model.nq == 25
    robot = yourdfpy.URDF.load(io.StringIO(hand.urdf), load_meshes=False)
    assert robot.validate() and len(robot.actuated_joint_names) == 25
    assert pin.buildModelFromXML(hand.urdf).nq == 25


def test_contacts_at_rest_raw_urdf_against_the_export():
    """The issue's measurement: the URDF in MuJoCo (no excludes possible) touches itself at rest,
    the MJCF does not."""
    hand = fivehand.load_hand()
    model, data = compiled(hand.urdf)
    mujoco.mj_forward(model, data)
    assert data.ncon > 20
    model, data = compiled(mjcf_string())
    mujoco.mj_forward(model, data)
    assert data.ncon == 0


def test_readme_names_at_top_level():
    assert fivehand.mjcf_string is mjcf_string
    assert set(POSE_NAMES) == set(KEYS)
