"""The standard-library URDF reader gives what yourdfpy gives, and refuses malformed files."""

import numpy as np
import pytest
import yourdfpy
from _kin_robots import MIMIC_URDF, RAIL
from _motion_scene import PANDA
from test_robot_urdf import write_mesh_robot

from ltlmanip.errors import RobotError
from ltlmanip.robot import load_robot
from ltlmanip.robot._urdf_xml import parse_urdf


def urdfs(tmp_path):
    mesh, _ = write_mesh_robot(tmp_path)
    mimic = tmp_path / "mimicbot.urdf"
    mimic.write_text(MIMIC_URDF)
    return [PANDA, RAIL, mesh, mimic]


def same(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return bool(np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), atol=1e-15))


def test_links_joints_and_collisions_match_yourdfpy(tmp_path):
    for path in urdfs(tmp_path):
        ours = parse_urdf(path)
        ref = yourdfpy.URDF.load(
            str(path), build_scene_graph=False, load_meshes=False, load_collision_meshes=False
        )
        assert ours.robot.name == ref.robot.name
        assert list(ours.joint_map) == list(ref.joint_map)
        assert list(ours.link_map) == list(ref.link_map)
        for name, j in ours.joint_map.items():
            r = ref.joint_map[name]
            assert (j.type, j.parent, j.child) == (r.type, r.parent, r.child)
            assert same(j.origin, r.origin) and same(j.axis, r.axis), name
            if r.limit is None:
                assert j.limit is None
            else:
                assert (j.limit.lower, j.limit.upper, j.limit.velocity) == (
                    r.limit.lower,
                    r.limit.upper,
                    r.limit.velocity,
                )
            if r.mimic is None:
                assert j.mimic is None
            else:
                assert (j.mimic.joint, j.mimic.multiplier, j.mimic.offset) == (
                    r.mimic.joint,
                    r.mimic.multiplier,
                    r.mimic.offset,
                )
        for name, link in ours.link_map.items():
            cols = ref.link_map[name].collisions
            assert len(link.collisions) == len(cols)
            for c, rc in zip(link.collisions, cols, strict=True):
                assert same(c.origin, rc.origin)
                g, rg = c.geometry, rc.geometry
                assert same(g.box and g.box.size, rg.box and rg.box.size)
                assert same(g.sphere and g.sphere.radius, rg.sphere and rg.sphere.radius)
                if rg.cylinder is not None:
                    assert (g.cylinder.radius, g.cylinder.length) == (
                        rg.cylinder.radius,
                        rg.cylinder.length,
                    )
                if rg.mesh is not None:
                    assert g.mesh.filename == rg.mesh.filename
                    assert same(g.mesh.scale, rg.mesh.scale)


BROKEN = {
    "not a robot": "<link name='a'/>",
    "joint without a name": "<robot name='r'><link name='a'/><link name='b'/><joint type='fixed'>"
    "<parent link='a'/><child link='b'/></joint></robot>",
    "joint without a child": "<robot name='r'><link name='a'/><joint name='j' type='fixed'>"
    "<parent link='a'/></joint></robot>",
    "bad number": "<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='fixed'>"
    "<parent link='a'/><child link='b'/><origin xyz='0 zero 0'/></joint></robot>",
    "unknown geometry": "<robot name='r'><link name='a'><collision><geometry><cone/></geometry>"
    "</collision></link></robot>",
    "empty geometry": "<robot name='r'><link name='a'><collision><geometry/></collision></link>"
    "</robot>",
}


@pytest.mark.parametrize("case", BROKEN)
def test_malformed_urdf_is_a_robot_error(case, tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(BROKEN[case])
    with pytest.raises(RobotError, match=r"bad.urdf: cannot parse URDF: "):
        load_robot(bad, ee_link="a", joints=())


def test_the_bundled_robot_loads_without_yourdfpy_trimesh_or_scipy_optimize():
    import subprocess
    import sys

    code = (
        "import sys; from ltlmanip.robot import load_robot, link_pose;"
        f"m = load_robot({str(PANDA)!r}, ee_link='panda_tcp',"
        " joints=[f'panda_joint{i}' for i in range(1, 8)]);"
        "print('numba' in sys.modules);"
        "link_pose(m, [0.0] * 7);"
        "print(sorted(k for k in ('yourdfpy', 'trimesh', 'scipy.optimize') if k in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "[]"], out.stdout + out.stderr  # numba: at first FK
