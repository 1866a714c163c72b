"""The demo report: one HTML page a new user opens first.

:func:`write_report` fills a directory with

* ``index.html``: the 3-D view of the hand (``hand.html`` in an iframe), the
  hand's info table, the workspace and paper figures, links to the files;
* ``hand.html``: the self-contained meshcat page (open pose, fingertip clouds);
* ``fivehand_<side>.urdf`` and ``info.json`` (:func:`fivehand.report.info.hand_info`);
* ``workspace/`` (``fivehand workspace``) and ``paper/``
  (:func:`fivehand.paper.grasp_examples.write_paper`) when that code is available;
  otherwise the page says the section is skipped and why;
* with ``synthesis=DIR`` (a ``fivehand synthesize`` results folder): a table
  of every job, with its best grasp or the reason it has none, and
  ``best_grasp.html``, the 3-D view of the best-scoring grasp of the hand described;
  then the stiffness of each job's best grasp (:func:`stiffness_rows`: principal
  stiffnesses, compliance, σ_min(G), with the definitions) and ``stiffness.png``
  (stiffness_min against ε).
* with ``design=DIR`` (a ``fivehand design`` results folder): a table of
  every hand (kinematic metrics, grasp metrics with their seed spread, the
  Pareto front marked) and the Pareto and heat-map figures (``design/``).

:func:`screenshot_report` renders ``index.html`` to a small PNG with headless
Chromium (the picture the README shows).
"""

from __future__ import annotations

import csv
import functools
import html
import json
from collections.abc import Callable
from pathlib import Path
from typing import cast

from .._util.atomic import OutputError, write_text_atomic
from ..hand.hand import Hand, load_hand
from ..hand.names import FINGERS
from ..hand.poses import pose_q
from .info import hand_info

_CSS = """
body { font-family: system-ui, sans-serif; margin: 0.8em auto; padding: 0 1em; max-width: 1100px; color: #222; }
h1 { margin-bottom: 0.1em; } .sub { color: #666; margin-top: 0; }
.row { display: grid; grid-template-columns: 520px 1fr; gap: 1.2em; align-items: start; }
iframe.view { width: 520px; height: 440px; border: 1px solid #ccc; }
h3 { margin: 0.6em 0 0.2em; font-size: 1em; }
table { border-collapse: collapse; font-size: 0.85em; } td, th { padding: 1px 8px; text-align: right; }
th { background: #eee; } td:first-child, th:first-child { text-align: left; }
figure { display: inline-block; margin: 0 1em 1em 0; } img { max-width: 520px; border: 1px solid #ddd; }
.note { color: #a60; }
"""


def _table(head: list[str], rows: list[list]) -> str:
    cell = lambda v: html.escape(v if isinstance(v, str) else f"{v:.1f}")  # noqa: E731 (a one-line local formatter)
    return (
        "<table><tr>"
        + "".join(f"<th>{html.escape(h)}</th>" for h in head)
        + "</tr>"
        + "".join("<tr>" + "".join(f"<td>{cell(v)}</td>" for v in r) + "</tr>" for r in rows)
        + "</table>"
    )


def info_tables(info: dict) -> str:
    """HTML tables of :func:`fivehand.report.info.hand_info`: segments [mm], joints [deg], totals."""
    seg_rows = []
    for f in FINGERS:
        s = info["segments"][f]
        seg_rows.append(
            [f]
            + [
                s[k] * 1e3 if k in s else "–"
                for k in (f"{f}_metacarpal", f"{f}_proximal", f"{f}_middle", f"{f}_distal")
            ]
        )
    joints = [[j["name"], j["lower_deg"], j["upper_deg"]] for j in info["joints"]]
    tips = [[f] + [c * 1e3 for c in info["tips_neutral"][f]] for f in FINGERS]
    p = info["parameters"]
    return (
        f"<p><b>{p['side']} hand</b>, HL = {p['hl']:g} m, HB = {p['hb']:g} m, proportions "
        f"{html.escape(p['proportions'])}; <b>{info['dof_total']} DoF</b> "
        f"({', '.join(f'{f} {n}' for f, n in info['dof'].items())}); "
        f"mass {info['total_mass_kg'] * 1e3:.1f} g.</p>"
        "<h3>Segment lengths [mm]</h3>"
        + _table(["finger", "metacarpal", "proximal", "middle", "distal"], seg_rows)
        + "<h3>Fingertips at the neutral pose [mm], wrist frame</h3>"
        + _table(["finger", "x", "y", "z"], tips)
        + "<h3>Joint limits [deg]</h3>"
        + _table(["joint", "lower", "upper"], joints)
    )


