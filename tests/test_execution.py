"""The execution plan (fivehand.execution) against physics computed apart from it.

* a box pinched between the thumb and index pads: after the plan's approach and
  squeeze and a quasi-static MuJoCo settle under the weight, the contact forces
  MuJoCo reports (``mj_contactForce``) are the plan's ``f*`` within 10 %, and
  they balance the weight (closed form: the two forces sum to -m g);
* the servo model of a pinch against the closed form of two springs in series;
* a squeeze set too weak is refused by the compliant check, and MuJoCo drops
  the object it would not hold;
* the plan in the document: a round trip, ``/1`` documents planned when executed,
  a stale or incomplete plan refused naming the field;
* synthesis rejects a grasp whose plan does not hold (``plan_not_held``) and
  records the predicted margins.
"""

from __future__ import annotations

import json
from dataclasses import replace

import mujoco
import numpy as np
import pinocchio as pin
import pytest
import yaml
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from fivehand import Grasp, GraspContact, HandParameters, load_hand
from fivehand._util.errors import InvalidParameter
from fivehand.cli import main
from fivehand.document import DocumentError
from fivehand.execution import ServoContactModel, contact_forces, load_cases, plan_grasp, predict_hold
from fivehand.sim import PhysicsSettings, build_scene

HAND = HandParameters()
MASS = 0.05
G = np.array([0.0, 0.0, -9.81])
GAP = 1e-5  # [m] between each pad and its face of the box


def pinch_box_grasp(mu: float = 1.0) -> Grasp:
    """A box between the thumb and index pads of the (opened) pinch pose, its faces 0.01 mm from the
    pad spheres, normals along the line of the pads; the forces hold the weight with a grip of
    2 m|g| / mu on each pad (equal and opposite along the line, each carrying half the weight)."""
    from fivehand.hand.poses import fitted_pose_angles

    hand = load_hand(HAND)
    q = hand.q_from_angles({k: 0.8 * v for k, v in fitted_pose_angles(hand, "pinch").items()})
    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, q)
    a, b = (data.oMf[hand.model.getFrameId(f"{f}_tip")].translation for f in ("thumb", "index"))
    ra, rb = (
        hand.collision_model.geometryObjects[hand.collision_model.getGeometryId(f"{f}_tip_0")].geometry.radius
        for f in ("thumb", "index")
    )
    u = (b - a) / np.linalg.norm(b - a)
    half = 0.5 * (np.linalg.norm(b - a) - ra - rb) - GAP
    centre = a + (ra + GAP + half) * u
    R = np.linalg.qr(np.c_[u, np.cross(u, [0, 0, 1.0]), [0, 0, 1.0]])[0]  # the box's x along u
    R[:, 0] = u
    R[:, 1] = np.cross([0, 0, 1.0], u) / np.linalg.norm(np.cross([0, 0, 1.0], u))
    R[:, 2] = np.cross(R[:, 0], R[:, 1])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, centre
    grip = 2 * MASS * np.linalg.norm(G) / mu
    h = -MASS * G / 2
    contacts = (
        GraspContact("thumb_tip", centre - half * u, u, grip * u + h),
        GraspContact("index_tip", centre + half * u, -u, -grip * u + h),
    )
    return Grasp(
        contacts=contacts,
        hand=HAND,
        q=q,
        object={"type": "box", "size": [2 * half, 0.003, 0.003], "mass": MASS},
        object_pose=T,
        gravity=G,
        mu=mu,
        tau_max=1.0,
        kind="precision",
    )


@pytest.fixture(scope="module")
def pinch():
    g = pinch_box_grasp()
    return g, plan_grasp(g)


def _mujoco_forces(scene, data) -> dict[str, np.ndarray]:
    """Force [N] each hand body applies on the object, from MuJoCo's contacts (world = wrist frame)."""
    model = scene.model
    out: dict[str, np.ndarray] = {}
    f6 = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        b1, b2 = model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]
        if scene.object_body not in (b1, b2):
            continue
        mujoco.mj_contactForce(model, data, i, f6)
        f = c.frame.reshape(3, 3).T @ f6[:3]  # on geom2, by geom1
        hand_body, on_object = (b1, f) if b2 == scene.object_body else (b2, -f)
        name = model.body(hand_body).name
        out[name] = out.get(name, np.zeros(3)) + on_object
    return out


