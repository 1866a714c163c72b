"""What a design sweep writes: the tables, the summary, the heat maps and the Pareto front.

* ``seeds.csv`` and ``design.csv`` (:mod:`.table`; ``pandas.read_csv`` opens them);
* ``summary.json``: the sweep's settings; every metric's unit, direction and
  description; per hand its kinematic metrics and each grasp metric's spread
  over seeds (averaged over objects and mu); for a typed sweep (``grasps: {type: ...}``)
  ``types_achieved`` (the spread over seeds of the count of distinct grasp types achieved over
  the object set), ``types`` (every type achieved in some seed) and ``types_every_seed``; the
  best hand per metric; the Pareto front over the sweep's two ``pareto`` metrics;
* ``figures/heatmap-<metric>.png``: the metric over HL (x) and HB/HL (y), one
  panel per (object, mu) for grasp metrics, one panel for ``types_achieved``; each hand is a cell (a grid of
  hands) or a square marker, coloured by the mean and labelled ``mean ± std``
  over the seeds;
* ``figures/pareto.png``: the two Pareto metrics of every hand, error bars
  one standard deviation over seeds, the non-dominated hands joined.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from .._util.atomic import write_bytes_atomic, write_text_atomic
from .grasp_metrics import GRASP_METRICS, RESULT_METRICS
from .kinematic_metrics import KINEMATIC_COLUMNS
from .table import TYPES_ACHIEVED, DesignTable, design_table, pareto_front

if TYPE_CHECKING:
    import os

    from matplotlib.axes import Axes
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Colormap
    from matplotlib.figure import Figure

    from ..synthesis.batch.store import ResultStore
    from .grasp_metrics import GraspMetric, ResultMetric
    from .store import DesignStore
    from .sweep import DesignHand, Sweep

SEEDS_CSV, DESIGN_CSV, SUMMARY = "seeds.csv", "design.csv", "summary.json"
#: Kinematic columns drawn as heat maps.
KINEMATIC_MAPS: tuple[str, ...] = (
    "hull_hand_cm3",
    "opposition_total_cm3",
    "kapandji_score",
    "envelope_m",
    "tip_span_m",
    "pad_gap_m",
    "mass_kg",
)
_UNITS = {
    **{k: "cm^3" for k in KINEMATIC_COLUMNS if k.endswith("_cm3")},
    "envelope_m": "m",
    "tip_span_m": "m",
    "pad_gap_m": "m",
    "mass_kg": "kg",
    "kapandji_score": "",
    "kapandji_stage": "",
}


def write_tables(sweep: Sweep, store: DesignStore, synth: ResultStore) -> DesignTable:
    """Rebuild ``seeds.csv`` and ``design.csv`` from the finished results (atomically); returns the table."""
    table = design_table(sweep, store, synth)
    write_text_atomic(store.root / SEEDS_CSV, _csv(table.seed_rows()))
    write_text_atomic(store.root / DESIGN_CSV, _csv(table.design_rows(), _design_columns(table)))
    return table


def write_outputs(sweep: Sweep, store: DesignStore, synth: ResultStore, figures: bool = True) -> DesignTable:
    """The tables, ``summary.json`` and (``figures``) the PNGs; returns the table."""
    table = write_tables(sweep, store, synth)
    summary = summarize(table)
    write_text_atomic(store.root / SUMMARY, json.dumps(finite_json(summary), indent=2) + "\n")
    if figures:
        for name in [*table.grasp_metric_names, *table.hand_metric_names, *KINEMATIC_MAPS]:
            write_bytes_atomic(store.root / "figures" / f"heatmap-{name}.png", heatmap_png(table, name))
        write_bytes_atomic(store.root / "figures" / "pareto.png", pareto_png(table))
    return table


def metric_info(table: DesignTable) -> dict[str, dict[str, str]]:
    """``{metric: {unit, direction, description}}`` of every metric of the table."""
    info = {
        m.name: {"unit": m.unit, "direction": m.direction, "description": m.description}
        for m in RESULT_METRICS.values()
    }
    info.update(
        {
            m.name: {"unit": m.unit, "direction": m.direction, "description": m.description}
            for m in table.sweep.grasp_metrics
        }
    )
    info.update(
        {
            k: {"unit": _UNITS.get(k, ""), "direction": d, "description": "kinematic (docs/design-study.md)"}
            for k, d in KINEMATIC_COLUMNS.items()
        }
    )
    return info


def summarize(table: DesignTable) -> dict[str, Any]:
    """The content of ``summary.json`` (module doc)."""
    sweep = table.sweep
    hands = []
    for hand in sweep.hands:
        kin = table.kinematics.get(hand.hand_id)
        hands.append(
            {
                **table.hand_fields(hand),
                "complete": table.complete(hand),
                "kinematics": None if kin is None else kin.columns(),
                "grasp": {m: table.hand_summary(m, hand) for m in table.grasp_metric_names},
                **_types_fields(table, hand),
            }
        )
    best = {}
    for name in table.metric_names:
        values = {h.label: s["mean"] for h in sweep.hands if (s := table.hand_summary(name, h))["n"]}
        values = {k: v for k, v in values.items() if math.isfinite(v)}
        if values:
            pick = (max if table.direction(name) == "max" else min)(values, key=values.__getitem__)
            best[name] = {"label": pick, "mean": values[pick]}
    x, y = sweep.pareto
    points = {
        h.label: (table.hand_summary(x, h)["mean"], table.hand_summary(y, h)["mean"])
        for h in sweep.hands
        if table.hand_summary(x, h)["n"] and table.hand_summary(y, h)["n"]
    }
    return {
        "format": "fivehand-design-summary/1",
        "sweep_file": str(sweep.path),
        "digest": sweep.digest(),
        "settings": {
            "objects": [n for n, _ in sweep.objects],
            "mu": list(sweep.mus),
            "seeds": list(sweep.seeds),
            "grasps": {
                "kind": sweep.kind,
                "count": sweep.count,
                "max_attempts": sweep.max_attempts,
                **({"type": sweep.grasp_type} if sweep.grasp_type is not None else {}),
            },
            "kinematics_grid": sweep.grid,
            "grasp_metrics": [m.name for m in sweep.grasp_metrics],
        },
        "complete": all(table.complete(h) for h in sweep.hands),
        "metrics": metric_info(table),
        "aggregation": "grasp metrics per hand: per seed the mean over the (object, mu) cells with a finite value, "
        "then mean, std (ddof 1), min, max over the seeds",
        "hands": hands,
        "best": best,
        "pareto": {
            "metrics": [x, y],
            "directions": [table.direction(x), table.direction(y)],
            "front": pareto_front(points, (table.direction(x), table.direction(y))),
        },
    }


def _types_fields(table: DesignTable, hand: DesignHand) -> dict[str, Any]:
    """A typed sweep's per-hand entries of ``summary.json``: the types achieved, their count's spread."""
    if not table.hand_metric_names:
        return {}
    per_seed = table.types_achieved(hand)
    return {
        TYPES_ACHIEVED: table.hand_summary(TYPES_ACHIEVED, hand),
        "types": None if per_seed is None else sorted(set().union(*per_seed)),
        "types_every_seed": None if per_seed is None else sorted(set.intersection(*per_seed)) if per_seed else [],
    }


# -- figures --------------------------------------------------------------------------------------------------


def new_figure() -> ModuleType:
    """Matplotlib's pyplot on the Agg backend (unless one is already chosen), for a new figure."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def png_bytes(fig: Figure) -> bytes:
    """The PNG of ``fig`` (110 dpi), and ``fig`` closed."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    new_figure().close(fig)
    return buf.getvalue()


def _label(name: str) -> str:
    metrics: list[ResultMetric | GraspMetric] = [*RESULT_METRICS.values(), *GRASP_METRICS.values()]
    unit = {m.name: m.unit for m in metrics}.get(name, _UNITS.get(name, ""))
    return f"{name} [{unit}]" if unit else name


def _fmt(v: float) -> str:
    return "–" if not math.isfinite(v) else f"{v:.3g}"


def heatmap_png(table: DesignTable, name: str) -> bytes:
    """PNG of metric ``name`` over HL x HB/HL (module doc)."""
    plt = new_figure()
    sweep = table.sweep
    kinematic = name in KINEMATIC_COLUMNS or name in table.hand_metric_names  # one value per hand
    panels = [(None, None)] if kinematic else [(o, mu) for o, _ in sweep.objects for mu in sweep.mus]
    ncols = 2 if len(panels) == 4 else min(len(panels), 3)
    nrows = math.ceil(len(panels) / ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(4.6 * ncols + 0.8, 3.8 * nrows + 0.4), squeeze=False, layout="constrained"
    )
    data = []
    for obj, mu in panels:
        cells = []
        for hand in sweep.hands:
            if kinematic:
                s = table.hand_summary(name, hand)
            else:
                keys = [(hand.hand_id, obj, mu, seed) for seed in sweep.seeds]
                if not all(k in table.runs for k in keys):
                    continue
                from .grasp_metrics import spread

                s = spread([table.runs[k][name] for k in keys])
            if s["n"]:
                cells.append((hand.params.hl, hand.ratio, s["mean"], s["std"], hand))
        data.append(cells)
    finite = [c[2] for cells in data for c in cells if math.isfinite(c[2])]
    vmin, vmax = (min(finite), max(finite)) if finite else (0.0, 1.0)
    if vmin == vmax:
        vmin, vmax = vmin - 0.5, vmax + 0.5
    cmap = plt.get_cmap("viridis" if table.direction(name) == "max" else "viridis_r")
    mappable = None
    for k, ((obj, mu), cells) in enumerate(zip(panels, data, strict=False)):
        ax = axes[k // ncols][k % ncols]
        mappable = _draw_cells(ax, cells, cmap, vmin, vmax) or mappable
        ax.set_xlabel("hand length HL [m]")
        ax.set_ylabel("HB / HL")
        ax.set_title("per hand" if kinematic else f"{obj}, μ = {mu:g}", fontsize=10)
    for k in range(len(panels), nrows * ncols):
        axes[k // ncols][k % ncols].axis("off")
    if mappable is not None:
        fig.colorbar(mappable, ax=axes.ravel().tolist(), shrink=0.9, label=_label(name))
    spread_txt = "" if kinematic else f"; mean ± std over {len(sweep.seeds)} seeds"
    fig.suptitle(
        f"{name}{spread_txt} ({'higher' if table.direction(name) == 'max' else 'lower'} is better)", fontsize=11
    )
    return png_bytes(fig)


def _draw_cells(
    ax: Axes,
    cells: Sequence[tuple[float, float, float, float, DesignHand]],
    cmap: str | Colormap,
    vmin: float,
    vmax: float,
) -> ScalarMappable | None:
    """Each hand as a coloured cell (hands on a full grid) or square marker, labelled mean ± std."""
    import matplotlib.colors as mcolors

    if not cells:
        ax.text(0.5, 0.5, "no finished hand", ha="center", va="center", transform=ax.transAxes)
        return None
    norm = mcolors.Normalize(vmin, vmax)
    hls = sorted({round(c[0], 9) for c in cells})
    rs = sorted({round(c[1], 9) for c in cells})
    grid = {(round(c[0], 9), round(c[1], 9)): c for c in cells}
    full = len(grid) == len(cells) == len(hls) * len(rs) and len(hls) > 1 and len(rs) > 1
    if full:
        Z = np.array([[grid[(h, r)][2] for h in hls] for r in rs])
        mappable: ScalarMappable = ax.pcolormesh(_edges(hls), _edges(rs), np.ma.masked_invalid(Z), cmap=cmap, norm=norm)
    else:
        mappable = ax.scatter(
            [c[0] for c in cells],
            [c[1] for c in cells],
            c=[c[2] for c in cells],
            cmap=cmap,
            norm=norm,
            marker="s",
            s=900,
            edgecolors="k",
            linewidths=0.5,
        )
        pad_x = 0.12 * (max(hls) - min(hls)) + 0.006
        pad_y = 0.12 * (max(rs) - min(rs)) + 0.006
        ax.set_xlim(min(hls) - pad_x, max(hls) + pad_x)
        ax.set_ylim(min(rs) - pad_y, max(rs) + pad_y)
    for hl, r, mean, std, hand in cells:
        txt = _fmt(mean) + ("" if not math.isfinite(std) else f"\n±{_fmt(std)}")
        shade = norm(mean) if math.isfinite(mean) else 0.5
        ax.annotate(txt, (hl, r), ha="center", va="center", fontsize=7, color="white" if shade < 0.5 else "black")
        if not full:
            ax.annotate(hand.label, (hl, r), xytext=(0, 19), textcoords="offset points", ha="center", fontsize=6)
    return mappable


def _edges(values: Sequence[float]) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def pareto_png(table: DesignTable) -> bytes:
    """PNG of the sweep's two Pareto metrics per hand (module doc)."""
    plt = new_figure()
    x, y = table.sweep.pareto
    dirs = (table.direction(x), table.direction(y))
    pts, err = {}, {}
    for hand in table.sweep.hands:
        sx, sy = table.hand_summary(x, hand), table.hand_summary(y, hand)
        if sx["n"] and sy["n"]:
            pts[hand.label] = (sx["mean"], sy["mean"])
            err[hand.label] = (np.nan_to_num(sx["std"]), np.nan_to_num(sy["std"]))
    front = pareto_front(pts, dirs)
    fig, ax = plt.subplots(figsize=(6.0, 4.4), layout="constrained")
    for label, (px, py) in pts.items():
        on = label in front
        ax.errorbar(
            px,
            py,
            xerr=err[label][0],
            yerr=err[label][1],
            fmt="o" if on else ".",
            color="C3" if on else "0.5",
            ms=7 if on else 5,
            capsize=2,
            lw=0.8,
        )
        ax.annotate(label, (px, py), xytext=(4, 4), textcoords="offset points", fontsize=7)
    if front:
        f = sorted((pts[k] for k in front), key=lambda p: p[0])
        ax.plot([p[0] for p in f], [p[1] for p in f], "-", color="C3", lw=1, label="Pareto front")
        ax.legend(fontsize=8)
    ax.set_xlabel(f"{_label(x)} ({'higher' if dirs[0] == 'max' else 'lower'} is better)")
    ax.set_ylabel(f"{_label(y)} ({'higher' if dirs[1] == 'max' else 'lower'} is better)")
    ax.set_title("Pareto front over the hands (error bars: 1 std over seeds)", fontsize=10)
    return png_bytes(fig)


