"""The :class:`MotionBackend` of a scene: OMPL over our FK + FCL checks."""

from __future__ import annotations

import atexit
import gc
import logging
import time
import weakref
from typing import TYPE_CHECKING

import numpy as np

from ltlmanip.collision import DENSE_RESOLUTION, Allowance, CollisionWorld, Held, checked_pairs
from ltlmanip.errors import RobotError, UnknownNameError
from ltlmanip.geometry import Pose, pose_from_matrix
from ltlmanip.motion._names import PLANNER_NAMES
from ltlmanip.motion._preimage import compute_preimage
from ltlmanip.motion._robots import (
    ParkedSpec,
    checked_config,
    parked_robots,
    pick_robot,
    robot_key,
    scene_where,
)
from ltlmanip.robot import link_pose, link_poses_batch, load_robot_spec, solve_ik
from ltlmanip.scene import RobotSpec, Scene
from ltlmanip.world import (
    Config,
    MotionQuery,
    MotionResult,
    MotionStatus,
    Preimage,
    PreimageStatus,
    RobotContact,
    WorldState,
)

if TYPE_CHECKING:
    from ltlmanip.motion._planner import OmplQuery

log = logging.getLogger(__name__)
_open: weakref.WeakSet = weakref.WeakSet()
atexit.register(lambda: [b.close() for b in list(_open)])

REPAIRS = 3
"""Segments of a returned path that fail dense re-validation are re-planned at most this often."""

EDGE_STEP = 0.01
"""Joint step (rad, or m) at which the planner checks each edge in one batch; every
returned path is re-checked at :data:`~ltlmanip.collision.DENSE_RESOLUTION` after."""


def _clearance_hint(clearance: float) -> str:
    if clearance <= 0:
        return ""
    return f" (the clearance is {clearance * 1000:g} mm: [planner] clearance, or plan --clearance)"


def build_backend(
    scene: Scene,
    *,
    robot: str | None = None,
    parked: ParkedSpec = None,
    planner: str = "KPIECE1",
    seed: int = 0,
    clearance: float | None = None,
    compiled: bool = True,
) -> OmplBackend:
    """Load the scene's robots and geometry; raise :class:`RobotError` if it is unusable.

    ``robot`` names the robot the backend moves (None: the scene's first); the others
    are obstacles wherever a world state's ``others`` put them, and the robots of
    ``parked`` (name -> configuration, or ``"start"``: every other robot at its start)
    stand still in every check. ``clearance`` (metres) overrides the scene's
    ``[planner] clearance``. ``compiled`` False computes the checks' FK with numpy (the
    same numbers, without numba's start-up; for a backend that only validates).
    """
    return OmplBackend(
        scene,
        robot=robot,
        parked=parked,
        planner=planner,
        seed=seed,
        clearance=clearance,
        compiled=compiled,
    )


