"""Section 5 of the seed paper, reproduced with the planar grasp model.

Data from the paper: incident angles θ = 20, 25, 30, 0, 10° (fingers 1…5),
μ = 0.25, weight W = 0.98 N (100 g), a rectangular and a "pyramidal" object held
by finger 1 on the left face and fingers 2–5 on the right face.

The paper's geometry is incomplete; every assumption made here is listed in
:data:`ASSUMPTIONS` and repeated in the report. Conventions: planar model,
wrench (f_x, f_y, m_z) [N, N, N·m], y up, gravity −y, inward normals, torque
reference c = the object's centroid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING

import numpy as np

from ..grasp.contact import Contact
from ..grasp.force import GraspForceResult, build_grasp_force_qp, solve_grasp_force_qp

if TYPE_CHECKING:
    from matplotlib.figure import Figure

MU = 0.25
WEIGHT = 0.98  # N
ANGLES_DEG = (20.0, 25.0, 30.0, 0.0, 10.0)
HALF_WIDTH = 0.05  # m, faces at x = ±0.05 (the paper's P2…P5 have x = 0.05)
CENTROID = (0.0, 0.025)  # m
PAPER_FORCES = {
    "rectangle": (2.087, 0.3922, 0.5295, 0.5687, 0.5883),
    "pyramid": (2.087, 0.666, 0.5883, 0.4511, 0.3530),
}
#: Contact heights y_i [m] of fingers 1…5.
HEIGHTS = {
    "rectangle": (0.025, 0.046, 0.040, 0.032, 0.022),
    "pyramid": (0.025, 0.045, 0.030, 0.020, 0.005),
}

ASSUMPTIONS = (
    "Both objects are treated in the plane of the paper's Figs. 4–5 with vertical contact "
    "faces at x = ±0.05 m: the paper's own equations (F_i cos θ_i is the normal component on "
    "both faces, N ≥ W/μ) hold only for vertical faces, so the 'pyramid' differs from the "
    "rectangle only in where the fingers touch.",
    "The object spans y ∈ [0, 0.05] m; its centre of mass, the torque reference c and the "
    "paper's point O are the centroid (0, 0.025) m; gravity W = 0.98 N acts along −y.",
    "Finger 1 touches the centre of the left face, (−0.05, 0.025) m (the paper's lever "
    "0.025 m for M1; its 'cos 30' there is read as cos 20, the angle of finger 1).",
    "Rectangle, fingers 2–5: the paper's contact points P2…P5 = (0.05, 0.046), (0.05, 0.04), "
    "(0.05, 0.032), (0.05, 0.022) m (its list y1…y4 = 0.04, 0.04, 0.032, 0.022 disagrees for "
    "finger 2; the points are used).",
    "Pyramid: fingers 3 and 4 at y = 0.03 and 0.02 m as the paper computes; fingers 2 and 5, "
    "'towards the corners', at y = 0.045 and 0.005 m (not given by the paper).",
    "Incident angle θ_i is measured from the inward face normal, and every finger force is "
    "tilted upwards (the direction in which friction must act to carry the weight).",
    "The QP uses the same contacts with the exact planar friction cone |f_t| ≤ μ f_n and "
    "minimises the total normal force Σ f_n (+1e-6·½‖f‖² regularisation).",
)


def paper_contacts(shape: str, mu: float = MU) -> list[Contact]:
    """The five planar contacts of ``shape`` ('rectangle' | 'pyramid')."""
    y = HEIGHTS[shape]
    left = Contact(np.array([-HALF_WIDTH, y[0]]), np.array([1.0, 0.0]), mu)
    right = [Contact(np.array([HALF_WIDTH, yi]), np.array([-1.0, 0.0]), mu) for yi in y[1:]]
    return [left] + right


def paper_force_vectors(shape: str) -> np.ndarray:
    """The paper's finger forces as vectors, shape (5, 2) [N]: ``|F_i|`` at θ_i, tilted up."""
    out = []
    for c, F, th in zip(paper_contacts(shape), PAPER_FORCES[shape], ANGLES_DEG, strict=False):
        t = math.radians(th)
        out.append(F * (math.cos(t) * c.normal + math.sin(t) * np.array([0.0, 1.0])))
    return np.array(out)


def gravity_wrench() -> np.ndarray:
    """External wrench of the weight about the centroid: (0, −W, 0)."""
    return np.array([0.0, -WEIGHT, 0.0])


@dataclass(frozen=True)
class PaperCheck:
    """The paper's forces checked: residuals and cone membership."""

    shape: str
    forces: np.ndarray  # (5, 2) N
    force_residual: np.ndarray  # (2,) N: Σ F + W
    moment_residual: float  # N·m about the centroid
    inside_cone: tuple[bool, ...]
    tan_ratio: tuple[float, ...]  # |f_t| / f_n (≤ μ inside)


