"""Validity of robot configurations in one world state: FK, then FCL."""

from __future__ import annotations

import math

import fcl
import numpy as np

from ltlmanip.collision._shapes import collide
from ltlmanip.collision._world import NO_ALLOWANCE, Allowance, CollisionWorld
from ltlmanip.robot import frames, frames_batch
from ltlmanip.world import WorldState

DENSE_RESOLUTION = 0.002
"""Joint-space step (rad, or m for prismatic joints) of dense re-validation."""


class StateChecker:
    """Collision checks of the robot (and a held object) for one :class:`WorldState`.

    ``margin`` (metres, the clearance) is kept between the robot or the held object and
    every world body it may not touch: a configuration closer than that is invalid
    (FCL distances). Self-collision is checked for contact only. This is the reference
    check: a bounding sphere per shape rules pairs out, FCL judges the rest.
    """

    def __init__(
        self,
        world: CollisionWorld,
        state: WorldState,
        allow: Allowance = NO_ALLOWANCE,
        margin: float = 0.0,
    ):
        m = world.model
        self.world, self.state, self.allow, self.model = world, state, allow, m
        self.compiled = world.compiled
        """FK by the compiled kernels, or (False) by numpy: the world's choice."""
        self.margin = float(margin)
        self.objs = world.link_objects()
        self.idx = np.array([s.frame for s in m.shapes], dtype=int)
        self.consts = (
            np.stack([s.T_frame_shape for s in m.shapes]) if m.shapes else np.zeros((0, 4, 4))
        )
        self.radii = np.array([s.radius for s in m.shapes])
        self.r2 = (self.radii + self.margin) ** 2
        """Squared bounding radius, padded by the margin, of each shape (against bodies)."""
        grip = world.gripper_mask
        self.arm_ids = np.flatnonzero(~grip)
        self.env = world.env_bodies(state)
        self.env_lo = np.array([b.center - b.half for b in self.env]).reshape(-1, 3)
        self.env_hi = np.array([b.center + b.half for b in self.env]).reshape(-1, 3)
        touches = {allow.gripper_touches} if allow.gripper_touches else set()
        self.grip_env = [b for b in self.env if b.name not in touches]
        touched = np.array([b.name in touches for b in self.env], dtype=bool)
        self.env_allowed = ~(grip[:, None] & touched)
        """Shape (n_shapes, n_bodies): the pair is checked (False: a touch the gripper may make)."""
        self.sa: np.ndarray
        self.sb: np.ndarray
        self.sa, self.sb = (
            world.self_pairs.T if len(world.self_pairs) else (np.zeros(0, int), np.zeros(0, int))
        )
        self.srad = self.radii[self.sa] + self.radii[self.sb]
        self.srad2 = self.srad**2
        self.held = None
        if state.held is not None:
            geom, r, _ = world.object_geom[state.held]
            frame, T_fe = m.link_frame[m.ee_link]
            self.held = fcl.CollisionObject(geom, fcl.Transform())
            self.held_radius = r + self.margin
            """Bounding radius of the held object, padded by the margin."""
            self.held_reach2 = (self.radii[self.arm_ids] + r + self.margin) ** 2
            self.T_frame_held = T_fe @ world.held_transform(state.held, state.grasp)
            ignore = (
                set(world.supports(state.held, allow.held_support)) if allow.held_support else set()
            )
            self.held_env = [b for b in self.env if b.name not in ignore]
            self.held_allowed = np.array([b.name not in ignore for b in self.env], dtype=bool)
            self.held_frame = frame
        self._request, self._result = fcl.CollisionRequest(), fcl.CollisionResult()

    # -- single configurations ---------------------------------------------------------------
    def valid(self, q) -> bool:
        """True if configuration ``q`` is within limits and collision-free."""
        if not self.model.within_limits(q):
            return False
        return self._valid_frames(frames(self.model, q, compiled=self.compiled))

    def valid_in_bounds(self, q) -> bool:
        """:meth:`valid` for a ``q`` known to be within limits (the planner's samples)."""
        return self._valid_frames(frames(self.model, q, compiled=self.compiled))

    def _valid_frames(self, F: np.ndarray) -> bool:
        """Collision-free with the frames ``F`` of one configuration (shape (n_frames, 4, 4))."""
        P = F[self.idx] @ self.consts
        C = P[:, :3, 3]
        c = C[:, None, :]
        out = np.maximum(np.maximum(self.env_lo - c, c - self.env_hi), 0.0)
        env = (np.einsum("kbi,kbi->kb", out, out) <= self.r2[:, None]) & self.env_allowed
        d = C[self.sa] - C[self.sb]
        pairs = np.einsum("pi,pi->p", d, d) <= self.srad2
        cands = [np.argwhere(env).tolist(), np.flatnonzero(pairs).tolist()]
        H = None
        if self.held is not None:
            H = F[self.held_frame] @ self.T_frame_held
            h = H[:3, 3]
            out = np.maximum(np.maximum(self.env_lo - h, h - self.env_hi), 0.0)
            near = (np.einsum("bi,bi->b", out, out) <= self.held_radius**2) & self.held_allowed
            d = C[self.arm_ids] - h
            arm = np.einsum("ki,ki->k", d, d) <= self.held_reach2
            cands += [np.flatnonzero(near).tolist(), np.flatnonzero(arm).tolist()]
        return self._valid_candidates(P, H, cands)

    # -- batches, edges, paths ---------------------------------------------------------------
    def first_invalid(self, Q) -> int | None:
        """Index of the first invalid configuration of ``Q`` (batch FK), or None.

        The broad phase runs over the whole batch (bounding sphere of each shape, and of a
        held object, against each world body's box; self pairs sphere to sphere); the narrow
        phase calls FCL for each candidate pair only, sample by sample, in order.
        """
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        bad = np.flatnonzero(
            ~np.all((self.model.lower - 1e-9 <= Q) & (self.model.upper + 1e-9 >= Q), axis=1)
        )
        limit = int(bad[0]) if len(bad) else len(Q)
        F = frames_batch(self.model, Q[:limit], compiled=self.compiled)
        Fs = F[:, self.idx]
        C = _moved(Fs, self.consts[:, :3, 3])
        h = None
        if self.held is not None:
            h = _moved(F[:, self.held_frame], self.T_frame_held[:3, 3])
        m = len(C)
        rows = [_by_row(c, m) for c in self._refine(F, self._pairs(C, h))]
        for i in sorted(set().union(*rows)):
            P = Fs[i] @ self.consts
            H = None if h is None else F[i, self.held_frame] @ self.T_frame_held
            if not self._valid_candidates(P, H, [r.get(i, ()) for r in rows]):
                return i
        return None if limit == len(Q) else limit

    def _pairs(self, C: np.ndarray, h) -> list[tuple[np.ndarray, ...]]:
        """Broad phase of a batch: shape centres ``C`` (m, n_shapes, 3), held-object centres
        ``h`` (m, 3) or None. Returns, per check kind (shape-body, self pair, held-body,
        held-arm shape), the ``np.nonzero`` indices (sample first) of candidate pairs."""
        env = self._near_bodies(C, self.radii + self.margin, self.env_allowed)
        kinds = [np.nonzero(env), _close_pairs(C, self.sa, C, self.sb, self.srad2)]
        if h is not None:
            near = self._near_bodies(h[:, None], self.held_radius, self.held_allowed[None])
            held_env = near[:, 0]
            held = np.zeros(len(self.arm_ids), dtype=int)
            close = _close_pairs(C, self.arm_ids, h[:, None], held, self.held_reach2)
            kinds += [np.nonzero(held_env), close]
        return kinds

    def _refine(self, F: np.ndarray, kinds: list[tuple[np.ndarray, ...]]):
        """Drop candidates a finer broad phase can rule out (frames ``F`` of the batch);
        the reference check keeps them all."""
        return kinds

    def _near_bodies(self, C: np.ndarray, r, allowed: np.ndarray) -> np.ndarray:
        """Bounding spheres (centres ``C`` of shape (m, k, 3), radii ``r``) that meet each
        world body's box, for the (sphere, body) pairs ``allowed`` (k, n_bodies). Shape:
        (m, k, n_bodies). Only pairs whose box around all m spheres meets the body's box are
        tested sample by sample (no other pair can meet)."""
        m, k = C.shape[:2]
        near = np.zeros((m, k, len(self.env)), dtype=bool)
        if m == 0:
            return near
        r = np.broadcast_to(np.asarray(r, dtype=float), (k,))
        lo, hi = C.min(axis=0) - r[:, None], C.max(axis=0) + r[:, None]
        maybe = np.all((lo[:, None] <= self.env_hi) & (hi[:, None] >= self.env_lo), axis=-1)
        ks, bs = np.nonzero(maybe & allowed)
        c = C[:, ks]
        out = np.maximum(np.maximum(self.env_lo[bs] - c, c - self.env_hi[bs]), 0.0)
        near[:, ks, bs] = np.einsum("...k,...k->...", out, out) <= np.square(r[ks])
        return near

    def _valid_candidates(self, P: np.ndarray, H, cands) -> bool:
        """Narrow phase of one sample: shape poses ``P``, held-object pose ``H`` (or None),
        and its candidates per check kind: [shape, body] pairs, self pairs, bodies near the
        held object, arm shapes near it."""
        objs, placed, req, res = self.objs, set(), self._request, self._result

        def put(k: int):
            if k not in placed:
                objs[k].setRotation(P[k, :3, :3])
                objs[k].setTranslation(P[k, :3, 3])
                placed.add(k)
            return objs[k]

        def hit(a, b) -> bool:
            if fcl.collide(a, b, req, res) == 0:
                return False
            res.is_collision, res.contacts[:] = False, []
            return True

        margin = self.margin
        near = hit if margin <= 0 else (lambda a, b: too_close(a, b, margin))
        env = self.env
        for s, b in cands[0]:
            if near(put(s), env[b].obj):
                return False
        sa, sb = self.sa, self.sb
        for k in cands[1]:
            if hit(put(int(sa[k])), put(int(sb[k]))):
                return False
        held = self.held
        if H is None or held is None or not (cands[2] or cands[3]):
            return True
        held.setRotation(H[:3, :3])
        held.setTranslation(H[:3, 3])
        for b in cands[2]:
            if near(held, env[b].obj):
                return False
        arm = self.arm_ids
        return not any(near(held, put(int(arm[k]))) for k in cands[3])

    def edge_valid(self, q0, q1, resolution: float = DENSE_RESOLUTION) -> bool:
        """Straight joint-space edge, checked every ``resolution`` (both ends included)."""
        return self.first_invalid(interpolate(q0, q1, resolution)) is None

    def check_path(self, path, resolution: float = DENSE_RESOLUTION) -> str | None:
        """Dense re-validation of a waypoint path: None, or what failed and where. Each
        edge is checked by :meth:`edge_valid` (a subclass may walk it faster); an edge that
        fails is sampled densely to say where."""
        if len(path) == 0:
            return "empty path"
        for k in range(max(1, len(path) - 1)):
            a, b = path[k], path[min(k + 1, len(path) - 1)]
            if self.edge_valid(a, b, resolution):
                continue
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
        F = frames(m, q, compiled=self.compiled)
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
                if why := self._contact(o, b.obj):
                    return f"link {shapes[i].link} {why} {b.name}"
        for a, b in zip(self.sa.tolist(), self.sb.tolist(), strict=True):
            if collide(self.objs[a], self.objs[b]):
                return f"self-collision between {shapes[a].link} and {shapes[b].link}"
        if self.held is not None:
            for b in self.held_env:
                if why := self._contact(self.held, b.obj):
                    return f"held object {self.state.held} {why} {b.name}"
            for i in self.arm_ids.tolist():
                if why := self._contact(self.held, self.objs[i]):
                    return f"held object {self.state.held} {why} link {shapes[i].link}"
        return "valid"

    def _contact(self, a, b) -> str:
        """'collides with', 'is closer than the clearance to', or '' (far enough)."""
        if collide(a, b):
            return "collides with"
        if self.margin > 0 and too_close(a, b, self.margin):
            d = max(distance(a, b), 0.0) * 1000
            return f"is {d:.2f} mm (under the clearance of {self.margin * 1000:g} mm) from"
        return ""


