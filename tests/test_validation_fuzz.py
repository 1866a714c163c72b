"""Every field of the job, sweep and grasp formats, fuzzed in both its mapping and list forms:
validation either accepts the value or refuses it with one line from fivehand's own error family
(never another exception); an unknown key is refused with the keys allowed there, as the
published JSON Schema lists them."""

from __future__ import annotations

import copy
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fivehand import FivehandError, Grasp
from fivehand.design.sweep import expand_sweep
from fivehand.document.schema import json_schema
from fivehand.synthesis.batch.jobfile import expand_jobs

BASE_JOB = {
    "objects": [
        {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1},
        {"name": "block", "type": "box", "size": [0.05, 0.04, 0.06], "density": 500},
    ],
    "hands": [{"hl": 0.19, "hb": 0.09, "side": "right", "proportions": "paper", "radius_scale": 1.0, "density": 1100}],
    "mu": [0.5, 1.0],
    "grasps": {"kind": "any", "count": 2, "max_attempts": 20},
    "seed": 0,
    "gravity": [0, 0, -9.81],
    "worst_axis": False,
    "simulate": False,
    "tau_max": 1.0,
}
BASE_SWEEP = {
    "hands": {
        "grid": {"hl": [0.17, 0.19], "ratio": [0.42, 0.47]},
        "percentiles": {"sex": ["female", "male"], "p": [5, 50]},
        "explicit": [{"name": "default", "hl": 0.19, "hb": 0.09}],
    },
    "proportions": ["paper"],
    "objects": [{"name": "rectangle", "type": "box", "size": [0.10, 0.05, 0.03], "mass": 0.1}],
    "mu": [0.5, 1.0],
    "seeds": 2,
    "grasps": {"kind": "any", "count": 2, "max_attempts": 10},
    "kinematics": {"grid": 4},
    "grasp_metrics": [],
    "pareto": ["mass_kg", "success_rate"],
    "optimize": {"hl": [0.165, 0.21], "ratio": [0.42, 0.48], "rounds": 1, "points": 3, "reference": "male-p50"},
}
BASE_GRASP = {
    "format": "fivehand-grasp/1",
    "kind": "precision",
    "frame": "wrist",
    "hand": {"hl": 0.19, "hb": 0.09, "side": "right"},
    "q": {"index_pip_flex": 0.3, "thumb_ip_flex": 0.5},
    "object": {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.15},
    "object_pose": {"position": [0.11, -0.015, -0.05], "quaternion_xyzw": [0.0, 0.0, 0.0, 1.0]},
    "mass": 0.15,
    "gravity": [0.0, 0.0, -9.81],
    "mu": 0.8,
    "planar": False,
    "contact_model": "pcwf",
    "friction_edges": 8,
    "tau_max": 1.0,
    "min_normal_force": 0.0,
    "max_normal_force": None,
    "objective": "normal",
    "contacts": [
        {
            "link": "index_tip",
            "position": [0.14, 0.0, -0.04],
            "normal": [-0.55, -0.82, -0.11],
            "force": [-0.09, -0.04, -0.06],
            "loaded": True,
            "mu": 0.7,
        },
        {
            "link": "thumb_tip",
            "position": [0.09, -0.004, -0.035],
            "normal": [0.83, -0.55, -0.05],
            "force": [1.0, -0.4, 0.7],
            "loaded": True,
        },
    ],
    "metrics": {"epsilon": 0.09, "force_closure": True, "n_contacts": 2},
    "provenance": {"fivehand_version": "0.1.0", "created_by": "a test", "seed": 0, "attempt": 1},
}
FORMATS = {
    "job": (BASE_JOB, lambda d: expand_jobs(d, "jobs.yaml")),
    "design": (BASE_SWEEP, lambda d: expand_sweep(d, "sweep.yaml")),
    "grasp": (BASE_GRASP, Grasp.from_dict),
}


def _schema_keys(schema: Any) -> set[str]:
    """Every property name anywhere in a JSON Schema."""
    keys: set[str] = set()
    if isinstance(schema, dict):
        keys |= set(schema.get("properties", {}))
        for v in schema.values():
            keys |= _schema_keys(v)
    elif isinstance(schema, list):
        for v in schema:
            keys |= _schema_keys(v)
    return keys


