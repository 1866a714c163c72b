"""The physical re-check's mesh distance (bench/recheck_grasps.py) against closed forms.

The re-check is the independent judge of synthesised grasps on meshes: its inside/outside must be
right even where trimesh's ray-based sign is not (a point 1 mm outside a fine mesh was once read
as inside), so an inside is confirmed by the winding number. Checked here on a sphere, whose
signed distance is |p| - r.
"""

import sys
from pathlib import Path

import numpy as np
import trimesh

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
import recheck_grasps as rc  # noqa: E402


def test_winding_numbers_are_one_inside_and_zero_outside_a_closed_mesh():
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.04)
    rng = np.random.default_rng(0)
    u = rng.normal(size=(40, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    P = np.vstack([u * 0.02, u * 0.06, u * 0.0385, u * 0.0415])
    w = rc.winding_numbers(mesh, P)
    assert np.allclose(w[:40], 1.0, atol=1e-9) and np.allclose(w[40:80], 0.0, atol=1e-9)
    assert np.all(w[80:120] > 0.999) and np.all(np.abs(w[120:]) < 1e-3)  # 1.5 mm either side of it


def test_mesh_sdf_matches_the_sphere_closed_form():
    r = 0.04
    mesh = trimesh.creation.icosphere(subdivisions=4, radius=r)
    obj = rc.MeshObj(mesh)
    rng = np.random.default_rng(1)
    u = rng.normal(size=(30, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    radii = rng.uniform(0.01, 0.07, size=30)
    d = obj.sdf(u * radii[:, None])
    sag = r - float(np.min(np.linalg.norm(mesh.triangles_center, axis=1)))  # facets inside the sphere by this
    assert np.all(np.sign(d) == np.sign(radii - r))
    assert np.allclose(d, radii - r, atol=sag + 1e-9)
