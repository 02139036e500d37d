"""Scene TOML loading: bundled scenes load; every kind of bad file gets a clear error."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ltlmanip.errors import InputError, SceneError, UnknownNameError
from ltlmanip.scene import Box, Cylinder, load_scene

ROOT = Path(__file__).resolve().parent.parent

GOOD = """
name = "mini"
labels = ["cus1", "trash"]

[[obstacles]]
name = "block"
geometry = { type = "box", size = [0.1, 0.1, 0.1] }
pose = { xyz = [0.8, 0, 0.05], quat = [2, 0, 0, 0] }

[[locations]]
name = "T1"
pose = { xyz = [0.5, 0, 0.06] }

[[locations]]
name = "T2"
pose = { xyz = [0.5, 0.2, 0.06], rpy = [0, 0, 1.5707963] }
labels = ["cus1"]

[[locations]]
name = "T3"
pose = { xyz = [0.5, -0.2, 0.06] }
labels = ["trash"]

[[objects]]
name = "can"
geometry = { type = "cylinder", radius = 0.03, length = 0.12 }
initial = "T1"
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return path


def test_minimal_scene_loads_with_defaults(tmp_path):
    scene = load_scene(write(tmp_path, GOOD))
    assert scene.name == "mini" and scene.robot is None
    assert scene.graph.areas == ("I",) and scene.start_area == "I"
    assert set(scene.graph.edges) == {("I", "T1"), ("I", "T2"), ("I", "T3")}
    assert scene.labels == {"cus1", "trash"}
    assert isinstance(scene.objects[0].geometry, Cylinder)
    assert isinstance(scene.obstacles[0].geometry, Box)
    assert scene.obstacles[0].pose.quat == (1.0, 0.0, 0.0, 0.0)  # normalised
    w, _, _, z = scene.location("T2").pose.quat
    assert math.isclose(w, math.cos(math.pi / 4), abs_tol=1e-6) and math.isclose(z, w, abs_tol=1e-6)


@pytest.mark.parametrize("path", sorted((ROOT / "scenes").glob("*.toml")), ids=lambda p: p.stem)
def test_bundled_scenes_load_with_their_robot(path):
    scene = load_scene(path)
    assert scene.robot is not None and scene.robot.urdf.is_file()
    assert len(scene.robot.start) == len(scene.robot.joints)
    assert len({o.initial for o in scene.objects}) == len(scene.objects)


def test_explicit_graph_with_two_areas(tmp_path):
    text = (
        GOOD
        + """
[graph]
areas = ["A", "B"]
edges = [["A", "T1"], ["A", "T2"], ["A", "B"], ["B", "T3"]]
start = "B"
area_positions = { A = [0.4, 0, 0.3] }
"""
    )
    scene = load_scene(write(tmp_path, text))
    assert scene.graph.areas == ("A", "B") and scene.start_area == "B"
    assert scene.graph.area_positions == {"A": (0.4, 0.0, 0.3)}