def test_the_squeeze_is_planned_for_three_times_the_loads_when_it_can_be(pinch):
    """The press QP is homogeneous in its loads (no joint-limit rows here, the pinch's torques far
    below tau_max): planned for 3 x the loads, the internal force is 3 x that for the loads alone,
    and a factor below 1 is refused."""
    from fivehand.execution import plan_squeeze
    from fivehand.execution.squeeze import squeeze_press

    g, _ = pinch
    model = plan_squeeze(g).servo_model
    weight = np.r_[MASS * G, np.zeros(3)]
    loads = load_cases(MASS, G)
    Kc, R, P = model.response()
    A = P @ Kc @ model.jacobian
    once = squeeze_press(model, weight, loads, g.tau_max, safety=1.0)
    thrice = squeeze_press(model, weight, loads, g.tau_max, safety=3.0)
    assert len(once.cases) == len(thrice.cases) == len(loads)
    assert np.linalg.norm(A @ thrice.dq) == pytest.approx(3.0 * np.linalg.norm(A @ once.dq), rel=1e-4)
    with pytest.raises(InvalidParameter, match="safety"):
        squeeze_press(model, weight, loads, g.tau_max, safety=0.5)


def test_scaled_loads_are_never_met_when_the_loads_themselves_are_not(pinch):
    """With rest among the cases, scaling the loads up only tightens each group's rows, so the
    press for 3 x the loads meets them all only when the one for the loads does. Over servo torque
    bounds from far too weak to ample and three weights, both presses solved in full (all three
    outcomes occur); ``squeeze_press``, which skips the scaled QP when the loads fail, returns the
    same press as solving both."""
    from fivehand.execution import plan_squeeze
    from fivehand.execution.squeeze import _press, squeeze_press

    g, _ = pinch
    model = plan_squeeze(g).servo_model
    Kc, R, P = model.response()
    A = P @ Kc @ model.jacobian
    seen = set()
    for tau in np.geomspace(1e-2, 1.0, 7):
        for scale in (1.0, 10.0, 100.0):
            weight = np.r_[scale * MASS * G, np.zeros(3)]
            loads = load_cases(scale * MASS, G)
            base = _press(model, A, R, weight, loads, tau, None)
            scaled = _press(model, A, R, 3 * weight, {k: 3 * w for k, w in loads.items()}, tau, None)
            met, met3 = len(base.cases) == len(loads), len(scaled.cases) == len(loads)
            assert met or not met3
            seen.add((met, met3))
            np.testing.assert_array_equal(
                squeeze_press(model, weight, loads, tau, safety=3.0).dq, (scaled if met3 else base).dq
            )
    assert seen == {(True, True), (True, False), (False, False)}


def test_the_pregrasp_reuses_a_geometry_data_of_the_hand_and_refuses_another(pinch):
    """A GeometryData of the hand's collision model gives the pregrasp made without one; one of
    another model (the hand's visual model, other geometries) or another object is refused by name."""
    from fivehand.execution import plan_squeeze, with_pregrasp

    g, planned = pinch
    hand = g.load_hand()
    squeeze = plan_squeeze(g)
    again = with_pregrasp(squeeze, g, geometry_data=pin.GeometryData(hand.collision_model))
    np.testing.assert_array_equal(again.plan.pregrasp, planned.plan.pregrasp)
    assert again.pregrasp_clearance == planned.pregrasp_clearance
    for wrong in (pin.GeometryData(hand.visual_model), "gdata"):
        with pytest.raises(InvalidParameter, match="geometry_data.*GeometryData of the hand's collision model"):
            with_pregrasp(squeeze, g, geometry_data=wrong)


