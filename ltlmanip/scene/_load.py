"""Load a scene TOML file (``docs/scene-format.md``) into the frozen :class:`Scene`.

Parsing happens here once; everything is validated and every problem names
the file, the key path and what is allowed. The core never sees TOML.
"""

from __future__ import annotations

import tomllib
from collections import deque
from pathlib import Path

from ltlmanip.errors import SceneError, UnknownNameError, did_you_mean, list_names, not_utf8
from ltlmanip.geometry import Pose
from ltlmanip.scene._fields import (
    MAX_COORDINATE,
    MAX_MESH_SCALE,
    MAX_SIZE,
    Table,
    resolve_file,
)
from ltlmanip.scene._model import (
    RETREATS,
    SINGLE_GRASP,
    Box,
    Cylinder,
    Geometry,
    Grasp,
    Location,
    LocationGraph,
    Mesh,
    Obstacle,
    PlannerSettings,
    Scene,
    SceneObject,
    Sphere,
)
from ltlmanip.scene._robots import check_start_areas, read_robots

GEOMETRY_TYPES = ("box", "cylinder", "sphere", "mesh")


def load_scene(path: str | Path, *, check_files: bool = True) -> Scene:
    """Read and validate a scene file.

    ``check_files=False`` skips checking that the URDF and mesh files exist
    (task-only commands need no geometry).
    """
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError(file, "", "no such scene file") from None
    except OSError as err:
        raise SceneError(file, "", f"cannot read: {err.strerror}") from None
    except UnicodeDecodeError as err:
        raise SceneError(file, "", f"{not_utf8(err)}; a scene is a TOML file in UTF-8") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SceneError(file, "", f"not valid TOML: {err}") from None
    return parse_scene(data, file=file.resolve(), check_files=check_files)


def parse_scene(data: dict, *, file: Path, check_files: bool = True) -> Scene:
    """Validate parsed TOML data; relative paths resolve against ``file``'s folder."""
    top = Table(file, "", data)
    name = top.string("name", file.stem)
    description = top.raw("description", "")
    if not isinstance(description, str):
        raise top.error("description", "must be a string")
    declared = top.strings("labels", None) if top.has("labels") else None
    top.raw("labels", None)
    robots = read_robots(top, check_files)
    planner = _planner(top.table("planner")) if top.has("planner") else PlannerSettings()
    top.raw("planner", None)
    obstacles = tuple(_obstacle(t, check_files) for t in top.tables("obstacles"))
    _unique(file, "obstacles", [o.name for o in obstacles])
    locs_tables = top.tables("locations")
    locations = tuple(_location(t) for t in locs_tables)
    if not locations:
        raise SceneError(file, "locations", "a scene needs at least one [[locations]] entry")
    _unique(file, "locations", [loc.name for loc in locations])
    _labels(file, locations, declared, locs_tables)
    objects = tuple(_object(t, check_files, locations) for t in top.tables("objects"))
    _unique(file, "objects", [o.name for o in objects])
    _shared_locations(file, objects)
    graph, start = _graph(top.table("graph", {}), locations)
    check_start_areas(file, robots, [loc.name for loc in locations] + list(graph.areas))
    top.done()
    return Scene(
        name=name,
        description=description,
        path=file,
        robot=robots[0] if robots else None,
        obstacles=obstacles,
        locations=locations,
        objects=objects,
        graph=graph,
        start_area=start,
        planner=planner,
        robots=robots,
    )


def _planner(t: Table) -> PlannerSettings:
    d = PlannerSettings()
    settings = PlannerSettings(
        planner=t.string("planner", d.planner),
        query_time=t.number("query_time", d.query_time, positive=True),
        time_limit=t.number("time_limit", d.time_limit, positive=True),
        resolution=t.number("resolution", d.resolution, positive=True, at_most=1.0),
        clearance=_clearance(t, d.clearance),
    )
    t.done()
    return settings


MAX_CLEARANCE = 0.1
"""Largest ``[planner] clearance`` accepted (metres): more leaves no room to grasp."""


