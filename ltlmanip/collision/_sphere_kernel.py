"""Compiled sphere broad phase (numba, cached on disk): FK fused with the sphere tests.

For one configuration, :func:`state_slack` runs the robot's FK (the kinematics
kernel :func:`~ltlmanip.robot._kernels.fk_into`), places every fitted sphere and
runs the tests of :class:`~ltlmanip.collision._fast.SphereChecker`'s numpy path,
in the same order of refinement and with the same comparisons: per (shape, body)
pair the shape's bounding sphere (padded by the margin) against the body's box,
then the shape's fitted spheres against the body's exact box, cylinder or sphere;
per self pair the two bounding spheres, then the fitted spheres pairwise; the
held object's bounding sphere against each body's box, then its fitted spheres
against the exact body; an arm shape's bounding sphere against the held object's
origin, then the fitted spheres of both. A pair is a *candidate* (FCL must judge
it) when both of its tests find spheres within reach; a state without candidates
is *cleared*.

A cleared state also gets a *slack* (metres): a lower bound, over all checked
pairs, of the real geometry's distance minus the margin (each pair's bound is the
larger of its two tests' bounds: the shapes lie inside their bounding spheres and
inside the union of their fitted spheres; bodies inside their box and their
form), each pair's bound times a weight the caller gives: 1/2 for two moving pieces
(self pairs, the held object against the arm) and 1 otherwise give a slack in metres
that no motion moving every point less than it can use up; an edge walk weighs each
pair by how fast its distance can change along the edge (docs/collision.md,
"Adaptive edge stepping"). A state not cleared gets :data:`NOT_CLEARED`.

:func:`walk_edge` certifies an edge with those slacks (see there). numba does not
track a cached kernel's callees: after editing ``fk_into``, delete this package's
``__pycache__/_sphere_kernel*.nb?`` files (a fresh install compiles afresh).

The geometry of one checker comes packed in two arrays (numba's dispatch costs per
argument), unpacked by :func:`_unpack` into: ``sph`` (S, 4) fitted spheres: local
centre in its moving frame, radius (the robot's, then the held object's); ``sfr``
(S,) their frames; ``shp`` (n_shapes, 4) bounding sphere of each shape: local centre,
radius; ``shi`` (n_shapes, 3): frame, first and end index of its fitted spheres;
``pairs`` (P, 2) self pairs (shape indices); ``arm`` arm shapes (checked against the
held object); ``bod`` (n_bodies, 22): box lo (3), hi (3), form centre (3), form
rotation (9, row-major), form dimensions (3), form; ``env_ok`` (n_shapes, n_bodies)
and ``held_ok`` (n_bodies,): pair checked (1) or allowed (0); ``hinfo``: held frame,
first and end index of its spheres (equal: nothing held); ``hloc`` (1, 4): the held
object's origin in the held frame, its bounding radius; ``box`` (6, n_bodies): the
bodies' boxes again, lo and hi as rows (loops over them vectorise). :func:`pack` builds them.

Compile time (a fresh install's first plan compiles everything here; see
``bench/bench_compile.py`` and docs/collision.md, "Compile time"): the planner calls two
kernels, :func:`batch_candidates` and :func:`walk_edge`, each with one argument layout
(C-contiguous float64 and int64 arrays, made so at the Python boundary); the kernels
they call are :data:`_inner` (no wrappers for calls from Python) and get no literal
arguments (``True``, ``0``: numba would compile them once more for those); there are no
slice copies between arrays (numba compiles string formatting for their shape errors)
and no ``np.sort``.
"""

from __future__ import annotations

import math

import numpy as np

from ltlmanip._numba import inner as _inner
from ltlmanip._numba import kernel as _kernel
from ltlmanip.robot import kernels

_fk_into = kernels().fk_into

NOT_CLEARED = -1.0
"""Slack of a state the spheres cannot clear (every cleared state has slack >= 0)."""


_BOX, _CYLINDER = 0, 1  # the forms of ltlmanip.collision._shapes (SPHERE: any other)