def test_a_box_pinch_squeeze_gives_the_planned_forces_in_mujoco(pinch):
    g, planned = pinch
    plan = planned.plan
    fstar = plan.forces
    # the plan's f*: equilibrium with the weight (closed form) and inside the friction cones
    assert np.allclose(fstar.sum(axis=0), -MASS * G, atol=1e-9)
    n = np.array([c.normal for c in g.contacts])
    fn = np.einsum("ij,ij->i", fstar, n)
    assert np.all(fn > 0) and np.all(np.linalg.norm(fstar - fn[:, None] * n, axis=1) < g.mu * fn)
    assert planned.prediction.holds

    # condim 4: the pads' torsional friction stops the turn about the line of the pads, which two
    # point contacts leave free and no load here asks of them
    scene = build_scene(g, PhysicsSettings(condim=4))
    model = scene.model
    data = mujoco.MjData(model)
    scene.reset(data)
    dt = model.opt.timestep
    for start, end in ((scene.ctrl_pregrasp, scene.ctrl_grasp), (scene.ctrl_grasp, scene.ctrl_squeeze)):
        for k in range(1, 11):
            data.ctrl[:] = start + k / 10 * (end - start)
            mujoco.mj_step(model, data, nstep=int(0.03 / dt))
    data.xfrc_applied[scene.object_body, :3] = MASS * G  # the weight (the scene's gravity is off)
    data.eq_active[scene.hold] = 0
    mujoco.mj_step(model, data, nstep=int(1.0 / dt))  # quasi-static: the object and servos at rest
    assert np.linalg.norm(data.qvel) < 1e-2
    by_body = _mujoco_forces(scene, data)
    fingers = {name.split("_")[0] for name in by_body}
    assert fingers == {"thumb", "index"}  # the pads' spheres and their distal capsules
    sim = {f: sum(v for k, v in by_body.items() if k.startswith(f)) for f in fingers}
    total = sum(sim.values())
    np.testing.assert_allclose(total, -MASS * G, atol=0.02 * MASS * 9.81)  # it holds the weight
    # the grip: each pad's normal force is the planned one within 10 %. (How the weight's tangential
    # part splits between the pads is not compared: MuJoCo touches each pad at two geoms, the tip
    # sphere and the distal capsule's end, where the plan has one point.)
    for c, f in zip(g.contacts, fstar, strict=False):
        finger = c.link.split("_")[0]
        assert sim[finger] @ c.normal == pytest.approx(f @ c.normal, rel=0.1), finger


def _x_pinch(J: np.ndarray, kp: np.ndarray, k: float) -> ServoContactModel:
    """Two contacts 2 cm apart on the x axis pressing inwards (mu 1, springs k_n = k_t = ``k``)."""
    return ServoContactModel(
        ("a", "b"),
        np.array([[-0.01, 0, 0], [0.01, 0, 0]]),
        np.array([[1.0, 0, 0], [-1.0, 0, 0]]),
        np.array([1.0, 1.0]),
        np.zeros(3),
        J,
        kp,
        (k, k),
    )


