"""``fivehand stiffness DOC [--json]``: the grasp stiffness of a grasp document, and its response to a load.

The compliance analysis of :mod:`fivehand.compliance.document` (the conventions:
centre, torque length, contacts, springs) printed as a table or JSON; ``--html``
draws the hand, the object, the compliance ellipsoid at the centre, its
principal directions and the controllable internal forces in one meshcat page.

Spring flags (defaults: the pad model on each link's URDF radius, the servo
gains of the MJCF export as joint springs; ``docs/compliance.md``):

* ``--kq 0.5`` every joint 0.5 N m/rad; ``--kq thumb_ip_flex=0.2,index_dip_flex=inf``
  those joints (the rest keep the default); ``--kq 0.5,thumb_ip_flex=inf`` both;
* ``--ks 5000`` k_n = 5000 N/m at every contact; ``--ks 5000,3000,0.01`` k_n, k_t
  [N/m] and k_theta [N m/rad]; ``--ks 2=8000`` contact 2 only (its index in the
  document, from 0); ``--ks thumb_tip=,1500`` every contact on that link, k_t only.
  A component left out (or empty) keeps the pad model's value. Repeatable; later
  flags override earlier ones;
* ``--pad-modulus PA`` and ``--pad-preload N``: the pad model itself.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

from .._util.errors import InvalidParameter
from .common import add_force_argument, add_quiet_argument, check_output, emit, wrote

if TYPE_CHECKING:
    import numpy as np

    from ..compliance import ComplianceAnalysis, ContactStiffness
    from ..document.grasp import Grasp
    from ..hand import Hand

_KS = "KN[,KT[,KTHETA]] for every contact, or CONTACT=KN[,KT[,KTHETA]] (CONTACT: an index from 0 or a link)"
_KQ = "a number [N m/rad] for every joint and/or joint=value pairs, comma-separated (inf: rigid)"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand stiffness`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "stiffness",
        help="grasp stiffness, compliance ellipsoid and response to a load of a grasp document",
        description="Compliance analysis of a grasp document with hand and q (e.g. one that 'fivehand synthesize' "
        "wrote): the grasp stiffness K about the object's centre of mass, its principal stiffnesses "
        "and directions, stiffness_min, sigma_min_G, isotropy, manipulability volume, internal forces; "
        "with --wrench the object's displacement and the contact-force changes under that load. Every "
        "contact is a spring, loaded or not (--loaded-only drops the unloaded ones). Springs: a "
        "linearised Hertz pad per contact and the hand's servo gains per joint, unless --ks/--kq/--pad-* "
        "say otherwise (docs/compliance.md).",
    )
    p.add_argument("grasp", metavar="DOC.json", help="grasp document with hand and q")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("-o", "--output", default=None, help="write to this file (atomically) instead of stdout")
    p.add_argument("--kq", metavar="SPEC", help=f"joint stiffness: {_KQ}; default the servo gains kp")
    p.add_argument(
        "--ks",
        metavar="SPEC",
        action="append",
        default=[],
        help=f"contact springs: {_KS}; components left out keep the pad model's (repeatable)",
    )
    p.add_argument(
        "--pad-modulus", metavar="PA", default=None, help="Young's modulus of the pad model in Pa (default 1e6)"
    )
    p.add_argument(
        "--pad-preload", metavar="N", default=None, help="preload the pad model is linearised at, in N (default 1)"
    )
    p.add_argument(
        "--contact-model",
        metavar="MODEL",
        default=None,
        help="pcwf | sfc (soft finger: adds a torsional spring); default the document's",
    )
    p.add_argument(
        "--loaded-only",
        action="store_true",
        help="analyse only the contacts that carry load in the stored force solution",
    )
    p.add_argument(
        "--wrench",
        metavar="FX,FY,FZ,MX,MY,MZ",
        default=None,
        help="external wrench on the object about its centre [N, N m], wrist frame: print the "
        "object's displacement and the contact-force changes under it",
    )
    p.add_argument(
        "--html",
        metavar="OUT",
        default=None,
        help="also write a self-contained meshcat page: hand, object, compliance ellipsoid, "
        "principal directions, internal forces",
    )
    add_force_argument(p)
    add_quiet_argument(p)
    p.set_defaults(func=run)


# -- parsing ---------------------------------------------------------------------------------------------------


def _number(name: str, text: str, allow_inf: bool = False) -> float:
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)) or v <= 0:
        raise InvalidParameter(name, text, "a number > 0" + (" or inf" if allow_inf else ""))
    return v


def parse_wrench(text: str) -> list[float]:
    """``"fx,fy,fz,mx,my,mz"`` -> six finite numbers [N, N m]."""
    parts = text.split(",")
    try:
        w = [float(x) for x in parts]
    except ValueError:
        w = []
    if len(w) != 6 or not all(math.isfinite(x) for x in w):
        raise InvalidParameter("--wrench", text, "six finite numbers fx,fy,fz,mx,my,mz [N, N m]")
    return w


def parse_kq(hand: Hand, text: str) -> np.ndarray:
    """``--kq`` as an array (25,) in q order [N m/rad] (see the module doc)."""
    from ..compliance import joint_stiffness

    base, named = None, {}
    for item in (s.strip() for s in text.split(",")):
        if "=" in item:
            joint, value = (s.strip() for s in item.split("=", 1))
            named[joint] = _number(f"--kq {joint}", value, allow_inf=True)
        elif base is None and item:
            base = _number("--kq", item, allow_inf=True)
        else:
            raise InvalidParameter("--kq", text, _KQ)
    kq = joint_stiffness(hand, base).copy()
    if named:
        override = joint_stiffness(hand, named)  # UnknownName lists the joints
        for joint in named:
            kq[hand.q_index[joint]] = override[hand.q_index[joint]]
    return kq


_TARGET = re.compile(r"^\s*([^=]+?)\s*=(.*)$")


def parse_ks(grasp: Grasp, specs: Sequence[str], base: ContactStiffness) -> ContactStiffness:
    """``--ks`` flags applied in order to the pad model's springs ``base`` of every document contact."""
    from ..compliance import ContactStiffness

    values = [list(base.normal), list(base.tangential), list(base.torsional)]
    links = [cast(str, c.link) for c in grasp.contacts]  # a document checked for compliance has every link
    for spec in specs:
        m = _TARGET.match(spec)
        target, rest = (m.group(1), m.group(2)) if m else (None, spec)
        which: Sequence[int]
        if target is None:
            which = range(len(links))
        elif target.isdigit():
            if int(target) >= len(links):
                raise InvalidParameter("--ks", spec, f"a contact index 0..{len(links) - 1}")
            which = [int(target)]
        elif target in links:
            which = [i for i, link in enumerate(links) if link == target]
        else:
            raise InvalidParameter("--ks", spec, f"{_KS}; the document's links are {', '.join(dict.fromkeys(links))}")
        parts = rest.split(",")
        if len(parts) > 3 or not any(s.strip() for s in parts):
            raise InvalidParameter("--ks", spec, _KS)
        for k, s in enumerate(parts):
            if s.strip():
                v = _number(f"--ks {['KN', 'KT', 'KTHETA'][k]}", s.strip())
                for i in which:
                    values[k][i] = v
    return ContactStiffness(*values)  # type: ignore[arg-type]  # lists: ContactStiffness makes them arrays


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand stiffness`` with the parsed ``args``; returns the exit code."""
    from .._util.validation import choice
    from ..compliance import PadModel
    from ..compliance.document import check_document, compliance_report, default_springs, grasp_compliance
    from ..compliance.report_table import compliance_table
    from ..document.grasp import Grasp

    check_output(args.output, args.force)
    check_output(args.html, args.force)
    grasp = Grasp.load(args.grasp)
    check_document(grasp)
    if args.contact_model is not None:
        choice("--contact-model", args.contact_model, ("pcwf", "sfc"))
    wrench = None if args.wrench is None else parse_wrench(args.wrench)
    pad = PadModel(
        **{
            field: _number(flag, value)
            for field, flag, value in (
                ("modulus", "--pad-modulus", args.pad_modulus),
                ("preload", "--pad-preload", args.pad_preload),
            )
            if value is not None
        }
    )
    hand = cast("Hand", grasp.load_hand())  # check_document: the document has a hand
    kq = None if args.kq is None else parse_kq(hand, args.kq)
    ks = parse_ks(grasp, args.ks, default_springs(grasp, pad, hand)) if args.ks else pad
    analysis = grasp_compliance(
        grasp, hand=hand, contact_model=args.contact_model, ks=ks, kq=kq, loaded_only=args.loaded_only
    )
    report = compliance_report(analysis, grasp, hand=hand, wrench=wrench)
    if args.html:
        write_html(args.html, grasp, analysis, args.force)
    emit(json.dumps(report, indent=2) + "\n" if args.json else compliance_table(report), args.output, args.force, args)
    if args.html:
        wrote(args, args.html)
    return 0


def write_html(path: str, grasp: Grasp, analysis: ComplianceAnalysis, force: bool = False) -> None:
    """One self-contained meshcat page (:func:`fivehand.viewer.ellipsoids.show_grasp_compliance`)."""
    from ..viewer import Scene
    from ..viewer.ellipsoids import show_grasp_compliance

    scene = Scene()
    show_grasp_compliance(scene, grasp, analysis)
    scene.save_html(path, force)