BAD = [
    # (what, replace this, with this, error type, words the message must contain)
    (
        "unknown top key",
        'name = "mini"',
        'name = "mini"\nobject = 1',
        SceneError,
        ["scene.toml: object", "unknown key", "did you mean 'objects'"],
    ),
    (
        "unknown nested key",
        'initial = "T1"',
        'initial = "T1"\ngrasp_pose = 1',
        SceneError,
        ["objects[0].grasp_pose", "did you mean 'grasp'"],
    ),
    (
        "unknown initial location",
        'initial = "T1"',
        'initial = "T9"',
        UnknownNameError,
        ["objects[0].initial", "unknown location 'T9'", "T1, T2, T3"],
    ),
    (
        "duplicate location",
        'name = "T3"',
        'name = "T2"',
        SceneError,
        ["locations[2].name", "duplicate name 'T2'"],
    ),
    (
        "label with no location",
        '"cus1", "trash"]',
        '"cus1", "trash", "cus2"]',
        SceneError,
        ["label 'cus2' is declared but no location has it"],
    ),
    (
        "undeclared label",
        'labels = ["trash"]',
        'labels = ["trsh"]',
        UnknownNameError,
        ["locations[2].labels", "unknown label 'trsh'", "did you mean 'trash'"],
    ),
    (
        "bad geometry type",
        '"cylinder"',
        '"cilinder"',
        SceneError,
        ["objects[0].geometry.type", "did you mean 'cylinder'", "box, cylinder, sphere, mesh"],
    ),
    (
        "rpy and quat",
        "quat = [2, 0, 0, 0]",
        "quat = [1, 0, 0, 0], rpy = [0, 0, 0]",
        SceneError,
        ["obstacles[0].pose.quat", "either rpy or quat"],
    ),
    (
        "wrong vector length",
        "xyz = [0.8, 0, 0.05]",
        "xyz = [0.8, 0]",
        SceneError,
        ["obstacles[0].pose.xyz", "list of 3 numbers"],
    ),
    (
        "negative size",
        "size = [0.1, 0.1, 0.1]",
        "size = [0.1, -0.1, 0.1]",
        SceneError,
        ["obstacles[0].geometry.size", "box edge lengths must be in (0, 100] m", "-0.1"],
    ),
    ("not TOML", 'name = "mini"', "name = = mini", SceneError, ["not valid TOML"]),
]


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_scene_gets_a_clear_error(tmp_path, case):
    _, old, new, kind, words = case
    assert old in GOOD
    with pytest.raises(kind) as info:
        load_scene(write(tmp_path, GOOD.replace(old, new, 1)))
    for word in words:
        assert word in str(info.value)


@pytest.mark.parametrize(
    ("name", "initial", "message"),
    [
        ("snack", "T1", r"objects\[1\].initial: 'snack' starts at 'T1', where 'can'"),
        ("can", "T2", r"objects\[1\].name: duplicate name 'can'"),
    ],
    ids=["two objects sharing a location", "duplicate object names"],
)
def test_bad_second_object(tmp_path, name, initial, message):
    text = (
        GOOD
        + f"""
[[objects]]
name = "{name}"
geometry = {{ type = "sphere", radius = 0.03 }}
initial = "{initial}"
"""
    )
    with pytest.raises(SceneError, match=message):
        load_scene(write(tmp_path, text))


def test_disconnected_location_graph(tmp_path):
    text = GOOD + '\n[graph]\nedges = [["I", "T1"], ["I", "T2"]]\n'
    with pytest.raises(SceneError, match="does not connect T3 to start 'I'"):
        load_scene(write(tmp_path, text))


def test_graph_edge_to_unknown_node(tmp_path):
    text = GOOD + '\n[graph]\nedges = [["I", "T1"], ["I", "T2"], ["I", "T4"]]\n'
    with pytest.raises(UnknownNameError, match=r"graph.edges\[2\]: unknown graph node 'T4'"):
        load_scene(write(tmp_path, text))


def test_missing_urdf_is_reported_unless_files_are_not_checked(tmp_path):
    text = GOOD + '\n[robot]\nurdf = "nope.urdf"\nee_link = "tcp"\njoints = ["j1"]\n'
    path = write(tmp_path, text)
    with pytest.raises(SceneError, match=r"robot.urdf: file not found"):
        load_scene(path)
    assert load_scene(path, check_files=False).robot.joints == ("j1",)


def test_start_of_wrong_length(tmp_path):
    text = GOOD + '\n[robot]\nurdf = "x.urdf"\nee_link = "tcp"\njoints = ["j1"]\nstart = [0, 1]\n'
    with pytest.raises(SceneError, match=r"robot.start: must be a list of 1 numbers"):
        load_scene(write(tmp_path, text), check_files=False)


def test_missing_file_and_required_key(tmp_path):
    with pytest.raises(SceneError, match="no such scene file"):
        load_scene(tmp_path / "absent.toml")
    with pytest.raises(InputError, match=r"objects\[0\]: missing key 'initial'"):
        load_scene(write(tmp_path, GOOD.replace('initial = "T1"', "")))