def check_paper_forces(shape: str) -> PaperCheck:
    """Force and moment equilibrium residuals of the paper's F1…F5, and cone membership."""
    F = paper_force_vectors(shape)
    cs = paper_contacts(shape)
    c = np.array(CENTROID)
    total = F.sum(axis=0) + gravity_wrench()[:2]
    moment = sum((ct.position[0] - c[0]) * f[1] - (ct.position[1] - c[1]) * f[0] for ct, f in zip(cs, F, strict=False))
    ratios = tuple(
        float(abs(f @ np.array([-ct.normal[1], ct.normal[0]])) / (f @ ct.normal)) for ct, f in zip(cs, F, strict=False)
    )
    return PaperCheck(shape, F, total, float(moment), tuple(r <= MU + 1e-12 for r in ratios), ratios)


def optimal_forces(shape: str, mu: float = MU, weight: float = WEIGHT) -> GraspForceResult:
    """QP-optimal (least total normal force) finger forces for the same contacts."""
    qp = build_grasp_force_qp(paper_contacts(shape, mu), [0.0, -weight, 0.0], center=CENTROID, objective="normal")
    return solve_grasp_force_qp(qp)


def two_face_normal_force(mu: float, weight: float = WEIGHT) -> float:
    """Total normal force of the least-force two-face hold, from the QP [N]."""
    cs = [
        Contact(np.array([-HALF_WIDTH, 0.025]), np.array([1.0, 0.0]), mu),
        Contact(np.array([HALF_WIDTH, 0.025]), np.array([-1.0, 0.0]), mu),
    ]
    res = solve_grasp_force_qp(build_grasp_force_qp(cs, [0.0, -weight, 0.0], center=CENTROID, objective="normal"))
    return res.total_normal_force


def figure_6a(path: str | Path | IO[bytes] | None = None) -> Figure:
    """Required finger force vs incident angle, QP-derived points with F = N/cos θ over them.

    Returns the ``matplotlib.figure.Figure``; also saves it as a PNG to ``path`` if given.
    """
    from matplotlib.figure import Figure  # not pyplot: leaves the caller's backend alone

    N = two_face_normal_force(MU) / 2  # per face, from the QP
    th = np.arange(0, 61, 5.0)
    F_pts = N / np.cos(np.radians(th))  # the normal component is what the hold needs
    th_c = np.linspace(0, 60, 200)
    fig = Figure(figsize=(5, 3.5))
    ax = fig.subplots()
    ax.plot(th, F_pts, "o", label=f"model: N = {N:.3f} N per face (QP)")
    ax.plot(th_c, (WEIGHT / (2 * MU)) / np.cos(np.radians(th_c)), "-", label="closed form F = N / cos θ")
    ax.scatter(
        ANGLES_DEG,
        [N / math.cos(math.radians(a)) for a in ANGLES_DEG],
        marker="x",
        color="k",
        zorder=3,
        label="paper's angles",
    )
    ax.set_xlabel("incident angle θ [deg]")
    ax.set_ylabel("required finger force F [N]")
    ax.set_title("Fig. 6a: force vs incident angle\n(μ = 0.25, W = 0.98 N)")  # one line would not fit
    ax.legend(fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120, format="png")
    return fig


