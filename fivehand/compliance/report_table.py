"""The compliance report of a grasp document as a text table (``fivehand stiffness`` without ``--json``)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any


def _vec(v: Iterable[float], scale: float = 1.0, fmt: str = "8.3f") -> str:
    return "[" + ", ".join(f"{scale * x:{fmt}}" for x in v) + "]"


def _g(v: float | None, fmt: str = ".4g", unit: str = "") -> str:
    return "n/a" if v is None else f"{v:{fmt}}{unit}"


def compliance_table(d: Mapping[str, Any]) -> str:
    """A readable text table of a compliance report, what ``fivehand stiffness`` prints.

    Args:
        d: A report of :func:`fivehand.compliance.document.compliance_report` (or the JSON of one).

    Returns:
        The table, lines ending in a newline; lengths in mm, stiffnesses in N/m and N m/rad.
    """
    L = d["length"]
    lines = [
        f"centre               {_vec(d['center'], 1e3, '.1f')} mm (wrist frame); grasp size L = {1e3 * L:.1f} mm",
        f"contacts             {d['n_contacts']} ({', '.join(sorted(set(d['contact_models'])))})",
        "",
        "contact  link                loaded   k_n [N/m]   k_t [N/m]   k_theta [N m/rad]",
    ]
    for c in d["contacts"]:
        loaded = {True: "yes", False: "no", None: "-"}[c["loaded"]]
        lines.append(
            f"{c['index']:>7d}  {c['link']:<18}  {loaded:<6} {c['k_n']:>10.1f}  {c['k_t']:>10.1f}   {c['k_theta']:.3e}"
        )
    kq = [v for v in d["joint_stiffness"].values() if v is not None]
    rigid = len(d["joint_stiffness"]) - len(kq)
    lines.append(
        "joint springs        "
        + (f"{min(kq):.3g} .. {max(kq):.3g} N m/rad" if kq else "none")
        + (f" ({rigid} joints rigid)" if rigid else "")
    )
    lines += [
        "",
        f"stiffness_min        {d['stiffness_min']:.6g} N/m  (smallest principal translational stiffness)",
        "principal translational stiffness [N/m]  direction (wrist frame)",
    ]
    lines += [f"  {t['stiffness']:>14.6g}  {_vec(t['direction'])}" for t in d["principal_translational"]]
    lines += ["principal rotational stiffness about the centre [N m/rad]  axis"]
    lines += [f"  {t['stiffness']:>14.6g}  {_vec(t['direction'])}" for t in d["principal_rotational"]]
    free = len(d["free_motions"])
    lines += [
        f"rank of K            {d['rank_K']} of 6"
        + (f"  ({free} free twist(s): the object is not held along them)" if free else ""),
        f"compliance_max       {_g(None if d['compliance_max'] is None else 1e3 * d['compliance_max'], '.4g', ' mm/N')}"
        "  (largest displacement of the centre per newton through it)",
        f"sigma_min_G          {d['sigma_min_G']:.6g}  (torque rows / {1e3 * d['torque_length']:.1f} mm)",
        f"isotropy_G           {d['isotropy_G']:.4g}",
        f"manipulability vol.  {_g(d['manipulability_volume'], '.4g')}",
        f"internal forces      {d['internal_forces']} (controllable {d['controllable_internal_forces']})",
        f"rigid-body motions   {d['rigid_body_motions']}; internal motions {d['internal_motions']}; "
        f"structural forces {d['structural_forces']}",
    ]
    r = d["response"]
    if r is not None:
        w = r["wrench"]
        lines += [
            "",
            f"under the wrench f = {_vec(w[:3], 1, '.4g')} N, m = {_vec(w[3:], 1, '.4g')} N m about the centre:",
            f"object translation   {_vec(r['translation'], 1e3, '.4f')} mm",
            f"object rotation      {_vec(r['rotation'], 1e3, '.4f')} mrad",
            "contact  force change [N]",
        ]
        for c, f in zip(d["contacts"], r["contact_forces"], strict=False):
            lines.append(f"{c['index']:>7d}  {_vec(f, 1, '9.5f')}")
        taus = {j: t for j, t in r["joint_torques"].items() if t is not None and abs(t) >= 5e-7}
        if taus:
            top = max(taus, key=lambda j: abs(taus[j]))
            lines.append(f"joint torque change  max |dtau| {abs(taus[top]):.4g} N m ({top})")
    return "\n".join(lines) + "\n"