class OmplBackend:
    """Grasp/place pre-images (IK, cached) and resumable OMPL motion queries of one robot.

    Every check of free motion keeps :attr:`clearance` metres between the robot (and a
    held object) and the world bodies it may not touch, unless a call passes its own
    ``clearance``; grasp/place approaches are checked for contact only. The scene's other
    robots are world bodies where a world state's ``others`` (and :attr:`parked`) put
    them; :meth:`first_robot_contact` checks against one of them moving. Pre-images are
    checked against the parked robots, as against the obstacles, and against no others.
    """

    def __init__(
        self,
        scene: Scene,
        *,
        robot: str | None = None,
        parked: ParkedSpec = None,
        planner: str = "KPIECE1",
        seed: int = 0,
        clearance: float | None = None,
        edge_step: float = EDGE_STEP,
        compiled: bool = True,
    ):
        if planner not in PLANNER_NAMES:
            raise UnknownNameError("planner", planner, PLANNER_NAMES)
        spec = pick_robot(scene, robot)
        where = scene_where(scene)
        self.scene, self.planner_name, self.seed = scene, planner, seed
        self.robot: RobotSpec = spec
        self.robot_name = spec.name
        """The robot this backend moves."""
        self.other_robots = tuple(r.name for r in scene.robots if r.name != spec.name)
        """The scene's other robots, in scene order."""
        self.model = load_robot_spec(spec)
        m = self.model
        self.joint_names = m.joint_names
        self.velocity_limits = tuple(float(v) for v in m.velocity)
        self.joint_limits = tuple(
            (float(lo), float(hi)) for lo, hi in zip(m.lower, m.upper, strict=True)
        )
        self.start_config: Config = checked_config(scene, spec, "start", m, spec.start)
        others = {name: load_robot_spec(scene.robot_named(name)) for name in self.other_robots}
        self.parked = parked_robots(scene, spec, parked, others)
        """The other robots standing still in every check of this backend."""
        self.clearance = float(scene.planner.clearance if clearance is None else clearance)
        """Margin (m) every check keeps by default (the scene's, or the override)."""
        if not (self.clearance >= 0 and np.isfinite(self.clearance)):
            raise RobotError(f"{where}: clearance must be >= 0 metres, got {self.clearance}")
        self.edge_step = edge_step
        self.world = CollisionWorld(
            scene,
            m,
            checked_pairs(m),
            clearance=self.clearance,
            name=spec.name,
            others=others,
            parked=self.parked,
            compiled=compiled,
        )
        initial = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
        checker = self.world.checker(initial)
        if not checker.valid(self.start_config):
            raise RobotError(
                f"{where}: {robot_key(scene, spec, 'start')} is in collision: "
                f"{checker.explain(self.start_config)}" + _clearance_hint(self.clearance)
            )
        self._seeded = False  # OMPL is imported and seeded at the first query (_ompl)
        self.resolution = scene.planner.resolution
        self._preimages: dict[tuple[str, str, str], Preimage] = {}
        self._queries: dict[tuple, OmplQuery] = {}
        self._solved: dict[tuple, MotionResult] = {}
        self._vias: tuple[Config, ...] | None = None
        self._built = 0  # OMPL queries built since the last garbage collection
        _open.add(self)

    @property
    def acceleration_limits(self) -> tuple[float, ...]:
        """Unscaled acceleration limit per planning joint; RobotError if the scene has none
        for a joint without a default (only timing trajectories needs them)."""
        try:
            return tuple(float(a) for a in self.robot.joint_accelerations())
        except KeyError as err:
            key = robot_key(self.scene, self.robot, "acceleration_limits")
            raise RobotError(
                f"{scene_where(self.scene)}: {key}: not given, and "
                f"there is no default for joint(s) {err.args[0]} (defaults exist for the bundled "
                "robots' joints); give one value per robot.joints entry, in rad/s² or m/s²"
            ) from None

    # -- grasp/place ----------------------------------------------------------------------
    def grasps(self, obj: str) -> tuple[str, ...]:
        names = [o.name for o in self.scene.objects]
        if obj not in names:
            raise UnknownNameError("object", obj, names)
        return tuple(g.name for g in self.scene.object(obj).grasps)

    def preimage(self, obj: str, location: str, grasp: str | None = None) -> Preimage:
        grasps = self.grasps(obj)
        locs = [loc.name for loc in self.scene.locations]
        if location not in locs:
            raise UnknownNameError("location", location, locs)
        if grasp is None:
            tried = [self.preimage(obj, location, g) for g in grasps]
            ok = next((p for p in tried if p.status is PreimageStatus.OK), None)
            if ok is not None:
                return ok
            reason = "; ".join(p.reason for p in tried)
            return Preimage.infeasible(obj, location, reason)
        if grasp not in grasps:
            raise UnknownNameError("grasp", grasp, grasps, where=f"object {obj!r}")
        key = (obj, location, grasp)
        if key not in self._preimages:
            pre = compute_preimage(
                self.world,
                obj,
                location,
                approach=self.robot.approach,
                reference=self.start_config,
                grasp=grasp,
            )
            if pre.reason:
                log.info("infeasible: %s", pre.reason)
            self._preimages[key] = pre
        return self._preimages[key]

    # -- motion ---------------------------------------------------------------------------
    def plan(
        self, query: MotionQuery, budget: float, *, resume: bool = True, reuse: bool = True
    ) -> MotionResult:
        key = query.key
        if reuse and key in self._solved:
            return self._solved[key]
        checker = self.world.fast_checker(query.world)
        for what, q in (("start", query.start), ("goal", query.goal)):
            if not checker.valid(q):
                return MotionResult(
                    status=MotionStatus.INVALID,
                    path=(),
                    time=0.0,
                    total_time=0.0,
                    tree_size=0,
                    message=f"{what} configuration invalid: {checker.explain(q)}",
                )
        oq = self._queries.get(key)
        extra = 0.0  # seconds of this call outside OMPL's solve()
        if oq is None:
            t0 = time.perf_counter()
            shortcut = self._shortcut(checker, query)
            extra = time.perf_counter() - t0
            if shortcut is not None:
                result = MotionResult(
                    status=MotionStatus.SOLVED,
                    path=shortcut,
                    time=extra,
                    total_time=extra,
                    tree_size=0,
                    message="shortcut",
                )
                self._solved[key] = result
                return result
            oq = self._query(checker, query.start, query.goal, self.planner_name)
            oq.total_time = extra  # the failed shortcut is part of this query's time
            self._queries[key] = oq
        out = oq.solve(budget)
        if not out.solved:
            if not resume:  # the next attempt at this query starts from an empty tree
                self._queries.pop(key).close(collect=False)
            return MotionResult(
                status=MotionStatus.TIMEOUT,
                path=(),
                time=out.time + extra,
                total_time=oq.total_time,
                tree_size=out.tree_size,
                message=f"no path within {budget:g} s",
            )
        path, repair_time, why = self._repair(checker, out.path)
        extra += repair_time
        oq.total_time += repair_time
        if path is None:
            if not resume:
                self._queries.pop(key).close(collect=False)
            return MotionResult(
                status=MotionStatus.TIMEOUT,
                path=(),
                time=out.time + extra,
                total_time=oq.total_time,
                tree_size=out.tree_size,
                message=f"path failed dense re-validation: {why}",
            )
        result = MotionResult(
            status=MotionStatus.SOLVED,
            path=path,
            time=out.time + extra,
            total_time=oq.total_time,
            tree_size=out.tree_size,
        )
        self._solved[key] = result
        self._queries.pop(key).close(collect=False)
        return result

    def _shortcut(self, checker, query: MotionQuery) -> tuple[Config, ...] | None:
        """A path of straight joint-space edges, if one is free: direct, or via an area.

        Areas of the location graph with positions (the thesis' intermediate
        area) get one IK configuration each, gripper oriented as at the start;
        each edge is checked densely in one batch. None if no such path is free.
        """
        start, goal = tuple(query.start), tuple(query.goal)
        if checker.edge_valid(start, goal):
            return (start, goal)
        for via in self._via_configs():
            if checker.edge_valid(start, via) and checker.edge_valid(via, goal):
                return (start, via, goal)
        return None

    def _via_configs(self) -> tuple[Config, ...]:
        if self._vias is None:
            R = link_pose(self.model, self.start_config)[:3, :3]
            vias = []
            for name, xyz in sorted(self.scene.graph.area_positions.items()):
                T = np.eye(4)
                T[:3, :3], T[:3, 3] = R, xyz
                ik = solve_ik(self.model, T, reference=self.start_config, seeds=4, enough=1)
                if ik.config is not None:
                    vias.append(tuple(ik.config))
                else:
                    log.info("area %s has no IK configuration: %s", name, ik.reason)
            self._vias = tuple(vias)
        return self._vias

    def _ompl(self):
        """The OMPL adapter (:mod:`~ltlmanip.motion._planner`), imported and seeded with
        this backend's seed at its first query: a backend that only checks (the
        validator's) never imports OMPL. OMPL's RNG exists only once a query does, so
        seeding here is seeding at construction."""
        from ltlmanip.motion import _planner

        if not self._seeded:
            _planner.seed_ompl(self.seed)
            self._seeded = True
        return _planner

    def _query(self, checker, start, goal, planner: str, resolution: float | None = None):
        m = self.model
        self._built += 1
        dims = 3 if not m.revolute[0] else 2
        return self._ompl().OmplQuery(
            m.lower,
            m.upper,
            checker.valid_in_bounds,
            start,
            goal,
            planner=planner,
            resolution=resolution or self.resolution,
            projection_dims=dims,
            motion=self._motion(checker),
        )

    def _motion(self, checker, step: float | None = None):
        """Edge check for OMPL: one batch per edge, every ``step`` (default: edge_step)."""
        step = step or self.edge_step
        return lambda a, b: checker.motion_valid(a, b, step)

    def _repair(self, checker, path):
        """Re-plan path segments that fail the dense check, finer each time."""
        spent, path, passed = 0.0, list(path), 0
        ompl = self._ompl()
        fine = DENSE_RESOLUTION / ompl.extent(self.model.lower, self.model.upper)
        for attempt in range(REPAIRS + 1):
            # segments before the last repaired one already passed
            bad = next(
                (
                    k
                    for k in range(passed, len(path) - 1)
                    if not checker.edge_valid(path[k], path[k + 1])
                ),
                None,
            )
            if bad is None:
                return tuple(path), spent, ""
            if attempt == REPAIRS:
                break
            self._built += 1
            out = ompl.plan_once(
                self.model.lower,
                self.model.upper,
                checker.valid_in_bounds,
                path[bad],
                path[bad + 1],
                1.0,
                planner="RRTConnect",
                resolution=fine,
                motion=self._motion(checker, DENSE_RESOLUTION),
            )
            spent += out.time
            if not out.solved:
                break
            path[bad : bad + 2] = out.path
            passed = bad
        return None, spent, checker.check_path(path)

    def _checker(self, world, touches, support, clearance, reference):
        allowance = Allowance(gripper_touches=touches, held_support=support)
        get = self.world.checker if reference else self.world.fast_checker
        return get(world, allowance, margin=clearance)

    def check_path(
        self,
        path: tuple[Config, ...],
        world: WorldState,
        *,
        touches: str | None = None,
        support: str | None = None,
        clearance: float | None = None,
        reference: bool = False,
    ) -> str | None:
        """Dense re-check of a waypoint path: None, or what failed and where.

        ``clearance`` (m) is the margin kept to world bodies; None: :attr:`clearance`
        for free motion, 0 with ``touches`` or ``support`` (a grasp/place approach ends in
        contact by design and is checked for contact only).
        ``reference`` True checks with FCL behind one bounding sphere per shape only,
        sharing none of the planner's sphere broad phase (for an independent validator).
        """
        checker = self._checker(world, touches, support, clearance, reference)
        return checker.check_path(path)

    def first_invalid(
        self,
        configs,
        world: WorldState,
        *,
        touches: str | None = None,
        support: str | None = None,
        clearance: float | None = None,
        reference: bool = False,
    ) -> int | None:
        """Index of the first invalid row of ``configs`` (shape (m, n_joints)), or None
        (``clearance`` and ``reference`` as in :meth:`check_path`)."""
        checker = self._checker(world, touches, support, clearance, reference)
        return checker.first_invalid(configs)

    def first_robot_contact(
        self,
        configs,
        other: str,
        other_configs,
        *,
        held: Held | None = None,
        held_other: Held | None = None,
        clearance: float | None = None,
        reference: bool = True,
    ) -> RobotContact | None:
        """The first sample at which this robot at ``configs[i]`` and robot ``other`` at
        ``other_configs[i]`` meet, or None (see :class:`~ltlmanip.world.MultiRobotBackend`)."""
        checker = self.world.pair_checker(
            other, held=held, held_other=held_other, margin=clearance, reference=reference
        )
        return checker.contact(configs, other_configs)

    def robots_meet(
        self,
        configs,
        other: str,
        other_configs,
        *,
        held: Held | None = None,
        held_other: Held | None = None,
        clearance: float | None = None,
    ):
        """Per row, whether this robot at ``configs[i]`` and robot ``other`` at
        ``other_configs[i]`` meet (closer than ``clearance``, None: :attr:`clearance`);
        every row checked, FCL judging what the spheres cannot clear. Shape: (m,), bool."""
        checker = self.world.pair_checker(
            other, held=held, held_other=held_other, margin=clearance, reference=False
        )
        return checker.meeting(configs, other_configs)

    def check_stats(self) -> tuple[int, int]:
        """(configurations checked, of them sent to FCL) by the planner's checkers so far."""
        return self.world.check_counts()

    def ee_pose(self, config: Config) -> Pose:
        return pose_from_matrix(link_pose(self.model, config, compiled=self.world.compiled))

    def ee_poses(self, configs) -> np.ndarray:
        return link_poses_batch(self.model, configs, compiled=self.world.compiled)

    def close(self) -> None:
        for q in self._queries.values():
            q.close(collect=False)
        self._queries.clear()
        if self._built:  # a full collection takes a while (numba's objects): only if needed
            gc.collect()  # once for every query this backend dropped
            self._built = 0
        _open.discard(self)

    def __enter__(self) -> OmplBackend:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
