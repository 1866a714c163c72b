"""Contact geometry from the real closest-point pair, against closed forms.

Each case puts a capsule or a sphere of the hand's kind next to a face, an edge,
a corner, a rim or an apex of a primitive and compares the synthesiser's
contact (:func:`fivehand.synthesis.distances.distance_to_object`: signed
distance, point on the object, normal into it) with the answer worked out by
hand below: the nearest point of the feature, and the normal along the line
from the finger's core to it, which must lie in the feature's normal cone (the
cone spanned by the normals of the faces that meet there). Every case is also
run with the whole scene moved by a seeded rigid motion.
"""

from __future__ import annotations

import math

import coal
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import nnls

from fivehand.objects import Box, Cylinder, Pyramid, TriangularPrism
from fivehand.synthesis.distances import BOX_ROUNDING, coal_transform, distance_to_object
from fivehand.synthesis.hand_model import ContactShape
from fivehand.synthesis.object_model import object_model

R_FINGER = 0.008  # a finger capsule's radius [m]
HALF_LENGTH = 0.015  # its half length [m]
ATOL = 1e-7  # distances [m]: GJK converges to ~1e-9 m
#: Points [m] and normals: on a curved surface GJK's witness point converges more slowly along
#: the surface than the distance, like the square root of its tolerance (up to ~3e-6 m on the
#: cylinder's side, i.e. ~4e-4 rad of normal); on flat faces both are exact to ~1e-9.
POINT_TOL, NORMAL_TOL = 1e-5, 1e-3


def capsule(r=R_FINGER, h=HALF_LENGTH) -> ContactShape:
    return ContactShape(
        "index_middle", "index", coal.Capsule(r, 2 * h), 0, pin.SE3.Identity(), "capsule", r, h, np.zeros(3)
    )


def sphere(r=R_FINGER) -> ContactShape:
    return ContactShape("index_tip", "index", coal.Sphere(r), 0, pin.SE3.Identity(), "sphere", r, 0.0, np.zeros(3))


def palm(half_sides) -> ContactShape:
    from fivehand.synthesis.object_model import box_convex

    h = np.asarray(half_sides, dtype=float)
    return ContactShape("wrist", None, box_convex(h), 0, pin.SE3.Identity(), "box", 0.0, 0.0, h)


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def frame(z_axis, origin) -> np.ndarray:
    """A pose (4, 4) whose z axis is ``z_axis`` (a capsule's axis) at ``origin``."""
    z = unit(z_axis)
    x = unit(np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0]))
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = origin
    return T


def angle_to_cone(n, generators) -> float:
    """Angle [rad] between unit ``n`` and the cone spanned by ``generators`` (k, 3) (NNLS projection)."""
    G = np.asarray(generators, dtype=float).T
    lam, _ = nnls(G, np.asarray(n, dtype=float))
    p = G @ lam
    if np.linalg.norm(p) < 1e-12:
        return math.pi / 2
    return math.acos(np.clip(p @ n / np.linalg.norm(p), -1.0, 1.0))


MOTIONS = {"object frame": np.eye(4)}
_rng = np.random.default_rng(2024)
_q = _rng.standard_normal(4)
MOTIONS["moved"] = pin.SE3(pin.Quaternion(_q / np.linalg.norm(_q)).matrix(), _rng.uniform(-0.1, 0.1, 3)).homogeneous