#: Most fingertip points per finger the report keeps in ``workspace/clouds.npz`` (a seeded subset:
#: the default grid's 531,441 ring and little samples are 27 MB in all; this keeps it near 2 MB).
#: ``write_report(full_clouds=True)`` / ``fivehand report --full-clouds`` keep every sample.
REPORT_CLOUD_POINTS = 20_000


def _workspace_section(out: Path, full_clouds: bool = False) -> tuple[str, list[Path]]:
    from .. import cli

    if "workspace" not in cli.COMMANDS:
        raise ImportError("the 'fivehand workspace' command is not available yet")
    d = out / "workspace"
    d.mkdir(exist_ok=True)
    points = [] if full_clouds else ["--cloud-points", str(REPORT_CLOUD_POINTS)]
    if cli.main(["workspace", "--out", str(d), "--quiet", *points]) != 0:
        raise RuntimeError("'fivehand workspace' failed")
    return "Fingertip workspaces (the paper's Fig. 2 and Fig. 3).", sorted(d.iterdir())


def _paper_section(out: Path) -> tuple[str, list[Path]]:
    from ..paper.grasp_examples import write_paper

    d = out / "paper"
    d.mkdir(exist_ok=True)
    return "Force closure of the paper's section 5 (Fig. 6a and 6b).", list(write_paper(d))


#: ``(title, function(out) -> (caption, files))`` of the figure sections.
SECTIONS: tuple[tuple[str, Callable[[Path], tuple[str, list[Path]]]], ...] = (
    ("Workspace", _workspace_section),
    ("Grasp analysis", _paper_section),
)


def _figure_section(title: str, make: Callable[[Path], tuple[str, list[Path]]], out: Path, links: list[Path]) -> str:
    try:
        caption, files = make(out)
    except Exception as exc:  # a missing or failing part must not sink the whole report
        return f"<h2>{title}</h2><p class='note'>Skipped: {html.escape(str(exc) or type(exc).__name__)}.</p>"
    rel = lambda p: Path(p).relative_to(out).as_posix()  # noqa: E731 (a one-line local helper)
    imgs = "".join(
        f"<figure><img src='{html.escape(rel(p))}' alt='{html.escape(Path(p).stem)}'>"
        f"<figcaption>{html.escape(Path(p).name)}</figcaption></figure>"
        for p in files
        if Path(p).suffix == ".png"
    )
    links += [Path(p) for p in files if Path(p).suffix != ".png"]
    return f"<h2>{title}</h2><p>{html.escape(caption)}</p>{imgs}"


def _read_table(path: Path) -> list[dict[str, str]]:
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            return list(csv.DictReader(fh))
    except OSError as exc:
        raise OutputError(f"cannot read synthesis results {str(path)!r}: {exc.strerror}") from None


def best_grasps(results_dir: str | Path) -> list[dict[str, str]]:
    """Rows of ``results.csv`` with rank 1 (each job's best grasp), best score first.

    Raises:
        OutputError: ``results_dir`` holds no ``results.csv``.
    """
    rows = [r for r in _read_table(Path(results_dir) / "results.csv") if r["rank"] == "1"]
    return sorted(rows, key=lambda r: -float(r["score"]))


def job_rows(results_dir: str | Path) -> list[dict[str, str]]:
    """One row per finished job: the job's ``jobs.csv`` fields, and its best grasp's ``results.csv`` fields.

    The best grasp's fields (``rank`` "1") are there when the job found one; jobs with grasps come first,
    best score first, then the jobs without a grasp in table order (their ``reason`` says why).

    Raises:
        OutputError: ``results_dir`` is not a current results folder, or a table is missing.
    """
    from ..synthesis.batch.store import check_results_folder

    check_results_folder(results_dir)
    best = {r["job_id"]: r for r in best_grasps(results_dir)}
    rows = [{**job, **best.get(job["job_id"], {})} for job in _read_table(Path(results_dir) / "jobs.csv")]
    found = sorted((r for r in rows if r["job_id"] in best), key=lambda r: -float(r["score"]))
    return found + [r for r in rows if r["job_id"] not in best]