def _clearance(t: Table, default: float) -> float:
    value = t.number("clearance", default)
    if not 0 <= value <= MAX_CLEARANCE:
        raise t.error("clearance", f"must be in [0, {MAX_CLEARANCE:g}] metres, got {value}")
    return value


def _geometry(t: Table, check_files: bool) -> Geometry:
    g = t.table("geometry")
    kind = g.string("type")
    if kind == "box":
        size = g.vector("size", 3)
        if min(size) <= 0 or max(size) > MAX_SIZE:
            raise g.error(
                "size", f"box edge lengths must be in (0, {MAX_SIZE:g}] m, got {list(size)}"
            )
        geom: Geometry = Box(size)  # type: ignore[arg-type]
    elif kind == "cylinder":
        geom = Cylinder(_length(g, "radius"), _length(g, "length"))
    elif kind == "sphere":
        geom = Sphere(_length(g, "radius"))
    elif kind == "mesh":
        scale = g.vector("scale", 3, [1.0, 1.0, 1.0])
        if min(scale) <= 0 or max(scale) > MAX_MESH_SCALE:
            raise g.error(
                "scale", f"scale factors must be in (0, {MAX_MESH_SCALE:g}], got {list(scale)}"
            )
        geom = Mesh(resolve_file(g, "path", check_files), scale)  # type: ignore[arg-type]
    else:
        raise g.error(
            "type",
            f"unknown geometry {kind!r}{did_you_mean(kind, GEOMETRY_TYPES)}; "
            f"valid types: {', '.join(GEOMETRY_TYPES)}",
        )
    g.done()
    return geom


def _length(t: Table, name: str) -> float:
    """A shape's radius or length (m): in (0, MAX_SIZE]."""
    return t.number(name, positive=True, at_most=MAX_SIZE, unit=" m")


def _obstacle(t: Table, check_files: bool) -> Obstacle:
    obstacle = Obstacle(
        name=t.string("name"),
        geometry=_geometry(t, check_files),
        pose=t.pose("pose"),
        color=t.color((0.6, 0.6, 0.6)),
    )
    t.done()
    return obstacle


def _location(t: Table) -> Location:
    loc = Location(
        name=t.string("name"), pose=t.pose("pose"), labels=frozenset(t.strings("labels", []))
    )
    t.done()
    return loc


def _object(t: Table, check_files: bool, locations: tuple[Location, ...]) -> SceneObject:
    names = [loc.name for loc in locations]
    initial = t.string("initial")
    if initial not in names:
        raise UnknownNameError("location", initial, names, where=f"{t.file}: {t.path('initial')}")
    obj = SceneObject(
        name=t.string("name"),
        geometry=_geometry(t, check_files),
        initial=initial,
        grasps=_grasps(t),
        color=t.color((0.8, 0.3, 0.2)),
    )
    t.done()
    return obj


def _grasps(t: Table) -> tuple[Grasp, ...]:
    """``grasp = {pose}`` (one grasp, named "grasp") or ``grasps = [{name, pose}, ...]``."""
    if not t.has("grasps"):
        return (Grasp(SINGLE_GRASP, t.pose("grasp", Pose())),)
    if t.has("grasp"):
        raise t.error("grasps", "give either grasp (one pose) or grasps (a list), not both")
    raw = t.raw("grasps")
    if not isinstance(raw, list) or not raw:
        raise t.error(
            "grasps",
            "must be a non-empty list of grasps, e.g. "
            'grasps = [{ name = "top", xyz = [0, 0, 0.02], rpy = [3.14159265, 0, 0] }]',
        )
    grasps: list[Grasp] = []
    for j, g in enumerate(t.tables("grasps")):
        name = g.string("name", f"grasp{j}")
        if not name.replace("_", "").replace("-", "").isalnum():
            raise g.error("name", f"grasp name {name!r} must be letters, digits, _ or -")
        for earlier in grasps:
            if earlier.name == name:
                raise g.error("name", f"duplicate grasp name {name!r} (names must be unique)")
        pose = g.own_pose()
        retreat = g.string("retreat", "up")
        if retreat not in RETREATS:
            raise g.error(
                "retreat",
                f"unknown retreat {retreat!r}{did_you_mean(retreat, RETREATS)}; "
                f"valid: {', '.join(RETREATS)}",
            )
        grasps.append(Grasp(name, pose, retreat))  # type: ignore[arg-type]
        g.done()
    return tuple(grasps)


