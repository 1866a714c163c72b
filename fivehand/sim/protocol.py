"""The hold test: does a grasp hold its object in MuJoCo, pulled along each axis?

Modelled on the MuJoCo evaluation of DexGraspBench / BODex
(JYChen18/DexGraspBench: ``src/task/eval_func/fc_mocap.py``,
``config/task/eval.yaml``). For each of the six directions +x, -x, +y, -y,
+z, -z of the wrist frame (the hand is fixed, so this is relative to the hand):

The servo targets are those of the document's execution plan
(:mod:`fivehand.execution`): the test executes the plan and never a squeeze of
its own.

1. **reset**: the hand at the plan's pregrasp, the object at its pose, at
   rest, servos aimed at the pregrasp (:meth:`~.scene.HoldScene.reset`);
2. **approach**: the servo targets go from the pregrasp to the grasp (the
   document's q) in ``approach_stages`` equal steps over ``approach_time``;
3. **squeeze**: they go from the grasp to the plan's squeeze in
   ``close_stages`` equal steps over ``close_time`` (DexGraspBench: 10 stages
   of 10 steps of 4 ms, 0.4 s). Through the approach and the squeeze a weld
   holds the object where the document puts it: with gravity off and nothing
   else touching it, a free object would drift from the first finger that
   arrives before the others press (a hand closes on an object that rests
   somewhere, or is handed over);
4. **release and settle**: the weld lets go; ``settle_time`` (0.1 s) with no
   load, for the grip to find its balance;
5. **pull**: a constant force ``load_factor`` x the object's weight
   (``m |g|``, with the document's gravity) along the direction, at the object's
   COM, for ``pull_time`` (2 s). DexGraspBench pulls with 10 m/s^2 x m,
   1.02 weights at 9.81 m/s^2; fivehand pulls with the weight itself, the
   load the synthesiser verified.

Every ``check_every`` (0.05 s) of the pull and at its end the object's pose is
compared with its pose in the document: the run **holds** when the COM has
moved less than 2 cm and the object has turned less than 15 deg at every
check (:class:`~.result.Thresholds`); a run that fails stops there
(DexGraspBench stops early too). DexGraspBench's thresholds are 5 cm and
15 deg; the 2 cm here is stricter. The turn is the angle of R R0^T.

A run also ends, held, once the object **has come to rest** in the grip: from
the ``rest_checks``-th check on, when it moved less than ``rest_speed`` x
``check_every`` and turned less than ``rest_turn_rate`` x ``check_every``
since the check before, and at those rates it would stay within the
thresholds for the rest of the pull. A constant pull on a grip that no longer
moves decides the run; the rule (0.05 s checks, 2 mm/s, 0.02 rad/s) is the
one measured against full pulls (``bench/README.md``, "MuJoCo hold test").
``rest_speed=None`` pulls for the whole ``pull_time``.

Steps 1-4 are the same for every direction, so they run once: each pull
starts from the settled state (kept by ``mujoco.mj_getState`` and set again
with ``mj_setState``, everything ``mj_step`` integrates). MuJoCo on one thread
repeats a run bit for bit, so this gives the verdicts of seven separate runs
at the cost of one close and seven pulls.

The test reports the count of axes held out of 6 and the hold along the
job's own gravity (one of the six when it lies along an axis, else a
seventh pull). Nothing in it is random: the same document gives the same
result.

:meth:`HoldProtocol.dexgraspbench` and :meth:`~.physics.PhysicsSettings.dexgraspbench`
are DexGraspBench's own settings (a pull of 10 m/s^2 x m, thresholds 5 cm /
15 deg, condim 4 with torsional friction), for rates that stand beside its
published ones.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from .._util.validation import number_in_range
from .engine import mujoco_module
from .physics import PhysicsSettings
from .result import AXES, AXIS_LABELS, DirectionHold, HoldResult, Thresholds, Trajectory, _TrajectoryRecorder
from .scene import HoldScene, build_scene

if TYPE_CHECKING:
    import mujoco

    from ..document.grasp import Grasp

#: Gravity [m/s^2] that sizes the pull of a grasp without gravity.
STANDARD_GRAVITY = 9.81


@dataclass(frozen=True)
class HoldProtocol:
    """The hold test's parameters (see the module doc).

    Attributes:
        load_factor: Pull = load_factor x ``m |g|`` [-], > 0.
        approach_time: Duration of the approach, pregrasp to grasp [s].
        approach_stages: Equal steps of the servo targets from the pregrasp to the grasp.
        close_time: Duration of the squeeze, grasp to squeeze targets [s].
        close_stages: Equal steps of the servo targets from the grasp to the squeeze.
        settle_time: Time between the release of the object and the pull [s].
        pull_time: Duration of the pull [s].
        check_every: Interval between pose checks during the pull [s].
        thresholds: When a run holds.
        rest_speed: The object is at rest below this speed [m/s] between two checks (module
            doc); None: never stop a held run early.
        rest_turn_rate: ... and below this turn rate [rad/s].
        rest_checks: The earliest check at which a run may end at rest (>= 2).
    """

    load_factor: float = 1.0
    approach_time: float = 0.2
    approach_stages: int = 5
    close_time: float = 0.4
    close_stages: int = 10
    settle_time: float = 0.1
    pull_time: float = 2.0
    check_every: float = 0.05
    thresholds: Thresholds = Thresholds()
    rest_speed: float | None = 2e-3
    rest_turn_rate: float = 2e-2
    rest_checks: int = 2

    def __post_init__(self) -> None:
        number_in_range("load_factor", self.load_factor, 0.0, 100.0, lo_open=True)
        number_in_range("approach_time", self.approach_time, 0.0, 10.0, "s")
        number_in_range("close_time", self.close_time, 0.0, 10.0, "s")
        for name in ("approach_stages", "close_stages"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 1000:
                raise InvalidParameter(name, v, "an integer in [1, 1000]")
        number_in_range("settle_time", self.settle_time, 0.0, 10.0, "s")
        number_in_range("pull_time", self.pull_time, 0.0, 60.0, "s", lo_open=True)
        number_in_range("check_every", self.check_every, 0.0, self.pull_time, "s", lo_open=True)
        if not isinstance(self.thresholds, Thresholds):
            raise InvalidParameter("thresholds", self.thresholds, "a fivehand.sim.Thresholds")
        if self.rest_speed is not None:
            number_in_range("rest_speed", self.rest_speed, 0.0, 1.0, "m/s", lo_open=True)
        number_in_range("rest_turn_rate", self.rest_turn_rate, 0.0, 10.0, "rad/s", lo_open=True)
        if (
            isinstance(self.rest_checks, bool)
            or not isinstance(self.rest_checks, int)
            or not 2 <= self.rest_checks <= 10000
        ):
            raise InvalidParameter("rest_checks", self.rest_checks, "an integer in [2, 10000]")

    @classmethod
    def dexgraspbench(cls, gravity: float = STANDARD_GRAVITY) -> HoldProtocol:
        """DexGraspBench's pull and thresholds (``config/task/eval.yaml``).

        A force of 10 m/s^2 x m (``load_factor`` ``10 / |g|`` for a grasp whose gravity is
        ``gravity`` [m/s^2]) for 2 s, held while the object moves < 5 cm and turns < 15 deg.
        """
        number_in_range("gravity", gravity, 0.0, 1e3, "m/s^2", lo_open=True)
        return cls(load_factor=10.0 / gravity, thresholds=Thresholds(translation=0.05, rotation=math.radians(15.0)))

    def as_dict(self) -> dict:
        """The protocol as a JSON-ready dict (``max_rotation_deg`` in degrees)."""
        return {
            "directions": list(AXIS_LABELS),
            "load_factor": self.load_factor,
            "approach_time": self.approach_time,
            "approach_stages": self.approach_stages,
            "close_time": self.close_time,
            "close_stages": self.close_stages,
            "settle_time": self.settle_time,
            "pull_time": self.pull_time,
            "check_every": self.check_every,
            "max_translation": self.thresholds.translation,
            "max_rotation_deg": math.degrees(self.thresholds.rotation),
            "rest_speed": self.rest_speed,
            "rest_turn_rate": self.rest_turn_rate,
            "rest_checks": self.rest_checks,
        }


def pose_change(p0: npt.ArrayLike, R0: npt.ArrayLike, p: npt.ArrayLike, R: npt.ArrayLike) -> tuple[float, float]:
    """``(|p - p0| [m], angle of R R0^T [rad])`` between two poses (positions (3,), rotations (3, 3))."""
    rel = np.asarray(R) @ np.asarray(R0).T
    cos = 0.5 * (np.trace(rel) - 1.0)
    sin = 0.5 * np.linalg.norm([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    return float(np.linalg.norm(np.asarray(p) - np.asarray(p0))), float(math.atan2(sin, cos))


def hold_test(
    grasp: Grasp | HoldScene,
    protocol: HoldProtocol | None = None,
    physics: PhysicsSettings | None = None,
    record_fps: float | None = None,
) -> HoldResult:
    """Run the hold test on a grasp document (see the module doc).

    Args:
        grasp: A :class:`fivehand.Grasp` with hand, q, object and mu, or a
            :class:`~.scene.HoldScene` already built from one (``physics`` is then its own).
        protocol: Default :class:`HoldProtocol()`.
        physics: Default :class:`PhysicsSettings()`.
        record_fps: Keep the motion at this many frames per second of simulated time in
            :attr:`HoldResult.trajectory` (for a replay); None keeps nothing.

    Raises:
        InvalidParameter: a grasp without hand, q, object or mu; a bad parameter.
        MissingDependency: MuJoCo is not installed (``pip install fivehand[sim]``).
    """
    result = _hold_test(grasp, protocol, physics, record_fps, gravity_first=False)
    assert result is not None  # only a gravity-first test stops early
    return result


def hold_test_gravity_first(
    grasp: Grasp | HoldScene, protocol: HoldProtocol | None = None, physics: PhysicsSettings | None = None
) -> HoldResult | None:
    """:func:`hold_test`, its pull along gravity first: None, the other pulls not run, when that one fails.

    The result is :func:`hold_test` 's when the object is held along gravity (or the grasp has
    none): the same settled state, the same pulls. Synthesis with ``simulate: true`` rejects on
    the first pull (most grasps that fail, fail there) for the cost of one close and one pull.
    """
    return _hold_test(grasp, protocol, physics, None, gravity_first=True)


def _hold_test(
    grasp: Grasp | HoldScene,
    protocol: HoldProtocol | None,
    physics: PhysicsSettings | None,
    record_fps: float | None,
    gravity_first: bool,
) -> HoldResult | None:
    """:func:`hold_test`; with ``gravity_first``, None when the pull along gravity, run first, fails."""
    t_wall = time.perf_counter()
    protocol = HoldProtocol() if protocol is None else protocol
    if not isinstance(protocol, HoldProtocol):
        raise InvalidParameter("protocol", protocol, "a fivehand.sim.HoldProtocol")
    scene = grasp if isinstance(grasp, HoldScene) else build_scene(grasp, physics)
    if record_fps is not None:
        number_in_range("record_fps", record_fps, 0.0, 1000.0, "frames/s", lo_open=True)
    g, force = _gravity_and_pull(scene, protocol)
    trajectory = None if record_fps is None else Trajectory.empty()
    settled = _close(scene, protocol, record_fps)
    along = _gravity_pull(g)
    done: dict[str, DirectionHold] = {}
    if gravity_first and along is not None:
        label, direction = along
        done[label] = _pull(scene, settled, label, direction, force, protocol, trajectory)
        if not done[label].held:
            return None
    axes = tuple(
        done[label] if label in done else _pull(scene, settled, label, AXES[label], force, protocol, trajectory)
        for label in AXIS_LABELS
    )
    gravity = None
    if along is not None:
        label, direction = along
        if label in AXIS_LABELS:
            gravity = axes[AXIS_LABELS.index(label)]
        else:
            gravity = (
                done[label] if label in done else _pull(scene, settled, label, direction, force, protocol, trajectory)
            )
    return HoldResult(
        axes,
        gravity,
        protocol.as_dict(),
        scene.physics.as_dict(),
        time.perf_counter() - t_wall,
        trajectory=None if trajectory is None else trajectory.frozen(),
    )


def hold_along_gravity(
    grasp: Grasp | HoldScene, protocol: HoldProtocol | None = None, physics: PhysicsSettings | None = None
) -> DirectionHold | None:
    """The one run of the hold test along the grasp's gravity (:class:`~.result.DirectionHold`).

    None without gravity. A cheaper first check than the six (``simulate: true`` rejects on it).
    """
    protocol = HoldProtocol() if protocol is None else protocol
    scene = grasp if isinstance(grasp, HoldScene) else build_scene(grasp, physics)
    g, force = _gravity_and_pull(scene, protocol)
    along = _gravity_pull(g)
    if along is None:
        return None
    label, direction = along
    return _pull(scene, _close(scene, protocol, None), label, direction, force, protocol, None)


def _gravity_pull(g: np.ndarray | None) -> tuple[str, tuple[float, ...]] | None:
    """``(label, unit direction (3,))`` of the pull along gravity ``g`` (3,), None without gravity.

    The label of the axis direction it lies along, else ``"gravity"``.
    """
    if g is None or not np.linalg.norm(g) > 0:
        return None
    d = g / np.linalg.norm(g)
    label = next((lab for lab in AXIS_LABELS if np.allclose(d, AXES[lab], rtol=0.0, atol=1e-12)), "gravity")
    return label, (AXES[label] if label != "gravity" else tuple(float(x) for x in d))


def _gravity_and_pull(scene: HoldScene, protocol: HoldProtocol) -> tuple[np.ndarray | None, float]:
    """The grasp's gravity (3,) or None, and the pull [N]: load_factor x m |g| (STANDARD_GRAVITY without g)."""
    g = None if scene.grasp.gravity is None else np.asarray(scene.grasp.gravity, dtype=float)
    g_norm = 0.0 if g is None else float(np.linalg.norm(g))
    return g, protocol.load_factor * scene.mass * (g_norm if g_norm > 0 else STANDARD_GRAVITY)


