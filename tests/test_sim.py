"""The MuJoCo hold test (fivehand.sim) against physics and geometry known independently.

* an object the hand does not touch falls as the closed form of MuJoCo's
  semi-implicit Euler step says (x_n = a dt^2 n (n + 1) / 2), in the direction pulled;
* a rod in a closed fist (fingers closed onto it by bisection on MuJoCo's own
  distances, not by the synthesiser) holds in all six directions with mu = 1,
  and with mu = 0 slides out along its axis, keeping its axis;
* the simulation repeats bit for bit;
* the pulls branched from one settled state give the verdicts of separate runs;
* the hold criterion against rotations and translations built in closed form;
* the object's mass properties against MuJoCo's own inertia of the same geoms;
* a torus and an open-top cup as convex pieces of their surface: MuJoCo finds no
  contact for a ball in the hole or the cavity and finds one on the surface;
  every piece lies inside the mesh (trimesh), and the pieces' outer faces tile the surface.
"""

from __future__ import annotations

import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest
import trimesh

from fivehand import Grasp, GraspContact, HandParameters, load_hand
from fivehand._util.errors import FivehandError, InvalidParameter, MissingDependency
from fivehand.cli import main
from fivehand.execution import ExecutionPlan
from fivehand.export.mjcf import MjcfOptions, build_mjcf, joint_qpos_index, to_text
from fivehand.hand.actuators import joint_gains
from fivehand.objects import make_object
from fivehand.sim import (
    AXES,
    DirectionHold,
    HoldProtocol,
    HoldResult,
    Thresholds,
    build_scene,
    hold_along_gravity,
    hold_test,
    hold_test_gravity_first,
    object_geoms,
    object_inertia,
    pose_change,
    surface_pieces,
)

HAND = HandParameters()
#: One object of each primitive kind.
PRIMITIVES = [
    {"type": "box", "size": [0.05, 0.03, 0.02], "mass": 0.2},
    {"type": "sphere", "radius": 0.03, "mass": 0.1},
    {"type": "cylinder", "radius": 0.01, "height": 0.1, "mass": 0.05},
    {"type": "pyramid", "base_side": 0.06, "height": 0.05, "mass": 0.1},
    {"type": "prism", "sides": [0.03, 0.04, 0.05], "length": 0.07, "mass": 0.1},
]
ROD = {"radius": 0.012, "length": 0.12, "mass": 0.05}
#: The fist's plan closes each finger flexion joint this much past the contact [rad].
FIST_SQUEEZE = 0.05
EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "grasps"
SHORT = HoldProtocol(close_time=0.2, close_stages=5, settle_time=0.05, pull_time=0.3)


# -- a rod closed in a fist, built without the synthesiser -------------------------------------------------------


