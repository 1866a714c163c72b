"""The hold test: does a grasp hold its object in MuJoCo, pulled along each axis?

Modelled on the MuJoCo evaluation of DexGraspBench / BODex
(JYChen18/DexGraspBench: ``src/task/eval_func/fc_mocap.py``,
``config/task/eval.yaml``). For each of the six directions +x, -x, +y, -y,
+z, -z of the wrist frame (the hand is fixed, so this is relative to the hand):

1. **reset**: the hand at the grasp's q, the object at its pose, at rest,
   servos aimed at q (:meth:`~.scene.HoldScene.reset`);
2. **close**: the servo targets go from q to the squeeze q + dq
   (:mod:`.squeeze`) in ``close_stages`` equal steps over ``close_time``
   (DexGraspBench: 10 stages of 10 steps of 4 ms, 0.4 s). Meanwhile a weld
   holds the object where the document puts it: with gravity off and nothing
   else touching it, a free object would drift from the first finger that
   arrives before the others press (a hand closes on an object that rests
   somewhere, or is handed over);
3. **release and settle**: the weld lets go; ``settle_time`` (0.1 s) with no
   load, for the grip to find its balance;
4. **pull**: a constant force ``load_factor`` x the object's weight
   (m |g|, with the document's gravity) along the direction, at the object's
   COM, for ``pull_time`` (2 s). DexGraspBench pulls with 10 m/s^2 x m,
   1.02 weights at 9.81 m/s^2; fivehand pulls with the weight itself, the
   load the synthesiser verified.

Every ``check_every`` (0.1 s) of the pull and at its end the object's pose is
compared with its pose in the document: the run **holds** when the COM has
moved less than 2 cm and the object has turned less than 15 deg at every
check (:class:`~.result.Thresholds`); a run that fails stops there
(DexGraspBench stops early too). DexGraspBench's thresholds are 5 cm and
15 deg; the 2 cm here is stricter. The turn is the angle of R R0^T.

The test reports the count of axes held out of 6 and the hold along the
job's own gravity (one of the six when it lies along an axis, else a
seventh run). Nothing in it is random: MuJoCo on one thread repeats a run bit
for bit, so the same document gives the same result.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameter
from ..validation import number_in_range
from .engine import mujoco_module
from .physics import PhysicsSettings
from .result import AXES, AXIS_LABELS, DirectionHold, HoldResult, Thresholds, Trajectory
from .scene import HoldScene, build_scene

#: Gravity [m/s^2] that sizes the pull of a grasp without gravity.
STANDARD_GRAVITY = 9.81


@dataclass(frozen=True)
class HoldProtocol:
    """The hold test's parameters (see the module doc).

    Attributes:
        load_factor: Pull = load_factor x m |g| [-], > 0.
        close_time: Duration of the close [s].
        close_stages: Equal steps of the servo targets from q to the squeeze.
        settle_time: Time between the release of the object and the pull [s].
        pull_time: Duration of the pull [s].
        check_every: Interval between pose checks during the pull [s].
        thresholds: When a run holds.
    """

    load_factor: float = 1.0
    close_time: float = 0.4
    close_stages: int = 10
    settle_time: float = 0.1
    pull_time: float = 2.0
    check_every: float = 0.1
    thresholds: Thresholds = Thresholds()

    def __post_init__(self) -> None:
        number_in_range("load_factor", self.load_factor, 0.0, 100.0, lo_open=True)
        number_in_range("close_time", self.close_time, 0.0, 10.0, "s")
        if isinstance(self.close_stages, bool) or not isinstance(self.close_stages, int) or self.close_stages < 1:
            raise InvalidParameter("close_stages", self.close_stages, "an integer >= 1")
        number_in_range("settle_time", self.settle_time, 0.0, 10.0, "s")
        number_in_range("pull_time", self.pull_time, 0.0, 60.0, "s", lo_open=True)
        number_in_range("check_every", self.check_every, 0.0, self.pull_time, "s", lo_open=True)
        if not isinstance(self.thresholds, Thresholds):
            raise InvalidParameter("thresholds", self.thresholds, "a fivehand.sim.Thresholds")

    def as_dict(self) -> dict:
        return {"directions": list(AXIS_LABELS), "load_factor": self.load_factor, "close_time": self.close_time,
                "close_stages": self.close_stages, "settle_time": self.settle_time, "pull_time": self.pull_time,
                "check_every": self.check_every,
                "max_translation": self.thresholds.translation,
                "max_rotation_deg": math.degrees(self.thresholds.rotation)}


def pose_change(p0, R0, p, R) -> tuple[float, float]:
    """``(|p - p0| [m], angle of R R0^T [rad])`` between two poses (positions (3,), rotations (3, 3))."""
    rel = np.asarray(R) @ np.asarray(R0).T
    cos = 0.5 * (np.trace(rel) - 1.0)
    sin = 0.5 * np.linalg.norm([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    return float(np.linalg.norm(np.asarray(p) - np.asarray(p0))), float(math.atan2(sin, cos))


def hold_test(grasp, protocol: HoldProtocol | None = None, physics: PhysicsSettings | None = None,
              record_fps: float | None = None) -> HoldResult:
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
    t_wall = time.perf_counter()
    protocol = HoldProtocol() if protocol is None else protocol
    if not isinstance(protocol, HoldProtocol):
        raise InvalidParameter("protocol", protocol, "a fivehand.sim.HoldProtocol")
    scene = grasp if isinstance(grasp, HoldScene) else build_scene(grasp, physics)
    if record_fps is not None:
        number_in_range("record_fps", record_fps, 0.0, 1000.0, "frames/s", lo_open=True)
    g, force = _gravity_and_pull(scene, protocol)
    g_norm = 0.0 if g is None else float(np.linalg.norm(g))
    data = mujoco_module().MjData(scene.model)
    trajectory = None if record_fps is None else Trajectory.empty()
    axes = tuple(_run(scene, data, label, AXES[label], force, protocol, trajectory, record_fps)
                 for label in AXIS_LABELS)
    gravity = None
    if g_norm > 0:
        d = g / g_norm
        gravity = next((r for r in axes if np.allclose(d, r.direction, rtol=0.0, atol=1e-12)), None)
        if gravity is None:
            gravity = _run(scene, data, "gravity", tuple(float(x) for x in d), force, protocol, trajectory,
                           record_fps)
    return HoldResult(axes, gravity, protocol.as_dict(), scene.physics.as_dict(), time.perf_counter() - t_wall,
                      trajectory=None if trajectory is None else trajectory.frozen())


def hold_along_gravity(grasp, protocol: HoldProtocol | None = None, physics: PhysicsSettings | None = None):
    """The one run of the hold test along the grasp's gravity (:class:`~.result.DirectionHold`), or None
    without gravity: a cheaper first check than the six (``simulate: true`` rejects on it)."""
    protocol = HoldProtocol() if protocol is None else protocol
    scene = grasp if isinstance(grasp, HoldScene) else build_scene(grasp, physics)
    g, force = _gravity_and_pull(scene, protocol)
    if g is None or not np.linalg.norm(g) > 0:
        return None
    d = g / np.linalg.norm(g)
    label = next((lab for lab in AXIS_LABELS if np.allclose(d, AXES[lab], rtol=0.0, atol=1e-12)), "gravity")
    direction = AXES[label] if label != "gravity" else tuple(float(x) for x in d)
    return _run(scene, mujoco_module().MjData(scene.model), label, direction, force, protocol, None, None)


def _gravity_and_pull(scene: HoldScene, protocol: HoldProtocol):
    """The grasp's gravity (3,) or None, and the pull [N]: load_factor x m |g| (STANDARD_GRAVITY without g)."""
    g = None if scene.grasp.gravity is None else np.asarray(scene.grasp.gravity, dtype=float)
    g_norm = 0.0 if g is None else float(np.linalg.norm(g))
    return g, protocol.load_factor * scene.mass * (g_norm if g_norm > 0 else STANDARD_GRAVITY)