@_inner
def _aabb_d2(x, y, z, bod, b):
    """Squared distance from point (x, y, z) to body ``b``'s world box (rows of ``bod`` are
    indexed in place: a row view would cost a reference count per call)."""
    o0 = max(max(bod[b, 0] - x, x - bod[b, 3]), 0.0)
    o1 = max(max(bod[b, 1] - y, y - bod[b, 4]), 0.0)
    o2 = max(max(bod[b, 2] - z, z - bod[b, 5]), 0.0)
    return o0 * o0 + o1 * o1 + o2 * o2


@_inner
def _place(T, f, src, row, out, at):
    """``out[at] = T[f] @ (src[row, :3], 1)``: a local point placed in the world."""
    c0, c1, c2 = src[row, 0], src[row, 1], src[row, 2]
    for i in range(3):
        out[at, i] = T[f, i, 0] * c0 + T[f, i, 1] * c1 + T[f, i, 2] * c2 + T[f, i, 3]


@_inner
def _place_origin(T, hinfo, hloc, out, at):
    """``out[at]``: the held object's origin placed in the world (as :func:`_place`; its
    own kernel, as a literal row 0 would compile a second :func:`_place`)."""
    f = hinfo[0]
    c0, c1, c2 = hloc[0, 0], hloc[0, 1], hloc[0, 2]
    for i in range(3):
        out[at, i] = T[f, i, 0] * c0 + T[f, i, 1] * c1 + T[f, i, 2] * c2 + T[f, i, 3]


@_inner
def _spheres_to_body(X, sph, first, end, bod, b, margin, cap):
    """Lower bound of spheres ``first:end`` (centres ``X``) to body ``b``'s exact form minus
    the margin, or any value of at least ``cap`` when it is no lower (a square root only
    for a sphere that may set it); ``NOT_CLEARED`` if one is within reach (the numpy
    path's ``d2 <= reach**2``, its squared distances computed as
    ``SphereChecker._body_near`` computes them)."""
    form = int(bod[b, 21])
    o0, o1, o2 = bod[b, 6], bod[b, 7], bod[b, 8]
    low = cap
    for s in range(first, end):
        reach = sph[s, 3] + margin
        d0, d1, d2 = X[s, 0] - o0, X[s, 1] - o1, X[s, 2] - o2  # in the form's frame: p
        p0 = d0 * bod[b, 9] + d1 * bod[b, 12] + d2 * bod[b, 15]
        p1 = d0 * bod[b, 10] + d1 * bod[b, 13] + d2 * bod[b, 16]
        p2 = d0 * bod[b, 11] + d1 * bod[b, 14] + d2 * bod[b, 17]
        q2 = max(abs(p2) - bod[b, 20], 0.0)
        if form == _BOX:
            q0 = max(abs(p0) - bod[b, 18], 0.0)
            q1 = max(abs(p1) - bod[b, 19], 0.0)
            e2 = q0 * q0 + q1 * q1 + q2 * q2
        elif form == _CYLINDER:
            radial = max(math.sqrt(p0 * p0 + p1 * p1) - bod[b, 18], 0.0)
            e2 = radial * radial + q2 * q2
        else:
            ball = max(math.sqrt(p0 * p0 + p1 * p1 + p2 * p2) - bod[b, 18], 0.0)
            e2 = ball * ball
        if e2 <= reach * reach:
            return NOT_CLEARED
        t = low + reach
        if e2 < t * t:
            low = math.sqrt(e2) - reach
    return low


@_inner
def _spheres_apart(X, sph, a0, a1, b0, b1, pad, cap):
    """Lower bound of the distance between spheres ``a0:a1`` and ``b0:b1`` minus ``pad``
    (or a value of at least ``cap``, as :func:`_spheres_to_body`); ``NOT_CLEARED`` if two
    are within reach."""
    low = cap
    for i in range(a0, a1):
        for j in range(b0, b1):
            reach = sph[i, 3] + sph[j, 3] + pad
            e0, e1, e2 = X[i, 0] - X[j, 0], X[i, 1] - X[j, 1], X[i, 2] - X[j, 2]
            d2 = e0 * e0 + e1 * e1 + e2 * e2
            if d2 <= reach * reach:
                return NOT_CLEARED
            t = low + reach
            if d2 < t * t:
                low = math.sqrt(d2) - reach
    return low


