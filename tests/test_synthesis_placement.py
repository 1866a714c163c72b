"""Precision placement: the object's hull faces and the rotation that turns one to face the thumb.

Independent sources: closed-form areas and normals of a box and a square pyramid, the principal
axes of a box-shaped mesh (a box's axes of inertia are its edges), trimesh's hull area, and the
defining properties of a rotation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from fivehand.objects import MeshObject, make_object
from fivehand.synthesis.candidates import _facing_placement, _spin, _turn
from fivehand.synthesis.object_model import object_model


def test_a_box_has_six_faces_of_the_closed_form_areas():
    om = object_model(make_object({"type": "box", "size": [0.1, 0.07, 0.015], "mass": 0.1}))
    normals, areas = om.own_faces
    np.testing.assert_array_equal(normals, np.vstack([np.eye(3), -np.eye(3)]))
    np.testing.assert_allclose(areas, [0.07 * 0.015, 0.1 * 0.015, 0.1 * 0.07] * 2, rtol=1e-12)


def test_a_pyramid_s_faces_are_outward_and_add_up_to_its_surface():
    """Five faces: the base s^2 and four triangles of slant height sqrt(h^2 + s^2/4), s slant / 2
    each; each normal is a supporting plane's, touching the pyramid along a face (>= 3 vertices)."""
    s, h = 0.06, 0.05
    om = object_model(make_object({"type": "pyramid", "base_side": s, "height": h, "mass": 0.1}))
    normals, areas = om.own_faces
    slant = math.hypot(h, s / 2)
    np.testing.assert_allclose(np.sort(areas), [s * slant / 2] * 4 + [s**2], rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, rtol=1e-12)
    V = om.vertices
    for n in normals:
        top = V @ n
        assert np.count_nonzero(top >= top.max() - 1e-12) >= 3


def test_a_turned_box_mesh_s_faces_are_its_own_frame_s_axes():
    """A box mesh turned in its file: its own frame is its principal axes of inertia, the box's
    edges, so every hull face's normal is +-e_i there, and the areas are trimesh's."""
    rng = np.random.default_rng(3)
    q = rng.normal(size=4)
    R = trimesh.transformations.quaternion_matrix(q / np.linalg.norm(q))
    box = trimesh.creation.box(extents=[0.08, 0.05, 0.03])
    box.apply_transform(R)
    om = object_model(MeshObject(box.vertices, box.faces, mass=0.1))
    normals, areas = om.own_faces
    assert len(normals) == 6  # the 12 hull triangles merged into the box's faces
    np.testing.assert_allclose(np.abs(normals).max(axis=1), 1.0, atol=1e-9)
    assert areas.sum() == pytest.approx(box.convex_hull.area, rel=1e-9)
    np.testing.assert_allclose(np.sort(areas), np.repeat([0.05 * 0.03, 0.08 * 0.03, 0.08 * 0.05], 2), rtol=1e-9)


unit = st.tuples(*[st.floats(-1, 1)] * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1)


@settings(max_examples=100, deadline=None)
@given(unit, unit, st.floats(0, 2 * math.pi))
def test_turn_and_spin_are_rotations_that_do_what_they_say(a, b, angle):
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    for R in (_turn(a, b), _turn(a, -a), _spin(a, angle)):
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(_turn(a, b) @ a, b, atol=1e-12)
    np.testing.assert_allclose(_turn(a, -a) @ a, -a, atol=1e-12)
    S = _spin(a, angle)
    np.testing.assert_allclose(S @ a, a, atol=1e-12)
    w = np.cross(a, b if abs(a @ b) < 0.99 else [1.0, 0, 0] if abs(a[0]) < 0.9 else [0, 1.0, 0])
    w /= np.linalg.norm(w)
    assert (S @ w) @ w == pytest.approx(math.cos(angle), abs=1e-12)  # turned by the angle about a


def test_the_facing_placement_puts_a_face_across_the_thumb_s_line():
    """Of the pairs at the gaps given, only those whose gap is the box's width along the drawn
    face plus the pads fit, and the rotation turns that face's normal to -u."""
    om = object_model(make_object({"type": "box", "size": [0.05, 0.04, 0.03], "mass": 0.1}))
    U = np.tile([0.0, 0.0, 1.0], (3, 1))
    widths = [0.05, 0.04, 0.03]
    for seed in range(20):
        rng = np.random.default_rng(seed)
        k_wanted = seed % 3
        gaps = np.full(3, 1.0)
        gaps[k_wanted] = widths[k_wanted] + 0.02  # only this pair fits its face
        out = _facing_placement(om, rng, U, gaps, 0.02)
        if out is None:  # the face drawn was of another width: no pair fits
            continue
        R, k = out
        assert k == k_wanted
        faced = R.T @ -U[k]  # the face normal turned to -u, in the object's own frame
        np.testing.assert_allclose(np.abs(faced), np.eye(3)[k], atol=1e-12)


def test_the_facing_placement_takes_only_pairs_that_point_into_their_faces():
    """A pair that fits the face's width but whose digits do not point into it is never drawn."""
    om = object_model(make_object({"type": "box", "size": [0.05, 0.05, 0.05], "mass": 0.1}))
    U = np.tile([0.0, 0.0, 1.0], (4, 1))
    gaps = np.full(4, 0.07)  # every pair fits: the cube is 5 cm wide along every face, pads 2 cm
    pointing = np.array([False, True, False, False])
    for seed in range(10):
        out = _facing_placement(om, np.random.default_rng(seed), U, gaps, 0.02, pointing)
        assert out is not None and out[1] == 1
    assert _facing_placement(om, np.random.default_rng(0), U, gaps, 0.02, np.zeros(4, dtype=bool)) is None


