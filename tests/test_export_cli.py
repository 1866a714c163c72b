"""fivehand mjcf | srdf | mesh on the command line; meshes read back by trimesh."""

import io

import numpy as np
import pytest
import trimesh

import fivehand
from fivehand.cli import main
from fivehand.export.mesh import hand_mesh, hand_scene, mesh_bytes
from fivehand.hand.poses import pose_q


def test_mjcf_cli_writes_the_hand_and_its_scene(tmp_path):
    mujoco = pytest.importorskip("mujoco")
    out = tmp_path / "left.xml"
    assert (
        main(
            [
                "mjcf",
                "--hl",
                "0.17",
                "--hb",
                "0.08",
                "--side",
                "left",
                "--tau-max",
                "0.5",
                "--coupling",
                "dip_pip",
                "--coupling-ratio",
                "0.7",
                "-o",
                str(out),
                "--scene",
            ]
        )
        == 0
    )
    assert out.read_text() == fivehand.mjcf_string(
        hl=0.17, hb=0.08, side="left", tau_max=0.5, coupling="dip_pip", coupling_ratio=0.7
    )
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "scene_left.xml"))
    assert (model.nq, model.nu, model.neq) == (25, 21, 4)
    assert model.geom("floor").pos[2] == pytest.approx(-0.17)


@pytest.mark.parametrize(
    "argv",
    [
        ["mjcf", "--scene"],
        ["mjcf", "--coupling", "tendon"],
        ["mjcf", "--tau-max", "-1"],
        ["mjcf", "--coupling-ratio", "2"],
        ["mesh", "-o", "x.ply"],
        ["mesh", "-o", "x.stl", "--pose", "wave"],
        ["mesh", "-o", "x.stl", "--format", "fbx"],
    ],
)
def test_bad_export_arguments_exit_2_and_write_nothing(argv, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert "error:" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_mesh_reaches_the_middle_fingertip_pad_at_neutral(right_hand):
    """The flat hand reaches from the thumb's TM knuckle sphere (0.073 HL - 0.13 HB) to the
    middle fingertip pad (1.001 HL + 0.08 HB), hand-model.md's layout."""
    mesh = hand_mesh(right_hand)
    hl, hb = right_hand.params.hl, right_hand.params.hb
    assert mesh.bounds[1][0] == pytest.approx(1.001 * hl + 0.08 * hb, abs=2e-4)
    assert mesh.bounds[0][0] == pytest.approx(0.073 * hl - 0.13 * hb, abs=2e-4)


@pytest.mark.parametrize("fmt", ["stl", "glb", "obj"])
def test_mesh_cli_formats_read_back_with_the_pose(fmt, tmp_path, right_hand):
    out = tmp_path / f"fist.{fmt}"
    assert main(["mesh", "--pose", "fist", "-o", str(out)]) == 0
    loaded = trimesh.load(str(out), force="mesh")
    expected = hand_mesh(right_hand, pose_q(right_hand, "fist"))
    np.testing.assert_allclose(loaded.bounds, expected.bounds, atol=1e-6)
    tips = right_hand.tip_positions(pose_q(right_hand, "fist"))
    assert all(np.all(loaded.bounds[0] - 1e-6 <= t) and np.all(t <= loaded.bounds[1] + 1e-6) for t in tips.values())


def test_glb_keeps_one_named_node_per_geometry(right_hand):
    scene = trimesh.load(io.BytesIO(mesh_bytes(hand_scene(right_hand), "glb")), file_type="glb")
    names = {g.name for g in right_hand.visual_model.geometryObjects}
    assert names <= set(scene.graph.nodes)