def _synthesis_section(results_dir: Path, hand: Hand, out: Path, links: list[Path]) -> str:
    """Every job as a table row (its best grasp, or why it has none), and a 3-D view of the best one for ``hand``."""
    from ..document.grasp import Grasp
    from ..viewer import Scene

    rows = job_rows(results_dir)
    head = ["object", "HL [m]", "HB [m]", "μ", "kind", "contacts", "ε", "normal force [N]", "score"]
    body = []
    for r in rows:
        if "rank" in r:
            body.append(
                f"<tr><td>{html.escape(r['object'])}</td>"
                + "".join(
                    f"<td>{html.escape(v)}</td>"
                    for v in (
                        r["hl"],
                        r["hb"],
                        r["mu"],
                        r["kind"],
                        r["n_contacts"].split(".")[0],
                        f"{float(r['epsilon']):.3f}",
                        f"{float(r['total_normal_force']):.2f}",
                        f"{float(r['score']):.3f}",
                    )
                )
                + "</tr>"
            )
        else:
            reason = r["reason"] or "no grasp found"
            body.append(
                f"<tr class='none'><td>{html.escape(r['object'])}</td><td>{html.escape(r['hl'])}</td>"
                f"<td>{html.escape(r['hb'])}</td><td>{html.escape(r['mu'])}</td>"
                f"<td colspan='5' style='text-align: left'>no grasp: {html.escape(reason)}</td></tr>"
            )
    table = "<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>" + "".join(body) + "</table>"
    p = hand.params
    mine = [r for r in rows if "rank" in r and (float(r["hl"]), float(r["hb"]), r["side"]) == (p.hl, p.hb, p.side)]
    view = ""
    if mine:
        best = mine[0]
        grasp = Grasp.load(Path(results_dir) / best["grasp_file"])
        scene = Scene()
        scene.show_hand(cast("Hand", grasp.load_hand()), grasp.q)  # a synthesised grasp has a hand
        scene.show_grasp(grasp)
        scene.save_html(out / "best_grasp.html")
        links.append(out / "best_grasp.html")
        view = (
            f"<p>Best grasp of this hand: {html.escape(best['kind'])} grasp of "
            f"{html.escape(best['object'])} (μ = {html.escape(best['mu'])}), "
            f"ε = {float(best['epsilon']):.3f}.</p>"
            "<iframe class='view' src='best_grasp.html' title='best grasp'></iframe>"
        )
    n_none = sum("rank" not in r for r in rows)
    return (
        f"<h2>Grasp synthesis</h2><p>Every job in <code>{html.escape(str(results_dir))}</code>: its best "
        f"verified grasp, best score first; {n_none} of {len(rows)} jobs found none (the reason is "
        f"given).</p>{table}{view}"
    )


#: At most this many best grasps (one per job, best score first) in the stiffness table.
STIFFNESS_ROWS = 20


def stiffness_rows(results_dir: str | Path, limit: int = STIFFNESS_ROWS) -> list[dict]:
    """The compliance of each job's best grasp (best score first, at most ``limit``).

    Each row: the ``results.csv`` fields of the grasp, and ``analysis``, the
    :func:`fivehand.compliance.document.compliance_report` of its document with
    the default springs (``None`` when the document cannot be analysed, e.g.
    ``fpc`` contacts). Computed from the documents, so a folder written before
    synthesis recorded ``stiffness_min`` is reported too.
    """
    from .._util.errors import FivehandError
    from ..compliance.document import compliance_report, grasp_compliance
    from ..document.grasp import Grasp

    rows = []
    for r in best_grasps(results_dir)[:limit]:
        grasp = Grasp.load(Path(results_dir) / r["grasp_file"])
        try:
            analysis = compliance_report(grasp_compliance(grasp), grasp)
        except FivehandError:
            analysis = None
        rows.append({**r, "analysis": analysis})
    return rows


