"""Validity of robot configurations in one world state: FK, then FCL."""

from __future__ import annotations

import math

import fcl
import numpy as np

from ltlmanip.collision._shapes import collide
from ltlmanip.collision._world import NO_ALLOWANCE, Allowance, CollisionWorld, _manager
from ltlmanip.robot import frames, frames_batch
from ltlmanip.synergy import WorldState

DENSE_RESOLUTION = 0.002
"""Joint-space step (rad, or m for prismatic joints) of dense re-validation."""

_CB = fcl.defaultCollisionCallback


class StateChecker:
    """Collision checks of the robot (and a held object) for one :class:`WorldState`."""

    def __init__(self, world: CollisionWorld, state: WorldState, allow: Allowance = NO_ALLOWANCE):
        m = world.model
        self.world, self.state, self.allow, self.model = world, state, allow, m
        self.objs = world.link_objects()
        self.idx = np.array([s.frame for s in m.shapes], dtype=int)
        self.consts = (
            np.stack([s.T_frame_shape for s in m.shapes]) if m.shapes else np.zeros((0, 4, 4))
        )
        self.radii = np.array([s.radius for s in m.shapes])
        grip = world.gripper_mask
        self.grip = grip.tolist()
        self.arm_ids = np.flatnonzero(~grip)
        self.env = world.env_bodies(state)
        self.env_lo = np.array([b.center - b.half for b in self.env]).reshape(-1, 3)
        self.env_hi = np.array([b.center + b.half for b in self.env]).reshape(-1, 3)
        self.r2 = self.radii**2
        self.env_mgr = _manager(self.env)
        if allow.gripper_touches:
            self.grip_env = world.env_bodies(state, without={allow.gripper_touches})
            self.grip_env_mgr = _manager(self.grip_env)
        else:
            self.grip_env, self.grip_env_mgr = self.env, self.env_mgr
        self.sa: np.ndarray
        self.sb: np.ndarray
        self.sa, self.sb = (
            world.self_pairs.T if len(world.self_pairs) else (np.zeros(0, int), np.zeros(0, int))
        )
        self.srad = self.radii[self.sa] + self.radii[self.sb]
        self.held = None
        if state.held is not None:
            geom, r, _ = world.object_geom[state.held]
            frame, T_fe = m.link_frame[m.ee_link]
            self.held = fcl.CollisionObject(geom, fcl.Transform())
            self.held_radius = r
            self.T_frame_held = T_fe @ world.T_gripper_object[state.held]
            ignore = (
                set(world.supports(state.held, allow.held_support)) if allow.held_support else set()
            )
            self.held_env = [b for b in self.env if b.name not in ignore]
            self.held_env_mgr = _manager(self.held_env)
            self.held_frame = frame

    # -- single configurations ---------------------------------------------------------------
    def valid(self, q) -> bool:
        """True if configuration ``q`` is within limits and collision-free."""
        if not self.model.within_limits(q):
            return False
        return self._valid_frames(frames(self.model, q))

    def valid_in_bounds(self, q) -> bool:
        """:meth:`valid` for a ``q`` known to be within limits (the planner's samples)."""
        return self._valid_frames(frames(self.model, q))

    def _candidates(self, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Shapes whose bounding sphere meets some world body's box, and self pairs whose
        bounding spheres meet, for shape centres ``C`` of shape (..., n_shapes, 3)."""
        near = np.clip(C[..., :, None, :], self.env_lo, self.env_hi) - C[..., :, None, :]
        env = np.any(np.einsum("...k,...k->...", near, near) <= self.r2[:, None], axis=-1)
        d = C[..., self.sa, :] - C[..., self.sb, :]
        pairs = np.einsum("...k,...k->...", d, d) <= self.srad**2
        return env, pairs

    def _valid_frames(self, F: np.ndarray, P=None, env=None, pairs=None) -> bool:
        if P is None:
            P = F[self.idx] @ self.consts
            env, pairs = self._candidates(P[:, :3, 3])
        objs, placed = self.objs, set()

        def put(i: int):
            if i not in placed:
                objs[i].setRotation(P[i, :3, :3])
                objs[i].setTranslation(P[i, :3, 3])
                placed.add(i)
            return objs[i]

        for i in np.flatnonzero(env).tolist():
            data = fcl.CollisionData()
            (self.grip_env_mgr if self.grip[i] else self.env_mgr).collide(put(i), data, _CB)
            if data.result.is_collision:
                return False
        for k in np.flatnonzero(pairs).tolist():
            if collide(put(int(self.sa[k])), put(int(self.sb[k]))):
                return False
        if self.held is not None:
            T = F[self.held_frame] @ self.T_frame_held
            self.held.setRotation(T[:3, :3])
            self.held.setTranslation(T[:3, 3])
            data = fcl.CollisionData()
            self.held_env_mgr.collide(self.held, data, _CB)
            if data.result.is_collision:
                return False
            d = np.linalg.norm(P[self.arm_ids, :3, 3] - T[:3, 3], axis=1)
            for i in self.arm_ids[d <= self.radii[self.arm_ids] + self.held_radius].tolist():
                if collide(self.held, put(i)):
                    return False
        return True

    # -- batches, edges, paths ---------------------------------------------------------------
    def first_invalid(self, Q) -> int | None:
        """Index of the first invalid configuration of ``Q`` (batch FK), or None."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        bad = np.flatnonzero(
            ~np.all((self.model.lower - 1e-9 <= Q) & (self.model.upper + 1e-9 >= Q), axis=1)
        )
        limit = int(bad[0]) if len(bad) else len(Q)
        F = frames_batch(self.model, Q[:limit])
        P = F[:, self.idx] @ self.consts
        env, pairs = self._candidates(P[:, :, :3, 3])
        for i in range(limit):
            if not self._valid_frames(F[i], P[i], env[i], pairs[i]):
                return i
        return None if limit == len(Q) else limit

    def edge_valid(self, q0, q1, resolution: float = DENSE_RESOLUTION) -> bool:
        """Straight joint-space edge, checked every ``resolution`` (both ends included)."""
        return self.first_invalid(interpolate(q0, q1, resolution)) is None

    def check_path(self, path, resolution: float = DENSE_RESOLUTION) -> str | None:
        """Dense re-validation of a waypoint path: None, or what failed and where."""
        if len(path) == 0:
            return "empty path"
        for k in range(max(1, len(path) - 1)):
            a, b = path[k], path[min(k + 1, len(path) - 1)]
            Q = interpolate(a, b, resolution)
            i = self.first_invalid(Q)
            if i is not None:
                return f"segment {k} (of {len(path) - 1}), state {i}: {self.explain(Q[i])}"
        return None

    def explain(self, q) -> str:
        """Human-readable reason why ``q`` is invalid (or 'valid')."""
        m = self.model
        q = np.asarray(q, dtype=float)
        for j, name in enumerate(m.joint_names):
            if not m.lower[j] - 1e-9 <= q[j] <= m.upper[j] + 1e-9:
                return f"joint {name} = {q[j]:.4f} outside [{m.lower[j]:.4f}, {m.upper[j]:.4f}]"
        F = frames(m, q)
        P = F[self.idx] @ self.consts
        for o, T in zip(self.objs, P, strict=True):
            o.setRotation(T[:3, :3])
            o.setTranslation(T[:3, 3])
        if self.held is not None:
            T = F[self.held_frame] @ self.T_frame_held
            self.held.setRotation(T[:3, :3])
            self.held.setTranslation(T[:3, 3])
        shapes = m.shapes
        grip = self.world.gripper_mask
        for i, o in enumerate(self.objs):
            for b in self.grip_env if grip[i] else self.env:
                if collide(o, b.obj):
                    return f"link {shapes[i].link} collides with {b.name}"
        for a, b in zip(self.sa.tolist(), self.sb.tolist(), strict=True):
            if collide(self.objs[a], self.objs[b]):
                return f"self-collision between {shapes[a].link} and {shapes[b].link}"
        if self.held is not None:
            for b in self.held_env:
                if collide(self.held, b.obj):
                    return f"held object {self.state.held} collides with {b.name}"
            for i in self.arm_ids.tolist():
                if collide(self.held, self.objs[i]):
                    return f"held object {self.state.held} collides with link {shapes[i].link}"
        return "valid"


def interpolate(q0, q1, resolution: float = DENSE_RESOLUTION) -> np.ndarray:
    """States from ``q0`` to ``q1`` no more than ``resolution`` apart per joint. Shape: (n, dof)."""
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    n = max(1, math.ceil(float(np.max(np.abs(q1 - q0), initial=0.0)) / resolution))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return q0 + t * (q1 - q0)
