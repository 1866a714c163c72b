"""``synthesize(job)``: verified, ranked grasps of one object by one hand.

For attempt k = 0, 1, … (up to ``job.max_attempts``, stopping at
``job.count`` grasps, or at ``job.best_of`` when set, of which the best
``job.count`` are kept) a generator of :mod:`.candidates` proposes
``(q, object pose)`` from the random stream ``default_rng([job.seed, k])``:
precision for ``kind="precision"``, power for ``"power"``, alternating for
``"any"``; for a ``job.grasp_type``, the type's generator (:mod:`fivehand.grasp_types`), from
``default_rng([job.seed, k, feix])``, and a grasp is kept only when it meets the type's definition
(:func:`fivehand.grasp_types.type_mismatch`; rejected as ``type_<reason>``), its document
recording ``grasp_type``. ``grasp_type="all"`` searches every type that applies to the object
in turn, ``job.count`` grasps (and ``job.max_attempts`` attempts) each.
:func:`.verify.verify_grasp` checks it from scratch; a grasp is kept when it passes,
its kind is the one asked for (or ``"any"``), and it
differs from those already kept. Its execution plan
(:func:`fivehand.execution.plan_grasp`: pregrasp, grasp and squeeze servo
targets) is computed and checked with the compliant model; with
``job.plan_check`` (the default) a grasp whose plan is not predicted to hold
under every test load is rejected as ``plan_not_held``, and every document
carries its plan and the predicted margins (``plan_margin_<load>``,
``plan_margin``, ``plan_torque_ratio``, ``plan_translation``, ``plan_rotation``,
``plan_holds``, ``plan_contacts``, ``squeeze_normal_force``, ``pregrasp_clearance``).
With ``job.simulate`` the MuJoCo hold test (:func:`fivehand.sim.hold_test`) is the
last check: the grasp must hold along the job's gravity (with ``worst_axis``, along all
six axes), and its metrics gain ``sim_hold_gravity`` and ``sim_hold_6``; a grasp that does not hold is
rejected as ``sim_not_held``. Forces and metrics are rounded to
:data:`DECIMALS` decimals so that a seed repeats bit for bit. Grasps are ranked by
:func:`.score.grasp_score` (documented in :mod:`.score`), ties in order found.
Each grasp also records ``stiffness_min`` [N/m] and ``sigma_min_G``
(:func:`fivehand.compliance.document.compliance_columns`: default springs, every
contact, about the object's COM, torques over its max radius).

Before any attempt the object's width is compared with the hand's pad gap
(the largest gap between the thumb's pad and another fingertip pad over the
fingertip clouds, :attr:`.hand_model.SynthesisHand.pad_gap`); a wider object
gets no grasps and the reason says so. Otherwise,
when fewer grasps than wanted were found, the reason counts the rejections.

Module-level and picklable: the hand is built once per process
(:func:`.hand_model.synthesis_hand`, cached by its parameters).
"""

from __future__ import annotations

import functools
import time
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import Any, cast

import numpy as np
import pinocchio as pin
from threadpoolctl import ThreadpoolController

from ..compliance.document import compliance_columns
from ..document.grasp import Grasp, GraspContact
from ..execution.plan import plan_squeeze, with_pregrasp
from ..grasp_types import GraspType, grasp_type, grasp_types, shape_class, type_mismatch
from ..grasp_types.sides import radial_directions
from ..objects.base import SurfaceSamples
from .candidates import Candidate, own_extents, power_candidate, precision_candidate, side_candidate
from .hand_model import SynthesisHand, synthesis_hand
from .job import SynthesisJob, SynthesisResult
from .object_model import ObjectModel, object_model
from .score import grasp_score
from .verify import CONTACT_MODEL, FRICTION_EDGES, contact_epsilon, verify_grasp

#: Object surface samples used to choose contact points.
SURFACE_SAMPLES = 512
#: Forces and metrics are rounded to this many decimals (one BLAS thread makes
#: them repeat; the rounding hides the last bits).
DECIMALS = 12
#: Two grasps whose q differ by less than this [rad] (max-norm) are the same.
DUPLICATE_Q = 1e-3


def synthesize(job: SynthesisJob) -> SynthesisResult:
    """Run one :class:`~fivehand.synthesis.job.SynthesisJob` (see the module doc).

    BLAS runs on one thread meanwhile (restored afterwards): multi-threaded
    OpenBLAS sums change their last bits from run to run, which the force QP
    amplifies to ~1e-12 N, and a seed must repeat bit for bit. Jobs run one
    per core anyway (processes, not threads).
    """
    if not isinstance(job, SynthesisJob):
        from .._util.errors import InvalidParameter

        raise InvalidParameter("job", job, "a fivehand.synthesis.SynthesisJob")
    with _thread_pools().limit(limits=1, user_api="blas"):
        return _synthesize(job)


@functools.cache
def _thread_pools() -> ThreadpoolController:
    """The process's thread-pool libraries (BLAS among them), searched for once per process.

    numpy's and scipy's OpenBLAS are loaded when fivehand is imported, before the first call; forked
    processes inherit them with the controller.
    """
    return ThreadpoolController()