def _run(scene: HoldScene, data, label: str, direction, force: float, protocol: HoldProtocol,
         trajectory: "Trajectory | None", fps: float | None) -> DirectionHold:
    """One run: reset, close, pull along ``direction`` (unit, (3,)) with ``force`` [N]."""
    mujoco = mujoco_module()
    model = scene.model
    dt = model.opt.timestep
    scene.reset(data)
    p0, R0 = scene.object_pose(data)
    t0 = data.time
    every = None if fps is None else max(1, int(round(1.0 / (fps * dt))))

    def advance(n: int) -> None:
        if every is None:
            mujoco.mj_step(model, data, nstep=n)
            return
        for _ in range(n):
            if int(round((data.time - t0) / dt)) % every == 0:
                trajectory.add(label, data.time - t0, scene.hand_q(data), scene.object_frame(data))
            mujoco.mj_step(model, data)

    stage_steps = max(1, int(round(protocol.close_time / protocol.close_stages / dt)))
    for k in range(1, protocol.close_stages + 1):
        data.ctrl[:] = scene.ctrl_grasp + (k / protocol.close_stages) * (scene.ctrl_squeeze - scene.ctrl_grasp)
        advance(stage_steps)
    data.eq_active[scene.hold] = 0  # release the object
    settle_steps = max(1, int(round(protocol.settle_time / dt)))
    advance(settle_steps)
    settle = pose_change(p0, R0, *scene.object_pose(data))

    data.xfrc_applied[scene.object_body, :3] = force * np.asarray(direction)
    checks = max(1, int(round(protocol.pull_time / protocol.check_every)))
    check_steps = max(1, int(round(protocol.check_every / dt)))
    worst_t, worst_r, pulled = 0.0, 0.0, 0.0
    for k in range(checks):
        advance(check_steps)
        pulled += check_steps * dt
        moved, turned = pose_change(p0, R0, *scene.object_pose(data))
        if not (np.isfinite(moved) and np.isfinite(turned)):  # a diverged run has not held
            moved, turned = math.inf, math.pi
        worst_t, worst_r = max(worst_t, moved), max(worst_r, turned)
        if not protocol.thresholds.holds(worst_t, worst_r):
            break
    if trajectory is not None:
        trajectory.add(label, data.time - t0, scene.hand_q(data), scene.object_frame(data))
    data.xfrc_applied[:] = 0.0
    return DirectionHold(label, tuple(float(x) for x in direction), float(force),
                         protocol.thresholds.holds(worst_t, worst_r), min(worst_t, 1e9), worst_r,
                         settle[0], settle[1], pulled, protocol.thresholds)