_STIFFNESS_DEFINITIONS = (
    "K = G (Ks⁻¹ + J Kq⁻¹ Jᵀ)⁻¹ Gᵀ, the grasp stiffness (6 × 6, about the object's centre of mass): "
    "at each contact its spring Ks (a linearised Hertz pad on the link's URDF radius, E = 1 MPa, "
    "preload 1 N) in series with the joint servos Kq (the MJCF gains) through the hand Jacobian J; "
    "the contacts in parallel through the grasp matrix G. Every contact counts, loaded or not: it touches.",
    "k₁ ≤ k₂ ≤ k₃ [N/m]: the principal translational stiffnesses, eigenvalues of K's translation block; "
    "stiffness_min = k₁, the stiffness in the softest direction.",
    "k_rot [N m/rad]: the smallest principal rotational stiffness about the centre.",
    "compliance [mm/N]: the largest displacement of the centre per newton of force through it, the "
    "object free to turn.",
    "σ_min(G): the smallest singular value of G, torque rows divided by the object's max radius "
    "(0: some wrench cannot be balanced).",
    "Sources and equations: docs/compliance.md; one grasp in full: fivehand stiffness GRASP.json.",
)


def _stiffness_section(results_dir: Path, out: Path) -> str:
    """The stiffness of the best grasps (a table and a figure), with the definitions."""
    rows = stiffness_rows(results_dir)
    if not rows:
        return "<h2>Grasp stiffness</h2><p>No job found a grasp: nothing to analyse.</p>"
    head = [
        "object",
        "HL [m]",
        "kind",
        "contacts",
        "k₁ [N/m]",
        "k₂ [N/m]",
        "k₃ [N/m]",
        "k_rot [N m/rad]",
        "compliance [mm/N]",
        "σ_min(G)",
        "ε",
    ]
    body = []
    for r in rows:
        a = r["analysis"]
        cells = [r["object"], r["hl"], r["kind"], r["n_contacts"].split(".")[0]]
        if a is None:
            body.append(
                "<tr>"
                + "".join(f"<td>{html.escape(v)}</td>" for v in cells)
                + f"<td colspan='{len(head) - 4}' style='text-align: left'>not analysable "
                "(frictionless contacts)</td></tr>"
            )
            continue
        k = a["translational_stiffness"]
        cmax = a["compliance_max"]
        cells += [
            f"{k[0]:.0f}",
            f"{k[1]:.0f}",
            f"{k[2]:.0f}",
            f"{a['rotational_stiffness'][0]:.3g}",
            "–" if cmax is None else f"{1e3 * cmax:.3f}",
            f"{a['sigma_min_G']:.3f}",
            f"{float(r['epsilon']):.3f}",
        ]
        body.append("<tr>" + "".join(f"<td>{html.escape(v)}</td>" for v in cells) + "</tr>")
    table = "<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>" + "".join(body) + "</table>"
    figure = ""
    points = [r for r in rows if r["analysis"] is not None]
    if points:
        _stiffness_figure(points, out / "stiffness.png")
        figure = (
            "<figure><img src='stiffness.png' alt='stiffness of the best grasps'>"
            "<figcaption>stiffness_min against ε of each job's best grasp</figcaption></figure>"
        )
    total = len(best_grasps(results_dir))
    shown = f"the {len(rows)} best of {total}" if total > len(rows) else f"all {total}"
    return (
        f"<h2>Grasp stiffness</h2><p>The compliance of each job's best grasp ({shown}, best score first), "
        f"default springs.</p>{table}<ul>"
        + "".join(f"<li>{html.escape(d)}</li>" for d in _STIFFNESS_DEFINITIONS)
        + f"</ul>{figure}"
    )