def check(shape, shape_pose, obj, *, point, normal, distance, cone, motion, point_free=None):
    """The contact of ``shape`` at ``shape_pose`` on ``obj`` (both in the object frame, then both
    moved by ``motion``) equals the closed form: ``point`` (only its components outside
    ``point_free``, a direction along which the nearest point is not unique), inward ``normal``,
    ``distance``; minus the normal lies in the normal cone spanned by ``cone`` (outward normals)."""
    M = MOTIONS[motion]
    d = distance_to_object(shape, coal_transform(M @ shape_pose), object_model(obj), coal_transform(M))
    R, t = M[:3, :3], M[:3, 3]
    p_local = R.T @ (d.point_object - t)
    n_local = R.T @ d.normal
    assert d.distance == pytest.approx(distance, abs=ATOL)
    err = p_local - point
    if point_free is not None:
        err -= (err @ point_free) * np.asarray(point_free)
    assert np.allclose(err, 0.0, atol=POINT_TOL), (p_local, point)
    assert np.allclose(n_local, normal, atol=NORMAL_TOL), (n_local, normal)
    assert angle_to_cone(-n_local, cone) < NORMAL_TOL
    # the finger's surface point is ``distance`` away from the object's, along the normal
    assert np.allclose(d.point_shape, d.point_object - distance * d.normal, atol=ATOL)


BOX = Box((0.02, 0.03, 0.04), mass=0.1)
A, B, C = BOX.half_extents
EX, EY, EZ = np.eye(3)


@pytest.mark.parametrize("motion", MOTIONS)
@pytest.mark.parametrize("gap", [5e-4, -5e-4])
def test_box_face_edge_corner(motion, gap):
    r = R_FINGER
    # face x = a: a sphere over it, and a capsule lying on it along y (its nearest point slides along y)
    check(
        sphere(),
        frame(EZ, [A + r + gap, 0.01, -0.02]),
        BOX,
        point=[A, 0.01, -0.02],
        normal=-EX,
        distance=gap,
        cone=[EX],
        motion=motion,
    )
    check(
        capsule(),
        frame(EY, [A + r + gap, 0.0, 0.01]),
        BOX,
        point=[A, 0.0, 0.01],
        normal=-EX,
        distance=gap,
        cone=[EX],
        motion=motion,
        point_free=EY,
    )
    # edge x = a, y = b: a sphere off it along (u, v), the nearest point is the edge point
    u, v = 3.0, 1.0
    w = unit([u, v, 0.0])
    check(
        sphere(),
        frame(EZ, [A, B, 0.015] + (r + gap) * w),
        BOX,
        point=[A, B, 0.015],
        normal=-w,
        distance=gap,
        cone=[EX, EY],
        motion=motion,
    )
    # a capsule across that edge, its axis along (1, -1, 0): unique nearest point on the edge
    w = unit([1.0, 1.0, 0.0])
    check(
        capsule(),
        frame([1.0, -1.0, 0.0], [A, B, -0.01] + (r + gap) * w),
        BOX,
        point=[A, B, -0.01],
        normal=-w,
        distance=gap,
        cone=[EX, EY],
        motion=motion,
    )
    # a capsule along the edge (parallel to z): nearest points slide along z
    w = unit([1.0, 2.0, 0.0])
    check(
        capsule(),
        frame(EZ, [A, B, 0.0] + (r + gap) * w),
        BOX,
        point=[A, B, 0.0],
        normal=-w,
        distance=gap,
        cone=[EX, EY],
        motion=motion,
        point_free=EZ,
    )
    # corner (a, b, c): a sphere off it along (1, 2, 3), a capsule end-on along the same line
    w = unit([1.0, 2.0, 3.0])
    check(
        sphere(),
        frame(EZ, [A, B, C] + (r + gap) * w),
        BOX,
        point=[A, B, C],
        normal=-w,
        distance=gap,
        cone=[EX, EY, EZ],
        motion=motion,
    )
    check(
        capsule(),
        frame(w, [A, B, C] + (r + gap + HALF_LENGTH) * w),
        BOX,
        point=[A, B, C],
        normal=-w,
        distance=gap,
        cone=[EX, EY, EZ],
        motion=motion,
    )


CYL = Cylinder(0.025, 0.08, mass=0.1)
RC, HC = CYL.radius, CYL.height / 2


