"""Two robots moving at once, checked against each other sample by sample.

Both robots' trajectories are sampled at the same instants: row ``i`` of one
batch and row ``i`` of the other are where the robots are at the same time.
Every part of one robot (each collision shape, and the object it holds) is
checked against every part of the other. A bounding sphere per part rules pairs
out over a whole chunk of samples at once; with ``fitted`` the parts' covering
spheres (:mod:`ltlmanip.collision._spheres`) rule out more. FCL judges every
pair the spheres cannot clear, sample by sample, in order.
"""

from __future__ import annotations

import fcl
import numpy as np

from ltlmanip.collision._checker import distance, too_close
from ltlmanip.collision._parts import RobotPart
from ltlmanip.robot import RobotModel, frames, frames_batch
from ltlmanip.world import RobotContact

CHUNK = 256
"""Samples per broad-phase batch (a contact early on ends the check before the rest)."""


class _Side:
    """One robot of the pair: its model and parts as arrays, and an FCL object per part."""

    def __init__(self, model: RobotModel, parts: tuple[RobotPart, ...]):
        self.model, self.parts = model, parts
        self.labels = [p.label for p in parts]
        self.frame = np.array([p.frame for p in parts], dtype=int)
        self.consts = np.stack([p.T_frame_part for p in parts]).reshape(-1, 4, 4)
        self.radius = np.array([p.radius for p in parts], dtype=float)
        self.objs = [fcl.CollisionObject(p.geometry, fcl.Transform()) for p in parts]
        k = max((len(p.spheres[1]) for p in parts), default=1)
        self.sph_c = np.zeros((len(parts), k, 3))
        """Covering sphere centres of each part in its moving frame, padded. Shape: (n, k, 3)."""
        self.sph_r = np.zeros((len(parts), k))
        self.sph_ok = np.zeros((len(parts), k), dtype=bool)
        """Which of the padded sphere slots are real spheres. Shape: (n, k)."""
        for j, p in enumerate(parts):
            c, r = p.spheres
            self.sph_c[j, : len(r)], self.sph_r[j, : len(r)], self.sph_ok[j, : len(r)] = c, r, True

    def centres(self, F: np.ndarray) -> np.ndarray:
        """Origin of every part for frames ``F`` (m, n_frames, 4, 4). Shape: (m, n, 3)."""
        Fs = F[:, self.frame]
        return np.einsum("mkij,kj->mki", Fs[..., :3, :3], self.consts[:, :3, 3]) + Fs[..., :3, 3]

    def spheres(self, F: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """World centres of part ``j[c]``'s covering spheres in sample ``i[c]``: (c, k, 3)."""
        T = F[i, self.frame[j]]
        return np.einsum("cab,ckb->cka", T[:, :3, :3], self.sph_c[j]) + T[:, None, :3, 3]

    def put(self, j: int, F: np.ndarray) -> fcl.CollisionObject:
        """Part ``j``'s FCL object, posed for one sample's frames ``F`` (n_frames, 4, 4)."""
        T = F[self.frame[j]] @ self.consts[j]
        o = self.objs[j]
        o.setRotation(T[:3, :3])
        o.setTranslation(T[:3, 3])
        return o


class RobotPairChecker:
    """Robot A (with what it holds) against robot B (with what it holds), both moving.

    Two parts closer than ``margin`` metres (FCL distance), or touching with a margin
    of 0, are a contact. Built by :meth:`CollisionWorld.pair_checker`, which names the
    parts ``robot/link`` and ``robot/holds object``.
    """

    def __init__(
        self,
        a: tuple[RobotModel, tuple[RobotPart, ...]],
        b: tuple[RobotModel, tuple[RobotPart, ...]],
        margin: float = 0.0,
        *,
        fitted: bool = False,
        compiled: bool = True,
    ):
        self.a, self.b = _Side(*a), _Side(*b)
        self.margin = float(margin)
        self.fitted = fitted
        """Whether the covering spheres refine the bounding spheres' broad phase."""
        self.compiled = compiled
        """FK by the compiled kernels, or (False) by numpy (see :mod:`ltlmanip.robot._fk`)."""
        self.reach2 = (self.a.radius[:, None] + self.b.radius[None] + self.margin) ** 2
        """Squared distance of two part origins below which the pair may meet. Shape: (nA, nB)."""
        self._request, self._result = fcl.CollisionRequest(), fcl.CollisionResult()
        self.samples = 0
        """Samples checked by :meth:`first_contact` (counter for benchmarks)."""
        self.narrow = 0
        """Of those, the ones the spheres could not clear (sent to FCL)."""

    def first_contact(self, QA, QB) -> int | None:
        """Index of the first sample at which A at ``QA[i]`` and B at ``QB[i]`` meet, or
        None. ``QA`` (m, nA joints) and ``QB`` (m, nB joints) are sampled at the same
        instants."""
        QA = np.atleast_2d(np.asarray(QA, dtype=float))
        QB = np.atleast_2d(np.asarray(QB, dtype=float))
        if len(QA) != len(QB):
            raise ValueError(f"{len(QA)} samples of one robot against {len(QB)} of the other")
        for s in range(0, len(QA), CHUNK):
            FA, FB = self._frames(QA[s : s + CHUNK], QB[s : s + CHUNK])
            self.samples += len(FA)
            i, ja, jb = self._candidates(FA, FB)
            if len(i) == 0:
                continue
            cuts = np.flatnonzero(np.diff(i)) + 1
            for rows in np.split(np.arange(len(i)), cuts):
                k = int(i[rows[0]])
                self.narrow += 1
                if self._meet(FA[k], FB[k], ja[rows].tolist(), jb[rows].tolist()):
                    return s + k
        return None

    def meeting(self, QA, QB) -> np.ndarray:
        """Per sample, whether A at ``QA[i]`` and B at ``QB[i]`` meet (every sample
        checked: for many unrelated pairs of configurations at once). Shape: (m,), bool."""
        QA = np.atleast_2d(np.asarray(QA, dtype=float))
        QB = np.atleast_2d(np.asarray(QB, dtype=float))
        if len(QA) != len(QB):
            raise ValueError(f"{len(QA)} samples of one robot against {len(QB)} of the other")
        out = np.zeros(len(QA), dtype=bool)
        for s in range(0, len(QA), CHUNK):
            FA, FB = self._frames(QA[s : s + CHUNK], QB[s : s + CHUNK])
            self.samples += len(FA)
            i, ja, jb = self._candidates(FA, FB)
            cuts = np.flatnonzero(np.diff(i)) + 1
            for rows in np.split(np.arange(len(i)), cuts) if len(i) else ():
                k = int(i[rows[0]])
                self.narrow += 1
                out[s + k] = self._meet(FA[k], FB[k], ja[rows].tolist(), jb[rows].tolist())
        return out

    def _frames(self, QA, QB) -> tuple[np.ndarray, np.ndarray]:
        """Both robots' frames for a chunk of samples."""
        a, b, c = self.a.model, self.b.model, self.compiled
        return frames_batch(a, QA, compiled=c), frames_batch(b, QB, compiled=c)

    def _candidates(self, FA: np.ndarray, FB: np.ndarray):
        """(sample, part of A, part of B) of every pair the spheres cannot clear, sample
        first and in order."""
        d = self.a.centres(FA)[:, :, None] - self.b.centres(FB)[:, None]
        i, ja, jb = np.nonzero(np.einsum("mabk,mabk->mab", d, d) <= self.reach2)
        if not self.fitted or len(i) == 0:
            return i, ja, jb
        XA, XB = self.a.spheres(FA, i, ja), self.b.spheres(FB, i, jb)
        d = XA[:, :, None] - XB[:, None]
        reach = self.a.sph_r[ja][:, :, None] + self.b.sph_r[jb][:, None] + self.margin
        ok = self.a.sph_ok[ja][:, :, None] & self.b.sph_ok[jb][:, None]
        near = np.any(ok & (np.einsum("cabk,cabk->cab", d, d) <= reach**2), axis=(1, 2))
        return i[near], ja[near], jb[near]

    def _meet(self, FA: np.ndarray, FB: np.ndarray, ja: list[int], jb: list[int]) -> bool:
        """Whether any candidate pair of one sample (frames ``FA``, ``FB``) meets (FCL)."""
        req, res, margin = self._request, self._result, self.margin
        for x, y in zip(ja, jb, strict=True):
            oa, ob = self.a.put(x, FA), self.b.put(y, FB)
            if margin > 0:
                if too_close(oa, ob, margin):
                    return True
            elif fcl.collide(oa, ob, req, res) > 0:
                res.is_collision, res.contacts[:] = False, []
                return True
        return False

    def contact(self, QA, QB) -> RobotContact | None:
        """The first sample at which the robots meet, with the two parts and why; None."""
        i = self.first_contact(QA, QB)
        if i is None:
            return None
        QA, QB = np.atleast_2d(QA), np.atleast_2d(QB)
        found = self._first_pair(QA[i], QB[i])
        assert found is not None, "FCL found the contact the broad phase passed it"
        a, b, why = found
        return RobotContact(sample=i, parts=(a, b), message=f"{a} and {b} {why} at sample {i}")

    def explain(self, qa, qb) -> str:
        """Which parts meet with A at ``qa`` and B at ``qb`` (or 'apart'), FCL on every pair."""
        found = self._first_pair(qa, qb)
        if found is None:
            return "apart"
        a, b, why = found
        return f"{a} and {b} {why}"

    def _first_pair(self, qa, qb) -> tuple[str, str, str] | None:
        """(part of A, part of B, how they meet) of the first pair that meets, or None."""
        c = self.compiled
        FA, FB = frames(self.a.model, qa, compiled=c), frames(self.b.model, qb, compiled=c)
        for x in range(len(self.a.objs)):
            for y in range(len(self.b.objs)):
                oa, ob = self.a.put(x, FA), self.b.put(y, FB)
                if fcl.collide(oa, ob, self._request, fcl.CollisionResult()) > 0:
                    return self.a.labels[x], self.b.labels[y], "collide"
                if self.margin > 0 and too_close(oa, ob, self.margin):
                    mm = max(distance(oa, ob), 0.0) * 1000
                    why = (
                        f"come {mm:.2f} mm close (under the clearance of {self.margin * 1000:g} mm)"
                    )
                    return self.a.labels[x], self.b.labels[y], why
        return None