ROBOT = '\n[robot]\nurdf = "x.urdf"\nee_link = "tcp"\njoints = ["panda_joint1", "rail_joint"]\n'


def test_acceleration_limits_default_by_joint_name_and_scales_to_one_half(tmp_path):
    robot = load_scene(write(tmp_path, GOOD + ROBOT), check_files=False).robot
    assert robot.joint_accelerations() == (15.0, 1.0)
    assert robot.velocity_scale == robot.acceleration_scale == 0.5
    text = GOOD + ROBOT + "acceleration_limits = [3, 2]\nvelocity_scale = 1\n"
    robot = load_scene(write(tmp_path, text), check_files=False).robot
    assert robot.joint_accelerations() == (3.0, 2.0) and robot.velocity_scale == 1.0


@pytest.mark.parametrize(
    "extra, message",
    [
        ("acceleration_limits = [3]", r"robot.acceleration_limits: must be a list of 2 numbers"),
        ("acceleration_limits = [3, 0]", r"robot.acceleration_limits: must all be > 0"),
        ("velocity_scale = 1.5", r"robot.velocity_scale: must be in \(0, 1\], got 1.5"),
        ("acceleration_scale = 0", r"robot.acceleration_scale: must be > 0"),
    ],
)
def test_bad_limits_name_the_key(tmp_path, extra, message):
    with pytest.raises(SceneError, match=message):
        load_scene(write(tmp_path, GOOD + ROBOT + extra + "\n"), check_files=False)


def test_a_joint_without_a_default_needs_acceleration_limits(tmp_path):
    text = GOOD + '\n[robot]\nurdf = "x.urdf"\nee_link = "tcp"\njoints = ["elbow"]\n'
    robot = load_scene(write(tmp_path, text), check_files=False).robot  # task-only is fine
    with pytest.raises(KeyError, match="elbow"):
        robot.joint_accelerations()


# -- grasp sets -------------------------------------------------------------------------------
SIDE_MATRIX = "[[0, 0, 1, 0], [0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1]]"


def with_grasps(text: str) -> str:
    return GOOD + text


def test_single_grasp_key_is_one_grasp_named_grasp(tmp_path):
    scene = load_scene(write(tmp_path, with_grasps("grasp = { xyz = [0, 0, 0.02] }\n")))
    (only,) = scene.objects[0].grasps
    assert only.name == "grasp" and only.pose.xyz == (0.0, 0.0, 0.02) and only.retreat == "up"
    assert scene.objects[0].grasp == only.pose


def test_grasp_list_with_names_matrix_and_retreat(tmp_path):
    text = with_grasps(
        "grasps = [\n"
        '  { name = "top", xyz = [0, 0, 0.025], rpy = [3.14159265, 0, 0] },\n'
        f'  {{ name = "side", matrix = {SIDE_MATRIX}, retreat = "back" }},\n'
        "  { xyz = [0, 0, 0.01] },\n"
        "]\n"
    )
    can = load_scene(write(tmp_path, text)).objects[0]
    assert [g.name for g in can.grasps] == ["top", "side", "grasp2"]
    assert can.grasp_named("side").retreat == "back"
    assert can.grasp_named(None).name == "top"  # the first grasp is preferred
    R = can.grasp_named("side").pose.matrix()[:3, :3]
    assert abs(R[0, 2] - 1) < 1e-9 and abs(R[2, 0] - 1) < 1e-9


