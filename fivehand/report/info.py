"""A hand's vital statistics, as a JSON-ready dict and as a text table.

Used by ``fivehand info`` and the demo report.
"""

from __future__ import annotations

import math
from typing import Any

from ..hand.hand import Hand
from ..hand.names import FINGER_JOINTS, FINGER_SEGMENTS, FINGERS


def hand_info(hand: Hand) -> dict[str, Any]:
    """Segment lengths [m], joint table [deg], DoF, mass [kg], neutral tips [m].

    Returns a dict with keys ``parameters``, ``segments`` (``{finger: {link:
    length}}``), ``joints`` (list of ``{name, finger, lower_deg, upper_deg}``
    in chain order, thumb first), ``dof`` (``{finger: n}``), ``dof_total``,
    ``total_mass_kg`` and ``tips_neutral`` (``{finger: [x, y, z]}``).
    """
    p = hand.params
    lengths = p.segment_lengths()
    tips = hand.tip_positions(hand.q_neutral())
    joints = []
    for f in FINGERS:
        for name in FINGER_JOINTS[f]:
            i = hand.q_index[name]
            joints.append(
                {
                    "name": name,
                    "finger": f,
                    "lower_deg": math.degrees(hand.model.lowerPositionLimit[i]),
                    "upper_deg": math.degrees(hand.model.upperPositionLimit[i]),
                }
            )
    return {
        "parameters": {
            "hl": p.hl,
            "hb": p.hb,
            "side": p.side,
            "proportions": p.proportions,
            "radius_scale": p.radius_scale,
            "density": p.density,
        },
        "segments": {f: dict(zip(FINGER_SEGMENTS[f], lengths[f], strict=False)) for f in FINGERS},
        "joints": joints,
        "dof": {f: len(FINGER_JOINTS[f]) for f in FINGERS},
        "dof_total": hand.model.nq,
        "total_mass_kg": hand.total_mass,
        "tips_neutral": {f: tips[f].tolist() for f in FINGERS},
    }


def format_info(info: dict[str, Any]) -> str:
    """The dict of :func:`hand_info` as plain-text tables (lengths in mm)."""
    p = info["parameters"]
    out = [
        f"fivehand {p['side']} hand  HL={p['hl']:g} m  HB={p['hb']:g} m  proportions={p['proportions']}",
        "",
        "Segment lengths [mm]",
        f"  {'finger':<8}{'metacarpal':>12}{'proximal':>10}{'middle':>9}{'distal':>9}",
    ]
    for f in FINGERS:
        seg = info["segments"][f]
        mid = seg.get(f"{f}_middle")
        out.append(
            f"  {f:<8}{seg[f'{f}_metacarpal'] * 1e3:>12.2f}{seg[f'{f}_proximal'] * 1e3:>10.2f}"
            f"{'-' if mid is None else f'{mid * 1e3:.2f}':>9}{seg[f'{f}_distal'] * 1e3:>9.2f}"
        )
    out += ["", "Joints [deg]", f"  {'joint':<18}{'lower':>8}{'upper':>8}"]
    out += [f"  {j['name']:<18}{j['lower_deg']:>8.1f}{j['upper_deg']:>8.1f}" for j in info["joints"]]
    dof = ", ".join(f"{f} {n}" for f, n in info["dof"].items())
    out += [
        "",
        f"DoF: {info['dof_total']} ({dof})",
        f"Total mass: {info['total_mass_kg'] * 1e3:.1f} g",
        "",
        "Fingertips at the neutral pose [mm], wrist frame",
    ]
    out += [f"  {f:<8}" + "".join(f"{c * 1e3:>9.2f}" for c in info["tips_neutral"][f]) for f in FINGERS]
    return "\n".join(out) + "\n"
