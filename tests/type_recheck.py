"""A grasp type's definition re-checked from a grasp document's JSON alone, without fivehand's checker.

Used by tests/test_grasp_types.py and bench/bench_types.py. It reads the contacts' link names and
normals and ``q`` by joint name; for a ``side`` rule it gets the links' radial directions from
yourdfpy's forward kinematics of the document's hand (a second URDF reader). The rules are those of
docs/grasp-types.md ("The check"); the template (digits, rules, thumb, arrangement) is read from
``fivehand types``' JSON form.
"""

from __future__ import annotations

import io
import math

import numpy as np

from fivehand.grasp_types import grasp_type

DIGITS = ("thumb", "index", "middle", "ring", "little")
PALM = {"wrist", "index_metacarpal", "middle_metacarpal", "ring_metacarpal", "little_metacarpal"}


def _radial_by_yourdfpy(doc: dict) -> dict[str, np.ndarray]:
    """``{link: radial direction}`` at the document's q, by yourdfpy's FK of the document's hand:
    a finger link's y axis (its flexion axis), toward the thumb for a right hand."""
    import yourdfpy

    from fivehand.hand.render import urdf_string

    h = doc["hand"]
    text = urdf_string(h["hl"], h["hb"], h["side"], h["proportions"], h["radius_scale"], h["density"])
    robot = yourdfpy.URDF.load(io.StringIO(text), load_meshes=False, build_collision_scene_graph=False)
    robot.update_cfg({j: doc["q"].get(j, 0.0) for j in robot.actuated_joint_names})
    sign = 1.0 if h["side"] == "right" else -1.0
    return {c["link"]: sign * robot.get_transform(c["link"], "wrist")[:3, 1] for c in doc["contacts"]}


def _angle_deg(a, b):
    a, b = np.asarray(a) / np.linalg.norm(a), np.asarray(b) / np.linalg.norm(b)
    return math.degrees(math.acos(max(-1.0, min(1.0, float(a @ b)))))


def meets_definition(doc: dict, name: str) -> bool:
    """The type's definition, from the document's JSON alone (docs/grasp-types.md)."""
    t = grasp_type(name).to_dict()
    touched: dict[str, set] = {}
    for c in doc["contacts"]:
        link = c["link"]
        part = "palm" if link in PALM else link.split("_")[0]
        segment = link if part == "palm" else ("pad" if link.endswith("_tip") else link.split("_", 1)[1])
        touched.setdefault(part, set()).add(segment)
    for part in (*DIGITS, "palm"):
        rule = t["contacts"].get(part, "none")
        got = touched.get(part, set())
        if (
            (rule in ("pad", "any", "side") and not got)
            or (rule == "pad" and got != {"pad"})
            or (rule == "none" and got)
        ):
            return False
        if rule == "side":
            radial = _radial_by_yourdfpy(doc)
            sides = [
                _angle_deg(c["normal"], radial[c["link"]])
                for c in doc["contacts"]
                if c["link"].startswith(part + "_") and not c["link"].endswith("_tip")
            ]
            if not sides or min(sides) > 45.0:
                return False
    if sum(f in touched for f in DIGITS[1:]) < t["min_fingers"]:
        return False
    abd = doc["q"]["thumb_tm_abd"]
    if (t["thumb"] == "abducted" and abd < math.radians(20)) or (t["thumb"] == "adducted" and abd > math.radians(6)):
        return False
    pads = [c["normal"] for c in doc["contacts"] if c["link"].endswith("_tip") and not c["link"].startswith("thumb")]
    spread = max((_angle_deg(a, b) for a in pads for b in pads), default=0.0)
    if t["arrangement"] == "row":
        return spread <= 40.0
    if t["arrangement"] == "circle":
        return spread >= 45.0
    return True