@pytest.mark.parametrize("motion", MOTIONS)
@pytest.mark.parametrize("gap", [5e-4, -5e-4])
def test_cylinder_side_cap_rim(motion, gap):
    r = R_FINGER
    th = 0.7
    radial = np.array([math.cos(th), math.sin(th), 0.0])
    # side: a sphere, and a capsule parallel to the axis (nearest points slide along z)
    check(
        sphere(),
        frame(EZ, (RC + r + gap) * radial + [0, 0, 0.01]),
        CYL,
        point=RC * radial + [0, 0, 0.01],
        normal=-radial,
        distance=gap,
        cone=[radial],
        motion=motion,
    )
    check(
        capsule(),
        frame(EZ, (RC + r + gap) * radial),
        CYL,
        point=RC * radial,
        normal=-radial,
        distance=gap,
        cone=[radial],
        motion=motion,
        point_free=EZ,
    )
    # cap: a sphere over it, a capsule lying on it
    p = 0.6 * RC * radial + [0, 0, HC]
    check(sphere(), frame(EZ, p + [0, 0, r + gap]), CYL, point=p, normal=-EZ, distance=gap, cone=[EZ], motion=motion)
    check(
        capsule(r, 0.004),
        frame(EX, [0.0, 0.005, HC + r + gap]),
        CYL,
        point=[0.0, 0.005, HC],
        normal=-EZ,
        distance=gap,
        cone=[EZ],
        motion=motion,
        point_free=EX,
    )
    # rim: a sphere off the rim along (u radial + w z); a capsule along the rim's tangent
    w = unit(2.0 * radial + EZ)
    rim = RC * radial + [0, 0, HC]
    check(
        sphere(),
        frame(EZ, rim + (r + gap) * w),
        CYL,
        point=rim,
        normal=-w,
        distance=gap,
        cone=[radial, EZ],
        motion=motion,
    )
    tangent = np.cross(EZ, radial)
    check(
        capsule(),
        frame(tangent, rim + (r + gap) * w),
        CYL,
        point=rim,
        normal=-w,
        distance=gap,
        cone=[radial, EZ],
        motion=motion,
    )
    # bottom rim, off it along (radial - z)
    w = unit(radial - EZ)
    rim = RC * radial - [0, 0, HC]
    check(
        sphere(),
        frame(EZ, rim + (r + gap) * w),
        CYL,
        point=rim,
        normal=-w,
        distance=gap,
        cone=[radial, -EZ],
        motion=motion,
    )


PYR = Pyramid(0.05, 0.05, mass=0.1)
S, HP = PYR.base_side / 2, PYR.height
APEX = np.array([0.0, 0.0, HP])
# outward normals of the side faces: the +x face contains (s, +-s, 0) and the apex
N_PX, N_PY = unit([HP, 0.0, S]), unit([0.0, HP, S])
N_MX, N_MY = unit([-HP, 0.0, S]), unit([0.0, -HP, S])


@pytest.mark.parametrize("motion", MOTIONS)
@pytest.mark.parametrize("gap", [5e-4, -5e-4])
def test_pyramid_apex_and_edges(motion, gap):
    r = R_FINGER
    sides = [N_PX, N_PY, N_MX, N_MY]
    # apex: straight above it, and off it along a positive combination of the side normals
    check(
        sphere(),
        frame(EZ, APEX + [0, 0, r + gap]),
        PYR,
        point=APEX,
        normal=-EZ,
        distance=gap,
        cone=sides,
        motion=motion,
    )
    w = unit(1.0 * N_PX + 0.5 * N_PY + 0.2 * N_MX + 0.3 * N_MY)
    check(
        sphere(), frame(EZ, APEX + (r + gap) * w), PYR, point=APEX, normal=-w, distance=gap, cone=sides, motion=motion
    )
    check(
        capsule(),
        frame(w, APEX + (r + gap + HALF_LENGTH) * w),
        PYR,
        point=APEX,
        normal=-w,
        distance=gap,
        cone=sides,
        motion=motion,
    )
    # side edge from the base corner (s, s, 0) to the apex, 40 % of the way up
    e = 0.6 * np.array([S, S, 0.0]) + 0.4 * APEX
    w = unit(N_PX + 2.0 * N_PY)  # both normals are perpendicular to the edge
    check(
        sphere(), frame(EZ, e + (r + gap) * w), PYR, point=e, normal=-w, distance=gap, cone=[N_PX, N_PY], motion=motion
    )
    # a capsule across that edge: axis perpendicular to the edge and to w
    axis = np.cross(unit(APEX - [S, S, 0.0]), w)
    check(
        capsule(),
        frame(axis, e + (r + gap) * w),
        PYR,
        point=e,
        normal=-w,
        distance=gap,
        cone=[N_PX, N_PY],
        motion=motion,
    )
    # base edge y = s, z = 0 (between the base and the +y face): off it along (-z + the face normal)
    e = np.array([0.01, S, 0.0])
    w = unit(N_PY - EZ)
    check(
        sphere(), frame(EZ, e + (r + gap) * w), PYR, point=e, normal=-w, distance=gap, cone=[N_PY, -EZ], motion=motion
    )
    # a side face: the pad on the +x face at its centroid
    c = (np.array([S, S, 0.0]) + np.array([S, -S, 0.0]) + APEX) / 3
    check(
        sphere(), frame(EZ, c + (r + gap) * N_PX), PYR, point=c, normal=-N_PX, distance=gap, cone=[N_PX], motion=motion
    )