@pytest.mark.parametrize(
    ("text", "key", "message"),
    [
        ("grasps = []\n", "objects[0].grasps", "must be a non-empty list of grasps"),
        ('grasps = "top"\n', "objects[0].grasps", "must be a non-empty list of grasps"),
        (
            'grasp = { xyz = [0, 0, 0] }\ngrasps = [{ name = "a" }]\n',
            "objects[0].grasps",
            "either grasp (one pose) or grasps (a list), not both",
        ),
        (
            'grasps = [{ name = "a" }, { name = "a", xyz = [0, 0, 0.1] }]\n',
            "objects[0].grasps[1].name",
            "duplicate grasp name 'a'",
        ),
        (
            'grasps = [{ name = "a", rpx = [0, 0, 0] }]\n',
            "objects[0].grasps[0].rpx",
            "unknown key (did you mean 'rpy'?); allowed keys here: matrix, name, quat, retreat,",
        ),
        (
            'grasps = [{ name = "a b" }]\n',
            "objects[0].grasps[0].name",
            "must be letters, digits, _ or -",
        ),
        (
            'grasps = [{ retreat = "sideways" }]\n',
            "objects[0].grasps[0].retreat",
            "unknown retreat 'sideways'; valid: up, back",
        ),
        (
            "grasps = [{ matrix = [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] }]\n",
            "objects[0].grasps[0].matrix",
            "is not a rigid transform: the rotation part is not orthonormal",
        ),
        (
            "grasps = [{ matrix = [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] }]\n",
            "objects[0].grasps[0].matrix",
            "is not a rigid transform: the rotation part is a reflection",
        ),
        (
            "grasps = [{ matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]] }]\n",
            "objects[0].grasps[0].matrix",
            "the last row is [0.0, 0.0, 1.0, 1.0], not [0, 0, 0, 1]",
        ),
        (
            "grasps = [{ matrix = [[1, 0, 0], [0, 1, 0], [0, 0, 1]] }]\n",
            "objects[0].grasps[0].matrix",
            "must be 4 rows of 4 numbers (a 4x4 matrix)",
        ),
        (
            f"grasps = [{{ matrix = {SIDE_MATRIX}, xyz = [0, 0, 0] }}]\n",
            "objects[0].grasps[0].xyz",
            "give either matrix or xyz/rpy/quat, not both",
        ),
        (
            "grasps = [{ quat = [0, 0, 0, 0] }]\n",
            "objects[0].grasps[0].quat",
            "must not be zero: it is no rotation",
        ),
    ],
)
def test_bad_grasp_list_gets_a_clear_error(tmp_path, text, key, message):
    path = write(tmp_path, with_grasps(text))
    with pytest.raises(SceneError) as err:
        load_scene(path)
    shown = str(err.value)
    assert str(path.resolve()) in shown and key in shown, shown
    assert message in shown, shown