def warm_up(jobs: Iterable[SynthesisJob]) -> None:
    """Build, once per process, what the first call of :func:`synthesize` on ``jobs`` would.

    That is the synthesis hand of every distinct hand, the squeeze QP's solver module and, for
    ``simulate`` jobs, MuJoCo and the hold scene's hand text of every (hand, tau_max, mu)
    (:func:`fivehand.sim.scene.warm_up`). All are cached per process, so that processes forked
    afterwards inherit them (:func:`fivehand.synthesis.batch.runner.run_jobs` calls it).
    """
    jobs = tuple(jobs)
    for params in dict.fromkeys(job.hand for job in jobs):
        synthesis_hand(params)
    import proxsuite  # noqa: F401  (imported on the first squeeze otherwise)

    if any(job.simulate for job in jobs):
        from ..sim.scene import warm_up as warm_up_scenes

        warm_up_scenes((job.hand, job.tau_max, job.mu) for job in jobs if job.simulate)


def _synthesize(job: SynthesisJob) -> SynthesisResult:
    t0 = time.perf_counter()
    om = object_model(job.object_spec)
    sh = synthesis_hand(job.hand)
    width = om.min_width()
    reason: str | None
    if width > sh.pad_gap:
        reason = (
            f"object wider than the hand's pad gap ({100 * width:.1f} cm > {100 * sh.pad_gap:.1f} cm): "
            "its thinnest width exceeds the largest gap between the thumb's pad and another fingertip pad"
        )
        return SynthesisResult(job, (), 0, time.perf_counter() - t0, reason)
    if job.simulate:  # a mesh the hold test cannot model: the job ends with the reason (jobs.csv)
        from ..sim.pieces import sim_model_error

        unmodelled = sim_model_error(om.obj)
        if unmodelled is not None:
            return SynthesisResult(job, (), 0, time.perf_counter() - t0, f"hold test: {unmodelled}")
    samples = om.obj.surface_points(SURFACE_SAMPLES, seed=job.seed)
    data = sh.hand.model.createData()
    gdata = pin.GeometryData(sh.hand.collision_model)
    types: list[GraspType | None] = [None]
    if job.grasp_type is not None:
        types = list(job_grasp_types(job, om))
        if not types:
            shape, w = shape_class(own_extents(om))
            reason = f"no grasp type applies to a {shape} object {100 * w:.1f} cm wide (fivehand types)"
            return SynthesisResult(job, (), 0, time.perf_counter() - t0, reason)
    grasps: list[Grasp] = []
    rejected: Counter = Counter()
    attempts = n_verified = 0
    for gtype in types:
        found, n = _search(job, sh, om, samples, data, gdata, gtype, rejected)
        attempts += n
        n_verified += len(found)
        found.sort(key=lambda e: (-e[0], e[1]))
        grasps.extend(g for _, _, g in found[: job.count])
    wanted = job.count * len(types)
    reason = None
    if len(grasps) < wanted:
        counts = ", ".join(f"{name} {n}" for name, n in sorted(rejected.items(), key=lambda e: (-e[1], e[0])))
        reason = f"found {len(grasps)} of {wanted} grasps in {attempts} attempts" + (
            f"; rejected: {counts}" if counts else ""
        )
    return SynthesisResult(job, tuple(grasps), attempts, time.perf_counter() - t0, reason, n_verified)


def job_grasp_types(job: SynthesisJob, om: ObjectModel) -> tuple[GraspType, ...]:
    """The grasp types a typed job asks for: its one type, or every type that applies to the object."""
    if job.grasp_type != "all":
        return (grasp_type(cast(str, job.grasp_type)),)
    shape, width = shape_class(own_extents(om))
    return tuple(t for t in grasp_types().values() if t.applies_to(shape, width, job.hand.hl))