def figure_6b(path: str | Path | IO[bytes] | None = None) -> Figure:
    """Required total normal force vs μ, from the QP, with N = W/μ over it.

    Returns the ``matplotlib.figure.Figure``; also saves it as a PNG to ``path`` if given.
    """
    from matplotlib.figure import Figure  # not pyplot: leaves the caller's backend alone

    mus = np.linspace(0.1, 1.0, 19)
    N = [two_face_normal_force(m) for m in mus]
    mu_c = np.linspace(0.1, 1.0, 200)
    fig = Figure(figsize=(5, 3.5))
    ax = fig.subplots()
    ax.plot(mus, N, "o", label="model: least total normal force (QP)")
    ax.plot(mu_c, WEIGHT / mu_c, "-", label="closed form N = W / μ")
    ax.set_xlabel("friction coefficient μ")
    ax.set_ylabel("required normal force N [N]")
    ax.set_title("Fig. 6b: normal force vs μ (W = 0.98 N)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120, format="png")
    return fig


def _force_table(res: GraspForceResult) -> list[str]:
    rows = [
        "| finger | y [m] | f_x [N] | f_y [N] | normal N_i [N] | ‖F_i‖ [N] | angle [deg] |",
        "|---|---|---|---|---|---|---|",
    ]
    for i, (ct, f, n) in enumerate(zip(res.qp.contacts, res.forces, res.normal_forces, strict=False)):
        # A finger the optimum leaves idle has no force direction: print a dash.
        ang = f"{math.degrees(math.atan2(f[1], n)):.2f}" if n > 1e-12 else "–"
        rows.append(
            f"| F{i + 1} | {ct.position[1]:.3f} | {f[0]:.4f} | {f[1]:.4f} | {n:.4f} | {np.linalg.norm(f):.4f} | {ang} |"
        )
    return rows


def report(out_dir: Path) -> str:
    """The markdown report (and the figures it links, written beside it)."""
    lines = [
        "# Seed paper, section 5, reproduced",
        "",
        f"Planar model; μ = {MU}, W = {WEIGHT} N, incident angles θ1…θ5 = "
        + ", ".join(f"{a:g}°" for a in ANGLES_DEG)
        + ".",
        "",
        "## Assumptions (the paper's geometry is incomplete)",
        "",
        *[f"{i + 1}. {a}" for i, a in enumerate(ASSUMPTIONS)],
        "",
        "## Required normal force",
        "",
        f"Closed form: 2 μ N ≥ W, so N ≥ W/(2μ) = {WEIGHT / (2 * MU):.2f} N per face, {WEIGHT / MU:.2f} N in all.",
    ]
    total = two_face_normal_force(MU)
    lines += [f"QP (least total normal force, two faces): {total:.6f} N in all, {total / 2:.6f} N per face.", ""]
    for shape in ("rectangle", "pyramid"):
        chk = check_paper_forces(shape)
        lines += [
            f"## The paper's forces, {shape}",
            "",
            "| finger | F [N] | θ [deg] | f_x [N] | f_y [N] | f_t / f_n | inside cone (μ = 0.25) |",
            "|---|---|---|---|---|---|---|",
        ]
        for i in range(5):
            lines.append(
                f"| F{i + 1} | {PAPER_FORCES[shape][i]} | {ANGLES_DEG[i]:g} | {chk.forces[i, 0]:.4f} | "
                f"{chk.forces[i, 1]:.4f} | {chk.tan_ratio[i]:.4f} | {'yes' if chk.inside_cone[i] else 'NO'} |"
            )
        lines += [
            "",
            f"Force residual ΣF + W = ({chk.force_residual[0]:+.4f}, {chk.force_residual[1]:+.4f}) N; "
            f"moment residual about the centroid = {chk.moment_residual:+.5f} N·m.",
            f"{sum(chk.inside_cone)} of 5 forces lie inside their friction cone: an incident angle above "
            f"atan μ = {math.degrees(math.atan(MU)):.2f}° cannot be held by friction.",
            "",
        ]
        res = optimal_forces(shape)
        lines += [f"## QP-optimal forces, {shape}", "", f"Status: {res.status}; iterations {res.iterations}.", ""]
        if res.solved:
            lines += _force_table(res)
            lines += [
                "",
                f"Total normal force {res.total_normal_force:.6f} N (left face {res.normal_forces[0]:.6f} N, "
                f"right face {res.normal_forces[1:].sum():.6f} N); equilibrium residual "
                f"{res.equilibrium_residual:.2e}; smallest cone margin {res.cone_margin:.2e} N.",
                "",
            ]
        else:
            lines += [f"Reason: {res.reason}", ""]
    lines += [
        "## Figures",
        "",
        "![Fig. 6a](fig6a_force_vs_angle.png)",
        "",
        "Fig. 6a: finger force needed to deliver the per-face normal force at incident angle θ; "
        "closed form F = N / cos θ.",
        "",
        "![Fig. 6b](fig6b_force_vs_mu.png)",
        "",
        "Fig. 6b: least total normal force of the two-face hold vs μ from the QP; closed form N = W / μ.",
        "",
    ]
    return "\n".join(lines)


def write_paper(out_dir: str | Path) -> list[Path]:
    """Write report.md, fig6a_force_vs_angle.png and fig6b_force_vs_mu.png into ``out_dir``."""
    import io

    from .._util.atomic import write_bytes_atomic, write_text_atomic

    out_dir = Path(out_dir)
    paths = []
    for name, fn in (("fig6a_force_vs_angle.png", figure_6a), ("fig6b_force_vs_mu.png", figure_6b)):
        buf = io.BytesIO()
        fn(buf)
        write_bytes_atomic(out_dir / name, buf.getvalue())
        paths.append(out_dir / name)
    write_text_atomic(out_dir / "report.md", report(out_dir))
    return [out_dir / "report.md"] + paths