PRISM = TriangularPrism.from_sides((0.04, 0.05, 0.045), 0.07, mass=0.1)


def prism_side_normals():
    """Outward normals (3, 3) of the prism's side faces, face i from vertex i to vertex i + 1."""
    t = np.asarray(PRISM.triangle)
    out = []
    for i in range(3):
        d = t[(i + 1) % 3] - t[i]
        out.append(unit([d[1], -d[0], 0.0]))  # counter-clockwise triangle: the outward normal is (dy, -dx)
    return np.array(out)


@pytest.mark.parametrize("motion", MOTIONS)
@pytest.mark.parametrize("gap", [5e-4, -5e-4])
def test_prism_edges(motion, gap):
    r = R_FINGER
    t = np.asarray(PRISM.triangle)
    N = prism_side_normals()
    half = PRISM.length / 2
    for i in range(3):
        v = np.array([t[i, 0], t[i, 1], 0.005])
        before, after = N[(i - 1) % 3], N[i]  # the faces meeting at vertex i
        w = unit(after + 0.5 * before)
        # a sphere off the longitudinal edge, and a capsule along it (sliding along z)
        check(
            sphere(),
            frame(EZ, v + (r + gap) * w),
            PRISM,
            point=v,
            normal=-w,
            distance=gap,
            cone=[before, after],
            motion=motion,
        )
        check(
            capsule(r, 0.01),
            frame(EZ, v + (r + gap) * w),
            PRISM,
            point=v,
            normal=-w,
            distance=gap,
            cone=[before, after],
            motion=motion,
            point_free=EZ,
        )
        # the cap edge z = L/2 on side face i, at its midpoint: off it along (face normal + z)
        m = np.r_[(t[i] + t[(i + 1) % 3]) / 2, half]
        w = unit(N[i] + 0.7 * EZ)
        check(
            sphere(),
            frame(EZ, m + (r + gap) * w),
            PRISM,
            point=m,
            normal=-w,
            distance=gap,
            cone=[N[i], EZ],
            motion=motion,
        )
        # and the corner (vertex i on the top cap)
        corner = np.r_[t[i], half]
        w = unit(after + before + EZ)
        check(
            sphere(),
            frame(EZ, corner + (r + gap) * w),
            PRISM,
            point=corner,
            normal=-w,
            distance=gap,
            cone=[before, after, EZ],
            motion=motion,
        )


