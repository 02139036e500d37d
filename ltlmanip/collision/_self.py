"""Self-collision link pairs worth checking, found by sampling (as MoveIt's setup assistant does).

A link pair is disabled when the links move rigidly together, are adjacent in the kinematic tree
(directly, or through links without collision geometry), always in contact
(in at least :data:`ALWAYS_FRACTION` of the samples), or never in contact over
:data:`SAMPLES` random configurations within the joint limits. The remaining
pairs are cached in ``$LTLMANIP_CACHE_DIR`` (default ``~/.cache/ltlmanip``)
under ``selfcollision-<hash>.json``, keyed by the URDF, mesh and joint setup.
"""

from __future__ import annotations

import itertools
import json
import logging
import os
from pathlib import Path

import fcl
import numpy as np

from ltlmanip.collision._shapes import collide, link_geometry, placed
from ltlmanip.robot import LinkShape, RobotModel, frames_batch

log = logging.getLogger(__name__)

SAMPLES = 3000
ALWAYS_FRACTION = 0.95
VERSION = 2


def cache_dir() -> Path:
    env = os.environ.get("LTLMANIP_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "ltlmanip"


def adjacent_pairs(model: RobotModel) -> set[frozenset[str]]:
    """Links joined by a joint, skipping over links without collision geometry."""
    has_geom = {s.link for s in model.shapes}

    def geometric_parent(link: str) -> str | None:
        p = model.parent_link[link]
        while p is not None and p not in has_geom:
            p = model.parent_link[p]
        return p

    pairs = set()
    for link in has_geom:
        p = geometric_parent(link)
        if p is not None:
            pairs.add(frozenset((link, p)))
    return pairs


def sample_contacts(model: RobotModel, n: int, seed: int = 0) -> dict[frozenset[str], int]:
    """For every pair of links with geometry, in how many of ``n`` samples they touch."""
    rng = np.random.default_rng(seed)
    Q = rng.uniform(model.lower, model.upper, size=(n, model.n_joints))
    F = frames_batch(model, Q, compiled=False)  # once per robot (then cached): no numba
    links = sorted({s.link for s in model.shapes})
    objs: dict[str, list[tuple[LinkShape, fcl.CollisionGeometry]]] = {lk: [] for lk in links}
    for s in model.shapes:
        objs[s.link].append((s, link_geometry(s)))
    counts = {frozenset(p): 0 for p in itertools.combinations(links, 2)}
    for i in range(n):
        placed_objs = {
            lk: [
                (placed(g, F[i, s.frame] @ s.T_frame_shape), F[i, s.frame] @ s.T_frame_shape, s)
                for s, g in objs[lk]
            ]
            for lk in links
        }
        for a, b in itertools.combinations(links, 2):
            if _links_touch(placed_objs[a], placed_objs[b]):
                counts[frozenset((a, b))] += 1
    return counts


def _links_touch(a, b) -> bool:
    for oa, Ta, sa in a:
        for ob, Tb, sb in b:
            if np.linalg.norm(Ta[:3, 3] - Tb[:3, 3]) <= sa.radius + sb.radius and collide(oa, ob):
                return True
    return False


def checked_pairs(
    model: RobotModel, *, samples: int = SAMPLES, use_cache: bool = True
) -> tuple[tuple[str, str], ...]:
    """Link pairs the self-collision check must test (sorted), computed once and cached."""
    path = cache_dir() / f"selfcollision-{model.urdf_sha[:24]}-{samples}.json"
    if use_cache and path.is_file():
        try:
            data = json.loads(path.read_text())
            if data.get("version") == VERSION:
                return tuple(tuple(p) for p in data["checked"])
        except (OSError, ValueError, KeyError):
            log.warning("ignoring unreadable self-collision cache %s", path)
    adjacent = adjacent_pairs(model)
    counts = sample_contacts(model, samples)
    frame = {s.link: s.frame for s in model.shapes}
    checked = sorted(
        (min(p), max(p))
        for p, c in counts.items()
        if p not in adjacent
        and len({frame[lk] for lk in p}) == 2  # links on one rigid frame never move apart
        and 0 < c < ALWAYS_FRACTION * samples
    )
    if use_cache:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".tmp")
            tmp.write_text(
                json.dumps(
                    {
                        "version": VERSION,
                        "robot": model.name,
                        "samples": samples,
                        "checked": checked,
                    },
                    indent=1,
                )
            )
            tmp.replace(path)
        except OSError as err:
            log.warning("cannot write self-collision cache %s: %s", path, err)
    return tuple(checked)
