"""The robot as plain arrays: what the hot path (FK, collision, IK) reads.

Built once from a URDF by :func:`ltlmanip.robot.load_robot`; nothing here holds
a yourdfpy or trimesh object.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SHAPE_KINDS = ("box", "cylinder", "sphere", "mesh")

KinArrays = tuple[np.ndarray, np.ndarray, np.ndarray]
"""What :attr:`RobotModel.kin` returns: the compiled kernels' (meta, coef, A)."""


@dataclass(frozen=True, eq=False)
class LinkShape:
    """One collision primitive or mesh of a link."""

    link: str
    """Name of the link the shape belongs to."""
    kind: str
    """One of :data:`SHAPE_KINDS`."""
    params: tuple[float, ...]
    """box: (x, y, z) edge lengths; cylinder: (radius, length); sphere: (radius,); mesh: ()."""
    frame: int
    """Index of the moving frame (see :class:`RobotModel`) the shape is rigidly attached to."""
    T_frame_shape: np.ndarray
    """Shape pose in that frame. Shape: (4, 4)."""
    radius: float
    """Bounding-sphere radius about the shape origin, in metres."""
    vertices: np.ndarray | None = None
    """Mesh vertices in the shape frame (scale applied). Shape: (n, 3)."""
    faces: np.ndarray | None = None
    """Mesh triangles as vertex indices. Shape: (m, 3)."""


@dataclass(frozen=True, eq=False)
class RobotModel:
    """A URDF reduced to a chain of moving frames over the planning joints.

    Frame 0 is the robot base (``T_world_base`` applied). Every other moving
    frame ``k`` is the child of a joint that depends on a planning joint:
    ``T_world_k = T_world_parent[k] @ (A0[k] + f1 A1[k] + f2 A2[k])`` with
    ``f1, f2 = sin q, 1 - cos q`` (revolute) or ``q, 0`` (prismatic), where
    ``q = multiplier[k] * config[qindex[k]] + offset[k]``. Fixed joints and
    non-planning joints at their fixed values are folded into the constants.
    """

    name: str
    """Robot name from the URDF."""
    urdf_sha: str
    """SHA-256 of the URDF text (keys caches)."""
    joint_names: tuple[str, ...]
    """Planning joints, in configuration order."""
    lower: np.ndarray
    """Lower joint limits. Shape: (n_joints,)."""
    upper: np.ndarray
    """Upper joint limits. Shape: (n_joints,)."""
    velocity: np.ndarray
    """Velocity limits (rad/s or m/s). Shape: (n_joints,)."""
    revolute: np.ndarray
    """True where the planning joint rotates. Shape: (n_joints,)."""
    T_world_base: np.ndarray
    """Base pose in the world. Shape: (4, 4)."""
    parent: np.ndarray
    """Parent moving frame of each moving frame (frame 0: -1). Shape: (n_frames,)."""
    qindex: np.ndarray
    """Planning-joint index driving each moving frame (frame 0: -1). Shape: (n_frames,)."""
    multiplier: np.ndarray
    """Mimic multiplier per moving frame. Shape: (n_frames,)."""
    offset: np.ndarray
    """Mimic offset per moving frame. Shape: (n_frames,)."""
    prismatic: np.ndarray
    """True where the frame's joint translates. Shape: (n_frames,)."""
    A: np.ndarray
    """Joint constants (A0, A1, A2) per moving frame. Shape: (n_frames, 3, 4, 4)."""
    axis: np.ndarray
    """Joint axis of each moving frame in that frame's coordinates. Shape: (n_frames, 3)."""
    link_frame: dict[str, tuple[int, np.ndarray]]
    """Every link: (moving frame, ``T_frame_link`` of shape (4, 4))."""
    shapes: tuple[LinkShape, ...]
    """All collision shapes."""
    ee_link: str
    """End-effector link name."""
    parent_link: dict[str, str | None]
    """URDF parent link of every link (root: None); used for adjacency."""

    @property
    def kin(self) -> KinArrays:
        """The chain packed for the compiled kernels: ``(meta, coef, A)``.

        ``meta`` (int64, (n_frames, 3)): parent, qindex, prismatic (0/1);
        ``coef`` (float64, (n_frames, 5)): multiplier, offset, axis x, y, z;
        ``A`` (float64, (n_frames, 3, 4, 4)): :attr:`A` with ``A[0, 0]`` set to
        :attr:`T_world_base` (frame 0 has no joint).
        """
        kin = self.__dict__.get("_kin")
        if kin is None:
            meta = np.stack([self.parent, self.qindex, self.prismatic], axis=1).astype(np.int64)
            coef = np.column_stack([self.multiplier, self.offset, self.axis]).astype(np.float64)
            A = np.array(self.A, dtype=np.float64, order="C")
            A[0, 0] = self.T_world_base
            kin = (np.ascontiguousarray(meta), np.ascontiguousarray(coef), A)
            object.__setattr__(self, "_kin", kin)
        return kin

    def link_target(self, link: str | None = None) -> tuple[int, np.ndarray]:
        """(moving frame, contiguous ``T_frame_link``) of ``link`` (default: the end effector)."""
        cache = self.__dict__.get("_targets")
        if cache is None:
            cache = {}
            object.__setattr__(self, "_targets", cache)
        name = link or self.ee_link
        out = cache.get(name)
        if out is None:
            frame, T = self.link_frame[name]
            out = cache[name] = (int(frame), np.ascontiguousarray(T, dtype=np.float64))
        return out

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    def within_limits(self, q, tol: float = 1e-9) -> bool:
        lims = self.__dict__.get("_lims")
        if lims is None:
            lims = list(zip(self.lower.tolist(), self.upper.tolist(), strict=True))
            object.__setattr__(self, "_lims", lims)
        if len(q) != len(lims):
            return False
        return all(lo - tol <= v <= hi + tol for v, (lo, hi) in zip(q, lims, strict=True))