def test_the_servo_model_of_a_pinch_is_two_springs_in_series():
    """Two contacts on the x axis, one joint each (lever arms r1, r2): finger k is a spring of
    stiffness 1/k_k = 1/k_n + r_k^2/kp_k along x. A servo offset dq1 and a load w along x move the
    object by du = (k1 r1 dq1 + w) / (k1 + k2); contact 1 presses with k1 (r1 dq1 - du), contact 2
    with k2 du. A load that would pull contact 1 off leaves contact 2 alone with all of it."""
    r1, r2, kp1, kp2, kn = 0.05, 0.08, 2.0, 1.0, 1e4
    J = np.zeros((6, 2))
    J[0, 0] = r1  # contact 1 moves along +x with joint 1
    J[3, 1] = -r2  # contact 2 along -x with joint 2
    model = _x_pinch(J, np.array([kp1, kp2]), kn)
    k1 = 1 / (1 / kn + r1**2 / kp1)
    k2 = 1 / (1 / kn + r2**2 / kp2)
    dq = np.array([0.02, 0.0])
    w = -0.3  # towards contact 1
    du = (k1 * r1 * dq[0] + w) / (k1 + k2)
    cf = contact_forces(model, dq, np.array([w, 0, 0, 0, 0, 0]))
    assert cf.held and cf.active.all() and not cf.sliding.any()
    np.testing.assert_allclose(cf.forces, [[k1 * (r1 * dq[0] - du), 0, 0], [-k2 * du, 0, 0]], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(cf.motion, [du, 0, 0, 0, 0, 0], rtol=1e-9, atol=1e-15)
    cf = contact_forces(model, dq, np.array([0.3, 0, 0, 0, 0, 0]))  # k1 (r1 dq1 - du) < 0: it separates
    assert cf.held and cf.active.tolist() == [False, True]
    np.testing.assert_allclose(cf.forces, [[0, 0, 0], [-0.3, 0, 0]], atol=1e-12)
    # pulled sideways (along y) the pinch holds by friction, each contact's tangential spring kt taking half
    cf = contact_forces(model, dq, np.array([-0.3, 0.1, 0, 0, 0, 0]))
    np.testing.assert_allclose(cf.forces[:, 1], [-0.05, -0.05], rtol=1e-9)


def _couple(d: float) -> tuple[ServoContactModel, np.ndarray, float]:
    """Two pads pressing a held object along +-x at (-a, 0, h) and (a, 0, -h), each moved along
    x, y and z by a joint of its own (J = I, kp each): per contact a normal spring
    k_n' = 1/(1/k_n + 1/kp) and tangential ones k_t' = 1/(1/k_t + 1/kp). Pressed in by d each, the
    pads push with k_n' d and -k_n' d: no net force, a couple 2 k_n' d h about +y. Let go, the
    object turns about y until the springs balance it: each pad moves by theta (h, 0, a) (contact
    1; minus that for 2), so the restoring couple is 2 (k_n' h^2 + k_t' a^2) theta (the two pads are
    symmetric about the centre: no translation), and theta = k_n' d h / (k_n' h^2 + k_t' a^2)."""
    a, h, kp, kn, kt = 0.02, 0.01, 0.5, 1e5, 1e4
    model = ServoContactModel(
        ("a", "b"),
        np.array([[-a, 0, h], [a, 0, -h]]),
        np.array([[1.0, 0, 0], [-1.0, 0, 0]]),
        np.array([5.0, 5.0]),
        np.zeros(3),
        np.eye(6),
        np.full(6, kp),
        (kn, kt),
    )
    kn_, kt_ = 1 / (1 / kn + 1 / kp), 1 / (1 / kt + 1 / kp)
    dq = np.array([d, 0, 0, -d, 0, 0])
    return model, dq, kn_ * d * h / (kn_ * h**2 + kt_ * a**2)


def test_a_press_that_does_not_balance_turns_the_object_by_the_closed_form():
    """:func:`_couple`: the predicted motion is the closed-form turn about y and no translation, and
    the contact forces are the springs' at that turn."""
    model, dq, theta = _couple(1e-4)
    cf = contact_forces(model, dq, np.zeros(6))
    assert cf.held and cf.active.all() and not cf.sliding.any()
    np.testing.assert_allclose(cf.motion, [0, 0, 0, 0, theta, 0], rtol=1e-9, atol=1e-15)
    kn_, kt_ = 1 / (1 / 1e5 + 1 / 0.5), 1 / (1 / 1e4 + 1 / 0.5)
    np.testing.assert_allclose(
        cf.forces[0], [kn_ * (1e-4 - 0.01 * theta), 0, -kt_ * 0.02 * theta], rtol=1e-9, atol=1e-15
    )


def test_the_check_refuses_a_squeeze_that_turns_the_object_past_the_hold_test_threshold():
    """The hold test fails a run whose object turns 15 degrees; a press predicted to turn it that
    far fails the check at rest though its forces stay inside the cones, one that turns it less
    passes."""
    from fivehand.execution.prediction import MAX_ROTATION, MAX_TRANSLATION
    from fivehand.sim.result import Thresholds

    assert (MAX_TRANSLATION, MAX_ROTATION) == (Thresholds().translation, Thresholds().rotation)
    rest = {"rest": np.zeros(6)}
    per_press = _couple(1.0)[2]  # the turn is linear in the press
    for fraction, holds in ((1.2, False), (0.8, True)):  # of MAX_ROTATION
        model, dq, theta = _couple(fraction * MAX_ROTATION / per_press)
        p = predict_hold(model, dq, rest, None)["rest"]
        assert p.rotation == pytest.approx(theta, rel=1e-9)
        assert p.margin > 0.5  # the forces are well inside their cones either way
        assert p.holds is holds, (np.degrees(theta), p)


@pytest.mark.parametrize("keep", [[True], [1, 0], np.array([True, False, True])])
def test_a_subset_of_contacts_is_one_boolean_per_contact(keep):
    model = _x_pinch(np.eye(6)[:, :2], np.array([1.0, 1.0]), 1e4)
    with pytest.raises(InvalidParameter, match="keep.*2 booleans"):
        model.subset(keep)
    one = model.subset(np.array([False, True]))
    assert one.links == ("b",) and one.jacobian.shape == (3, 2) and np.array_equal(one.jacobian, np.eye(6)[3:, :2])


def test_a_squeeze_set_too_weak_is_refused_and_drops_in_mujoco(pinch):
    g, planned = pinch
    plan = planned.plan
    weak = replace(plan, squeeze=plan.grasp + 0.02 * (plan.squeeze - plan.grasp))
    hand = g.load_hand()
    from fivehand.hand.actuators import joint_gains
    from fivehand.kinematics import hand_jacobian

    J = hand_jacobian(hand, g.q, [(c.link, c.position) for c in g.contacts], point_frame="wrist")
    model = ServoContactModel(
        tuple(c.link for c in g.contacts),
        np.array([c.position for c in g.contacts]),
        np.array([c.normal for c in g.contacts]),
        np.array([g.mu, g.mu]),
        g.analysis_center(),
        J,
        joint_gains(hand.params).kp_vector(hand.q_index),
        plan.contact_stiffness,
    )
    loads = load_cases(g.mass, g.gravity)
    strong = predict_hold(model, plan.squeeze - plan.grasp, loads, g.tau_max)
    weak_prediction = predict_hold(model, weak.squeeze - weak.grasp, loads, g.tau_max)
    assert strong.holds and not weak_prediction.holds
    assert weak_prediction.metrics()["plan_margin_mz"] < 0  # along gravity, the weight slips
    from fivehand.sim import hold_test

    physics = PhysicsSettings(condim=4)  # as in the test above: the pads' torsion stops the free turn
    assert hold_test(build_scene(g, physics, plan=plan)).held_gravity
    assert not hold_test(build_scene(g, physics, plan=weak)).held_gravity


# -- the plan in the document ------------------------------------------------------------------------------------


def test_a_planned_document_round_trips_bit_for_bit(pinch, tmp_path):
    g, planned = pinch
    doc = replace(g, plan=planned.plan)
    path = tmp_path / "g.json"
    doc.save(path)
    d = json.loads(path.read_text())
    assert d["format"] == "fivehand-grasp/2"
    assert set(d["plan"]) == {"pregrasp", "grasp", "squeeze", "kp", "tau_max", "contact_stiffness", "forces"}
    assert set(d["plan"]["squeeze"]) == set(d["q"]) and d["plan"]["grasp"] == d["q"]
    back = Grasp.load(path)
    for name in ("pregrasp", "grasp", "squeeze", "kp", "forces"):
        assert np.array_equal(getattr(back.plan, name), getattr(planned.plan, name)), name
    assert back.to_dict() == doc.to_dict()
    assert back.execution_plan is back.plan  # executed as written, never recomputed


def test_a_version_1_document_is_read_and_planned_when_executed(pinch, tmp_path):
    g, planned = pinch
    d = g.to_dict()
    d["format"] = "fivehand-grasp/1"
    path = tmp_path / "old.json"
    path.write_text(json.dumps(d))
    old = Grasp.load(path)
    assert old.plan is None
    assert np.array_equal(old.execution_plan.squeeze, planned.plan.squeeze)  # the same computation
    out = tmp_path / "new.json"
    assert main(["plan", str(path), "-o", str(out), "--quiet"]) == 0
    assert Grasp.load(out).plan is not None and json.loads(out.read_text())["format"] == "fivehand-grasp/2"


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda p: p["kp"].pop("index_mcp_flex"), "plan.kp"),
        (lambda p: p["grasp"].__setitem__("index_mcp_flex", p["grasp"]["index_mcp_flex"] + 0.01), "plan.grasp"),
        (lambda p: p["forces"].pop(), "plan.forces"),
        (lambda p: p["kp"].__setitem__("index_mcp_flex", -1.0), "plan.kp"),
        (lambda p: p["squeeze"].__setitem__("index_mcp_flex", 9.0), "plan.squeeze.index_mcp_flex"),
        (lambda p: p.__setitem__("tau_max", 0.5), "plan.tau_max"),
        (lambda p: p.__setitem__("extra", 1), "plan.extra"),
    ],
)
def test_a_stale_or_broken_plan_is_refused_naming_the_field(pinch, tmp_path, mutate, field):
    g, planned = pinch
    d = replace(g, plan=planned.plan).to_dict()
    mutate(d["plan"])
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d))
    with pytest.raises(DocumentError, match=field.replace(".", r"\.")):
        Grasp.load(path)