# -- helpers --------------------------------------------------------------------------------------------------


def _design_columns(table: DesignTable) -> list[str]:
    from .grasp_metrics import STATS

    hand = [
        "hand_id",
        "label",
        "source",
        "hl",
        "hb",
        "ratio",
        "proportions",
        "side",
        "object",
        "object_type",
        "mu",
        "n_seeds",
        *KINEMATIC_COLUMNS,
        "kapandji_pattern",
    ]
    return hand + [f"{m}_{s}" for m in table.grasp_metric_names for s in STATS]


def _csv(rows: Sequence[Mapping[str, Any]], columns: Sequence[str] | None = None) -> str:
    buf = io.StringIO()
    cols = list(columns) if columns is not None else (list(rows[0]) if rows else [])
    writer = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


def finite_json(value: Any) -> Any:
    """A JSON-able value without NaN: NaN and infinities become null (``None``).

    Args:
        value: Floats, mappings, lists and tuples of them, anything else kept as it is.

    Returns:
        The same structure, mappings as dicts and tuples as lists.
    """
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {k: finite_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_json(v) for v in value]
    return value


# -- the report section ---------------------------------------------------------------------------------------

#: Figures of a design folder the report shows, when present.
REPORT_FIGURES: tuple[str, ...] = (
    "pareto.png",
    "heatmap-success_rate.png",
    "heatmap-best_epsilon.png",
    "heatmap-kapandji_score.png",
)