def _search(
    job: SynthesisJob,
    sh: SynthesisHand,
    om: ObjectModel,
    samples: SurfaceSamples,
    data: pin.Data,
    gdata: pin.GeometryData,
    gtype: GraspType | None,
    rejected: Counter,
) -> tuple[list[tuple[float, int, Grasp]], int]:
    """The verified grasps (score, attempt, document) of one search, and its attempts; counts rejections."""
    found: list[tuple[float, int, Grasp]] = []
    attempts = 0
    tm = sh.hand.q_index["thumb_tm_abd"]
    for k in range(job.max_attempts):
        if len(found) >= job.search_count:
            break
        attempts += 1
        rng = np.random.default_rng([job.seed, k] if gtype is None else [job.seed, k, gtype.feix])
        if gtype is not None:
            kind = gtype.kind
        else:
            kind = job.kind if job.kind != "any" else ("precision" if k % 2 == 0 else "power")
        if gtype is not None and gtype.generator == "pads":
            cand = precision_candidate(sh, om, samples, rng, data, gtype)
        elif gtype is not None and gtype.generator == "side":
            cand = side_candidate(sh, om, samples, rng, data, gtype)
        elif gtype is not None:
            cand = power_candidate(sh, om, samples, rng, data, gdata, gtype)
        elif kind == "precision":
            cand = precision_candidate(sh, om, samples, rng, data)
        else:
            cand = power_candidate(sh, om, samples, rng, data, gdata)
        if not isinstance(cand, Candidate):
            rejected[cand.reason] += 1
            continue
        v = verify_grasp(
            sh,
            om,
            cand.q,
            cand.object_pose,
            job.mu,
            job.gravity,
            job.tau_max,
            samples,
            job.worst_axis,
            data,
            gdata,
            epsilon=False,
        )
        if not v.ok:
            rejected[v.reason] += 1
            continue
        if (gtype is not None or job.kind != "any") and v.kind != kind:
            rejected[f"kind_{v.kind}"] += 1
            continue
        if gtype is not None:
            links = [str(c.link) for c in v.contacts]
            normals = np.array([c.normal for c in v.contacts], dtype=float)
            pin.forwardKinematics(sh.hand.model, data, cand.q)
            radial = radial_directions(sh.hand, data, links)
            mismatch = type_mismatch(gtype, links, normals, float(cand.q[tm]), radial)
            if mismatch is not None:
                rejected[f"type_{mismatch}"] += 1
                continue
        if any(g.kind == v.kind and np.max(np.abs(g.q - cand.q)) < DUPLICATE_Q for _, _, g in found):
            rejected["duplicate"] += 1
            continue
        # a verified grasp's contacts carry their forces
        contacts = tuple(
            GraspContact(c.link, c.position, c.normal, np.round(cast(np.ndarray, c.force), DECIMALS))
            for c in v.contacts
        )
        doc = _document(job, om.mass, v.kind, cand, contacts, {}, k, getattr(om.obj, "repairs", ()))
        # the plan check before the metrics that only rank (epsilon, the compliance columns)
        squeeze = plan_squeeze(doc, sh, first_failure=job.plan_check)
        if job.plan_check and not squeeze.prediction.holds:
            rejected["plan_not_held"] += 1
            continue
        planned = with_pregrasp(squeeze, doc, sh, om, gdata)
        T = cand.object_pose  # epsilon, stiffness_min, sigma_min_G about the object's COM, torques / its max radius
        com = T[:3, :3] @ om.com + T[:3, 3]
        measured = {"epsilon": contact_epsilon(v.contacts, job.mu, com, om.max_radius), **v.metrics}
        metrics = {name: round(float(x), DECIMALS) for name, x in measured.items()}
        metrics["score"] = round(grasp_score(metrics), DECIMALS)
        columns = compliance_columns(sh.hand, cand.q, v.contacts, com, om.max_radius, CONTACT_MODEL)
        metrics.update({name: round(x, DECIMALS) for name, x in columns.items()})
        if gtype is not None:
            doc = replace(doc, grasp_type=gtype.name)
        doc = replace(
            doc,
            plan=planned.plan,
            metrics={
                **metrics,
                **{
                    name: (x if isinstance(x, bool | int) else round(float(x), DECIMALS))
                    for name, x in planned.metrics().items()
                },
            },
        )
        if job.simulate:
            held = _simulated_hold(doc, job.worst_axis)
            if held is None:
                rejected["sim_not_held"] += 1
                continue
            doc = replace(doc, metrics={**doc.metrics, **held})
        found.append((metrics["score"], k, doc))
    return found, attempts


def _simulated_hold(doc: Grasp, worst_axis: bool) -> dict | None:
    """The hold-test metrics of ``doc``, or None when it does not hold as the job asks.

    The run along gravity first: most grasps that fail, fail there, for a sixth of the cost.
    """
    from ..sim import build_scene, hold_test_gravity_first

    result = hold_test_gravity_first(build_scene(doc))
    if result is None:
        return None
    ok = result.held_all if worst_axis else result.held_gravity is not False
    return result.metrics() if ok else None


def _document(
    job: SynthesisJob,
    mass: float,
    kind: str | None,
    cand: Candidate,
    contacts: tuple[GraspContact, ...],
    metrics: Mapping[str, Any],
    attempt: int,
    repairs: Sequence[str] = (),
) -> Grasp:
    """The grasp document of a verified candidate: everything the checks used, and where it came from."""
    from .. import __version__

    return Grasp(
        contacts=contacts,
        hand=job.hand,
        q=cand.q.copy(),
        object=job.object_spec,
        object_pose=cand.object_pose,
        mass=mass,
        gravity=np.asarray(job.gravity, dtype=float),
        mu=job.mu,
        contact_model=CONTACT_MODEL,
        friction_edges=FRICTION_EDGES,
        tau_max=job.tau_max,
        objective="normal",
        kind=kind,
        metrics=metrics,
        provenance={
            "fivehand_version": __version__,
            "created_by": "fivehand.synthesis.synthesize",
            "job_id": job.job_id,
            "seed": job.seed,
            "attempt": attempt,
            **({"mesh_repairs": list(repairs)} if repairs else {}),
        },
    )
