"""A polyline with smooth corner blends: the geometric path a motion is timed along.

Each interior corner of the validated polyline is replaced by a quintic Bézier
blend that leaves the incoming edge ``ℓ`` before the corner and joins the
outgoing edge ``ℓ`` after it (control points: three on each edge, the corner
twice). The blend is tangent to both edges with zero curvature where it
meets them, so the path is C² in its parameter ``s`` (Euclidean joint-space
length on the straight parts). Away from its corners the path *is* the
polyline, which the planner has already validated; only blends (and the
time-law's tiny deviations) need re-checking.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

BLEND = 0.1
"""Largest blend reach ``ℓ`` (rad of joint-space distance from the corner along each edge)."""
REVERSAL = -0.98
"""Corners whose edge directions have a cosine below this get no blend (the robot stops)."""


def _bernstein(u: np.ndarray, n: int) -> np.ndarray:
    """Bernstein basis of degree n at u. Shape: (len(u), n + 1)."""
    k = np.arange(n + 1)
    return np.array([comb(n, i) for i in k]) * u[:, None] ** k * (1 - u[:, None]) ** (n - k)


@dataclass(frozen=True)
class Element:
    """One piece of the path: a straight stretch or a corner blend."""

    start: float
    """Path parameter where it starts."""
    length: float
    """Its parameter length (> 0)."""
    control: np.ndarray
    """Line: (2, n_joints) end points; blend: (6, n_joints) Bézier control points."""
    edge: int
    """Line: index j of the polyline edge (W[j], W[j+1]) it lies on; blend: -1 - corner index."""
    ease: str = ""
    """Line only: "in", "out" or "both" where the path starts/stops (zero path speed there)."""


@dataclass(frozen=True)
class BlendedPath:
    """The polyline ``waypoints`` with blends at the corners listed in ``blended``."""

    waypoints: np.ndarray
    """Validated polyline. Shape: (m, n_joints)."""
    elements: tuple[Element, ...]

    @property
    def length(self) -> float:
        last = self.elements[-1]
        return last.start + last.length

    @classmethod
    def build(cls, waypoints: np.ndarray, blended: frozenset[int] | None = None) -> BlendedPath:
        """Blend every interior corner (``blended`` None) or only the corners listed."""
        W = np.asarray(waypoints, dtype=float)
        m = len(W)
        edges = np.diff(W, axis=0)
        lengths = np.linalg.norm(edges, axis=1)
        unit = edges / lengths[:, None]
        reach = np.zeros(m)
        for c in range(1, m - 1):
            if blended is not None and c not in blended:
                continue
            if float(unit[c - 1] @ unit[c]) < REVERSAL:
                continue
            reach[c] = min(BLEND, lengths[c - 1] / 2, lengths[c] / 2)
        elements: list[Element] = []
        s = 0.0
        for j in range(m - 1):
            a = W[j] + reach[j] * unit[j]
            b = W[j + 1] - reach[j + 1] * unit[j]
            straight = float(np.linalg.norm(b - a))
            ease = ("in" if j == 0 else "") + ("out" if j == m - 2 else "")
            ease = "both" if ease == "inout" else ease
            span = 1.5 * straight if ease in ("in", "out") else straight
            elements.append(
                Element(start=s, length=span, control=np.stack([a, b]), edge=j, ease=ease)
            )
            s += span
            c = j + 1
            if c < m - 1 and reach[c] > 0:
                ell, y1, y2 = reach[c], unit[j], unit[c]
                P = np.stack(
                    [
                        W[c] - ell * y1,
                        W[c] - ell / 2 * y1,
                        W[c],
                        W[c],
                        W[c] + ell / 2 * y2,
                        W[c] + ell * y2,
                    ]
                )
                elements.append(Element(start=s, length=2.5 * ell, control=P, edge=-1 - c))
                s += 2.5 * ell
        return cls(W, tuple(elements))

    def stops(self) -> list[int]:
        """Interior corners without a blend (the path has a kink there: the robot must stop)."""
        blends = {-1 - e.edge for e in self.elements if e.edge < 0}
        return [c for c in range(1, len(self.waypoints) - 1) if c not in blends]

    def corner_near(self, s: float) -> int | None:
        """The interior corner whose blend (or nearest blend) holds path parameter ``s``."""
        e = self.elements[int(self.element_at(np.array([s]))[0])]
        if e.edge < 0:
            return -1 - e.edge
        m = len(self.waypoints)
        ends = [c for c in (e.edge, e.edge + 1) if 0 < c < m - 1]
        if not ends:
            return None
        return ends[0] if len(ends) == 1 or s < e.start + e.length / 2 else ends[1]

    def element_at(self, s: np.ndarray) -> np.ndarray:
        """Index of the element each path parameter falls in. Shape: (len(s),)."""
        starts = np.array([e.start for e in self.elements])
        return np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(self.elements) - 1)

    def __call__(self, s, order: int = 0) -> np.ndarray:
        """Positions (order 0) or derivatives d/ds (1, 2, 3) at ``s``. Shape: (len(s), n)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.zeros((len(s), self.waypoints.shape[1]))
        which = self.element_at(s)
        for i in np.unique(which):
            e = self.elements[i]
            mask = which == i
            u = np.clip((s[mask] - e.start) / e.length, 0.0, 1.0)
            out[mask] = _element(e, u, order)
        return out


def _element(e: Element, u: np.ndarray, order: int) -> np.ndarray:
    P = e.control
    if len(P) == 2:  # straight: q = P0 + (P1 - P0) h(u)
        h = _EASE[e.ease][order](u)
        return P[0] * (order == 0) + h[:, None] * (P[1] - P[0]) / e.length**order
    D = P
    for _ in range(order):  # hodograph: derivative control points, degree drops by one
        D = (len(D) - 1) * np.diff(D, axis=0)
    return _bernstein(u, len(D) - 1) @ D / e.length**order


def _ease_in(u):  # 1.5u² - 0.5u³: h(0) = h'(0) = 0, h(1) = 1, h'(1) = 1.5, h''(1) = 0
    return (1.5 * u**2 - 0.5 * u**3, 3 * u - 1.5 * u**2, 3 - 3 * u, -3 + 0 * u)


def _ease_out(u):  # 1 - h_in(1 - u)
    h = _ease_in(1 - u)
    return (1 - h[0], h[1], -h[2], h[3])


def _both(u):  # smoothstep: at rest at both ends
    return (3 * u**2 - 2 * u**3, 6 * u - 6 * u**2, 6 - 12 * u, -12 + 0 * u)


def _straight(u):
    return (u, 1 + 0 * u, 0 * u, 0 * u)


_EASE = {
    ease: tuple((lambda u, k=k, f=f: f(u)[k]) for k in range(4))
    for ease, f in (("", _straight), ("in", _ease_in), ("out", _ease_out), ("both", _both))
}
"""Shape h(u) of a straight element and its derivatives (order 0-3), by ease."""
