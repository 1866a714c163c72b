"""Three implementations of the fingertip kinematics agree: Pinocchio, yourdfpy, DH."""

import io

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from conftest import random_q

import fivehand
from fivehand.hand.names import FINGERS, JOINTS


def load_yourdfpy(urdf_text):
    return yourdfpy.URDF.load(io.StringIO(urdf_text), load_meshes=False, build_collision_scene_graph=False)


@pytest.mark.parametrize("side", ["right", "left"])
def test_pinocchio_yourdfpy_and_dh_tips_agree(side, rng):
    hand = fivehand.load_hand(hl=0.21, hb=0.095, side=side)
    robot = load_yourdfpy(hand.urdf)
    dh = fivehand.hand_dh(hand.params)
    data = hand.model.createData()
    assert sorted(robot.actuated_joint_names) == sorted(JOINTS)
    worst = 0.0
    for q in random_q(hand, rng, 100):
        pin.framesForwardKinematics(hand.model, data, q)
        robot.update_cfg({name: q[hand.q_index[name]] for name in JOINTS})
        for finger in FINGERS:
            M = data.oMf[hand.tip_frame_ids[finger]]
            T_y = robot.get_transform(f"{finger}_tip", "wrist")
            T_dh = dh[finger].tip_transform(q[list(hand.finger_q_indices(finger))])
            for T in (T_y, T_dh):
                worst = max(worst, np.abs(T[:3, 3] - M.translation).max())
                np.testing.assert_allclose(T[:3, 3], M.translation, atol=1e-10)
                np.testing.assert_allclose(T[:3, :3], M.rotation, atol=1e-10)
    assert worst < 1e-10


def test_dh_batched_equals_single(right_hand, rng):
    dh = fivehand.finger_dh(right_hand.params, "ring")
    Q = rng.uniform(
        right_hand.lower[list(right_hand.finger_q_indices("ring"))],
        right_hand.upper[list(right_hand.finger_q_indices("ring"))],
        size=(20, 6),
    )
    batched = dh.tip_positions(Q)
    single = np.array([dh.tip_transform(q)[:3, 3] for q in Q])
    np.testing.assert_allclose(batched, single, atol=1e-15)


def test_dh_table_uses_eq1_convention():
    """Eq. 1 with alpha = 0 is a planar rotation plus a shift L along the new x."""
    T = fivehand.dh_matrix(0.3, 0.0, 0.05, 0.0)
    np.testing.assert_allclose(T[:3, 3], [0.05 * np.cos(0.3), 0.05 * np.sin(0.3), 0.0])
    T = fivehand.dh_matrix(0.0, 0.02, 0.0, np.pi / 2)
    np.testing.assert_allclose(T[:3, :3] @ [0, 0, 1], [0, -1, 0], atol=1e-15)
    assert T[2, 3] == 0.02


def test_left_hand_is_mirror_image_of_right(right_hand, left_hand, rng):
    M = np.diag([1.0, -1.0, 1.0])
    dr, dl = right_hand.model.createData(), left_hand.model.createData()
    for q in random_q(right_hand, rng, 30):
        pin.framesForwardKinematics(right_hand.model, dr, q)
        pin.framesForwardKinematics(left_hand.model, dl, q)  # same q order, same limits
        for fid in range(1, right_hand.model.nframes):
            name = right_hand.model.frames[fid].name
            Rr, Rl = dr.oMf[fid], dl.oMf[left_hand.model.getFrameId(name)]
            np.testing.assert_allclose(Rl.translation, M @ Rr.translation, atol=1e-12, err_msg=name)
            np.testing.assert_allclose(Rl.rotation, M @ Rr.rotation @ M, atol=1e-12, err_msg=name)
    np.testing.assert_array_equal(left_hand.lower, right_hand.lower)
    np.testing.assert_array_equal(left_hand.upper, right_hand.upper)
    # The thumb is on the radial side: +y for the right hand, -y for the left.
    assert right_hand.tip_positions(right_hand.q_neutral())["thumb"][1] > 0
    assert left_hand.tip_positions(left_hand.q_neutral())["thumb"][1] < 0