GROUP = 4
"""Shapes (consecutive, so mostly along the chain) sharing a box against which
:func:`_candidates_at` skips distant bodies before testing the shapes one by one."""

HEADER = 8
"""Leading entries of the packed ints: S, n_shapes, P, n_arm, n_bodies, held frame, first
and end index of the held object's spheres."""


def pack(sph, sfr, shp, shi, pairs, arm, bod, env_ok, held_ok, hinfo, hloc):
    """The packed (floats, ints) of one checker's geometry (see the module)."""
    box = np.asarray(bod)[:, :6].T
    reals = (sph, shp, bod, hloc, box)
    floats = np.concatenate([np.ravel(x) for x in reals]).astype(np.float64)
    head = [len(sph), len(shp), len(pairs), len(arm), len(bod), *hinfo]
    counts = [head, sfr, shi, pairs, arm, env_ok, held_ok]
    ints = np.concatenate([np.ravel(np.asarray(x, dtype=np.int64)) for x in counts])
    return np.ascontiguousarray(floats), np.ascontiguousarray(ints)


@_inner
def _unpack(F, N):
    """The geometry arrays of (floats ``F``, ints ``N``) as views (see the module)."""
    S, n, P, na, nb = N[0], N[1], N[2], N[3], N[4]
    sph = F[: 4 * S].reshape((S, 4))
    o = 4 * S
    shp = F[o : o + 4 * n].reshape((n, 4))
    o += 4 * n
    bod = F[o : o + 22 * nb].reshape((nb, 22))
    o += 22 * nb
    hloc = F[o : o + 4].reshape((1, 4))
    box = F[o + 4 : o + 4 + 6 * nb].reshape((6, nb))
    hinfo = N[5:HEADER]
    o = HEADER
    sfr = N[o : o + S]
    o += S
    shi = N[o : o + 3 * n].reshape((n, 3))
    o += 3 * n
    pairs = N[o : o + 2 * P].reshape((P, 2))
    o += 2 * P
    arm = N[o : o + na]
    o += na
    env_ok = N[o : o + n * nb].reshape((n, nb))
    held_ok = N[o + n * nb : o + n * nb + nb]
    return sph, sfr, shp, shi, pairs, arm, bod, box, env_ok, held_ok, hinfo, hloc


@_inner
def _pair_lows(C, shp, pairs, arm, bod, box, env_ok, held_ok, hinfo, hloc, margin, w, L, M):
    """The pairs' bounding-sphere tests. Shape-body pairs: the squared distance of the
    shape's bounding centre to the body's box into ``L`` (inf: not checked), and per shape
    into ``M`` the least of them and the least beyond reach (no square root: a shape's
    bound is monotone in it). The other pairs (self, held-body, held-arm, in that order):
    their bound times its weight into ``L`` (-inf: within reach, the fitted spheres must
    decide; nan: not checked). Returns the number of pairs (entries of ``L`` written)."""
    n_shapes, n_bodies = shp.shape[0], bod.shape[0]
    at = 0
    for k in range(n_shapes):  # branch-free over the bodies' boxes (box: rows lo, hi)
        R = shp[k, 3] + margin
        R2 = R * R
        x, y, z = C[k, 0], C[k, 1], C[k, 2]
        least, beyond = np.inf, np.inf
        for b in range(n_bodies):
            o0 = max(max(box[0, b] - x, x - box[3, b]), 0.0)
            o1 = max(max(box[1, b] - y, y - box[4, b]), 0.0)
            o2 = max(max(box[2, b] - z, z - box[5, b]), 0.0)
            d2 = o0 * o0 + o1 * o1 + o2 * o2
            d2 = d2 if env_ok[k, b] != 0 else np.inf
            L[at + b] = d2
            least = min(least, d2)
            beyond = min(beyond, d2 if d2 > R2 else np.inf)
        M[k, 0], M[k, 1] = least, beyond
        at += n_bodies
    for p in range(pairs.shape[0]):
        a, c = pairs[p, 0], pairs[p, 1]
        R = shp[a, 3] + shp[c, 3]
        e0, e1, e2 = C[a, 0] - C[c, 0], C[a, 1] - C[c, 1], C[a, 2] - C[c, 2]
        d2 = e0 * e0 + e1 * e1 + e2 * e2
        L[at] = (math.sqrt(d2) - R) * w[n_shapes + p] if d2 > R * R else -np.inf
        at += 1
    if hinfo[2] > hinfo[1]:
        wh = w[n_shapes + pairs.shape[0]]
        hx, hy, hz = C[n_shapes, 0], C[n_shapes, 1], C[n_shapes, 2]
        R = hloc[0, 3] + margin
        for b in range(n_bodies):
            if held_ok[b] == 0:
                L[at] = np.nan
            else:
                d2 = _aabb_d2(hx, hy, hz, bod, b)
                L[at] = (math.sqrt(d2) - R) * wh if d2 > R * R else -np.inf
            at += 1
        for i in range(arm.shape[0]):
            a = arm[i]
            wa = w[n_shapes + pairs.shape[0] + 1 + i]
            R = shp[a, 3] + hloc[0, 3] + margin
            e0, e1, e2 = C[a, 0] - hx, C[a, 1] - hy, C[a, 2] - hz
            d2 = e0 * e0 + e1 * e1 + e2 * e2
            L[at] = (math.sqrt(d2) - R) * wa if d2 > R * R else -np.inf
            at += 1
    return at