def test_a_bare_contact_document_has_no_plan():
    g = Grasp(contacts=(GraspContact(None, np.zeros(3), np.array([0, 0, 1.0])),), mu=0.5)
    with pytest.raises(InvalidParameter, match="hand"):
        _ = g.execution_plan


# -- synthesis -------------------------------------------------------------------------------------------------------


def test_synthesis_rejects_grasps_whose_plan_does_not_hold(monkeypatch):
    """A check nothing passes (a friction margin of 1: no tangential force at all) rejects every
    verified grasp as plan_not_held; with plan_check False the same grasps come back, each with its
    plan and predicted margins, and the verdict False."""
    import fivehand.execution.prediction as prediction
    from fivehand.synthesis import SynthesisJob, synthesize

    monkeypatch.setattr(prediction, "REQUIRED_MARGIN", 1.0)
    job = SynthesisJob(
        HAND, {"type": "sphere", "radius": 0.03, "mass": 0.1}, mu=0.8, kind="precision", n_grasps=2, max_attempts=40
    )
    refused = synthesize(job)
    assert refused.grasps == () and "plan_not_held" in refused.reason
    kept = synthesize(replace(job, plan_check=False))
    assert len(kept.grasps) == 2
    for g in kept.grasps:
        assert g.plan is not None and g.metrics["plan_holds"] is False
        assert {f"plan_margin_{k}" for k in ("rest", "px", "mx", "py", "my", "pz", "mz")} <= set(g.metrics)
    n = int(refused.reason.split("plan_not_held ")[1].split(",")[0].split(";")[0])
    assert n >= 2 and "found 0 of 2" in refused.reason


