"""Named grasp fixtures for the grasp tests, and independent reference solvers.

The references here are written from the definitions, not from fivehand's code:
a plain ``scipy.optimize.linprog`` force-closure LP, a direct ConvexHull ε,
and quadprog for the grasp-force QP.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, QhullError

from fivehand.grasp import Contact

#: Regular tetrahedron on a sphere of radius 0.05 m (docs/conventions.md).
TETRA_RADIUS = 0.05
TETRA_VERTICES = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / np.sqrt(3) * TETRA_RADIUS


def tetrahedron(mu: float = 0.5, model: str = "pcwf") -> list[Contact]:
    """Four contacts at the tetrahedron vertices, inward normals."""
    return [Contact(p, -p, mu, model) for p in TETRA_VERTICES]


def random_grasp(rng: np.random.Generator) -> list[Contact]:
    """3–5 spatial contacts on a ~5 cm object, μ in [0.1, 1], normals tilted off inward."""
    m = int(rng.integers(3, 6))
    P = rng.normal(size=(m, 3))
    P /= np.linalg.norm(P, axis=1)[:, None]
    P *= 0.05 * rng.uniform(0.6, 1.4, size=(m, 1))
    normals = -P / np.linalg.norm(P, axis=1)[:, None] + 0.4 * rng.normal(size=(m, 3))
    mus = rng.uniform(0.1, 1.0, size=m)
    return [Contact(p, n, mu) for p, n, mu in zip(P, normals, mus, strict=False)]


def spatial_edges(n, mu, k):
    """Pyramid edges written out from docs/conventions.md (independently of friction.py)."""
    n = np.asarray(n, float)
    e = np.array([1.0, 0, 0]) if abs(n[2]) > 0.9 else np.array([0, 0, 1.0])
    t1 = np.cross(n, e)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    return [n + mu * (np.cos(2 * np.pi * j / k) * t1 + np.sin(2 * np.pi * j / k) * t2) for j in range(k)]


def reference_wrenches(contacts, k=8, c=None, rho=None):
    """Primitive wrenches [f; (p−c)×f/ρ] straight from the definition."""
    c = np.zeros(3) if c is None else np.asarray(c, float)
    if rho is None:  # documented default: the largest distance, 1 when every contact is at c
        rho = max(np.linalg.norm(ct.position - c) for ct in contacts) or 1.0
    rows = []
    for ct in contacts:
        for f in spatial_edges(ct.normal, ct.mu, k):
            rows.append(np.r_[f, np.cross(ct.position - c, f) / rho])
    return np.array(rows)


def linprog_force_closure(W, tol=1e-9) -> tuple[bool, float]:
    """max t s.t. Σλ_i w_i = 0, Σλ = 1, λ_i >= t; FC iff rank = d and t* > tol."""
    n, d = W.shape
    if np.linalg.matrix_rank(W, tol=1e-9 * max(1.0, np.linalg.norm(W, 2))) < d:
        return False, 0.0
    c = np.r_[np.zeros(n), -1.0]
    A_eq = np.vstack([np.c_[W.T, np.zeros(d)], np.r_[np.ones(n), 0.0]])
    b_eq = np.r_[np.zeros(d), 1.0]
    A_ub = np.c_[-np.eye(n), np.ones(n)]
    r = linprog(c, A_ub=A_ub, b_ub=np.zeros(n), A_eq=A_eq, b_eq=b_eq, bounds=[(None, None)] * (n + 1), method="highs")
    t = float(r.x[-1])
    return t > tol, t


def hull_epsilon(W) -> float:
    """Smallest facet distance of the origin in ConvexHull(W), 0 if outside or flat."""
    try:
        h = ConvexHull(W)
    except QhullError:
        return 0.0
    return max(0.0, float(np.min(-h.equations[:, -1] / np.linalg.norm(h.equations[:, :-1], axis=1))))


def quadprog_solve(qp):
    """quadprog on the same QP: returns (x, objective) or None if inconsistent."""
    import quadprog

    fin_u, fin_l = np.isfinite(qp.u), np.isfinite(qp.l)
    Cq = np.vstack([qp.A, -qp.C[fin_u], qp.C[fin_l]]).T
    bq = np.r_[qp.b, -qp.u[fin_u], qp.l[fin_l]]
    try:
        x = quadprog.solve_qp(qp.H, -qp.g, Cq, bq, qp.A.shape[0])[0]
    except ValueError:
        return None
    return x, float(0.5 * x @ qp.H @ x + qp.g @ x)


def spatial_faces(n, mu, k):
    """Pyramid face rows written out from grasp-conventions.md: (cos φ t1 + sin φ t2) − μ cos(π/k) n."""
    n = np.asarray(n, float)
    e = np.array([1.0, 0, 0]) if abs(n[2]) > 0.9 else np.array([0, 0, 1.0])
    t1 = np.cross(n, e)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    phi = 2 * np.pi * (np.arange(k) + 0.5) / k
    return [np.cos(p) * t1 + np.sin(p) * t2 - mu * np.cos(np.pi / k) * n for p in phi]


def reference_qp(contacts, w, c, k=8, f_min=0.0, f_max=np.inf):
    """The grasp-force QP's constraint data from the definitions, contact by contact:
    (G (d, n) about c in N and N·m, fpc tangent rows T (r, n), C (rows, n), l, u), with
    the rows in fivehand's documented order: cone rows of each contact, then normal rows."""
    c = np.asarray(c, float)
    planar = contacts[0].position.size == 2
    nv = [ct.position.size + (ct.model == "sfc") for ct in contacts]
    off = np.concatenate([[0], np.cumsum(nv)])
    n = int(off[-1])
    d = 3 if planar else 6
    G = np.zeros((d, n))
    T, cone, normal = [], [], []
    for i, ct in enumerate(contacts):
        p, nn, s = ct.position - c, ct.normal, slice(off[i], off[i] + ct.position.size)
        for a in range(p.size):
            f = np.zeros(p.size)
            f[a] = 1.0
            G[: p.size, off[i] + a] = f
            G[p.size :, off[i] + a] = (p[0] * f[1] - p[1] * f[0]) if planar else np.cross(p, f)
        if ct.model == "sfc":
            G[3:, off[i] + 3] = nn
        row = np.zeros(n)
        row[s] = nn
        normal.append(row)
        if ct.model == "fpc":
            tangents = [np.array([-nn[1], nn[0]])]
            if not planar:
                e = np.array([1.0, 0, 0]) if abs(nn[2]) > 0.9 else np.array([0, 0, 1.0])
                t1 = np.cross(nn, e) / np.linalg.norm(np.cross(nn, e))
                tangents = [t1, np.cross(nn, t1)]
            for t in tangents:
                r = np.zeros(n)
                r[s] = t
                T.append(r)
            continue
        if planar:
            t = np.array([-nn[1], nn[0]])
            faces = [t - ct.mu * nn, -t - ct.mu * nn]
        else:
            faces = spatial_faces(nn, ct.mu, k)
        for fa in faces:
            r = np.zeros(n)
            r[s] = fa
            cone.append(r)
        if ct.model == "sfc":
            for sign in (1.0, -1.0):
                r = np.zeros(n)
                r[s] = -ct.gamma * nn
                r[off[i] + 3] = sign
                cone.append(r)
    C = np.array(cone + normal)
    lo = np.r_[np.full(len(cone), -np.inf), np.full(len(normal), f_min)]
    u = np.r_[np.zeros(len(cone)), np.full(len(normal), f_max)]
    return G, np.array(T).reshape(-1, n), C, lo, u