@_inner
def _pair_fit(T, X, done, geo, margin, w, i, cap):
    """The fitted spheres' bound of pair ``i`` (in :func:`_pair_lows`' order) times its
    weight, or a value of at least ``cap`` when it is no lower; ``NOT_CLEARED`` if
    spheres are within reach. The pieces' spheres are placed (frames ``T``) the first
    time a pair needs them (``done``, as in :func:`_candidates_at`); ``geo`` is
    :func:`_unpack`'s."""
    sph, sfr, shp, shi, pairs, arm, bod, _, _, _, hinfo, _ = geo
    n_shapes, n_bodies, P = shp.shape[0], bod.shape[0], pairs.shape[0]
    if i < n_shapes * n_bodies:
        k, b = i // n_bodies, i % n_bodies
        wk = w[k]
        _ensure(T, X, sph, sfr, shi[k, 1], shi[k, 2], done, k)
        fit = _spheres_to_body(X, sph, shi[k, 1], shi[k, 2], bod, b, margin, cap / wk)
    elif i < n_shapes * n_bodies + P:
        p = i - n_shapes * n_bodies
        a, c = pairs[p, 0], pairs[p, 1]
        wk = w[n_shapes + p]
        _ensure(T, X, sph, sfr, shi[a, 1], shi[a, 2], done, a)
        _ensure(T, X, sph, sfr, shi[c, 1], shi[c, 2], done, c)
        fit = _spheres_apart(X, sph, shi[a, 1], shi[a, 2], shi[c, 1], shi[c, 2], 0.0, cap / wk)
    elif i < n_shapes * n_bodies + P + n_bodies:
        wk = w[n_shapes + P]
        b = i - n_shapes * n_bodies - P
        _ensure(T, X, sph, sfr, hinfo[1], hinfo[2], done, n_shapes)
        fit = _spheres_to_body(X, sph, hinfo[1], hinfo[2], bod, b, margin, cap / wk)
    else:
        j = i - n_shapes * n_bodies - P - n_bodies
        a = arm[j]
        wk = w[n_shapes + P + 1 + j]
        _ensure(T, X, sph, sfr, shi[a, 1], shi[a, 2], done, a)
        _ensure(T, X, sph, sfr, hinfo[1], hinfo[2], done, n_shapes)
        fit = _spheres_apart(X, sph, shi[a, 1], shi[a, 2], hinfo[1], hinfo[2], margin, cap / wk)
    return fit if fit == NOT_CLEARED else fit * wk


