"""``fivehand view``: HTML export, bad input, and the server mode on 127.0.0.1."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import urllib.request

import pytest

from fivehand import cli

#: Run the CLI with just this issue's commands, so these tests do not depend
#: on sub-commands still being written elsewhere.
PRELUDE = "import sys, fivehand.cli as c; c.COMMANDS = ('view',); sys.exit(c.main(sys.argv[1:]))"


@pytest.fixture
def run(monkeypatch):
    monkeypatch.setattr(cli, "COMMANDS", ("view",))
    return lambda *argv: cli.main(list(argv))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_html_writes_one_self_contained_page(run, tmp_path, capsys):
    out = tmp_path / "fist.html"
    assert run("view", "--pose", "fist", "--workspace", "--html", str(out)) == 0
    page = out.read_text()
    assert page.lstrip().startswith("<!DOCTYPE html>") and "<script src" not in page
    assert page.count("handle_command") > 66  # hand geometries and their placements
    assert f"wrote {out}" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["fist.html"]  # no temp file left


GRASP = {
    "format": "fivehand-grasp/1",
    "hand": {"hl": 0.19, "hb": 0.09},
    "q": {},
    "mu": 0.5,
    "object": {"type": "box", "size": [0.04, 0.04, 0.04], "mass": 0.1},
    "object_pose": {"position": [0.12, 0, -0.04], "quaternion_xyzw": [0, 0, 0, 1]},
    "contacts": [{"link": "index_tip", "position": [0.12, 0, -0.02], "normal": [0, 0, -1], "force": [0, 0, -2]}],
}


def test_grasp_file_object_and_contacts_reach_the_page(run, tmp_path):
    grasp = tmp_path / "g.json"
    grasp.write_text(json.dumps(GRASP))
    plain, with_grasp = tmp_path / "plain.html", tmp_path / "grasp.html"
    assert run("view", "--html", str(plain)) == 0
    assert run("view", "--grasp", str(grasp), "--html", str(with_grasp)) == 0
    # object, contact sphere, shaft, head, cone: 5 objects + 5 placements more
    assert with_grasp.read_text().count("handle_command") == plain.read_text().count("handle_command") + 10


def test_the_document_hand_is_drawn_and_disagreeing_flags_exit_2(run, tmp_path, capsys):
    from fivehand import Grasp, HandParameters
    from fivehand.cli.view_cmd import build_scene, view_hand_parameters

    grasp = tmp_path / "g.json"
    grasp.write_text(json.dumps({**GRASP, "hand": {"hl": 0.17, "hb": 0.08, "side": "left"}}))
    args = cli.build_parser().parse_args(["view", "--grasp", str(grasp)])
    assert view_hand_parameters(args, Grasp.load(grasp)) == HandParameters(0.17, 0.08, "left")
    args = cli.build_parser().parse_args(["view", "--grasp", str(grasp), "--hl", "0.170", "--side", "left"])
    assert view_hand_parameters(args, Grasp.load(grasp)) == HandParameters(0.17, 0.08, "left")  # agreeing flags
    assert build_scene(args).hand_viz.model.nq == 25
    for flags, message in (
        (["--hl", "0.19"], "--hl=0.19 is invalid: allowed 0.17, the hand of"),
        (["--side", "right"], "--side='right' is invalid: allowed 'left', the hand of"),
    ):
        assert run("view", "--grasp", str(grasp), *flags, "--html", str(tmp_path / "o.html")) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and message in err and str(grasp) in err, err
    assert not (tmp_path / "o.html").exists()


@pytest.mark.parametrize(
    "option, content, message",
    [
        ("--q", None, "cannot read"),
        ("--grasp", None, "cannot read"),
        ("--q", "{", "not valid JSON"),
        ("--grasp", "{", "not valid JSON"),
        ("--q", "[0.1, 0.2]", "a bare list is ambiguous"),
        ("--grasp", "[0.1, 0.2]", "grasp=[0.1, 0.2] is invalid: allowed an object"),
        ("--grasp", json.dumps({**GRASP, "q": [0.1, 0.2], "order": ["index_mcp_flex"]}), "len(q)=2"),
        (
            "--q",
            json.dumps({"q": {"index_pip_flex": -0.5}}),
            "index_pip_flex=-0.5 is invalid: allowed [0, 1.91986] rad",
        ),
        ("--grasp", json.dumps({**GRASP, "q": {"index_pip_flex": -0.5}}), "q.index_pip_flex=-0.5 is invalid"),
        ("--grasp", json.dumps({**GRASP, "object": {"type": "cone"}}), "object.type='cone'"),
        ("--grasp", json.dumps({**GRASP, "contacts": [{"position": [0, 0]}]}), "contacts[0].normal='<missing>'"),
        (
            "--grasp",
            json.dumps({**GRASP, "contacts": [{"position": [0, 0], "normal": [1, 0]}]}),
            "contacts[0].position=[0.0, 0.0] is invalid: allowed 3 numbers",
        ),
        (
            "--grasp",
            json.dumps({**GRASP, "contacts": [{**GRASP["contacts"][0], "loaded": False}]}),
            "contacts[0].loaded=False is invalid",
        ),
        (
            "--grasp",
            json.dumps({"q": [0.0] * 25, "contacts_frame": "wrist", "contacts": []}),
            "grasp file of an older fivehand",
        ),
    ],
)
def test_bad_files_exit_2_with_one_line_and_no_output(run, tmp_path, capsys, option, content, message):
    path = tmp_path / "in.json"
    if content is not None:
        path.write_text(content)
    out = tmp_path / "out.html"
    assert run("view", option, str(path), "--html", str(out)) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("fivehand view: error: ") and message in err and str(path) in err, err
    assert len(err.splitlines()) == 1
    assert not out.exists()


def test_bad_pose_and_bad_output_directory_exit_2(run, tmp_path, capsys):
    assert run("view", "--pose", "wave", "--html", str(tmp_path / "a.html")) == 2
    assert "unknown pose 'wave'" in capsys.readouterr().err
    assert run("view", "--html", str(tmp_path / "missing" / "a.html")) == 2
    assert "does not exist" in capsys.readouterr().err


def _other_addresses() -> list[str]:
    """This machine's non-loopback IPv4 addresses (the outgoing one; no packet is sent)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("10.254.254.254", 1))
        except OSError:
            return []
        addr = s.getsockname()[0]
    return [] if addr.startswith("127.") or addr == "0.0.0.0" else [addr]


def _serve(*argv) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-c", PRELUDE, "view", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    proc.stdout.close()
    proc.stderr.close()


def test_server_binds_127_0_0_1_serves_the_viewer_and_stops_on_ctrl_c():
    port = free_port()
    proc = _serve("--pose", "pinch", "--port", str(port))
    try:
        line = proc.stdout.readline()  # blocks until the server is up (or exits)
        assert f"http://127.0.0.1:{port}/static/" in line, (line, proc.stderr.read() if proc.poll() else "")
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/static/", timeout=10) as resp:
            assert resp.status == 200 and b"MeshCat" in resp.read()
        # Nothing listens on the other interfaces of this machine.
        for addr in _other_addresses():
            with socket.socket() as s, pytest.raises(OSError):
                s.settimeout(2)
                s.connect((addr, port))
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=10) == 0
    finally:
        _stop(proc)


def test_port_in_use_exits_2():
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        proc = _serve("--port", str(port))
        try:
            assert proc.wait(timeout=60) == 2
            err = proc.stderr.read().strip()
            assert err == f"fivehand view: error: cannot serve on 127.0.0.1:{port}: Address already in use"
        finally:
            _stop(proc)