def _stiffness_figure(rows: list[dict], path: Path) -> None:
    """stiffness_min against ε of ``rows`` (:func:`stiffness_rows`), a small PNG at ``path`` (atomic)."""
    import io

    from matplotlib.figure import Figure  # not pyplot: leaves the caller's backend alone

    from .._util.atomic import write_bytes_atomic

    fig = Figure(figsize=(4.6, 3.2), dpi=100)
    ax = fig.add_subplot()
    for kind, marker in (("precision", "o"), ("power", "s")):
        sel = [r for r in rows if r["kind"] == kind]
        if sel:
            ax.scatter(
                [float(r["epsilon"]) for r in sel],
                [r["analysis"]["stiffness_min"] for r in sel],
                marker=marker,
                label=kind,
                alpha=0.8,
            )
    ax.set_xlabel("ε (Ferrari–Canny, L1)")
    ax.set_ylabel("stiffness_min [N/m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    write_bytes_atomic(path, buf.getvalue())


def write_report(
    out: str | Path,
    hand: Hand | None = None,
    figures: bool = True,
    synthesis: str | Path | None = None,
    design: str | Path | None = None,
    full_clouds: bool = False,
) -> Path:
    """Write the report into directory ``out`` (created if missing); returns ``index.html``.

    Args:
        out: The report's directory.
        hand: The hand to describe (default ``load_hand()``: HL 0.19 m, HB 0.09 m).
        figures: Also run the workspace and paper sections (slower).
        synthesis: A ``fivehand synthesize`` results folder to summarise.
        design: A ``fivehand design`` results folder to summarise (its hands, Pareto front, figures).
        full_clouds: Keep every workspace sample in ``workspace/clouds.npz`` (tens of MB) instead of
            at most :data:`REPORT_CLOUD_POINTS` per finger.
    """
    from ..viewer import Scene
    from ..viewer.clouds import sample_tip_clouds

    out = Path(out)
    if synthesis is not None:
        job_rows(synthesis)  # a bad results folder fails before anything is written
    if design is not None:
        from ..design.outputs import read_summary

        read_summary(design)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create output directory {str(out)!r}: {exc.strerror}") from None
    hand = load_hand() if hand is None else hand
    info = hand_info(hand)
    urdf = out / f"fivehand_{hand.params.side}.urdf"
    write_text_atomic(urdf, hand.urdf)
    write_text_atomic(out / "info.json", json.dumps(info, indent=2) + "\n")
    scene = Scene()
    scene.show_hand(hand, pose_q(hand, "open"))
    scene.show_workspace(sample_tip_clouds(hand, n=300), size=0.0015)
    scene.save_html(out / "hand.html")

    links = [urdf, out / "info.json", out / "hand.html"]
    sections = (
        [
            _figure_section(
                t, functools.partial(f, full_clouds=True) if full_clouds and f is _workspace_section else f, out, links
            )
            for t, f in SECTIONS
        ]
        if figures
        else []
    )
    if synthesis is not None:
        sections.append(_synthesis_section(Path(synthesis), hand, out, links))
        sections.append(_stiffness_section(Path(synthesis), out))
    if design is not None:
        from ..design.outputs import report_section

        html_text, files = report_section(design, out)
        sections.append(html_text)
        links += [p for p in files if p.suffix != ".png"]
    link_items = "".join(
        f"<li><a href='{html.escape(p.relative_to(out).as_posix())}'>"
        f"{html.escape(p.relative_to(out).as_posix())}</a></li>"
        for p in links
    )
    page = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>fivehand report</title><style>{_CSS}</style></head>
<body>
<h1>fivehand: a 25-DoF anthropomorphic hand</h1>
<p class="sub">Drag to rotate, scroll to zoom. Coloured dots: where each fingertip can reach.</p>
<div class="row">
<iframe class="view" src="hand.html" title="3-D view of the hand"></iframe>
<div>{info_tables(info)}</div>
</div>
{"".join(sections)}
<h2>Files</h2><ul>{link_items}</ul>
</body></html>
"""
    index = out / "index.html"
    write_text_atomic(index, page)
    return index


def screenshot_report(
    index: str | Path, png: str | Path, size: tuple[int, int] = (1000, 700), colors: int = 128
) -> Path:
    """PNG of the report page, ``size`` [px], reduced to ``colors`` colours (small file)."""
    from PIL import Image

    from ..viewer.browser import screenshot

    png = Path(png)
    tmp = png.with_name(f".{png.name}.tmp.png")
    try:
        screenshot(index, tmp, size=size, budget_ms=5000)
        Image.open(tmp).convert("RGB").quantize(colors).save(tmp, optimize=True)
        tmp.replace(png)
    finally:
        tmp.unlink(missing_ok=True)
    return png
