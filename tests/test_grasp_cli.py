"""``fivehand analyze`` and ``fivehand paper``: good input, every malformed case, outputs."""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path

import pytest

from fivehand.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "grasps"
GOOD = json.loads((EXAMPLES / "box_tripod.json").read_text())


def _write(tmp_path, data, name="g.json"):
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else json.dumps(data))
    return str(p)


def test_analyze_json_output(tmp_path, capsys):
    assert main(["analyze", str(EXAMPLES / "paper_rectangle.json"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["force_closure"] is True and d["rank"] == 3 and d["status"] == "solved"
    assert d["total_normal_force"] == pytest.approx(3.92, rel=1e-6)
    assert d["normal_forces"][0] == pytest.approx(1.96, rel=1e-6)
    assert d["equilibrium_residual"] < 1e-9 and d["epsilon"] > 0
    assert len(d["forces"]) == 5 and all(len(f) == 2 for f in d["forces"])


def test_analyze_table_and_output_file(tmp_path, capsys):
    out = tmp_path / "a.txt"
    assert main(["analyze", str(EXAMPLES / "box_tripod.json"), "-o", str(out)]) == 0
    text = out.read_text()
    assert "force closure        yes" in text and "total normal force" in text
    assert not list(tmp_path.glob(".*tmp"))


def test_analyze_infeasible_is_reported_not_raised(tmp_path, capsys):
    bad = copy.deepcopy(GOOD)
    bad["max_normal_force"] = 0.2  # far too little to carry 2 N with μ = 0.5
    assert main(["analyze", _write(tmp_path, bad), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "infeasible" and d["reason"] and d["total_normal_force"] is None


def _mutations():
    def drop(key):
        return lambda d: d.pop(key)

    def setv(path, value):
        def f(d):
            obj = d
            for k in path[:-1]:
                obj = obj[k]
            obj[path[-1]] = value

        return f

    return [
        (drop("mu"), "mu"),
        (drop("contacts"), "contacts"),
        (lambda d: d["contacts"][1].pop("normal"), "contacts[1].normal"),
        (setv(["contacts", 0, "normal"], [0, 0, 0]), "contacts[0].normal"),
        (setv(["contacts", 2, "position"], [0.03, 0.0]), "contacts[2].position"),
        (setv(["center"], [0, 0]), "center"),
        (setv(["external_wrench"], [0, 0, -1]), "external_wrench"),
        (setv(["mu"], -0.1), "mu"),
        (setv(["contacts", 3, "mu"], -1), "contacts[3].mu"),
        (setv(["contacts", 0, "position"], [0.0, "a", 0.0]), "contacts[0].position[1]"),
        (setv(["mu"], "high"), "mu"),
        (setv(["friction_edges"], 2), "friction_edges"),
        (setv(["contact_model"], "soft"), "contact_model"),
        (setv(["planar"], "yes"), "planar"),
        (setv(["min_normal_force"], -1.0), "min_normal_force"),
        (setv(["max_normal_force"], 0.05), "max_normal_force"),
        (setv(["torque_length"], 0.0), "torque_length"),
        (setv(["contacts"], []), "contacts"),
        (setv(["spare"], 1), "spare"),
    ]


@pytest.mark.parametrize("mutate, field", _mutations(), ids=[f for _, f in _mutations()])
def test_analyze_malformed_exits_2_naming_field(tmp_path, capsys, mutate, field):
    data = copy.deepcopy(GOOD)
    mutate(data)
    assert main(["analyze", _write(tmp_path, data)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert re.search(rf"(^|\W){re.escape(field)}=", err), err


@pytest.mark.parametrize(
    "text, needle",
    [
        ('{"planar": false, "mu": NaN}', "mu="),
        ("{not json", "not valid JSON"),
        ("[1, 2]", "grasp="),
    ],
)
def test_analyze_nan_and_bad_json(tmp_path, capsys, text, needle):
    if "NaN" in text:
        data = copy.deepcopy(GOOD)
        text = json.dumps(data).replace('"mu": 0.5', '"mu": NaN')
    assert main(["analyze", _write(tmp_path, text)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err


def test_analyze_unreadable_file(tmp_path, capsys):
    assert main(["analyze", str(tmp_path / "missing.json")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "missing.json" in err


def test_paper_writes_report_and_figures(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out)]) == 0
    report = (out / "report.md").read_text()
    for name in ("fig6a_force_vs_angle.png", "fig6b_force_vs_mu.png"):
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    assert "1.96 N per face, 3.92 N in all" in report
    assert "3.920000 N in all, 1.960000 N per face" in report
    assert "## Assumptions" in report
    for f in ("2.087", "0.3922", "0.5295", "0.5687", "0.5883", "0.666", "0.4511", "0.353"):
        assert f"| {f} |" in report
    assert not list(out.glob(".*"))


def test_paper_numbers():
    from fivehand.paper import grasp_examples as paper

    for shape in ("rectangle", "pyramid"):
        res = paper.optimal_forces(shape)
        assert res.solved and res.equilibrium_residual < 1e-9 and res.cone_margin > -1e-8
        assert res.total_normal_force == pytest.approx(3.92, rel=1e-6)
        assert res.normal_forces[0] == pytest.approx(1.96, rel=1e-6)
        chk = paper.check_paper_forces(shape)
        # F1 cos 20° = 1.96 N as the paper says; angles above atan(0.25) = 14.04° leave the cone
        assert chk.forces[0, 0] == pytest.approx(1.96, abs=2e-3)
        assert chk.inside_cone == (False, False, False, True, True)
    for mu in (0.1, 0.25, 0.5, 1.0):
        assert paper.two_face_normal_force(mu) == pytest.approx(0.98 / mu, rel=1e-6)