@pytest.mark.parametrize("motion", MOTIONS)
def test_palm_box_is_rounded_by_its_documented_radius(motion):
    """The palm box against a sphere object: on a face the plain box distance; off an edge the
    box shrunk by BOX_ROUNDING, swept by that radius (closed forms)."""
    from fivehand.objects import Sphere

    h = np.array([0.026, 0.028, 0.0135])
    ball = Sphere(0.02, mass=0.1)
    t = BOX_ROUNDING
    # face -z: the ball centre 3 mm below the palm face
    pose = np.eye(4)
    pose[:3, 3] = [-0.005, 0.004, -(h[2] + 0.02 + 0.003)]
    check_palm = lambda Tp, **kw: check(palm(h), Tp, ball, motion=motion, **kw)  # noqa: E731
    # seen from the ball (the object): the palm is at  -pose; the ball's nearest point is towards the palm
    Tp = np.linalg.inv(pose)
    check_palm(Tp, point=[0.0, 0.0, 0.02], normal=-EZ, distance=0.003, cone=[EZ])
    # off the edge x = +h0, z = -h2 of the palm, along (1, 0, -1)/sqrt 2 from the rounded edge's axis
    w = unit([1.0, 0.0, -1.0])
    axis_point = np.array([h[0] - t, 0.01, -(h[2] - t)])
    centre = axis_point + (t + 0.004 + 0.02) * w  # 4 mm from the rounded edge
    Tp = np.eye(4)
    Tp[:3, 3] = -centre
    check_palm(Tp, point=-0.02 * w, normal=w, distance=0.004, cone=[-w])


# -- synthesised grasps: every contact normal in the primitive's normal cone ----------------------


def normal_cone(obj, p, tol=1e-6):
    """Outward normals (k, 3) spanning the normal cone of ``obj`` at its surface point ``p``
    (object frame), from the faces through ``p`` (closed forms)."""
    if isinstance(obj, Box):
        h = np.asarray(obj.half_extents)
        return [np.sign(p[i]) * np.eye(3)[i] for i in range(3) if abs(p[i]) >= h[i] - tol]
    if isinstance(obj, Cylinder):
        out = []
        rho = math.hypot(p[0], p[1])
        if rho >= obj.radius - tol:
            out.append(np.array([p[0] / rho, p[1] / rho, 0.0]))
        if abs(p[2]) >= obj.height / 2 - tol:
            out.append(np.array([0.0, 0.0, np.sign(p[2])]))
        return out
    if isinstance(obj, Pyramid):
        planes = [(-EZ, 0.0)] + [(n, n @ APEX) for n in (N_PX, N_PY, N_MX, N_MY)]
    else:  # the prism
        t = np.asarray(obj.triangle)
        planes = [(n, n[:2] @ t[i]) for i, n in enumerate(prism_side_normals())]
        planes += [(EZ, obj.length / 2), (-EZ, obj.length / 2)]
    return [n for n, d in planes if abs(n @ p - d) <= tol]


@pytest.mark.parametrize("obj", [CYL, PYR, PRISM], ids=["cylinder", "pyramid", "prism"])
def test_synthesised_contacts_push_inside_the_normal_cone(obj):
    """Grasps of the cylinder, the pyramid and the prism: each contact point is on the surface,
    its normal in the closed-form normal cone there, and its force inside the friction cone of
    the nearest normal of that cone (the real cone, not the reported normal's)."""
    from fivehand import HandParameters
    from fivehand.synthesis import SynthesisJob, synthesize

    if isinstance(obj, Cylinder):
        spec = {"type": "cylinder", "radius": obj.radius, "height": obj.height}
    elif isinstance(obj, Pyramid):
        spec = {"type": "pyramid", "base_side": obj.base_side, "height": obj.height}
    else:
        spec = {"type": "prism", "vertices": [list(v) for v in obj.triangle], "length": obj.length}
    mu = 0.5
    found = []
    for grasp_kind in ("precision", "power"):
        job = SynthesisJob(
            HandParameters(), dict(spec, mass=0.1), mu=mu, kind=grasp_kind, n_grasps=2, seed=4, max_attempts=60
        )
        found += list(synthesize(job).grasps)
    assert any(g.kind == "power" for g in found)
    for g in found:
        R, t = g.object_pose[:3, :3], g.object_pose[:3, 3]
        for c in g.contacts:
            p, n, f = R.T @ (c.position - t), R.T @ c.normal, R.T @ c.force
            cone = normal_cone(obj, p)
            assert cone, p  # on the surface
            assert angle_to_cone(-n, cone) < NORMAL_TOL
            # the force's angle to the cone's nearest inward normal is within atan(mu) (up to the
            # normal's own error: the QP puts forces on the friction pyramid's edges)
            if np.linalg.norm(f) > 1e-9:
                assert angle_to_cone(-unit(f), cone) <= math.atan(mu) + NORMAL_TOL