@_inner
def _slack_at(T, X, C, L, M, done, geo, margin, w):
    """Slack of the configuration whose frames are ``T`` (see the module); ``X``, ``C``,
    ``L``, ``M`` and ``done`` are scratch for the sphere centres, the bounding centres (the
    last row: the held origin), the pairs' tests (:func:`_pair_lows`) and which pieces'
    spheres are placed (only those of the pairs whose bound needs them); ``geo`` is
    :func:`_unpack`'s, ``w`` the weights (see :func:`batch_slack`).

    Every pair within reach of its bounding spheres is refined by its fitted spheres
    first; then the pair of least bounding bound, then every other pair whose bounding
    bound is below the slack so far. The slack is the least, over the pairs, of the larger
    of the two bounds (whatever the order: a pair not refined has a bounding bound no
    lower than the slack)."""
    _, _, shp, shi, pairs, arm, bod, box, env_ok, held_ok, hinfo, hloc = geo
    done[:] = False
    n_shapes, n_bodies = shp.shape[0], bod.shape[0]
    for k in range(n_shapes):
        _place(T, shi[k, 0], shp, k, C, k)
    if hinfo[2] > hinfo[1]:
        _place_origin(T, hinfo, hloc, C, n_shapes)
    n_pairs = _pair_lows(
        C, shp, pairs, arm, bod, box, env_ok, held_ok, hinfo, hloc, margin, w, L, M
    )
    n_env = n_shapes * n_bodies
    best = np.inf  # the state's slack so far
    for k in range(n_shapes):  # pairs within reach of their bounding spheres first
        R = shp[k, 3] + margin
        if M[k, 0] <= R * R:
            for b in range(n_bodies):
                if L[k * n_bodies + b] <= R * R:
                    fit = _pair_fit(T, X, done, geo, margin, w, k * n_bodies + b, best)
                    if fit == NOT_CLEARED:
                        return NOT_CLEARED
                    best = min(best, max(fit, 0.0))
    for i in range(n_env, n_pairs):
        if L[i] == -np.inf:
            fit = _pair_fit(T, X, done, geo, margin, w, i, best)
            if fit == NOT_CLEARED:
                return NOT_CLEARED
            best = min(best, max(fit, 0.0))
    arg, low = -1, np.inf  # the pair of least bounding bound beyond reach
    for k in range(n_shapes):
        if M[k, 1] < np.inf:
            v = (math.sqrt(M[k, 1]) - (shp[k, 3] + margin)) * w[k]
            if v < low:
                low, arg = v, k
    if arg >= 0:
        for b in range(n_bodies):
            if L[arg * n_bodies + b] == M[arg, 1]:
                arg = arg * n_bodies + b
                break
    for i in range(n_env, n_pairs):
        if L[i] < low and L[i] > -np.inf:
            low, arg = L[i], i
    if arg >= 0 and low < best:
        fit = _pair_fit(T, X, done, geo, margin, w, arg, best)
        best = min(best, max(low, fit, 0.0))
        for k in range(n_shapes):
            R = shp[k, 3] + margin
            if M[k, 1] < np.inf and (math.sqrt(M[k, 1]) - R) * w[k] < best:
                for b in range(n_bodies):
                    i = k * n_bodies + b
                    d2 = L[i]
                    if d2 > R * R and d2 < np.inf and i != arg:
                        v = (math.sqrt(d2) - R) * w[k]
                        if v < best:
                            fit = _pair_fit(T, X, done, geo, margin, w, i, best)
                            best = min(best, max(v, fit, 0.0))
        for i in range(n_env, n_pairs):
            if L[i] < best and i != arg:  # false for nan
                fit = _pair_fit(T, X, done, geo, margin, w, i, best)
                best = min(best, max(L[i], fit, 0.0))
    return best


@_kernel
def batch_slack(Q, meta, coef, A, F, N, margin, w):
    """Slack of every configuration of ``Q``: the smallest over checked pairs of the pair's
    bound times its weight ``w`` (per robot shape against the bodies, per self pair, the
    held object against the bodies, per arm shape against the held object; 1/2 for two
    moving pieces gives the module's slack in metres). Shape: (m,)."""
    T = np.empty((meta.shape[0], 4, 4))  # scratch: frames, centres, bounds as in walk_edge
    X = np.empty((N[0], 3))
    C = np.empty((N[1] + 1, 3))
    L = np.empty(N[1] * N[4] + N[2] + N[4] + N[3])
    M = np.empty((N[1], 2))
    done = np.zeros(N[1] + 1, dtype=np.bool_)
    geo = _unpack(F, N)
    out = np.empty(Q.shape[0])
    for i in range(Q.shape[0]):
        _fk_into(Q[i], meta, coef, A, T)
        out[i] = _slack_at(T, X, C, L, M, done, geo, margin, w)
    return out