def test_a_box_s_pinch_candidates_are_built_when_the_digits_point_into_its_faces():
    """The thumb's cloud sample and the two anchor fingertips must point into the faces they meet
    (the test the pad placement applies), so fewer placements end with a digit that cannot reach
    its face pointing into it: of 60 seeded candidates of a 5 x 4 x 6 cm box, 30 are built (17
    when any fitting pair was drawn); the bound lies between the two."""
    from fivehand import HandParameters
    from fivehand.synthesis.candidates import Candidate, precision_candidate
    from fivehand.synthesis.hand_model import synthesis_hand

    sh = synthesis_hand(HandParameters())
    data = sh.hand.model.createData()
    om = object_model(make_object({"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.1}))
    samples = om.obj.surface_points(512, seed=0)
    built = sum(
        isinstance(precision_candidate(sh, om, samples, np.random.default_rng([0, k]), data), Candidate)
        for k in range(60)
    )
    assert built >= 25


def test_a_cylinder_is_turned_across_the_thumb_s_line_along_the_fingers_spread():
    """Only pairs whose gap is the diameter plus the pads (and that point into the object) fit; the
    axis is turned normal to the pair's line, along the fingertips' spread less its part along the
    line, so the thumb and the point opposite are the two ends of a diameter (support r each way)."""
    from fivehand.objects import Cylinder
    from fivehand.synthesis.candidates import _across_axis_placement

    cyl = make_object({"type": "cylinder", "radius": 0.01, "height": 0.12, "mass": 0.05})
    assert isinstance(cyl, Cylinder)
    om = object_model(cyl)
    rng = np.random.default_rng(4)
    U = rng.normal(size=(5, 3))
    U /= np.linalg.norm(U, axis=1)[:, None]
    gaps = np.array([0.05, 0.04, 0.04, 0.04, 0.07])  # 2 cm + 2 cm of pads: pairs 1-3 fit
    pointing = np.array([True, True, False, True, True])
    spread = rng.normal(size=(5, 3))
    for seed in range(10):
        R, k = _across_axis_placement(cyl, np.random.default_rng(seed), U, gaps, 0.02, pointing, spread)
        assert k in (1, 3)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        axis, u = R[:, 2], U[k]
        assert axis @ u == pytest.approx(0.0, abs=1e-12)
        along = spread[k] - (spread[k] @ u) * u
        np.testing.assert_allclose(axis, along / np.linalg.norm(along), atol=1e-12)
        assert om.own_support(R.T @ u) == pytest.approx(0.01, abs=1e-12)
        assert om.own_support(R.T @ -u) == pytest.approx(0.01, abs=1e-12)
    none = _across_axis_placement(cyl, rng, U, gaps, 0.02, np.zeros(5, dtype=bool), spread)
    assert none is None


def test_a_face_is_drawn_by_area_whatever_the_order_of_the_faces():
    """The faces' solid angles at the centre of mass add up to the whole sphere (4 pi: the hull
    closes around it), a slab's by the closed form of a rectangle seen on its axis; a face is drawn
    with the probability of its share of the area, and the face drawn does not depend on the order
    of the faces (a symmetric mesh's may swap from file to file)."""
    from fivehand.synthesis.candidates import _face_by_area

    h = np.array([0.05, 0.035, 0.0075])  # the slab of bench/jobs/physical.yaml
    slab = object_model(make_object({"type": "box", "size": list(2 * h), "mass": 0.15}))
    for axis in range(3):
        a, b = np.delete(h, axis)
        closed = 4 * math.asin(a * b / math.sqrt((a * a + h[axis] ** 2) * (b * b + h[axis] ** 2)))
        assert slab.own_face_angles[axis] == pytest.approx(closed, rel=1e-12)
    pyramid = object_model(make_object({"type": "pyramid", "base_side": 0.06, "height": 0.05, "mass": 0.1}))
    mesh = object_model(MeshObject(*_turned_box_mesh(), mass=0.1))
    for om in (slab, pyramid, mesh):
        assert om.own_face_angles.sum() == pytest.approx(4 * math.pi, rel=1e-9)
    normals, areas = slab.own_faces
    offsets = slab.own_supports(normals) - normals @ slab.own_com
    rng = np.random.default_rng(7)
    draws = 20000
    counts = np.zeros(3)
    for _ in range(draws):
        counts[np.argmax(np.abs(_face_by_area(normals, offsets, areas, slab.own_face_angles, rng)))] += 1
    share = (areas[:3] + areas[3:]) / areas.sum()
    for axis in range(3):
        p = share[axis]
        assert counts[axis] / draws == pytest.approx(p, abs=4 * math.sqrt(p * (1 - p) / draws))
    perm = np.random.default_rng(1).permutation(len(normals))
    angles = slab.own_face_angles
    for seed in range(20):
        first = _face_by_area(normals, offsets, areas, angles, np.random.default_rng(seed))
        again = _face_by_area(normals[perm], offsets[perm], areas[perm], angles[perm], np.random.default_rng(seed))
        np.testing.assert_array_equal(first, again)


def _turned_box_mesh() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(3)
    q = rng.normal(size=4)
    box = trimesh.creation.box(extents=[0.08, 0.05, 0.03])
    box.apply_transform(trimesh.transformations.quaternion_matrix(q / np.linalg.norm(q)))
    return box.vertices, box.faces