@pytest.mark.parametrize("motion", MOTIONS)
def test_palm_face_pushes_on_a_vertex_near_its_border(motion):
    """A cube's corner (its extreme point towards the palm) 0.4 mm below the palm's -z face and
    0.3 mm inside its border, i.e. over the rounded band: the palm pushes along its face normal
    (-z), not along the rounding's tilted pair. A cube face tilted 20 deg under the palm's edge
    keeps its own normal."""
    from fivehand.objects import Box as B

    h = np.array([0.026, 0.028, 0.0135])
    cube = B((0.02, 0.02, 0.02), mass=0.1)
    # the cube turned so that its corner (a, a, a) points along +z: R maps (1, 1, 1)/sqrt 3 to z
    R = pin.Quaternion.FromTwoVectors(unit([1.0, 1.0, 1.0]), EZ).matrix()
    corner = np.array([h[0] - 3e-4, 0.005, -h[2] - 4e-4])  # palm frame
    To = np.eye(4)
    To[:3, :3] = R
    To[:3, 3] = corner - R @ np.array([0.02, 0.02, 0.02])
    # the palm at identity, the cube at To: express the palm's pose in the cube's frame
    check(
        palm(h),
        np.linalg.inv(To),
        cube,
        point=[0.02, 0.02, 0.02],
        normal=R.T @ -EZ,
        distance=4e-4,
        cone=[EX, EY, EZ],
        motion=motion,
    )
    # a face of the cube tilted 20 deg about y, touching the palm's edge x = +h0, z = -h2 at 0.3 mm
    Ry = pin.utils.rotate("y", math.radians(-20.0))
    n_face = Ry @ EZ  # the cube's +z face normal in the palm frame: up, leaning away from the palm (-x)
    # the rounded edge's axis point, and the cube face at distance t + 0.3 mm along -n_face from it
    t = BOX_ROUNDING
    axis_point = np.array([h[0] - t, 0.0, -(h[2] - t)])
    on_face = axis_point - (t + 3e-4) * n_face
    To = np.eye(4)
    To[:3, :3] = Ry
    To[:3, 3] = on_face - Ry @ np.array([0.0, 0.0, 0.02])  # the face point is (0, 0, 0.02) in the cube
    check(
        palm(h),
        np.linalg.inv(To),
        cube,
        point=[0.0, 0.0, 0.02],
        normal=-EZ,
        distance=3e-4,
        cone=[EZ],
        motion=motion,
        point_free=Ry.T @ EY,
    )  # a line contact along the edge


# -- an invariant over random pads: the nearest point of a box, the normal in its cone -----------

coords = st.floats(-0.05, 0.05, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(x=coords, y=coords, z=coords, r=st.floats(0.004, 0.012))
def test_pad_against_a_box_is_its_closed_form_projection(x, y, z, r):
    """A pad anywhere whose centre is outside the box: distance |c - clamp(c)| - r, point
    clamp(c), normal from the centre to it, in the cone of the faces the point lies on."""
    h = np.asarray(BOX.half_extents)
    c = np.array([x, y, z])
    p = np.clip(c, -h, h)
    gap = float(np.linalg.norm(c - p))
    assume(gap > 1e-4)  # the centre outside (the pad's core; depths below r are covered above)
    w = (p - c) / gap
    cone = [np.sign(p[i]) * np.eye(3)[i] for i in range(3) if abs(abs(p[i]) - h[i]) < 1e-12]
    check(sphere(r), frame(EZ, c), BOX, point=p, normal=w, distance=gap - r, cone=cone, motion="moved")