@_kernel
def walk_edge(q0, q1, step, first, lims, rates, meta, coef, A, F, N, margin):
    """Certify samples ``first..n`` of the edge ``q0 + (i / n)(q1 - q0)``, ``n`` steps of at
    most ``step`` per joint (as ``interpolate`` takes them). Returns the samples the
    spheres could not clear (sorted; FCL must judge them), ``n`` and the number of
    probes; ``n`` is -1 (and nothing walked) if an end lies outside ``lims`` (rows:
    lower, upper bounds).

    Each pair is weighted by ``n / D``, where ``D`` (``rates`` @ |q1 - q0|; rows as the
    kernel's weights) bounds how fast (m per unit of edge) the pair's distance changes
    along this edge, so a slack counts in samples. A sample ``p`` with slack ``s``
    certifies every sample ``i`` with ``|i - p| < s`` (and the whole motion in between).
    Probes walk from ``first``: the next probe goes as far past the first uncertified
    sample as the last probe reached, and closer when it falls short, down to probing
    every sample where the slack is small.
    """
    nj = q0.shape[0]
    d = np.empty(nj)
    dmax = 0.0
    for j in range(nj):
        if not (lims[0, j] <= q0[j] <= lims[1, j] and lims[0, j] <= q1[j] <= lims[1, j]):
            return np.empty(0, dtype=np.int64), -1, 0
        d[j] = abs(q1[j] - q0[j])
        dmax = max(dmax, d[j])
    n = max(1, math.ceil(dmax / step))
    w = np.empty(rates.shape[0])
    for r in range(rates.shape[0]):
        D = 0.0
        for j in range(nj):
            D += rates[r, j] * d[j]
        w[r] = n / max(D, n * 1e-12)  # a pair at rest: 1e12 samples
    T = np.empty((meta.shape[0], 4, 4))  # scratch: the frames, the sphere centres, the
    X = np.empty((N[0], 3))  # bounding centres (and the held origin), the pairs' bounds
    C = np.empty((N[1] + 1, 3))
    L = np.empty(N[1] * N[4] + N[2] + N[4] + N[3])
    M = np.empty((N[1], 2))
    placed = np.zeros(N[1] + 1, dtype=np.bool_)  # which pieces' spheres are placed
    geo = _unpack(F, N)
    q = np.empty(nj)
    done = np.zeros(n + 1, dtype=np.bool_)
    judge = np.zeros(n + 1, dtype=np.bool_)  # the samples left to FCL
    n_left, probes, u, k_est = 0, 0, first, 0
    step = 1.0 / n
    while True:
        while u <= n and done[u]:
            u += 1
        if u > n:
            break
        p = min(u + k_est, n)
        t = 1.0 if p == n else p * step  # as numpy's linspace
        for j in range(nj):
            q[j] = q0[j] + t * (q1[j] - q0[j])
        _fk_into(q, meta, coef, A, T)
        s = _slack_at(T, X, C, L, M, placed, geo, margin, w)
        probes += 1
        if s < 0.0:
            if not done[p]:
                judge[p] = True
                n_left += 1
                done[p] = True
            k = 0
        else:
            r = s * (1.0 - 1e-9)
            k = n if r >= n else int(r)
            if k >= s:  # strictly inside the certified motion
                k = max(k - 1, 0)
            for i in range(max(first, p - k), min(n, p + k) + 1):
                done[i] = True
        k_est = k if done[u] else min(k, p - u - 1)
        k_est = max(k_est, 0)
    left = np.empty(n_left, dtype=np.int64)
    at = 0
    for i in range(n + 1):  # in order (np.sort would compile a sort for this alone)
        if judge[i]:
            left[at] = i
            at += 1
    return left, n, probes


