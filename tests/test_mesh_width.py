"""The width of a convex polyhedron along its face normals (fivehand.synthesis.width) against the direct
(vertices x faces) product, which is the definition; and the synthesiser's min_width on a fine mesh."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from fivehand.synthesis.width import face_widths


def brute(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    t = v[f]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    p = v @ n.T
    return p.max(axis=0) - p.min(axis=0)


@pytest.mark.parametrize("seed", range(4))
def test_widths_equal_the_definition_on_random_hulls(seed):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(3000, 3))
    points /= np.linalg.norm(points, axis=1, keepdims=True)
    points *= rng.uniform(0.2, 3.0, size=3)  # on an ellipsoid: every point a vertex of the hull
    if seed % 2:
        points = np.vstack([points, 0.5 * rng.uniform(-0.2, 0.2, size=(500, 3))])  # and interior points
    hull = ConvexHull(points)
    remap = np.full(len(points), -1)
    remap[hull.vertices] = np.arange(len(hull.vertices))
    v, f = points[hull.vertices], remap[hull.simplices]
    assert len(v) > 128  # beyond the direct path
    np.testing.assert_allclose(face_widths(v, f), brute(v, f), rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "mesh",
    [
        trimesh.creation.icosphere(subdivisions=4, radius=0.03),
        trimesh.creation.cylinder(radius=0.02, height=0.002, sections=600),
        trimesh.creation.capsule(height=0.1, radius=0.01, count=[64, 64]),
    ],
)
def test_widths_of_trimesh_shapes(mesh):
    h = mesh.convex_hull
    v, f = np.asarray(h.vertices), np.asarray(h.faces)
    np.testing.assert_allclose(face_widths(v, f), brute(v, f), rtol=0, atol=1e-14)


def test_min_width_of_a_fine_mesh_is_its_thinnest_extent(tmp_path):
    """A 40,960-face flattened sphere (semi-axes 30, 30, 10 mm): thinnest width 20 mm (to the tessellation)."""
    from fivehand.synthesis.object_model import object_model

    m = trimesh.creation.icosphere(subdivisions=6, radius=1.0)
    m.apply_scale([0.03, 0.03, 0.01])
    m.export(tmp_path / "lens.stl")
    om = object_model({"type": "mesh", "path": str(tmp_path / "lens.stl"), "mass": 0.05})
    assert om.min_width() == pytest.approx(0.02, abs=1e-6)