def _integration_state() -> int:
    """``mjSTATE_INTEGRATION``: what a pull starts from.

    Everything ``mj_step`` integrates (time, qpos, qvel, act, the solver's warm start, ctrl,
    applied forces, the active equalities), so that a run from this state repeats a run from a
    copy of the whole ``MjData`` bit for bit.
    """
    return int(mujoco_module().mjtState.mjSTATE_INTEGRATION)


@dataclass
class _Settled:
    """The state after the approach, the squeeze and the settle (shared by every pull).

    ``state`` is that state (``mujoco.mj_getState``, :func:`_integration_state`); every pull
    sets ``data``, the one ``MjData`` of the test, to it and runs there (a new ``MjData`` costs
    more than a short pull: its arena of megabytes is allocated and touched).
    """

    data: mujoco.MjData
    state: np.ndarray
    p0: np.ndarray
    R0: np.ndarray
    t0: float
    settle: tuple[float, float]
    every: int | None
    frames: list


def _close(scene: HoldScene, protocol: HoldProtocol, fps: float | None) -> _Settled:
    """Steps 1-4 of the module doc: reset, approach, squeeze, release, settle."""
    mujoco = mujoco_module()
    model = scene.model
    dt = model.opt.timestep
    data = mujoco.MjData(model)
    scene.reset(data)
    p0, R0 = scene.object_pose(data)
    t0 = data.time
    every = None if fps is None else max(1, int(round(1.0 / (fps * dt))))
    frames: list = []
    stages = (
        (scene.ctrl_pregrasp, scene.ctrl_grasp, protocol.approach_time, protocol.approach_stages),
        (scene.ctrl_grasp, scene.ctrl_squeeze, protocol.close_time, protocol.close_stages),
    )
    for start, end, duration, n in stages:
        steps = int(round(duration / n / dt))
        for k in range(1, n + 1):
            data.ctrl[:] = start + (k / n) * (end - start)
            _advance(scene, data, steps, t0, every, frames)
    data.eq_active[scene.hold] = 0  # release the object
    _advance(scene, data, max(1, int(round(protocol.settle_time / dt))), t0, every, frames)
    settle = pose_change(p0, R0, *scene.object_pose(data))
    spec = _integration_state()
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    return _Settled(data, state, p0, R0, t0, settle, every, frames)


