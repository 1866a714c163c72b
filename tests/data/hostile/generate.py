"""Write the hand-made hostile inputs of this folder (run once; the files are committed).

``python tests/data/hostile/generate.py`` rewrites every ``grasp_*.json`` and
``job_*.yaml`` here from ``examples/grasps/box_tripod.json`` and a one-sphere
job file. Names say what fivehand must do: ``*_refuse_*`` exit 2 with one line,
``*_ok_*`` a correct result. Inputs that cannot live in a repository (devices,
FIFOs, a 16 MB mesh, a 50 MB string, symbolic links) are made by the tests.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
BASE = json.loads((HERE.parents[2] / "examples" / "grasps" / "box_tripod.json").read_text())
JOB = """objects:
  - {name: ball, type: sphere, radius: 0.03, mass: 0.1}
mu: 0.5
grasps: {kind: precision, count: 1, max_attempts: 2}
"""


def grasp(name: str, change=None, text: str | None = None) -> None:
    if text is None:
        d = copy.deepcopy(BASE)
        change(d)
        text = json.dumps(d)
    (HERE / f"grasp_{name}.json").write_text(text)


def job(name: str, text: str) -> None:
    (HERE / f"job_{name}.yaml").write_text(text)


def setter(**fields):
    return lambda d: d.update(fields)


def bomb(leaf: str = '"lol"', levels: int = 9) -> str:
    """A YAML "billion laughs": each level lists the previous one 9 times (9^levels leaves in ~1 KB)."""
    text = f"&n0 [{', '.join([leaf] * 9)}]"
    for k in range(1, levels):
        text = f"&n{k} [{text}, " + ", ".join([f"*n{k - 1}"] * 8) + "]"
    return text


def main() -> None:
    for edges, label in ((1000, "1000"), (10**9, "1e9"), (10**20, "1e20"), (2**63, "2pow63")):
        grasp(f"refuse_friction_edges_{label}", setter(friction_edges=edges))
    many = [{"position": [0.03 * (i % 7 - 3) / 3, 0.01 * (i % 5), 0.0], "normal": [1.0, 0.0, 0.1]} for i in range(1000)]
    grasp("refuse_contacts_1000", setter(contacts=many))
    grasp("refuse_mu_401_digits", text=json.dumps(BASE).replace('"mu": 0.5', '"mu": 1' + "0" * 400))
    grasp("refuse_mu_5000_digits", text=json.dumps(BASE).replace('"mu": 0.5', '"mu": 1' + "0" * 4999))
    grasp(
        "refuse_hl_401_digits", text=json.dumps({**BASE, "hand": {"hl": 0}}).replace('"hl": 0', '"hl": 1' + "0" * 400)
    )
    sphere = {"type": "sphere", "radius": 0.03, "mass": 0.1}
    grasp("refuse_sphere_radius_1e300", setter(object={**sphere, "radius": 1e300}))
    grasp("refuse_sphere_radius_1e-300", setter(object={**sphere, "radius": 1e-300}))
    grasp("ok_sphere_object", setter(object=sphere, external_wrench=None, center=None))
    grasp("refuse_deep_nesting", text="[" * 20_000 + "]" * 20_000)
    grasp(
        "refuse_positions_1e306",
        lambda d: [c.update(position=[x * 1e306 for x in c["position"]]) for c in d["contacts"]],
    )
    grasp("ok_normals_1e300", lambda d: [c.update(normal=[x * 1e300 for x in c["normal"]]) for c in d["contacts"]])
    grasp("ok_normals_1e-300", lambda d: [c.update(normal=[x * 1e-300 for x in c["normal"]]) for c in d["contacts"]])
    grasp("refuse_normal_zero", lambda d: d["contacts"][0].update(normal=[0.0, 0.0, 0.0]))
    grasp("refuse_key_newline", lambda d: d.update({"contacts\nTraceback (most recent call last):\n  File": 1}))
    grasp("refuse_value_escape_codes", setter(contact_model="\x1b[2J\x1b[31mpwned\r\nTraceback"))
    grasp("refuse_torque_length_1e-13", setter(torque_length=1e-13))
    grasp("refuse_mu_1e10", setter(mu=1e10))
    grasp("refuse_center_1e7", setter(center=[1e7, 0.0, 0.0]))
    grasp("refuse_force_1e200", setter(external_wrench=[0.0, 0.0, -1e200, 0.0, 0.0, 0.0]))
    grasp("refuse_nan", text=json.dumps(BASE).replace('"mu": 0.5', '"mu": NaN'))
    grasp("refuse_infinity", text=json.dumps(BASE).replace('"mu": 0.5', '"mu": Infinity'))
    grasp("refuse_bool_as_number", setter(mu=True))
    grasp("refuse_mesh_nul_path", setter(object={"type": "mesh", "path": "part\u0000.stl", "mass": 0.1}))
    (HERE / "grasp_refuse_not_utf8.json").write_bytes(b'{"mu": "\xff"}')
    grasp("ok_fpc_no_wrench", setter(contact_model="fpc", external_wrench=None))

    job(
        "refuse_alias_bomb_objects",
        f"objects: {bomb('{name: ball, type: sphere, radius: 0.03, mass: 0.1}')}\nmu: 0.5\n",
    )
    job("refuse_alias_bomb_name", JOB.replace("name: ball", f"name: {bomb()}"))
    job("refuse_alias_bomb_radius", JOB.replace("radius: 0.03", f"radius: {bomb('0.03')}"))
    job("refuse_alias_bomb_hands", JOB + f"hands: {bomb('{hl: 0.19, hb: 0.09}')}\n")
    job("refuse_alias_bomb_tau_max", JOB + f"tau_max: {bomb('1.0')}\n")
    job("refuse_alias_bomb_gravity", JOB + f"gravity: {bomb('0.0')}\n")
    lines = ["base0: &m0 {k0: 0}"] + [f"base{i}: &m{i} {{<<: *m{i - 1}, k{i}: {i}}}" for i in range(1, 3000)]
    job("refuse_merge_key_bomb", JOB + "\n".join(lines) + "\n")
    job("refuse_alias_cycle", JOB + "gravity: &g [0.0, 0.0, *g]\n")
    job("refuse_deep_nesting", JOB.replace("mu: 0.5", "mu: " + "[" * 5000 + "0.5" + "]" * 5000))
    job("refuse_hl_401_digits", JOB + "hands: [{hl: 1" + "0" * 400 + ", hb: 0.09}]\n")
    job("refuse_mu_5000_digits", JOB.replace("mu: 0.5", "mu: 1" + "0" * 4999))
    job("refuse_radius_1e300", JOB.replace("radius: 0.03", "radius: 1.0e+300"))
    job("refuse_radius_1e-300", JOB.replace("radius: 0.03", "radius: 1.0e-300"))
    job("refuse_python_object_tag", JOB + "seed: !!python/object/apply:os.system ['echo pwned']\n")
    job("refuse_unknown_key", JOB + "sede: 3\n")
    job("refuse_key_newline", JOB + '"seed\\nTraceback (most recent call last):": 1\n')
    job(
        "refuse_mesh_nul_path",
        JOB.replace(
            "{name: ball, type: sphere, radius: 0.03, mass: 0.1}",
            '{name: part, type: mesh, path: "meshes/\\0part.stl", mass: 0.1}',
        ),
    )
    hands = ", ".join(f"{{hl: {0.15 + i * 0.0003:.4f}, hb: 0.07}}" for i in range(101))
    mus = ", ".join(f"{0.01 * i:.2f}" for i in range(100))
    job("refuse_too_many_jobs", JOB.replace("mu: 0.5", f"mu: [{mus}]") + f"hands: [{hands}]\n")
    job("refuse_count_1e9", JOB.replace("count: 1", "count: 1000000000"))
    job("refuse_friction_1e10", JOB.replace("mu: 0.5", "mu: 1.0e+10"))


if __name__ == "__main__":
    main()