@_inner
def _ensure(T, X, sph, sfr, first, end, done, k):
    """Place spheres ``first:end`` (piece ``k``) unless ``done[k]`` says they are."""
    if not done[k]:
        for s in range(first, end):
            _place(T, sfr[s], sph, s, X, s)
        done[k] = True


@_inner
def _candidates_at(T, X, C, G, done, geo, margin, out):
    """Write to ``out`` (columns: kind, first, second index) every pair of the
    configuration whose frames are ``T`` that the spheres cannot clear: kind 0 (shape,
    body), 1 (self pair, -), 2 (body, -) near the held object, 3 (arm index, -) near it,
    as ``SphereChecker.candidates`` lists them, until ``out`` is full (one row: whether
    there is any). Returns the row count. A shape's fitted spheres are placed the first
    time a pair needs them (``done``: per shape, then the held object, whether they
    are). ``G`` is scratch for the boxes around each :data:`GROUP` of shapes."""
    sph, sfr, shp, shi, pairs, arm, bod, box, env_ok, held_ok, hinfo, hloc = geo
    n_shapes, n_bodies = shp.shape[0], bod.shape[0]
    n, full = 0, out.shape[0]
    done[:] = False
    for k in range(n_shapes):
        _place(T, shi[k, 0], shp, k, C, k)
    lo0 = lo1 = lo2 = np.inf  # the box around every shape's bounding sphere and the margin
    hi0 = hi1 = hi2 = -np.inf
    for g in range(G.shape[0]):  # and around each group's (rows of G: lo, hi)
        g0, g1, g2, h0, h1, h2 = np.inf, np.inf, np.inf, -np.inf, -np.inf, -np.inf
        for k in range(g * GROUP, min(g * GROUP + GROUP, n_shapes)):
            R = shp[k, 3] + margin
            g0, g1, g2 = min(g0, C[k, 0] - R), min(g1, C[k, 1] - R), min(g2, C[k, 2] - R)
            h0, h1, h2 = max(h0, C[k, 0] + R), max(h1, C[k, 1] + R), max(h2, C[k, 2] + R)
        G[g, 0], G[g, 1], G[g, 2], G[g, 3], G[g, 4], G[g, 5] = g0, g1, g2, h0, h1, h2
        lo0, lo1, lo2 = min(lo0, g0), min(lo1, g1), min(lo2, g2)
        hi0, hi1, hi2 = max(hi0, h0), max(hi1, h1), max(hi2, h2)
    for b in range(n_bodies):  # a body outside a box is farther than reach from its shapes
        if (
            box[0, b] > hi0
            or box[3, b] < lo0
            or box[1, b] > hi1
            or box[4, b] < lo1
            or box[2, b] > hi2
            or box[5, b] < lo2
        ):
            continue
        for g in range(G.shape[0]):
            if (
                box[0, b] > G[g, 3]
                or box[3, b] < G[g, 0]
                or box[1, b] > G[g, 4]
                or box[4, b] < G[g, 1]
                or box[2, b] > G[g, 5]
                or box[5, b] < G[g, 2]
            ):
                continue
            for k in range(g * GROUP, min(g * GROUP + GROUP, n_shapes)):
                R = shp[k, 3] + margin
                if env_ok[k, b] == 0 or _aabb_d2(C[k, 0], C[k, 1], C[k, 2], bod, b) > R * R:
                    continue
                _ensure(T, X, sph, sfr, shi[k, 1], shi[k, 2], done, k)
                if _spheres_to_body(X, sph, shi[k, 1], shi[k, 2], bod, b, margin, 0.0) < 0.0:
                    out[n, 0], out[n, 1], out[n, 2] = 0, k, b
                    n += 1
                    if n == full:
                        return n
    for p in range(pairs.shape[0]):
        a, c = pairs[p, 0], pairs[p, 1]
        R = shp[a, 3] + shp[c, 3]
        e0, e1, e2 = C[a, 0] - C[c, 0], C[a, 1] - C[c, 1], C[a, 2] - C[c, 2]
        if e0 * e0 + e1 * e1 + e2 * e2 > R * R:
            continue
        _ensure(T, X, sph, sfr, shi[a, 1], shi[a, 2], done, a)
        _ensure(T, X, sph, sfr, shi[c, 1], shi[c, 2], done, c)
        if _spheres_apart(X, sph, shi[a, 1], shi[a, 2], shi[c, 1], shi[c, 2], 0.0, 0.0) < 0.0:
            out[n, 0], out[n, 1], out[n, 2] = 1, p, 0
            n += 1
            if n == full:
                return n
    if hinfo[2] == hinfo[1]:
        return n
    _place_origin(T, hinfo, hloc, C, n_shapes)
    hx, hy, hz = C[n_shapes, 0], C[n_shapes, 1], C[n_shapes, 2]
    R = hloc[0, 3] + margin
    for b in range(n_bodies):
        if held_ok[b] == 0 or _aabb_d2(hx, hy, hz, bod, b) > R * R:
            continue
        _ensure(T, X, sph, sfr, hinfo[1], hinfo[2], done, n_shapes)
        if _spheres_to_body(X, sph, hinfo[1], hinfo[2], bod, b, margin, 0.0) < 0.0:
            out[n, 0], out[n, 1], out[n, 2] = 2, b, 0
            n += 1
            if n == full:
                return n
    for j in range(arm.shape[0]):
        a = arm[j]
        R = shp[a, 3] + hloc[0, 3] + margin
        e0, e1, e2 = C[a, 0] - hx, C[a, 1] - hy, C[a, 2] - hz
        if e0 * e0 + e1 * e1 + e2 * e2 > R * R:
            continue
        _ensure(T, X, sph, sfr, shi[a, 1], shi[a, 2], done, a)
        _ensure(T, X, sph, sfr, hinfo[1], hinfo[2], done, n_shapes)
        if _spheres_apart(X, sph, shi[a, 1], shi[a, 2], hinfo[1], hinfo[2], margin, 0.0) < 0.0:
            out[n, 0], out[n, 1], out[n, 2] = 3, j, 0
            n += 1
            if n == full:
                return n
    return n