def _advance(scene: HoldScene, data: mujoco.MjData, n: int, t0: float, every: int | None, frames: list) -> None:
    """``n`` steps, keeping a frame ``(t, q, object frame)`` every ``every`` steps when recording."""
    mujoco = mujoco_module()
    if every is None:
        if n > 0:
            mujoco.mj_step(scene.model, data, nstep=n)
        return
    dt = scene.model.opt.timestep
    for _ in range(n):
        if int(round((data.time - t0) / dt)) % every == 0:
            frames.append((data.time - t0, scene.hand_q(data), scene.object_frame(data)))
        mujoco.mj_step(scene.model, data)


def _pull(
    scene: HoldScene,
    settled: _Settled,
    label: str,
    direction: Sequence[float],
    force: float,
    protocol: HoldProtocol,
    trajectory: _TrajectoryRecorder | None,
) -> DirectionHold:
    """Step 5 from a copy of the settled state: pull along ``direction`` (unit, (3,)) with ``force`` [N]."""
    mujoco = mujoco_module()
    model = scene.model
    dt = model.opt.timestep
    data = settled.data
    mujoco.mj_setState(model, data, settled.state, _integration_state())  # every pull: from the settled state
    frames = list(settled.frames)
    p0, R0 = settled.p0, settled.R0
    data.xfrc_applied[scene.object_body, :3] = force * np.asarray(direction)
    checks = max(1, int(round(protocol.pull_time / protocol.check_every)))
    check_steps = max(1, int(round(protocol.check_every / dt)))
    worst_t, worst_r, pulled = 0.0, 0.0, 0.0
    last = None
    for k in range(checks):
        _advance(scene, data, check_steps, settled.t0, settled.every, frames)
        pulled += check_steps * dt
        pose = scene.object_pose(data)
        moved, turned = pose_change(p0, R0, *pose)
        if not (np.isfinite(moved) and np.isfinite(turned)):  # a diverged run has not held
            moved, turned = math.inf, math.pi
        worst_t, worst_r = max(worst_t, moved), max(worst_r, turned)
        if not protocol.thresholds.holds(worst_t, worst_r):
            break
        if last is not None and protocol.rest_speed is not None and k + 1 >= protocol.rest_checks:
            step_t, step_r = pose_change(*last, *pose)
            left = protocol.pull_time - pulled
            v, w = step_t / (check_steps * dt), step_r / (check_steps * dt)
            if (
                v < protocol.rest_speed
                and w < protocol.rest_turn_rate
                and protocol.thresholds.holds(worst_t + v * left, worst_r + w * left)
            ):
                break  # at rest: the run has held (module doc)
        last = pose
    if trajectory is not None:
        for t, q, T in frames:
            trajectory.add(label, t, q, T)
        trajectory.add(label, data.time - settled.t0, scene.hand_q(data), scene.object_frame(data))
    settle = settled.settle
    return DirectionHold(
        label,
        cast("tuple[float, float, float]", tuple(float(x) for x in direction)),
        float(force),
        protocol.thresholds.holds(worst_t, worst_r),
        min(worst_t, 1e9),
        worst_r,
        settle[0],
        settle[1],
        pulled,
        protocol.thresholds,
    )