def fist_rod_grasp(mu: float) -> Grasp:
    """A rod across the palm (axis along the wrist's y), each long finger's MCP, PIP and DIP closed in
    turn onto it by bisection on MuJoCo's geom distances (to 0.1 mm), the thumb turned away; the
    contacts are the hand geoms within 0.5 mm, with the rod's radial normals."""
    hand = load_hand(HAND)
    root = build_mjcf(HAND, MjcfOptions(keyframes=False), hand=hand)
    m0 = mujoco.MjModel.from_xml_string(to_text(root))
    d0 = mujoco.MjData(m0)
    mujoco.mj_kinematics(m0, d0)
    pads = [i for i in range(m0.ngeom) if m0.geom_type[i] == mujoco.mjtGeom.mjGEOM_BOX and m0.geom_contype[i]]
    palm_z = min(d0.geom_xpos[i][2] - m0.geom_size[i][2] for i in pads)  # the palmar face at rest
    r, length = ROD["radius"], ROD["length"]
    centre = np.array([0.40 * HAND.hl, 0.0, palm_z - r - 2e-4])
    body = ET.SubElement(
        root.find("worldbody"),
        "body",
        name="rod",
        pos=" ".join(map(str, centre)),
        quat=f"{math.sqrt(0.5)} {math.sqrt(0.5)} 0 0",
    )
    ET.SubElement(body, "geom", type="cylinder", size=f"{r} {length / 2}", contype="0", conaffinity="0")
    m = mujoco.MjModel.from_xml_string(to_text(root))
    d = mujoco.MjData(m)
    rod_geom = int(np.flatnonzero(m.geom_bodyid == m.nbody - 1)[0])
    qadr = joint_qpos_index(m)
    ft = np.zeros(6)

    def distance(finger):
        mujoco.mj_kinematics(m, d)
        geoms = [
            g
            for g in range(m.ngeom)
            if m.geom_contype[g]
            and m.body(m.geom_bodyid[g]).name.startswith(finger)
            and "metacarpal" not in m.body(m.geom_bodyid[g]).name
        ]
        return min(mujoco.mj_geomDistance(m, d, rod_geom, g, 0.05, ft) for g in geoms)

    angles = {j: float(hand.lower[hand.q_index[j]]) for j in ("thumb_tm_abd", "thumb_tm_flex")}
    for j, v in angles.items():
        d.qpos[qadr[j]] = v
    for f in ("index", "middle", "ring", "little"):
        for joint in (f"{f}_mcp_flex", f"{f}_pip_flex", f"{f}_dip_flex"):
            lo, hi = d.qpos[qadr[joint]], float(hand.upper[hand.q_index[joint]])
            d.qpos[qadr[joint]] = hi
            if distance(f) <= 1e-4:
                for _ in range(30):
                    d.qpos[qadr[joint]] = 0.5 * (lo + hi)
                    lo, hi = (d.qpos[qadr[joint]], hi) if distance(f) > 1e-4 else (lo, d.qpos[qadr[joint]])
                d.qpos[qadr[joint]] = lo
            angles[joint] = float(d.qpos[qadr[joint]])
    mujoco.mj_kinematics(m, d)
    contacts = []
    for g in range(m.ngeom):
        if m.geom_contype[g] and mujoco.mj_geomDistance(m, d, rod_geom, g, 0.01, ft) < 5e-4:
            p = ft[:3].copy()  # the point on the rod
            radial = p - centre
            radial[1] = 0.0
            n = -radial / np.linalg.norm(radial)
            contacts.append(GraspContact(m.body(m.geom_bodyid[g]).name, p, n, 0.1 * n))
    T = np.eye(4)
    T[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # the cylinder's z along the wrist's -y
    T[:3, 3] = centre
    q = hand.q_from_angles(angles)
    # the plan: the fingers close FIST_SQUEEZE further at every flexion joint they closed with
    squeeze = q.copy()
    for f in ("index", "middle", "ring", "little"):
        for joint in (f"{f}_mcp_flex", f"{f}_pip_flex", f"{f}_dip_flex"):
            i = hand.q_index[joint]
            squeeze[i] = min(q[i] + FIST_SQUEEZE, hand.upper[i])
    kp = joint_gains(HAND).kp_vector(hand.q_index)
    plan = ExecutionPlan(q.copy(), q.copy(), squeeze, kp, 1.0, np.zeros((len(contacts), 3)))
    return Grasp(
        contacts=tuple(contacts),
        hand=HAND,
        q=q,
        object={"type": "cylinder", "radius": r, "height": length, "mass": ROD["mass"]},
        object_pose=T,
        gravity=np.array([0.0, 0.0, -9.81]),
        mu=mu,
        kind="power",
        tau_max=1.0,
        plan=plan,
    )


@pytest.fixture(scope="module")
def fist():
    return {mu: fist_rod_grasp(mu) for mu in (1.0, 0.0)}


def test_a_rod_in_a_closed_fist_holds_in_all_six_directions(fist):
    g = fist[1.0]
    assert sum(c.link.endswith(("_proximal", "_middle", "_distal")) for c in g.contacts) >= 8  # a wrap
    result = hold_test(g)
    assert result.hold_count == 6 and result.held_gravity and result.held_all
    for run in result.axes:
        assert run.translation < 0.005 and run.rotation < math.radians(5), run
        assert run.force == pytest.approx(ROD["mass"] * 9.81)
    assert result.metrics() == {"sim_hold_gravity": True, "sim_hold_6": 6}


def test_the_same_rod_without_friction_slides_out_along_its_axis(fist):
    g = fist[0.0]
    result = hold_test(g, record_fps=50)
    axis0 = g.pose[:3, 2]
    for label in ("+y", "-y"):  # along the rod's axis: nothing holds it
        run = result.axes[list(AXES).index(label)]
        assert not run.held and run.translation > 0.02
        frames = [i for i, lab in enumerate(result.trajectory.labels) if lab == label]
        T = result.trajectory.object_pose[frames[-1]]
        moved = T[:3, 3] - g.pose[:3, 3]
        assert abs(moved @ np.array(AXES[label])) > 0.99 * np.linalg.norm(moved)  # along the pull = the axis
        assert abs(T[:3, 2] @ axis0) > math.cos(math.radians(5))  # the axis keeps its direction
    assert result.hold_count < 6


def test_an_object_the_hand_does_not_touch_falls_as_semi_implicit_euler_says():
    ball = {"type": "sphere", "radius": 0.02, "mass": 0.2}
    T = np.eye(4)
    T[:3, 3] = [0.1, 0.0, -0.4]  # 30 cm below the hand
    g = Grasp(
        contacts=(GraspContact("index_tip", [0.1, 0.0, -0.38], [0.0, 0.0, -1.0], [0.0, 0.0, -0.1]),),
        hand=HAND,
        q=np.zeros(25),
        object=ball,
        object_pose=T,
        gravity=np.array([0.0, 0.0, -4.0]),
        mu=1.0,
    )
    result = hold_test(g, SHORT)
    assert result.hold_count == 0 and result.held_gravity is False
    dt, n = 0.002, 50  # the first check, 0.1 s into the pull: a = F / m = |g|
    expected = 4.0 * dt**2 * n * (n + 1) / 2
    for run in result.axes:
        assert run.force == pytest.approx(0.2 * 4.0)
        assert run.seconds == pytest.approx(0.1)
        assert run.translation == pytest.approx(expected, rel=1e-6)
        assert run.rotation < 1e-9 and run.settle_translation < 1e-9
    assert result.gravity is result.axes[list(AXES).index("-z")]


def test_the_simulation_repeats_bit_for_bit(fist):
    a = hold_test(fist[1.0], SHORT, record_fps=100)
    b = hold_test(fist[1.0], SHORT, record_fps=100)
    assert a.to_dict() | {"wall_seconds": 0} == b.to_dict() | {"wall_seconds": 0}
    assert np.array_equal(a.trajectory.object_pose, b.trajectory.object_pose)
    assert np.array_equal(a.trajectory.hand_q, b.trajectory.hand_q)


def test_pulls_branched_from_one_settled_state_are_separate_runs(fist):
    """Each pull starts from a copy of the state after one approach, squeeze and settle: the same
    verdicts and displacements as closing the hand afresh before every pull."""
    from fivehand.sim.protocol import _close, _pull

    g = fist[1.0]
    scene = build_scene(g)
    result = hold_test(scene, SHORT)
    force = g.mass * 9.81
    for axis in result.axes:
        alone = _pull(scene, _close(scene, SHORT, None), axis.label, axis.direction, force, SHORT, None)
        assert alone == axis


def test_the_scene_executes_the_documents_plan_with_its_gains(fist):
    g = fist[1.0]
    scene = build_scene(g)
    plan = g.execution_plan
    assert np.array_equal(scene.ctrl_squeeze[scene.hand_ctrl], plan.squeeze)
    assert np.array_equal(scene.ctrl_pregrasp[scene.hand_ctrl], plan.pregrasp)
    assert np.array_equal(scene.qpos0[scene.hand_qpos], plan.pregrasp)
    assert np.allclose(scene.model.actuator_gainprm[scene.hand_ctrl, 0], plan.kp)
    assert np.allclose(scene.model.actuator_biasprm[scene.hand_ctrl, 1], -plan.kp)


@pytest.mark.parametrize("spec", [*PRIMITIVES, "cup"])
def test_the_scene_text_is_the_serialisation_of_the_whole_tree(spec, tmp_path):
    """The hand's part is serialised once per settings and the object's parts put in: the text must be
    ElementTree's of the whole scene tree built in one piece, byte for byte, for every object kind."""
    from scipy.spatial.transform import Rotation

    from fivehand.sim.object_body import add_object_body
    from fivehand.sim.physics import PhysicsSettings
    from fivehand.sim.scene import _mjcf_options, _scene_text, _set_physics

    if spec == "cup":
        _cup().export(tmp_path / "cup.stl")
        spec = {"type": "mesh", "path": str(tmp_path / "cup.stl"), "mass": 0.08}
    obj = make_object(spec)
    hand = load_hand(HAND)
    rng = np.random.default_rng(7)
    for physics, mu, tau_max in ((PhysicsSettings(), 0.5, 1.0), (PhysicsSettings.dexgraspbench(), 1.25, 0.3)):
        for _ in range(2):  # the second time from the cache
            pose = np.eye(4)
            pose[:3, :3] = Rotation.random(random_state=rng).as_matrix()
            pose[:3, 3] = rng.uniform(-0.05, 0.1, 3)
            root = build_mjcf(HAND, _mjcf_options(tau_max, physics, mu), hand=hand)
            _set_physics(root, physics, mu)
            add_object_body(root, obj, pose, mu, physics)
            ET.indent(root, space="  ")
            assert _scene_text(hand, tau_max, physics, mu, obj, pose) == to_text(root)


def test_the_warm_up_builds_the_scenes_hand_for_simulate_jobs_only(fist, monkeypatch):
    """What forked workers inherit: the scene's hand text once per (hand, tau_max, mu) of the jobs that
    simulate, the same that build_scene then uses; one Hand per process for documents and synthesis."""
    from dataclasses import replace

    from fivehand.sim import scene
    from fivehand.synthesis import SynthesisJob
    from fivehand.synthesis.hand_model import synthesis_hand
    from fivehand.synthesis.synthesize import warm_up

    g = fist[1.0]
    job = SynthesisJob(HAND, g.object, mu=1.0, tau_max=g.tau_max)
    scene._hand_text.cache_clear()
    warm_up([job])
    assert scene._hand_text.cache_info().currsize == 0
    warm_up([replace(job, simulate=True, seed=s) for s in range(3)])
    assert scene._hand_text.cache_info().currsize == 1
    build_scene(g)  # the fist's hand, tau_max and mu
    assert scene._hand_text.cache_info()[:2] == (1, 1)  # one hit, no miss after the warm-up's
    assert g.load_hand() is synthesis_hand(HAND).hand
    monkeypatch.setitem(sys.modules, "mujoco", None)  # no MuJoCo: left to the jobs, which report it
    warm_up([replace(job, simulate=True, mu=0.5)])
    assert scene._hand_text.cache_info().currsize == 1


def test_gravity_off_the_axes_gets_its_own_run(fist):
    g = fist[1.0]
    tilted = Grasp.from_dict({**g.to_dict(), "gravity": [0.0, -3.0, -4.0]})
    result = hold_test(tilted, SHORT)
    assert result.gravity.label == "gravity" and result.gravity.direction == pytest.approx((0.0, -0.6, -0.8))
    assert result.gravity.force == pytest.approx(ROD["mass"] * 5.0)
    assert hold_along_gravity(tilted, SHORT) == result.gravity  # the one run alone is the same run
    assert hold_along_gravity(g, SHORT) == hold_test(g, SHORT).axes[list(AXES).index("-z")]


def test_the_gravity_first_test_is_the_hold_test_or_none_when_its_first_pull_fails(fist):
    g = fist[1.0]
    tilted = Grasp.from_dict({**g.to_dict(), "gravity": [0.0, -3.0, -4.0]})
    slippery = fist[0.0]
    outcomes = []
    for doc in (g, tilted, slippery):
        full, first = hold_test(doc, SHORT), hold_test_gravity_first(doc, SHORT)
        outcomes.append(full.gravity.held)
        if full.gravity.held:
            assert first.axes == full.axes and first.gravity == full.gravity
        else:
            assert first is None
    assert outcomes[0] and not outcomes[2]  # both branches


# -- the criterion, the result --------------------------------------------------------------------------------


def test_a_run_that_comes_to_rest_ends_early_with_the_verdict_of_the_full_pull(fist):
    """The early end at rest (HoldProtocol.rest_speed) against the whole 2 s pull, the protocol it
    shortens: the same verdict in every direction, a held run ends within its bound, a failed one
    fails at the same check."""
    full = HoldProtocol(rest_speed=None)
    docs = [fist[1.0], fist[0.0], Grasp.load(EXAMPLES / "ball_power.json")]
    ended_early = 0
    for g in docs:
        scene = build_scene(g)
        a, b = hold_test(scene, full), hold_test(scene)
        for x, y in zip(a.axes, b.axes, strict=False):
            assert x.held == y.held, (g.object, x.label)
            assert x.seconds == pytest.approx(2.0) or not x.held
            if not x.held:  # a run that fails fails at the same check, before any rest
                assert y.seconds == pytest.approx(x.seconds) and y.translation == x.translation
            else:
                earliest = HoldProtocol().rest_checks * HoldProtocol().check_every
                assert y.translation <= x.translation + 1e-12 and y.seconds >= earliest - 1e-9
                ended_early += y.seconds < 2.0 - 1e-9
    assert ended_early >= 6  # the fist alone holds six runs still


def test_the_rest_rule_is_validated():
    for kwargs in (
        {"rest_speed": 0.0},
        {"rest_speed": -1.0},
        {"rest_turn_rate": 0.0},
        {"rest_checks": 1},
        {"rest_checks": 2.5},
        {"rest_checks": True},
    ):
        with pytest.raises(InvalidParameter, match=next(iter(kwargs))):
            HoldProtocol(**kwargs)
    assert HoldProtocol(rest_speed=None).as_dict()["rest_speed"] is None


def test_pose_change_against_rotations_built_in_closed_form():
    rng = np.random.default_rng(3)
    for _ in range(20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(0, math.pi)
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        R = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K  # Rodrigues
        R0 = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        p0, dp = rng.normal(size=3), rng.normal(size=3)
        moved, turned = pose_change(p0, R0, p0 + dp, R @ R0)
        assert moved == pytest.approx(np.linalg.norm(dp)) and turned == pytest.approx(angle, abs=1e-9)


def test_the_hold_criterion_is_2_cm_and_15_degrees_and_the_result_checks_itself():
    t = Thresholds()
    assert t.holds(0.0199, math.radians(14.9)) and not t.holds(0.02, 0.0) and not t.holds(0.0, math.radians(15))
    run = DirectionHold("+x", (1.0, 0.0, 0.0), 1.0, True, 0.001, 0.01, 0.0, 0.0, 2.0)
    with pytest.raises(InvalidParameter, match="held"):
        DirectionHold("+x", (1.0, 0.0, 0.0), 1.0, True, 0.03, 0.01, 0.0, 0.0, 0.1)  # moved 3 cm: not held
    with pytest.raises(InvalidParameter, match="direction"):
        DirectionHold("+x", (0.0, 1.0, 0.0), 1.0, True, 0.001, 0.01, 0.0, 0.0, 2.0)
    with pytest.raises(InvalidParameter, match="axes"):
        HoldResult((run,) * 6, run)  # six "+x" runs
    with pytest.raises(InvalidParameter):
        HoldProtocol(load_factor=0)


# -- the object as MuJoCo sees it ----------------------------------------------------------------------------------


@pytest.mark.parametrize("spec", PRIMITIVES)
def test_mass_properties_match_mujocos_own_inertia_of_the_geoms(spec):
    obj = make_object(spec)
    props = object_inertia(obj)
    geoms, assets = object_geoms(obj)
    assert len(geoms) == 1
    xml = (
        "<mujoco><asset>"
        + "".join(f'<mesh name="{a["name"]}" vertex="{a["vertex"]}"/>' for a in assets)
        + "</asset><worldbody><body><freejoint/><geom "
        + " ".join(f'{k}="{v}"' for k, v in geoms[0].items())
        + f' mass="{obj.mass}"/></body></worldbody></mujoco>'
    )
    m = mujoco.MjModel.from_xml_string(xml)
    assert m.body_mass[1] == pytest.approx(props.mass)
    assert np.allclose(m.body_ipos[1], props.com, atol=1e-9)
    assert np.sort(m.body_inertia[1]) == pytest.approx(np.sort(np.linalg.eigvalsh(props.inertia)), rel=1e-6)


# -- non-convex meshes ------------------------------------------------------------------------------------------------


def _torus():
    return trimesh.creation.torus(0.035, 0.012, major_sections=40, minor_sections=20)


def _cup():
    R, H, w, b = 0.03, 0.08, 0.004, 0.005
    return trimesh.creation.revolve(
        np.array([[0, 0], [R, 0], [R, H], [R - w, H], [R - w, b], [0, b]], float), sections=48
    )


def _probe(pieces, centre, radius) -> int:
    """MuJoCo contacts between the pieces (one body) and a ball at ``centre``."""
    assets = "".join(
        f'<mesh name="p{k}" vertex="{" ".join(str(float(x)) for x in p.vertices.ravel())}"/>'
        for k, p in enumerate(pieces)
    )
    geoms = "".join(f'<geom type="mesh" mesh="p{k}"/>' for k in range(len(pieces)))
    xml = (
        f'<mujoco><asset>{assets}</asset><worldbody><body name="o">{geoms}</body>'
        f'<body pos="{" ".join(str(float(x)) for x in centre)}"><freejoint/>'
        f'<geom type="sphere" size="{radius}"/></body>'
        "</worldbody></mujoco>"
    )
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return int(d.ncon)


@pytest.mark.parametrize("name", ["torus", "cup"])
def test_a_non_convex_mesh_becomes_pieces_of_its_own_surface_spanning_no_hole(name):
    mesh = _torus() if name == "torus" else _cup()
    pieces = surface_pieces(mesh.vertices, mesh.faces)
    # every piece inside the mesh: trimesh's signed distance (> 0 inside) of points on each piece's hull
    points = np.vstack([trimesh.convex.convex_hull(p.vertices).sample(20, seed=k) for k, p in enumerate(pieces)])
    assert trimesh.proximity.signed_distance(mesh, points).min() > -1e-9
    # the pieces' outer faces tile the surface
    outer = sum(trimesh.convex.convex_hull(p.vertices).area for p in pieces)  # not needed exactly, but larger
    tiles = sum(_polygon_area(p.vertices[: len(p.vertices) // 2], p.normal) for p in pieces)
    assert tiles == pytest.approx(mesh.area, rel=1e-9) and outer > mesh.area
    assert sorted(f for p in pieces for f in p.faces) == list(range(len(mesh.faces)))
    # a ball in the hole (the cup's cavity) touches nothing; one on the surface does
    if name == "torus":
        inside, outside = [0.0, 0.0, 0.0], [0.035 + 0.012 + 0.004, 0.0, 0.0]
        radius = 0.035 - 0.012 - 0.002
    else:
        inside, outside = [0.0, 0.0, 0.045], [0.03 + 0.004, 0.0, 0.04]
        radius = 0.03 - 0.004 - 0.002
    assert _probe(pieces, inside, radius) == 0
    assert _probe(pieces, outside, 0.0045) > 0


def _polygon_area(corners, normal) -> float:
    c = corners - corners.mean(axis=0)
    angles = np.arctan2(c @ np.cross(normal, c[0]), c @ c[0])
    ring = corners[np.argsort(angles)]
    return 0.5 * abs(np.cross(ring, np.roll(ring, -1, axis=0)).sum(axis=0) @ normal)


def test_a_mesh_grasped_in_the_scene_collides_on_its_pieces(tmp_path):
    path = tmp_path / "cup.stl"
    _cup().export(path)
    obj = make_object({"type": "mesh", "path": str(path), "mass": 0.08})
    geoms, assets = object_geoms(obj)
    assert 2 <= len(geoms) == len(assets) <= 64  # the convex decomposition (tests/test_sim_model.py), capped


# -- errors and the command line ---------------------------------------------------------------------------------


def test_without_mujoco_the_error_says_how_to_install_it(monkeypatch, fist, tmp_path, capsys):
    path = tmp_path / "rod.json"
    fist[1.0].save(path)
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco raises ImportError
    with pytest.raises(MissingDependency, match=r"pip install fivehand\[sim\]") as info:
        hold_test(fist[1.0])
    assert isinstance(info.value, FivehandError)
    assert main(["simulate", str(path)]) == 2
    assert "pip install fivehand[sim]" in capsys.readouterr().err


def test_a_bare_contact_document_is_refused(capsys):
    assert main(["simulate", "examples/grasps/box_tripod.json"]) == 2
    err = capsys.readouterr().err
    assert "box_tripod.json" in err and "hand" in err and "Traceback" not in err


def test_simulate_prints_the_six_pulls_and_writes_a_replay(fist, tmp_path, capsys):
    path = tmp_path / "rod.json"
    fist[1.0].save(path)
    page = tmp_path / "replay.html"
    assert main(["simulate", str(path), "--json", "--html", str(page)]) == 0
    d = __import__("json").loads(capsys.readouterr().out)
    assert d["hold_count"] == 6 and [r["label"] for r in d["axes"]] == list(AXES)
    html = page.read_text()
    assert "set_animation" in html and html.count("handle_command") > 60
    assert main(["simulate", str(path)]) == 0
    assert "held in 6 of 6 directions; held along gravity (-z)" in capsys.readouterr().out


# -- the hold test inside a batch ------------------------------------------------------------------------------


def test_simulate_in_a_job_file_adds_the_hold_columns_and_keeps_old_job_ids(tmp_path):
    import csv

    import yaml

    from fivehand.synthesis import SynthesisJob
    from fivehand.synthesis.batch import load_job_file

    spec = {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1}
    plain = {"objects": [spec], "mu": 0.8, "grasps": {"kind": "power", "count": 1, "max_attempts": 20}}
    (tmp_path / "plain.yaml").write_text(yaml.safe_dump(plain))
    (tmp_path / "sim.yaml").write_text(yaml.safe_dump({**plain, "simulate": True}))
    job = load_job_file(tmp_path / "plain.yaml").jobs[0]
    assert not job.simulate and "simulate" not in job.to_dict()  # the id of a job without it is unchanged
    assert SynthesisJob.from_dict(job.to_dict()) == job
    sim_job = load_job_file(tmp_path / "sim.yaml").jobs[0]
    assert sim_job.simulate and sim_job.job_id != job.job_id
    assert load_job_file(tmp_path / "plain.yaml").with_simulate().jobs[0].job_id == sim_job.job_id

    for args in ([str(tmp_path / "sim.yaml")], [str(tmp_path / "plain.yaml"), "--simulate"]):
        out = tmp_path / f"out{len(args)}"
        assert main(["synthesize", *args, "--out", str(out), "--workers", "1", "--quiet"]) == 0
        rows = list(csv.DictReader(open(out / "results.csv")))
        assert rows and all(r["simulate"] == "1" for r in rows)
        for r in rows:  # each kept grasp held along gravity: the columns and its document say so
            assert r["sim_hold_gravity"] == "1" and 0 <= int(r["sim_hold_6"]) <= 6
            doc = Grasp.load(out / r["grasp_file"])
            assert doc.metrics["sim_hold_gravity"] is True and doc.metrics["sim_hold_6"] == int(r["sim_hold_6"])
            assert hold_test(doc).metrics() == {"sim_hold_gravity": True, "sim_hold_6": int(r["sim_hold_6"])}


def test_the_design_sweeps_hold_rate_metric_is_the_hold_test(fist):
    from fivehand.design.grasp_metrics import grasp_metric

    fn = grasp_metric("hold_rate").resolve()
    assert fn(fist[1.0], None) == 1.0 and fn(fist[0.0], None) == 0.0  # as the runs above: held / not along -z
