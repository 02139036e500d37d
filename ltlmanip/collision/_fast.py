"""The planner's checker: a sphere broad phase over whole batches in front of FCL.

Every robot shape, and a held object, is covered by fitted spheres
(:mod:`ltlmanip.collision._spheres`). For a batch of configurations the spheres'
centres come from one matrix product per moving frame; a test is a (sphere, world
body) pair, against the body's exact box, cylinder or sphere (a mesh body: a box
around it), or a (sphere, sphere) pair between robot shapes or the held object.
Tests whose spheres stay apart over the whole batch's bounding boxes are dropped
at once; the rest are evaluated per configuration. A sphere farther than the margin
from what it is tested against proves that part of the shape clear, because the
spheres cover the shapes; every pair a sphere cannot clear goes to FCL, which
stays the judge. The spheres only ever *clear* pairs.

With compiled kinematics (the world's ``compiled``), the same tests run first in one
numba kernel per batch, fused with FK (:mod:`ltlmanip.collision._sphere_kernel`): it
clears exactly the states this numpy path clears and lists exactly its candidate
pairs (``tests/test_collision_sphere_kernel.py`` holds the two equal); FCL judges
those pairs of the states it cannot clear. Its slack per state (a lower bound of the
clearance) lets :meth:`SphereChecker.motion_valid` certify stretches of an edge
without sampling them (docs/collision.md, "Adaptive edge stepping").
"""

from __future__ import annotations

import types
from dataclasses import dataclass

import numpy as np

from ltlmanip._compiled import import_compiled
from ltlmanip.collision._checker import DENSE_RESOLUTION, StateChecker, _by_row, interpolate
from ltlmanip.collision._lipschitz import (
    common_ancestor,
    contributions,
    joint_of,
    motion_bounds,
    strictly_below,
)
from ltlmanip.collision._shapes import BOX, CYLINDER
from ltlmanip.collision._spheres import transformed
from ltlmanip.collision._world import NO_ALLOWANCE, Allowance, CollisionWorld
from ltlmanip.robot import frames_batch
from ltlmanip.world import WorldState

COARSE_STRIDE = 8
"""An edge of many states is checked every this many states first."""


@dataclass(frozen=True)
class _SphereSet:
    """The robot's and a held object's fitted spheres, the same for every world state
    holding that object with that grasp (kept in ``CollisionWorld.sphere_sets``)."""

    ok: np.ndarray
    """Which of the (n_shapes, k) padded sphere slots are real spheres."""
    table: np.ndarray
    """Index of each shape's spheres in the sphere list (padding: 0, masked)."""
    shape_of: np.ndarray
    """The shape of each fitted robot sphere."""
    radius: np.ndarray
    """Radius of every fitted sphere (the robot's, then the held object's)."""
    held_ids: np.ndarray
    """The held object's sphere indices."""
    n_points: int
    """How many centres are moved: the spheres', the shapes' and the held origin."""
    by_frame: list
    """Per moving frame: sphere indices, their homogeneous local centres (4, n), frame
    (one small product per frame: a single product over all frames would be mostly
    zeros, and large enough for a multi-threaded BLAS, slow on a busy machine)."""
    sph: np.ndarray
    """The fitted spheres: local centre and radius. Shape: (n, 4)."""
    frame_of: np.ndarray
    """The moving frame of each centre."""