def _unique(file: Path, key: str, names: list[str]) -> None:
    seen: set[str] = set()
    for i, name in enumerate(names):
        if name in seen:
            raise SceneError(file, f"{key}[{i}].name", f"duplicate name {name!r}")
        seen.add(name)


def _labels(file: Path, locations, declared, tables: list[Table]) -> None:
    used = {lab for loc in locations for lab in loc.labels}
    for label in sorted(used):
        if "@" in label or not label.replace("_", "").isalnum():
            raise SceneError(file, "locations", f"label {label!r} must be letters, digits or _")
    if declared is None:
        return
    for t, loc in zip(tables, locations, strict=True):
        for label in sorted(loc.labels - set(declared)):
            raise UnknownNameError("label", label, declared, where=f"{file}: {t.path('labels')}")
    for label in declared:
        if label not in used:
            raise SceneError(file, "labels", f"label {label!r} is declared but no location has it")


def _shared_locations(file: Path, objects: tuple[SceneObject, ...]) -> None:
    taken: dict[str, str] = {}
    for i, obj in enumerate(objects):
        if obj.initial in taken:
            raise SceneError(
                file,
                f"objects[{i}].initial",
                f"{obj.name!r} starts at {obj.initial!r}, where {taken[obj.initial]!r} already is",
            )
        taken[obj.initial] = obj.name


def _graph(t: Table, locations: tuple[Location, ...]) -> tuple[LocationGraph, str]:
    loc_names = [loc.name for loc in locations]
    areas = t.strings("areas", ["I"])
    _unique(t.file, t.path("areas"), list(areas))
    for area in areas:
        if area in loc_names:
            raise t.error("areas", f"area {area!r} has the name of a location")
    nodes = loc_names + list(areas)
    if t.has("edges"):
        raw = t.raw("edges")
        if not isinstance(raw, list) or not all(
            isinstance(e, list) and len(e) == 2 and all(isinstance(x, str) for x in e) for e in raw
        ):
            raise t.error("edges", 'must be a list of [from, to] name pairs, e.g. [["I", "T1"]]')
        for i, (a, b) in enumerate(raw):
            for x in (a, b):
                if x not in nodes:
                    raise UnknownNameError(
                        "graph node", x, nodes, where=f"{t.file}: {t.path('edges')}[{i}]"
                    )
            if a == b:
                raise t.error(f"edges[{i}]", f"edge from {a!r} to itself")
        edges = tuple(dict.fromkeys((a, b) for a, b in raw))
    else:
        t.raw("edges", None)
        if len(areas) != 1:
            raise t.error("edges", f"with {len(areas)} areas the edge list must be given")
        edges = tuple((areas[0], name) for name in loc_names)
    start = t.string("start", areas[0] if areas else loc_names[0])
    if start not in nodes:
        raise UnknownNameError("graph node", start, nodes, where=f"{t.file}: {t.path('start')}")
    positions_t = t.table("area_positions", {})
    positions = {a: positions_t.vector(a, 3, bound=MAX_COORDINATE) for a in list(positions_t.data)}
    for a in positions:
        if a not in areas:
            raise UnknownNameError("area", a, areas, where=f"{t.file}: {t.path('area_positions')}")
    positions_t.done()
    t.done()
    _connected(t, nodes, edges, start)
    return LocationGraph(tuple(areas), edges, positions), start  # type: ignore[arg-type]


def _connected(t: Table, nodes: list[str], edges, start: str) -> None:
    adjacency: dict[str, set[str]] = {n: set() for n in nodes}
    for a, b in edges:
        adjacency[a].add(b)
        adjacency[b].add(a)
    seen, todo = {start}, deque([start])
    while todo:
        for nb in adjacency[todo.popleft()]:
            if nb not in seen:
                seen.add(nb)
                todo.append(nb)
    missing = [n for n in nodes if n not in seen]
    if missing:
        raise t.error(
            "edges", f"the location graph does not connect {list_names(missing)} to start {start!r}"
        )
