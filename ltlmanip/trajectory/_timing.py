"""Timing a motion: smooth, time-optimal, checked; the polyline where smoothing is unsafe.

A motion is a sequence of rest-to-rest :class:`Part` s (a grasp stops at its
contact). Each part starts as one piece: its polyline with blended corners
(:class:`~ltlmanip.trajectory._blend.BlendedPath`), or, for a part re-checked
in full, a spline through its thinned waypoints. The piece is timed by
TOPP-RA (:mod:`~ltlmanip.trajectory._reach`), sampled densely
(:func:`~ltlmanip.trajectory._quintic.dense`) and checked by the part's
``first_invalid``; where a sample fails, the piece is split at the corner whose
blend it belongs to (the robot stops there, on the polyline) and both halves are
retried. Straight pieces are the polyline.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass

import numpy as np

from ltlmanip.errors import TimingError
from ltlmanip.trajectory._blend import BlendedPath
from ltlmanip.trajectory._limits import LIMIT_TOLERANCE, Limits
from ltlmanip.trajectory._quintic import RATE_SUBSAMPLES, Points, dense
from ltlmanip.trajectory._reach import TimeOptimal
from ltlmanip.trajectory._spline import SplinePath

log = logging.getLogger(__name__)

FirstInvalid = Callable[[np.ndarray], "int | None"]
"""Index of the first invalid configuration of an array of shape (m, n_joints), or None."""


@dataclass(frozen=True)
class Part:
    """Waypoints the robot traverses from rest to rest, and how to check them."""

    waypoints: tuple[tuple[float, ...], ...]
    """Validated polyline. Shape: (m, n_joints)."""
    first_invalid: FirstInvalid
    """Collision check of dense samples (joint limits are checked here)."""
    validated: bool = False
    """The polyline's edges were checked densely in this same world: samples on them are
    not re-checked."""
    world: Hashable | None = None
    """What ``first_invalid`` checks against (world state and allowances), if known: parts
    with equal worlds share a check, so a part re-checked in full whose samples were found
    free in its world before (a regrasp where the object was just placed) is not checked
    again within one :class:`PieceMemo`."""


@dataclass(frozen=True)
class TimedMotion:
    """The timed trajectory of a motion, with how it was obtained."""

    points: Points
    """Trajectory points (quintic between consecutive ones)."""
    pieces: int
    """Rest-to-rest pieces (at least one per part)."""
    corners: int
    """Waypoints where smoothing fell back to a stop (the smooth path left the free space)."""
    stretch: float
    """Largest time stretch applied to a piece to respect the limits between points (>= 1)."""


TopP = Callable[["BlendedPath | SplinePath", Limits], tuple[Points, np.ndarray]]


def time_motion(
    parts: Sequence[Part],
    limits: Limits,
    *,
    topp: TopP | None = None,
    memo: PieceMemo | None = None,
) -> TimedMotion:
    """Time ``parts`` one after the other; the robot is at rest between parts.

    ``topp`` times one piece (default: :func:`piece_timer` of ``limits``); ``memo`` keeps
    timed pieces across the motions of a plan (default: one for this motion).
    Raises :class:`TimingError` if a straight piece cannot be timed validly.
    """
    if memo is None:
        memo = PieceMemo(topp or piece_timer(limits), limits)
    assert memo.limits == limits
    chunks: list[Points] = []
    pieces = corners = 0
    stretch = 1.0
    for part in parts:
        for timed, split, k in _time_part(part, limits, memo):
            chunks.append(timed)
            pieces += 1
            corners += split
            stretch = max(stretch, k)
    if not chunks:  # no part moves: one point at rest
        q = np.asarray(parts[0].waypoints[:1], dtype=float)
        chunks = [Points(np.zeros(1), q, np.zeros_like(q), np.zeros_like(q))]
    return TimedMotion(_concatenate(chunks), pieces, corners, stretch)


SIMPLIFY = 0.001
"""Max joint deviation (rad or m) when thinning waypoints of a part that is re-checked in full
(a grasp's approach: IK waypoints along a Cartesian line, with joint-space jitter)."""
ON_LINE = 1e-9
"""Max joint distance (rad or m) of a point from a line for it to count as on the line."""


def piece_timer(limits: Limits) -> TopP:
    """TOPP-RA for ``limits`` (:class:`~ltlmanip.trajectory._reach.TimeOptimal`, numpy
    only); reuse it across motions."""
    return TimeOptimal(limits)


def _corners(waypoints) -> np.ndarray:
    """The waypoints without repeats and without those on the line between their neighbours
    (an approach interpolated along a joint-space line is one straight edge)."""
    W = np.asarray(waypoints, dtype=float)
    keep = [W[0]]
    for k in range(1, len(W)):
        if np.max(np.abs(W[k] - keep[-1])) <= ON_LINE:
            continue
        if len(keep) >= 2 and _on_segments(keep[-1][None], keep[-2][None], W[k][None])[0]:
            keep[-1] = W[k]
        else:
            keep.append(W[k])
    return np.array(keep)


def _time_part(part: Part, limits: Limits, memo: PieceMemo):
    """Yield (points, fallback stops, stretch) for each piece of ``part`` in order."""
    todo = memo.pieces(part)
    split = 0
    while todo:
        W = todo.pop(0)
        path = BlendedPath.build(W) if part.validated or len(W) == 2 else SplinePath(W)
        timed, s, samples, k = memo.piece(path)
        bad = _first_out_of_bounds(samples.q, limits)
        if bad is None:
            bad = memo.first_invalid(part, path, samples, np.interp(samples.t, timed.t, s))
        if bad is None:
            yield timed, split, k
            split = 0
            continue
        corner = path.corner_near(float(np.interp(samples.t[bad], timed.t, s)))
        if corner is None:
            raise TimingError(
                f"the timed straight edge from {_fmt(W[0])} to {_fmt(W[1])} fails its dense "
                f"check at t = {samples.t[bad]:.3f} s"
            )
        log.info(
            "the blend at corner %d of %d leaves the free space: stopping there", corner, len(W)
        )
        todo[:0] = _split(W, [corner])
        split += 1


def _pieces(part: Part) -> list[np.ndarray]:
    W = _corners(part.waypoints)
    if not part.validated and len(W) > 2:  # all re-checked anyway: drop IK jitter
        W = _simplify(W, SIMPLIFY)
    return _split(W, BlendedPath.build(W).stops()) if len(W) >= 2 else []


class PieceMemo:
    """The timed pieces of one plan under one set of limits, by path.

    A piece met again (a regrasp where the object was just placed) is taken from here, and
    one traversed backwards (a retreat along its approach) is the time reverse of the piece
    forwards: the same trajectory points and the same dense samples, in reverse order. For
    parts re-checked in full it also remembers the worlds (:attr:`Part.world`) in which all
    of a piece's samples were found free, so identical samples in an identical world are
    checked once.
    """

    def __init__(self, topp: TopP, limits: Limits):
        self.topp, self.limits = topp, limits
        self.done: dict[tuple, tuple[Points, np.ndarray, Points, float, float]] = {}
        """(path kind, waypoints) -> points, path parameter at points, dense samples,
        stretch, path length, of the piece as first timed."""
        self.split: dict[tuple, list[np.ndarray]] = {}
        """(validated, waypoints) of a part -> the waypoints of its pieces."""
        self.free: dict[tuple, set[Hashable]] = {}
        """(path kind, waypoints) as first timed -> worlds where all its samples are free."""

    def pieces(self, part: Part) -> list[np.ndarray]:
        """Waypoints of each rest-to-rest piece of ``part`` (before any fallback): its
        corners (thinned if re-checked in full), split where the path reverses. A part
        traversed backwards has the reversed pieces of the part forwards."""
        W = np.asarray(part.waypoints, dtype=float)
        key = (part.validated, W.shape, W.tobytes())
        if key not in self.split:
            back = self.split.get((part.validated, W.shape, W[::-1].tobytes()))
            if back is not None:
                return [w[::-1] for w in back[::-1]]
            self.split[key] = _pieces(part)
        return list(self.split[key])

    def _key(self, path: BlendedPath | SplinePath, W: np.ndarray) -> tuple:
        return type(path).__name__, W.shape, np.ascontiguousarray(W).tobytes()

    def piece(self, path: BlendedPath | SplinePath) -> tuple[Points, np.ndarray, Points, float]:
        """Points, path parameter at points, dense samples and stretch of ``path`` timed."""
        W = path.waypoints
        hit = self.done.get(self._key(path, W))
        if hit is not None:
            p, s, d, k, _ = hit
            return p, s, d, k
        back = self.done.get(self._key(path, W[::-1]))
        if back is not None:
            p, s, d, k, length = back
            return _reversed(p), length - s[::-1], _reversed(d), k
        p, s = self.topp(path, self.limits)
        p, d, k = _within_limits(p, self.limits)
        self.done[self._key(path, W)] = (p, s, d, k, path.length)
        return p, s, d, k

    def first_invalid(
        self, part: Part, path: BlendedPath | SplinePath, samples: Points, s: np.ndarray
    ) -> int | None:
        """:func:`_first_invalid`, skipped for a fully re-checked piece whose samples were
        found free in the same world before."""
        if part.validated or part.world is None:
            return _first_invalid(part, path, samples, s)
        W = path.waypoints
        key = self._key(path, W)
        if key not in self.done:  # timed as the reverse of the piece stored
            key = self._key(path, W[::-1])
        free = self.free.setdefault(key, set())
        if part.world in free:
            return None
        bad = _first_invalid(part, path, samples, s)
        if bad is None:
            free.add(part.world)
        return bad


def _reversed(p: Points) -> Points:
    """The time reverse of a motion from rest to rest."""
    return Points(p.t[-1] - p.t[::-1], p.q[::-1], -p.v[::-1], p.a[::-1])


def _simplify(W: np.ndarray, tolerance: float) -> np.ndarray:
    """Ramer-Douglas-Peucker: the fewest waypoints within ``tolerance`` (max-norm) of ``W``."""
    a, b = W[0], W[-1]
    d = b - a
    u = np.clip((W - a) @ d / float(d @ d), 0.0, 1.0)
    off = np.max(np.abs(W - (a + u[:, None] * d)), axis=1)
    k = int(np.argmax(off))
    if off[k] <= tolerance:
        return W[[0, -1]]
    return np.vstack([_simplify(W[: k + 1], tolerance)[:-1], _simplify(W[k:], tolerance)])


def _split(W: np.ndarray, corners) -> list[np.ndarray]:
    cuts = [0, *sorted(corners), len(W) - 1]
    return [W[a : b + 1] for a, b in itertools.pairwise(cuts)]


def _first_invalid(
    part: Part, path: BlendedPath | SplinePath, samples: Points, s: np.ndarray
) -> int | None:
    """First sample the part's check rejects; samples on a validated edge are not re-checked."""
    check = np.ones(len(samples), dtype=bool)
    if part.validated:
        assert isinstance(path, BlendedPath), "a validated part is timed along its polyline"
        edge = np.array([e.edge for e in path.elements])[path.element_at(s)]
        on_line = edge >= 0
        j = np.where(on_line, edge, 0)
        a, b = path.waypoints[j], path.waypoints[j + 1]
        check = ~(on_line & _on_segments(samples.q, a, b))
    index = np.flatnonzero(check)
    if len(index) == 0:
        return None
    bad = part.first_invalid(samples.q[index])
    return None if bad is None else int(index[bad])


def _on_segments(Q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise: Q[i] lies on the segment from a[i] to b[i] (within :data:`ON_LINE`)."""
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    # a segment of no length (a path that comes back to where it was): its one point
    u = np.divide(np.einsum("ij,ij->i", Q - a, d), dd, out=np.zeros(len(dd)), where=dd > 0)
    off = np.max(np.abs(Q - (a + u[:, None] * d)), axis=1)
    return (off <= ON_LINE) & (u >= 0.0) & (u <= 1.0)


def _within_limits(timed: Points, limits: Limits) -> tuple[Points, Points, float]:
    """Stretch time uniformly if the quintic between points exceeds a limit somewhere.

    Returns the points, their dense samples for collision checks and the stretch.
    """
    rates = dense(timed, per_interval=RATE_SUBSAMPLES)
    rv, ra = limits.ratios(rates.v, rates.a)
    k = max(1.0, rv, float(np.sqrt(ra)))
    if k <= 1.0 + LIMIT_TOLERANCE / 2:
        return timed, dense(timed), 1.0
    k *= 1.0 + LIMIT_TOLERANCE / 4
    timed = timed.scaled_in_time(k)
    return timed, dense(timed), k


def _first_out_of_bounds(Q: np.ndarray, limits: Limits) -> int | None:
    inside = np.all(
        (np.asarray(limits.lower) - 1e-9 <= Q) & (np.asarray(limits.upper) + 1e-9 >= Q), axis=1
    )
    bad = np.flatnonzero(~inside)
    return int(bad[0]) if len(bad) else None


def _concatenate(chunks: list[Points]) -> Points:
    t, q, v, a = [chunks[0].t], [chunks[0].q], [chunks[0].v], [chunks[0].a]
    end = chunks[0].t[-1]
    for c in chunks[1:]:  # each starts at rest where the previous one stopped: drop the repeat
        t.append(c.t[1:] + end)
        q.append(c.q[1:])
        v.append(c.v[1:])
        a.append(c.a[1:])
        end += c.t[-1]
    return Points(np.concatenate(t), np.vstack(q), np.vstack(v), np.vstack(a))


def _fmt(q) -> str:
    return "[" + ", ".join(f"{x:.3f}" for x in q) + "]"