def distance(a: fcl.CollisionObject, b: fcl.CollisionObject) -> float:
    """FCL's distance between two objects (negative when they touch)."""
    return float(fcl.distance(a, b, fcl.DistanceRequest(), fcl.DistanceResult()))


def too_close(a: fcl.CollisionObject, b: fcl.CollisionObject, margin: float) -> bool:
    """True if the objects touch or are less than ``margin`` apart (FCL distance)."""
    return distance(a, b) < margin


def _close_pairs(
    A: np.ndarray, ia: np.ndarray, B: np.ndarray, ib: np.ndarray, reach2: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``np.nonzero`` (sample, pair) of the pairs ``p`` whose centres ``A[:, ia[p]]`` and
    ``B[:, ib[p]]`` (shapes (m, ., 3)) are within ``sqrt(reach2[p])`` of each other.

    A pair whose two boxes around all m centres are farther apart than its reach is
    within reach in no sample (the boxes' gap is at most any sample's distance), so only
    the other pairs are measured sample by sample: the same indices, in the same order,
    as measuring them all.
    """
    m = len(A)
    if m == 0 or len(ia) == 0:
        return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
    alo, ahi = A.min(axis=0)[ia], A.max(axis=0)[ia]
    blo, bhi = B.min(axis=0)[ib], B.max(axis=0)[ib]
    gap = np.maximum(np.maximum(alo - bhi, blo - ahi), 0.0)
    maybe = np.flatnonzero(np.einsum("pk,pk->p", gap, gap) <= reach2)
    d = A[:, ia[maybe]] - B[:, ib[maybe]]
    rows, cols = np.nonzero(np.einsum("...k,...k->...", d, d) <= reach2[maybe])
    return rows, maybe[cols]


def _by_row(nonzero: tuple[np.ndarray, ...], m: int) -> dict[int, list]:
    """``np.nonzero`` of an (m, ...) array as {row: [the rest of each index, in order]}
    (an int for an (m, n) array, a list for more dimensions)."""
    rows = nonzero[0]
    rest = nonzero[1].tolist() if len(nonzero) == 2 else np.stack(nonzero[1:], axis=1).tolist()
    if len(rows) == 0:
        return {}
    cuts = np.flatnonzero(np.diff(rows)) + 1
    starts = [0, *cuts.tolist()]
    ends = [*cuts.tolist(), len(rows)]
    return {int(rows[a]): rest[a:b] for a, b in zip(starts, ends, strict=True)}


def interpolate(q0, q1, resolution: float = DENSE_RESOLUTION) -> np.ndarray:
    """States from ``q0`` to ``q1`` no more than ``resolution`` apart per joint. Shape: (n, dof)."""
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    n = max(1, math.ceil(float(np.max(np.abs(q1 - q0), initial=0.0)) / resolution))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return q0 + t * (q1 - q0)


def _moved(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Points ``p`` (..., 3) moved by the rigid transforms ``T`` (m, ..., 4, 4): (m, ..., 3).
    Three multiply-adds, not ``einsum``: a few times quicker on these small trailing axes."""
    out = T[..., :3, 3].copy()
    for j in range(3):
        out += T[..., :3, j] * p[..., j, None]
    return out
