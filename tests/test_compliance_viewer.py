"""The compliance ellipsoid sent to meshcat, read back from meshcat's own scene tree."""

from __future__ import annotations

import numpy as np
import pytest
import umsgpack
from compliance_problems import PINCH, pinch_closed_form, planar_pinch
from meshcat.servers.tree import find_node

from fivehand._util.errors import InvalidParameter
from fivehand.compliance import ContactStiffness, SingularGrasp, problem_from_jacobians
from fivehand.compliance.analysis import ComplianceAnalysis
from fivehand.viewer import Scene
from fivehand.viewer.ellipsoids import compliance_ellipsoid, show_compliance


def node(scene, path):
    return find_node(scene.vis.window.tree, ["meshcat", "fivehand", *path.split("/")])


def transform(scene, path):
    return np.array(umsgpack.unpackb(node(scene, path).transform)["matrix"]).reshape(4, 4).T


def geometry(scene, path):
    return umsgpack.unpackb(node(scene, path).object)["object"]["geometries"][0]


def pinch(center=(0.0, 0.0, 0.0), soft=True):
    P, N, J_lin, J_ang = planar_pinch()
    ks = ContactStiffness(PINCH["kn"], PINCH["kt"], PINCH["ktors"])
    return ComplianceAnalysis(
        problem_from_jacobians(
            P, N, J_lin, J_ang, contact_model="sfc" if soft else "pcwf", ks=ks, kq=PINCH["kq"], center=center
        )
    )


def test_ellipsoid_axes_are_the_compliance_eigenvectors_times_its_eigenvalues():
    a = pinch()
    Ct = np.linalg.inv(pinch_closed_form(soft=True))[:3, :3]  # the closed form's compliance [m/N]
    c, V = np.linalg.eigh(Ct)
    scene = Scene()
    marker = show_compliance(scene, a, force=2.0, magnification=50.0)
    T = transform(scene, "compliance/ellipsoid")
    assert geometry(scene, "compliance/ellipsoid")["radius"] == 1.0  # a unit sphere, mapped by T
    np.testing.assert_allclose(T, marker.transform, atol=1e-15)
    np.testing.assert_allclose(np.sort(np.linalg.svd(T[:3, :3], compute_uv=False)), 50.0 * 2.0 * c, rtol=1e-9)
    np.testing.assert_allclose(T[:3, 3], [0, 0, 0], atol=1e-15)
    for k in range(3):  # each eigenvector's displacement lands on the surface
        d = 50.0 * 2.0 * Ct @ V[:, k]
        assert np.linalg.norm(np.linalg.solve(T[:3, :3], d)) == pytest.approx(1.0, rel=1e-9)
    rng = np.random.default_rng(0)
    for f in rng.normal(size=(20, 3)):  # any 2 N force's displacement lies inside
        d = 50.0 * 2.0 * Ct @ (f / np.linalg.norm(f))
        assert np.linalg.norm(np.linalg.solve(T[:3, :3], d)) <= 1.0 + 1e-9


def test_principal_arrows_run_from_the_centre_along_each_semi_axis():
    center = np.array([0.0, 0.0, 0.0])
    a = pinch(center)
    scene = Scene()
    marker = show_compliance(scene, a)
    assert marker.semi_axes[0] == pytest.approx(0.5 * a.problem.length)  # default size L/2
    for i in range(3):
        head = geometry(scene, f"compliance/axes/{i}/head")
        Th = transform(scene, f"compliance/axes/{i}/head")
        tip = Th[:3, 3] + Th[:3, 1] * head["height"] / 2
        np.testing.assert_allclose(tip, center + marker.semi_axes[i] * marker.axes[:, i], atol=1e-12)


def test_internal_force_arrows_end_at_the_contacts_along_the_squeeze():
    a = pinch()
    scene = Scene()
    show_compliance(scene, a, internal_forces=2)
    E = a.subspaces.controllable_internal_forces
    assert E.shape[1] >= 1
    P = a.problem.positions
    for j in range(2):  # the squeeze: along ±x at the two contacts, ending there
        head = geometry(scene, f"compliance/internal/0/{j}/head")
        Th = transform(scene, f"compliance/internal/0/{j}/head")
        np.testing.assert_allclose(Th[:3, 3] + Th[:3, 1] * head["height"] / 2, P[j], atol=1e-12)
        f = E[a.problem.translation_index[j], 0]
        np.testing.assert_allclose(Th[:3, 1], f / np.linalg.norm(f), atol=1e-12)


def test_an_unresisted_force_through_the_centre_has_no_ellipsoid():
    a = pinch(center=(0.0, 0.01, 0.0), soft=False)  # hard pinch: it spins about the x axis
    with pytest.raises(SingularGrasp, match="translational compliance"):
        compliance_ellipsoid(a)
    on_axis = pinch(center=(0.005, 0.0, 0.0), soft=False)  # a centre on the free axis is fine
    assert compliance_ellipsoid(on_axis).semi_axes.shape == (3,)
    with pytest.raises(InvalidParameter, match="force"):
        compliance_ellipsoid(on_axis, force=0.0)