class SphereChecker(StateChecker):
    """:class:`StateChecker` whose batches pass the sphere broad phase before FCL."""

    def __init__(
        self,
        world: CollisionWorld,
        state: WorldState,
        allow: Allowance = NO_ALLOWANCE,
        margin: float = 0.0,
    ):
        super().__init__(world, state, allow, margin)
        key = (state.held, state.grasp if state.held is not None else None)
        if key not in world.sphere_sets:  # the same for every world state holding that
            world.sphere_sets[key] = self._sphere_set(world, state)
        spheres: _SphereSet = world.sphere_sets[key]
        self._sph_ok, self._sph_table = spheres.ok, spheres.table
        self.sph_radius, self._held_ids = spheres.radius, spheres.held_ids
        self._n_points, self._by_frame = spheres.n_points, spheres.by_frame
        shape_of, sph, frame_of = spheres.shape_of, spheres.sph, spheres.frame_of
        n_shapes = len(self._sph_ok)
        ok = self._sph_ok
        env = self.env
        self.body_R = np.array([x.pose[:3, :3] for x in env]).reshape(-1, 3, 3)
        self.body_c = np.array([x.pose[:3, 3] for x in env]).reshape(-1, 3)
        self.body_form = np.array([x.form for x in env], dtype=int)
        self.body_dims = np.array([x.dims for x in env]).reshape(-1, 3)
        self.states = 0
        """Configurations checked by :meth:`first_invalid` (counter for benchmarks)."""
        self.narrow = 0
        """Of those, the ones the spheres could not clear (sent to FCL)."""
        self.samples = 0
        """Samples of the edges :meth:`motion_valid` and :meth:`edge_valid` took (each
        certified by a probe's slack or checked; for benchmarks)."""
        n_fit = len(self.sph_radius)
        if key not in world.motion_rates:  # the same for every world state holding that
            world.motion_rates[key] = (
                motion_bounds(self.model, sph, frame_of[:n_fit]),
                self._pair_rates(sph, frame_of[:n_fit], shape_of),
            )
        self.lipschitz, self.pair_rates = world.motion_rates[key]
        """Per joint: how far (m) any point of the robot and the held object moves, at
        most, per unit change of that joint (see :func:`motion_bounds`); and per weight of
        the compiled kernels (robot shapes against the bodies, self pairs, the held object
        against the bodies, arm shapes against the held object), how fast (m per unit
        joint change, per joint) that kind of pair's distance can change. Shapes:
        (n_joints,) and (n_weights, n_joints)."""
        self._lims = np.stack([self.model.lower - 1e-9, self.model.upper + 1e-9])
        """Joint limits with first_invalid's tolerance (rows: lower, upper)."""
        n_pairs, n_arm = len(self.sa), len(self.arm_ids)
        self._metres = np.r_[np.ones(n_shapes), np.full(n_pairs, 0.5), 1.0, np.full(n_arm, 0.5)]
        """Weights for a slack in metres (see :meth:`slack`)."""
        self._kernel: types.ModuleType | None = None
        self._geo: tuple = ()
        if self.compiled:
            self._kernel = import_compiled("ltlmanip.collision._sphere_kernel")
            self._geo = self._kernel_arrays(self._kernel.pack, sph, frame_of[:n_fit], ok)

    def _sphere_set(self, world: CollisionWorld, state: WorldState) -> _SphereSet:
        """The robot's and the held object's fitted spheres."""
        C, R = world.link_spheres()
        n_shapes, k = R.shape
        ok = np.isfinite(R)
        table = np.where(ok, np.cumsum(ok.ravel()).reshape(n_shapes, k) - 1, 0)
        shape_of = np.repeat(np.arange(n_shapes), k)[ok.ravel()]
        local = [C[ok], self.consts[:, :3, 3]]
        radius = [R[ok]]
        frame = [self.idx[shape_of], self.idx]
        if self.held is not None:
            assert state.held is not None
            hc, hr = world.object_spheres(state.held)
            local.insert(1, transformed(hc, self.T_frame_held))
            radius.append(hr)
            frame.insert(1, np.full(len(hr), self.held_frame))
            local.append(self.T_frame_held[None, :3, 3])
            frame.append(np.array([self.held_frame]))
        sph_radius = np.concatenate(radius)
        held_ids = np.arange(int(ok.sum()), len(sph_radius))
        pts, frame_of = np.concatenate(local), np.concatenate(frame)
        by_frame = []
        for f in np.unique(frame_of).tolist():
            on = frame_of == f
            by_frame.append((np.flatnonzero(on), np.c_[pts[on], np.ones(on.sum())].T, f))
        n_fit = len(sph_radius)
        sph = np.ascontiguousarray(np.c_[pts[:n_fit], sph_radius])
        return _SphereSet(
            ok=ok,
            table=table,
            shape_of=shape_of,
            radius=sph_radius,
            held_ids=held_ids,
            n_points=len(pts),
            by_frame=by_frame,
            sph=sph,
            frame_of=frame_of,
        )

    def _pair_rates(self, sph: np.ndarray, sfr: np.ndarray, shape_of: np.ndarray) -> np.ndarray:
        """:attr:`pair_rates`: a shape's own motion bound against the static bodies; for
        two pieces, the sum of their bounds relative to their deepest common frame
        (docs/collision.md, "Adaptive edge stepping")."""
        m = self.model
        n_robot = len(shape_of)
        per_frame = contributions(m, sph, sfr)
        below, onehot = strictly_below(m), joint_of(m)

        def rate(rows, c: int = 0) -> np.ndarray:
            return ((per_frame[rows] * below[c]) @ onehot).max(axis=0, initial=0.0)

        held = np.arange(n_robot, len(sph))
        shapes = [np.flatnonzero(shape_of == k) for k in range(len(self.idx))]
        out = [rate(r) for r in shapes]
        for a, b in zip(self.sa.tolist(), self.sb.tolist(), strict=True):
            c = common_ancestor(m, int(self.idx[a]), int(self.idx[b]))
            out.append(rate(shapes[a], c) + rate(shapes[b], c))
        if self.held is None:
            out.append(np.zeros(m.n_joints))
            return np.array(out)
        out.append(rate(held))
        for a in self.arm_ids.tolist():
            c = common_ancestor(m, int(self.idx[a]), int(self.held_frame))
            out.append(rate(shapes[a], c) + rate(held, c))
        return np.array(out)

    def _kernel_arrays(self, pack, sph: np.ndarray, sfr: np.ndarray, ok: np.ndarray) -> tuple:
        """The geometry arguments of the compiled kernels, packed by ``pack`` (see
        :mod:`ltlmanip.collision._sphere_kernel`)."""
        ends = np.cumsum(ok.sum(axis=1))
        shi = np.stack([self.idx, ends - ok.sum(axis=1), ends], axis=1)
        shp = np.column_stack([self.consts[:, :3, 3], self.radii])
        env = self.env
        bod = np.concatenate(  # per body: box lo, hi, centre, rotation, dims, form
            [
                self.env_lo,
                self.env_hi,
                self.body_c,
                self.body_R.reshape(-1, 9),
                self.body_dims,
                self.body_form[:, None].astype(float),
            ],
            axis=1,
        )
        held_ok = np.ones(len(env), dtype=np.uint8)
        hinfo = np.zeros(3, dtype=np.int64)
        hloc = np.zeros(4)
        if self.held is not None:
            assert self.state.held is not None
            held_ok = self.held_allowed.astype(np.uint8)
            hinfo[:] = self.held_frame, self._held_ids[0], self._held_ids[-1] + 1
            hloc[:] = *self.T_frame_held[:3, 3], self.world.object_geom[self.state.held][1]
        pairs = np.stack([self.sa, self.sb], axis=1) if len(self.sa) else np.zeros((0, 2))
        floats, ints = pack(
            sph, sfr, shp, shi, pairs, self.arm_ids, bod, self.env_allowed, held_ok, hinfo, hloc
        )
        return floats, ints, self.margin

    # -- the planner's entry points ----------------------------------------------------------
    def valid(self, q) -> bool:
        return self.model.within_limits(q) and self.valid_in_bounds(q)

    def valid_in_bounds(self, q) -> bool:
        """A configuration within limits (the planner's samples): cleared by the compiled
        spheres, or FCL on the pairs they cannot clear (without compiled FK: the
        reference's scalar path, quicker than a numpy batch of one)."""
        k = self._kernel
        if k is None:
            return super().valid_in_bounds(q)
        Q = np.ascontiguousarray(q, dtype=np.float64)[None]
        if len(k.batch_candidates(Q, self._lims, *self.model.kin, *self._geo, True)[0]) == 0:
            return True
        return self._kernel_judged(Q) is None

    def motion_valid(self, q0, q1, step: float = DENSE_RESOLUTION) -> bool:
        """The edge from ``q0`` (already known valid) to ``q1`` valid at every sample
        ``step`` (max joint change) apart, certified by the spheres' slack where it is
        large (:meth:`edge_walk`), each sample checked otherwise."""
        return self._walk_valid(q0, q1, step, 1)

    def edge_valid(self, q0, q1, resolution: float = DENSE_RESOLUTION) -> bool:
        return self._walk_valid(q0, q1, resolution, 0)

    def _walk_valid(self, q0, q1, step: float, first: int) -> bool:
        q0 = np.ascontiguousarray(q0, dtype=np.float64)
        q1 = np.ascontiguousarray(q1, dtype=np.float64)
        n = -1
        if self._kernel is not None:
            left, n = self.edge_walk(q0, q1, step, first)
        if n < 0:  # not compiled, or an end outside the limits
            return self.all_valid(interpolate(q0, q1, step)[first:])
        if len(left) == 0:
            return True
        t = left * (1.0 / n)  # numpy's linspace(0, 1, n + 1)[left], as the kernel steps
        t[left == n] = 1.0
        return self.all_valid(q0 + t[:, None] * (q1 - q0), cleared=False)

    def edge_walk(self, q0, q1, step: float, first: int = 0) -> tuple[np.ndarray, int]:
        """Samples ``first..n`` of the edge (``n`` steps of at most ``step`` per joint, as
        :func:`interpolate` takes them) that the spheres' slack does not certify (sorted:
        FCL must judge them), and ``n`` (-1: an end outside the joint limits, nothing
        walked). A certified sample, and the motion around it that its slack covers, is
        free (docs/collision.md, "Adaptive edge stepping")."""
        assert self._kernel is not None, "the walk is compiled"
        if not step > 0.0:  # the kernel divides by it (error_model numpy: no exception)
            raise ValueError(f"edge step must be positive, got {step}")
        kin, (floats, ints, margin) = self.model.kin, self._geo
        left, n, probes = self._kernel.walk_edge(
            q0, q1, step, first, self._lims, self.pair_rates, *kin, floats, ints, margin
        )
        self.states += probes
        self.samples += max(n + 1 - first, 0)
        return left, n

    def slack(self, Q) -> np.ndarray:
        """Per configuration of ``Q`` (within limits): the compiled spheres' slack, a lower
        bound (m) of the distance to everything checked minus the margin (self pairs and
        the held object against the arm: half of it), or -1 where they cannot clear it."""
        assert self._kernel is not None, "the slack is compiled"
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
        return self._kernel.batch_slack(Q, *self.model.kin, *self._geo, self._metres)

    def clears(self, Q) -> np.ndarray:
        """Which configurations of ``Q`` (within limits) the compiled spheres clear (those
        with a slack, without computing it; none from the first one outside the joint
        limits on). Shape: (m,)."""
        assert self._kernel is not None, "compiled"
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
        rows, _, m = self._kernel.batch_candidates(Q, self._lims, *self.model.kin, *self._geo, True)
        out = np.ones(len(Q), dtype=bool)
        out[rows[:, 0]] = False
        out[m:] = False  # outside the limits: not cleared
        return out

    def numpy_clears(self, Q) -> np.ndarray:
        """Which configurations of ``Q`` the numpy sphere path leaves no candidate pair
        (the reference of the compiled one). Shape: (m,)."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        rows = self.candidates(frames_batch(self.model, Q, compiled=self.compiled))
        out = np.ones(len(Q), dtype=bool)
        out[sorted(set().union(*rows))] = False
        return out

    def all_valid(self, Q: np.ndarray, *, cleared: bool = True) -> bool:
        """Every configuration of ``Q`` valid: a sparse batch first (most colliding edges
        fail there), then the configurations in between as a second batch. ``cleared``
        False: the compiled spheres already failed to clear them (FCL's turn)."""
        check = self.first_invalid
        if not cleared:
            check = self._judged_invalid if self._kernel is None else self._kernel_judged
        if len(Q) <= 4 * COARSE_STRIDE:
            return check(Q) is None
        coarse = np.zeros(len(Q), dtype=bool)
        coarse[COARSE_STRIDE - 1 :: COARSE_STRIDE] = True
        coarse[-1] = True
        return check(Q[coarse]) is None and check(Q[~coarse]) is None

    def first_invalid(self, Q) -> int | None:
        """Index of the first invalid configuration of ``Q``, or None (see the module):
        the compiled spheres clear what they can, FCL judges the rest."""
        k = self._kernel
        if k is None:
            return self._numpy_first_invalid(Q)
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
        self.states += len(Q)
        rows, _, limit = k.batch_candidates(Q, self._lims, *self.model.kin, *self._geo, True)
        if len(rows):  # one row per state the spheres cannot clear, in order
            i = self._kernel_judged(Q[rows[:, 0]])
            if i is not None:
                return int(rows[i, 0])
        return None if limit == len(Q) else limit

    def _numpy_first_invalid(self, Q) -> int | None:
        """:meth:`first_invalid` without compiled FK: the numpy spheres, then FCL."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        self.states += len(Q)
        bad = np.flatnonzero(
            ~np.all((self.model.lower - 1e-9 <= Q) & (self.model.upper + 1e-9 >= Q), axis=1)
        )
        limit = int(bad[0]) if len(bad) else len(Q)
        if limit == 0:
            return 0
        i = self._judged_invalid(Q[:limit])
        if i is not None:
            return i
        return None if limit == len(Q) else limit

    def kernel_candidates(self, Q) -> tuple[list[list[list]], np.ndarray]:
        """Per configuration of ``Q`` (within limits), the pairs the compiled spheres cannot
        clear, per check kind as :meth:`candidates` lists them ([shape, body] pairs, self
        pairs, bodies near the held object, arm shapes near it), and the frames."""
        assert self._kernel is not None, "the candidates are compiled"
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
        rows, F, m = self._kernel.batch_candidates(
            Q, self._lims, *self.model.kin, *self._geo, False
        )
        assert m == len(Q), "configurations within the joint limits"
        out: list[list[list]] = [[[], [], [], []] for _ in range(len(Q))]
        for i, kind, a, b in rows.tolist():
            out[i][kind].append([a, b] if kind == 0 else a)
        return out, F

    def _kernel_judged(self, Q) -> int | None:
        """Index of the first invalid configuration of ``Q`` (within limits): FCL on the
        pairs the compiled spheres cannot clear (the same pairs as :meth:`candidates`)."""
        cands, F = self.kernel_candidates(Q)
        for i, c in enumerate(cands):
            if not (c[0] or c[1] or c[2] or c[3]):
                continue
            self.narrow += 1
            P = F[i, self.idx] @ self.consts
            H = None if self.held is None else F[i, self.held_frame] @ self.T_frame_held
            if not self._valid_candidates(P, H, c):
                return i
        return None

    def _judged_invalid(self, Q) -> int | None:
        """Index of the first invalid configuration of ``Q`` (within limits) by the numpy
        spheres' candidates and FCL."""
        F = frames_batch(self.model, Q, compiled=self.compiled)
        rows = self.candidates(F)
        for i in sorted(set().union(*rows)):
            self.narrow += 1
            P = F[i, self.idx] @ self.consts
            H = None if self.held is None else F[i, self.held_frame] @ self.T_frame_held
            if not self._valid_candidates(P, H, [r.get(i, ()) for r in rows]):
                return i
        return None

    def centres(self, F: np.ndarray) -> np.ndarray:
        """World centres of every sphere for frames ``F`` (m, n_frames, 4, 4): (m, S, 3),
        the fitted spheres first, then each shape's bounding sphere centre, then the held
        object's origin."""
        m = len(F)
        X = np.empty((m, self._n_points, 3))
        for ids, Ph, f in self._by_frame:
            W = F[:, f, :3, :].reshape(-1, 4) @ Ph
            X[:, ids] = W.reshape(m, 3, -1).transpose(0, 2, 1)
        return X

    def candidates(self, F: np.ndarray) -> list[dict[int, list]]:
        """FCL pairs the spheres cannot clear, per check kind (shape-body, self pair,
        held-body, held-arm): {sample: [candidates]}. The reference broad phase (one
        bounding sphere per shape) runs first; its candidates are tried again with the
        fitted spheres."""
        m = len(F)
        X = self.centres(F)
        n = len(self.sph_radius)
        C = X[:, n : n + len(self.idx)]
        h = X[:, -1] if self.held is not None else None
        kinds = self._pairs(C, h)
        out = [self._refine_env(X, *kinds[0]), self._refine_self(X, *kinds[1])]
        if h is not None:
            out += [self._refine_held_env(X, *kinds[2]), self._refine_held_arm(X, *kinds[3])]
        return [_by_row(k, m) for k in out]

    def _body_near(self, P: np.ndarray, ok: np.ndarray, b: np.ndarray, reach) -> np.ndarray:
        """Whether any of the points ``P`` (t, k, 3; masked by ``ok``) is within ``reach``
        (t, k) of body ``b[t]``'s box, cylinder or sphere. Shape: (t,)."""
        d = P - self.body_c[b][:, None]
        R = self.body_R[b][:, None]
        p = d[..., 0, None] * R[..., 0, :] + d[..., 1, None] * R[..., 1, :]
        p += d[..., 2, None] * R[..., 2, :]
        dims = self.body_dims[b][:, None]
        form = self.body_form[b][:, None]
        q = np.maximum(np.abs(p) - dims, 0.0)
        box2 = (q * q).sum(axis=-1)
        radial = np.maximum(np.sqrt(p[..., 0] ** 2 + p[..., 1] ** 2) - dims[..., 0], 0.0)
        cyl2 = radial**2 + q[..., 2] ** 2
        ball = np.maximum(np.sqrt((p * p).sum(axis=-1)) - dims[..., 0], 0.0)
        d2 = np.where(form == BOX, box2, np.where(form == CYLINDER, cyl2, ball**2))
        return np.any(ok & (d2 <= reach**2), axis=1)

    def _refine_env(self, X, i, s, b):
        if len(i) == 0:
            return i, s, b
        ids = self._sph_table[s]
        near = self._body_near(
            X[i[:, None], ids], self._sph_ok[s], b, self.sph_radius[ids] + self.margin
        )
        return i[near], s[near], b[near]

    def _refine_self(self, X, i, p):
        if len(i) == 0:
            return i, p
        A, B = self._sph_table[self.sa[p]], self._sph_table[self.sb[p]]
        d = X[i[:, None, None], A[:, :, None]] - X[i[:, None, None], B[:, None, :]]
        reach = self.sph_radius[A][:, :, None] + self.sph_radius[B][:, None]
        ok = self._sph_ok[self.sa[p]][:, :, None] & self._sph_ok[self.sb[p]][:, None]
        near = np.any(ok & ((d * d).sum(axis=-1) <= reach**2), axis=(1, 2))
        return i[near], p[near]

    def _refine_held_env(self, X, i, b):
        if len(i) == 0:
            return i, b
        H = X[:, self._held_ids][i]
        ok = np.ones(H.shape[:2], dtype=bool)
        near = self._body_near(H, ok, b, self.sph_radius[self._held_ids][None] + self.margin)
        return i[near], b[near]

    def _refine_held_arm(self, X, i, k):
        if len(i) == 0:
            return i, k
        s = self.arm_ids[k]
        A = self._sph_table[s]
        hid = self._held_ids
        d = X[i[:, None, None], A[:, :, None]] - X[i][:, None, hid]
        reach = self.sph_radius[A][:, :, None] + self.sph_radius[hid] + self.margin
        ok = self._sph_ok[s][:, :, None]
        near = np.any(ok & ((d * d).sum(axis=-1) <= reach**2), axis=(1, 2))
        return i[near], k[near]