# -- numbers: finite, and sizes an arm can have ----------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            "[0.8, 0, 0.05]",
            "[0.8, nan, 0.05]",
            "obstacles[0].pose.xyz[1]: must be a finite number, got float nan",
        ),
        (
            "[0.8, 0, 0.05]",
            "[0.8, 0, -inf]",
            "obstacles[0].pose.xyz[2]: must be a finite number, got float -inf",
        ),
        (
            "[0.8, 0, 0.05]",
            '[0.8, "0", 0.05]',
            "obstacles[0].pose.xyz[1]: must be a finite number, got str '0'",
        ),
        (
            "quat = [2, 0, 0, 0]",
            "quat = [inf, 0, 0, 0]",
            "obstacles[0].pose.quat[0]: must be a finite number, got float inf",
        ),
        (
            "rpy = [0, 0, 1.5707963]",
            "rpy = [0, nan, 1.5707963]",
            "locations[1].pose.rpy[1]: must be a finite number",
        ),
        (
            "radius = 0.03",
            "radius = inf",
            "objects[0].geometry.radius: must be a finite number, got float inf",
        ),
        (
            "length = 0.12",
            "length = nan",
            "objects[0].geometry.length: must be a finite number, got float nan",
        ),
        (
            "[0.8, 0, 0.05]",
            "[0.8, 1e9, 0.05]",
            "obstacles[0].pose.xyz[1]: must be in [-100, 100] m, got 1e+09",
        ),
        (
            "[0.1, 0.1, 0.1]",
            "[0.1, 1e200, 0.1]",
            "obstacles[0].geometry.size: box edge lengths must be in (0, 100] m",
        ),
        (
            "radius = 0.03",
            "radius = 1e308",
            "objects[0].geometry.radius: must be in (0, 100] m, got 1e+308",
        ),
        (
            'initial = "T1"',
            'initial = "T1"\ngrasp = { xyz = [0, 0, 1e300] }',
            "objects[0].grasp.xyz[2]: must be in [-100, 100] m",
        ),
        (
            'initial = "T1"',
            'initial = "T1"\ngrasp = { matrix = [[1, 0, 0, 0], [0, 1, 0, 0], '
            "[0, 0, 1, nan], [0, 0, 0, 1]] }",
            "objects[0].grasp.matrix[2][3]: must be a finite number, got float nan",
        ),
        (
            'initial = "T1"',
            'initial = "T1"\ngrasp = { matrix = [[1, 0, 0, 1e6], [0, 1, 0, 0], '
            "[0, 0, 1, 0], [0, 0, 0, 1]] }",
            "objects[0].grasp.matrix[0][3]: must be in [-100, 100] m, got 1e+06",
        ),
    ],
)
def test_non_finite_and_huge_numbers_name_the_entry(tmp_path, old, new, message):
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(SceneError) as err:
        load_scene(path)
    assert f"{path.resolve()}: {message}" in str(err.value), str(err.value)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("approach = 1e308", "robot.approach: must be in (0, 2] m, got 1e+308"),
        ("approach = 2.5", "robot.approach: must be in (0, 2] m, got 2.5"),
        ("approach = inf", "robot.approach: must be a finite number, got float inf"),
        ("approach = 10" + "0" * 400, "robot.approach: must be a finite number, got int 1000"),
        ("start = [0, nan]", "robot.start[1]: must be a finite number, got float nan"),
        ("fixed_joints = { f = -inf }", "robot.fixed_joints.f: must be a finite number"),
        ("acceleration_limits = [3, inf]", "robot.acceleration_limits[1]: must be a finite number"),
        ("velocity_scale = nan", "robot.velocity_scale: must be a finite number, got float nan"),
        ("base = { xyz = [0, 0, 1e5] }", "robot.base.xyz[2]: must be in [-100, 100] m, got 100000"),
    ],
)
def test_robot_numbers_are_finite_and_sizes_an_arm_has(tmp_path, extra, message):
    path = write(tmp_path, GOOD + ROBOT + extra + "\n")
    with pytest.raises(SceneError) as err:
        load_scene(path, check_files=False)
    assert f"{path.resolve()}: {message}" in str(err.value), str(err.value)


def test_approach_up_to_the_bound_is_accepted(tmp_path):
    robot = load_scene(write(tmp_path, GOOD + ROBOT + "approach = 2\n"), check_files=False).robot
    assert robot.approach == 2.0


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[planner]\nresolution = 2\n", "planner.resolution: must be in (0, 1], got 2"),
        ("[planner]\nquery_time = nan\n", "planner.query_time: must be a finite number"),
        (
            "[graph]\narea_positions = { I = [0, inf, 0] }\n",
            "graph.area_positions.I[1]: must be a finite number, got float inf",
        ),
        (
            '[[obstacles]]\nname = "m"\npose = {}\n'
            'geometry = { type = "mesh", path = "m.stl", scale = [0.001, 0, 1] }\n',
            "obstacles[1].geometry.scale: scale factors must be in (0, 1000], "
            "got [0.001, 0.0, 1.0]",
        ),
    ],
)
def test_planner_graph_and_mesh_numbers(tmp_path, text, message):
    path = write(tmp_path, GOOD + "\n" + text)
    with pytest.raises(SceneError) as err:
        load_scene(path, check_files=False)
    assert f"{path.resolve()}: {message}" in str(err.value), str(err.value)


def test_a_scene_that_is_not_utf8_names_its_line(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes(
        GOOD.replace('name = "mini"', 'name = "mini"\ndescription = "caf\xe9"').encode("latin-1")
    )
    where = r"byte 0xe9 on line 3 \(offset \d+\) is not UTF-8 text"
    with pytest.raises(SceneError, match=rf"latin1.toml.*{where}"):
        load_scene(path)