def read_summary(design_dir: str | os.PathLike) -> dict[str, Any]:
    """The ``summary.json`` of a design folder.

    Raises:
        OutputError: ``design_dir`` holds no readable design summary.
    """
    from pathlib import Path

    from .._util.atomic import OutputError
    from ..document.read import DocumentError, read_value

    path = Path(design_dir) / SUMMARY
    try:
        data = read_value(path)
    except DocumentError as exc:
        raise OutputError(f"{str(design_dir)!r} is not a finished fivehand design folder: {exc.reason}") from None
    if not isinstance(data, dict) or data.get("format") != "fivehand-design-summary/1":
        raise OutputError(f"{str(path)!r} is not a fivehand design summary (format fivehand-design-summary/1)")
    return data


def report_section(design_dir: str | os.PathLike, out: str | os.PathLike) -> tuple[str, list]:
    """HTML of the report's design section and the files it copies into ``out/design/``."""
    import html
    from pathlib import Path

    summary = read_summary(design_dir)
    design_dir, out = Path(design_dir), Path(out)
    folder = out / "design"
    folder.mkdir(exist_ok=True)
    files = []
    for name in REPORT_FIGURES:
        src = design_dir / "figures" / name
        if src.exists():
            write_bytes_atomic(folder / name, src.read_bytes())
            files.append(folder / name)
    for name in (SUMMARY, DESIGN_CSV):
        if (design_dir / name).exists():
            write_bytes_atomic(folder / name, (design_dir / name).read_bytes())
            files.append(folder / name)

    def ms(stats: Mapping[str, Any] | None, digits: int = 3) -> str:
        if not stats or not stats.get("n") or stats.get("mean") is None:
            return "–"
        std = stats.get("std")
        return f"{stats['mean']:.{digits}g}" + ("" if std is None else f" ± {std:.2g}")

    front = set(summary["pareto"]["front"])
    head = [
        "hand",
        "HL [m]",
        "HB/HL",
        "mass [kg]",
        "Kapandji",
        "opposition [cm³]",
        "pad gap [cm]",
        "success rate",
        "best ε",
        "force / weight",
    ]
    rows = []
    for h in summary["hands"]:
        k = h["kinematics"] or {}
        g = h["grasp"]
        cells = [
            h["label"] + (" ★" if h["label"] in front else ""),
            f"{h['hl']:.3f}",
            f"{h['ratio']:.3f}",
            f"{k['mass_kg']:.3f}" if k else "–",
            f"{k['kapandji_score']}/10" if k else "–",
            f"{k['opposition_total_cm3']:.0f}" if k else "–",
            f"{100 * k['pad_gap_m']:.1f}" if k else "–",
            ms(g.get("success_rate")),
            ms(g.get("best_epsilon")),
            ms(g.get("force_ratio")),
        ]
        rows.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>")
    table = "<table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in head) + "</tr>" + "".join(rows) + "</table>"
    s = summary["settings"]
    x, y = summary["pareto"]["metrics"]
    imgs = "".join(
        f"<figure><img src='design/{html.escape(p.name)}' alt='{html.escape(p.stem)}'>"
        f"<figcaption>{html.escape(p.name)}</figcaption></figure>"
        for p in files
        if p.suffix == ".png"
    )
    note = "" if summary["complete"] else "<p class='note'>The sweep is not finished: rerun it with --resume.</p>"
    text = (
        f"<h2>Design study</h2><p>{len(summary['hands'])} hands × {len(s['objects'])} objects "
        f"({html.escape(', '.join(s['objects']))}) × μ {html.escape(', '.join(f'{m:g}' for m in s['mu']))} × "
        f"{len(s['seeds'])} seeds, {s['grasps']['count']} grasps of {s['grasps']['max_attempts']} attempts "
        f"each, from <code>{html.escape(str(design_dir))}</code>. Grasp metrics: mean ± std over the seeds "
        f"of the mean over objects and μ. ★: on the Pareto front of {html.escape(x)} and {html.escape(y)}."
        f"</p>{note}{table}{imgs}"
    )
    return text, files