def _paths(node: Any, path: tuple = ()) -> list[tuple]:
    """Every path to a value inside ``node`` (the root excluded)."""
    out = []
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        out.append(path + (k,))
        out += _paths(v, path + (k,))
    return out


def _get(node: Any, path: tuple) -> Any:
    for k in path:
        node = node[k]
    return node


_text = st.text(alphabet=st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=12)
_values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**25), 10**25),
    st.sampled_from(
        [
            0,
            1,
            -1,
            2,
            3,
            5,
            190,
            0.5,
            1e-9,
            1e9,
            "",
            "any",
            "box",
            "mesh",
            "paper",
            "male-p50",
            True,
            False,
            None,
            [],
            {},
            [0.1],
            [0.17, 0.19],
            {"type": "sphere"},
        ]
    ),
    _text,
    st.booleans(),
    st.none(),
    st.recursive(
        st.integers(-2, 3) | st.floats(-1, 1) | _text,
        lambda s: st.lists(s, max_size=3) | st.dictionaries(_text, s, max_size=2),
        max_leaves=6,
    ),
)
MUTATIONS = ("replace", "delete", "unknown_key", "schema_key", "as_list", "as_mapping")


@st.composite
def mutated(draw, name: str) -> dict:
    base, _ = FORMATS[name]
    doc = copy.deepcopy(base)
    keys = sorted(_schema_keys(json_schema(name)))
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent, key = _get(doc, path[:-1]), path[-1]
        what = draw(st.sampled_from(MUTATIONS))
        if what == "replace":
            parent[key] = draw(_values)
        elif what == "delete":
            del parent[key]
        elif what in ("unknown_key", "schema_key") and isinstance(parent[key], dict):
            parent[key][draw(_text if what == "unknown_key" else st.sampled_from(keys))] = draw(_values)
        elif what == "as_list":  # the mapping form of a field given as the list form, and the other way
            parent[key] = [parent[key]]
        elif what == "as_mapping" and isinstance(parent[key], list) and parent[key]:
            parent[key] = parent[key][0]
    return doc


def _check(name: str, doc: dict) -> None:
    try:
        FORMATS[name][1](doc)
    except FivehandError as exc:
        text = str(exc)
        assert text and "\n" not in text and "Traceback" not in text, text


SETTINGS = settings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


@pytest.mark.parametrize("name", list(FORMATS))
def test_bases_are_valid(name):
    base, check = FORMATS[name]
    check(copy.deepcopy(base))  # raises if the fuzzing starts from an invalid document


@pytest.mark.slow
@SETTINGS
@given(mutated("job"))
def test_fuzzed_job_files_are_accepted_or_refused_cleanly(doc):
    _check("job", doc)


@pytest.mark.slow
@SETTINGS
@given(mutated("design"))
def test_fuzzed_sweep_files_are_accepted_or_refused_cleanly(doc):
    _check("design", doc)


@pytest.mark.slow
@SETTINGS
@given(mutated("grasp"))
def test_fuzzed_grasp_documents_are_accepted_or_refused_cleanly(doc):
    _check("grasp", doc)


def _grasps_keys(schema: dict) -> list[str]:
    """The keys of a grasps entry, as the published JSON Schema of the job file lists them."""
    defs = schema["$defs"]
    (name,) = [n for n in defs if set(defs[n].get("properties", {})) >= {"kind", "count", "max_attempts"}]
    return list(defs[name]["properties"])


@pytest.mark.parametrize("form", ["mapping", "list"])
@pytest.mark.parametrize("name", ["job", "design"])
def test_an_unknown_key_lists_the_keys_allowed(name, form):
    doc = copy.deepcopy(FORMATS[name][0])
    entry = {"style": "tripod", "count": 2}
    doc["grasps"] = entry if form == "mapping" else [entry]
    if name == "design" and form == "list":
        pytest.skip("a design sweep takes one grasps mapping")
    with pytest.raises(FivehandError) as info:
        FORMATS[name][1](doc)
    text = str(info.value)
    where = "grasps.style" if form == "mapping" else "grasps[0].style"
    assert f"{where}='tripod' is invalid: allowed one of the keys " in text, text
    listed = text.split("one of the keys ")[1].split(" (")[0].split(", ")
    assert listed == _grasps_keys(json_schema(name)), text