def test_synthesised_documents_carry_a_plan_that_holds(tmp_path):
    job = {
        "objects": [{"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1}],
        "mu": 1.0,
        "grasps": {"kind": "precision", "count": 1, "max_attempts": 40},
    }
    path = tmp_path / "jobs.yaml"
    path.write_text(yaml.safe_dump(job))
    assert main(["synthesize", str(path), "--out", str(tmp_path / "o"), "--workers", "1", "--quiet"]) == 0
    (doc,) = sorted((tmp_path / "o" / "grasps").glob("*.json"))
    g = Grasp.load(doc)
    assert g.plan is not None and g.metrics["plan_holds"] is True
    hand = g.load_hand()
    assert np.all(g.plan.squeeze >= hand.lower) and np.all(g.plan.squeeze <= hand.upper)


@pytest.mark.parametrize(
    ("spec", "mu", "seed", "rule"),
    [
        ({"type": "box", "size": [0.05, 0.05, 0.05], "mass": 0.12}, 1.0, 0, "loaded"),  # a cube
        ({"type": "pyramid", "base_side": 0.06, "height": 0.05, "mass": 0.1}, 0.5, 0, "worst"),  # a pyramid
    ],
)
def test_a_press_the_check_refuses_is_planned_again_for_fewer_contacts(monkeypatch, spec, mu, seed, rule):
    """Seeded jobs of objects of bench/jobs/physical.yaml: some grasps hold only with the squeeze
    planned again. The cube's first press leaves contacts unloaded at rest (planned again for the
    loaded ones); the pyramid's loads them all (planned again without its worst contact). Checked
    with every contact, the second plan holds, and MuJoCo executing it holds the object along gravity."""
    import fivehand.execution.plan as plan_module
    from fivehand.execution.plan import plan_squeeze
    from fivehand.sim import hold_test
    from fivehand.synthesis import SynthesisJob, synthesize

    job = SynthesisJob(HandParameters(hl=0.19, hb=0.09), spec, mu=mu, kind="any", count=3, max_attempts=200, seed=seed)
    grasps = synthesize(job).grasps
    assert grasps and all(plan_squeeze(g).prediction.holds for g in grasps)
    with monkeypatch.context() as m:
        m.setattr(plan_module, "_replan_subsets", lambda *args: [])  # the first plan alone
        firsts = [plan_squeeze(g).prediction for g in grasps]
    again = [(g, p) for g, p in zip(grasps, firsts, strict=True) if not p.holds]
    assert again  # a grasp that holds only as planned again
    for g, first in again:
        normals = np.array([c.normal for c in g.contacts])
        loaded = np.einsum("ij,ij->i", first["rest"].forces, normals) > 0
        if rule == "loaded":
            assert 3 <= loaded.sum() < len(g.contacts)
            assert g.metrics["plan_contacts"] == loaded.sum()
        else:
            assert loaded.sum() in (0, len(g.contacts))  # none to leave out (or not held at rest)
            assert g.metrics["plan_contacts"] == len(g.contacts) - 1
        assert hold_test(build_scene(g)).held_gravity
    for g, first in zip(grasps, firsts, strict=True):
        if first.holds:
            assert g.metrics["plan_contacts"] == g.metrics["n_contacts"]


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(0.01, 0.05), min_size=3, max_size=3),
    st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-0.1, 0.1)),
)
def test_forces_balance_the_load_and_respect_the_contacts_whenever_held(dq, load):
    """A three-finger grasp of random servo offsets and loads: when the model says held, the forces
    balance the load (G lambda + w = 0), no contact pulls, and every sticking contact is inside its
    cone; a separated contact carries nothing."""
    a = np.deg2rad([90.0, 210.0, 330.0])
    points = 0.03 * np.c_[np.cos(a), np.sin(a), np.zeros(3)]
    normals = -points / 0.03
    J = np.zeros((9, 3))
    for k in range(3):  # finger k's joint moves its contact along its normal, 5 cm lever
        J[3 * k : 3 * k + 3, k] = 0.05 * normals[k]
    model = ServoContactModel(
        ("a", "b", "c"), points, normals, np.full(3, 0.5), np.zeros(3), J, np.array([1.0, 2.0, 1.5]), (1e5, 1e4)
    )
    w = np.r_[load, np.zeros(3)]
    cf = contact_forces(model, np.array(dq), w)
    assume(cf.held)  # about a third of these draws: the others leave the object free
    G = model.grasp_matrix()
    scale = max(np.abs(w).max(), np.abs(cf.forces).max(), 1e-3)  # the model's equilibrium tolerance: 1e-6 of it
    np.testing.assert_allclose((G @ cf.forces.ravel())[:3], -w[:3], rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose((G @ cf.forces.ravel())[3:], -w[3:], rtol=0, atol=1e-6 * scale * 0.03)
    fn = np.einsum("ij,ij->i", cf.forces, normals)
    ft = np.linalg.norm(cf.forces - fn[:, None] * normals, axis=1)
    assert np.all(fn >= -1e-12)
    stick = cf.active & ~cf.sliding
    assert np.all(ft[stick] <= 0.5 * fn[stick] + 1e-9)
    assert np.all(cf.forces[~cf.active] == 0)
    # the forces are the springs' once the object has moved by the predicted motion du:
    # lambda = Kc (J dq - G^T du) over the contacts that stay touching
    Ga = model.grasp_matrix(cf.active)
    rows = np.flatnonzero(np.repeat(cf.active, 3))
    spring = model.stiffness(cf.active, cf.sliding) @ (J[rows] @ np.array(dq) - Ga.T @ cf.motion)
    np.testing.assert_allclose(spring, cf.forces[cf.active].ravel(), rtol=0, atol=1e-6 * scale)


def test_a_plan_repeats_bit_for_bit_while_the_heap_moves():
    """ProxSuite's SIMD sums follow where its buffers land, so the squeeze QP's raw answer differs in
    its last digits from run to run (the synthesiser's documents did); the plan polishes it on its
    active set and must give the same bits however memory is laid out."""
    from pathlib import Path

    g = replace(Grasp.load(Path(__file__).resolve().parents[1] / "examples" / "grasps" / "ball_power.json"), plan=None)
    rng = np.random.default_rng(5)
    answers, junk = set(), []
    for _ in range(12):
        junk.append(np.empty(int(rng.integers(1, 300))))  # moves every later allocation
        p = plan_grasp(g)
        answers.add(p.plan.squeeze.tobytes() + p.plan.forces.tobytes())
    assert len(answers) == 1