@_kernel
def batch_candidates(Q, lims, meta, coef, A, F, N, margin, first):
    """The pairs FCL must judge for the configurations of ``Q`` before the first one outside
    ``lims`` (rows: lower, upper bounds; see :func:`_candidates_at`), and their frames
    (for FCL's poses). Returns rows (state, kind, first, second index), sorted by state,
    the frames and how many configurations were checked (``Q``'s length if all lie
    within ``lims``). With ``first``, only the first such pair of each state (a state
    without a row is cleared: the cheapest test, for a batch that only needs the
    verdict) and no frames (an empty array)."""
    m, nj = Q.shape[0], Q.shape[1]
    T = np.empty((0 if first else m, meta.shape[0], 4, 4))
    Ti = np.empty((meta.shape[0], 4, 4))
    X = np.empty((N[0], 3))
    C = np.empty((N[1] + 1, 3))
    G = np.empty(((N[1] + GROUP - 1) // GROUP, 6))
    geo = _unpack(F, N)
    out = np.empty((1 if first else N[1] * N[4] + N[2] + N[4] + N[3], 3), dtype=np.int64)
    done = np.zeros(N[1] + 1, dtype=np.bool_)
    rows = np.empty((max(16, (1 if first else 4) * m), 4), dtype=np.int64)
    total = 0
    for i in range(m):
        for j in range(nj):
            if not (lims[0, j] <= Q[i, j] <= lims[1, j]):
                return rows[:total], T, i
        Fi = Ti if first else T[i]
        _fk_into(Q[i], meta, coef, A, Fi)
        n = _candidates_at(Fi, X, C, G, done, geo, margin, out)
        if total + n > rows.shape[0]:
            grown = np.empty((2 * (total + n), 4), dtype=np.int64)
            for r in range(total):  # element-wise: a slice copy compiles numba's shape errors
                for c in range(4):
                    grown[r, c] = rows[r, c]
            rows = grown
        for r in range(n):
            rows[total, 0] = i
            for c in range(3):
                rows[total, 1 + c] = out[r, c]
            total += 1
    return rows[:total], T, m
