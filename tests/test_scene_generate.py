"""The scene generator reproduces the bundled files and the thesis' scene sizes."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from ltlmanip.robot import frames, link_pose, load_robot
from ltlmanip.scene import load_scene, parse_scene
from ltlmanip.scene._generate import bar_scene, bundled, bundled_specs, main, serving_scene

ROOT = Path(__file__).resolve().parent.parent


def test_bundled_files_are_what_the_generator_writes():
    for name, text in bundled().items():
        assert (ROOT / "scenes" / name).read_text() == text, f"regenerate scenes/{name}"
    for name, text in bundled_specs().items():
        assert (ROOT / "specs" / name).read_text() == text, f"regenerate specs/{name}"


def test_generator_main_writes_scenes_and_specs(tmp_path, capsys):
    main([str(tmp_path / "s"), str(tmp_path / "p")])
    assert sorted(p.name for p in (tmp_path / "s").iterdir()) == sorted(bundled())
    assert sorted(p.name for p in (tmp_path / "p").iterdir()) == sorted(bundled_specs())
    assert "shelf.toml" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("locations", "objects"), [(6, 3), (8, 3), (10, 3), (12, 3), (6, 4), (6, 5)]
)
def test_serving_variants_have_the_table_5_2_sizes(locations, objects):
    data = tomllib.loads(serving_scene(locations, objects))
    scene = parse_scene(data, file=ROOT / "scenes" / "x.toml")
    assert (len(scene.locations), len(scene.objects)) == (locations, objects)
    assert scene.labels == {"cus1", "cus2", "trash"}
    spots = [loc.pose.xyz for loc in scene.locations]
    gaps = [((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5 for a in spots for b in spots if a < b]
    assert min(gaps) >= 0.15


@pytest.mark.parametrize("k", range(2, 7))
def test_bar_has_two_locations_per_customer_and_two_prep(k):
    scene = parse_scene(tomllib.loads(bar_scene(k)), file=ROOT / "scenes" / "x.toml")
    assert len(scene.locations) == 2 * k + 2
    for label in ["prep", *(f"cus{i}" for i in range(1, k + 1))]:
        assert sum(label in loc.labels for loc in scene.locations) == 2
    assert {o.name for o in scene.objects} == {"drink1", "drink2", "snack", "tipjar"}


def test_figure_5_1_variant_fills_both_cus1_spots():
    scene = load_scene(ROOT / "scenes" / "bar_k3_occupied.toml")
    at = {o.name: scene.location(o.initial).labels for o in scene.objects}
    assert at == {"drink1": {"prep"}, "tipjar": {"prep"}, "drink2": {"cus1"}, "snack": {"cus1"}}


CLEARANCE = 0.003
"""Gap (m) the open hand must leave around every object it grasps."""


def _gripper_gap(scene, obj) -> float:
    """Least horizontal gap (m) between ``obj`` and a box of the open hand at its grasp pose
    (the object a cylinder about its z axis; the hand's boxes have vertical faces)."""
    r = scene.robot
    model = load_robot(r.urdf, ee_link=r.ee_link, joints=r.joints, fixed_joints=r.fixed_joints)
    F = frames(model, r.start)
    T_world_tcp = link_pose(model, r.start)
    T_obj_world = obj.grasp.matrix() @ np.linalg.inv(T_world_tcp)
    half = obj.geometry.length / 2
    gap = np.inf
    for shape in model.shapes:
        if shape.kind != "box":
            continue
        T = T_obj_world @ F[shape.frame] @ shape.T_frame_shape
        e = np.asarray(shape.params) / 2
        axis = np.column_stack(
            [np.zeros(50), np.zeros(50), np.linspace(-half, half, 50), np.ones(50)]
        )
        local = (np.linalg.inv(T) @ axis.T).T[:, :3]
        nearest = (T[:3, :3] @ np.clip(local, -e, e).T).T + T[:3, 3]
        beside = np.abs(nearest[:, 2]) <= half  # the nearest box point is beside the object
        if beside.any():
            gap = min(gap, float(np.hypot(*nearest[beside, :2].T).min()) - obj.geometry.radius)
    return gap


@pytest.mark.parametrize("name", sorted(bundled()))
def test_every_object_fits_in_the_open_hand(name):
    # a tip jar as wide as the open hand (80 mm) was carried up by the fingers after a place
    scene = load_scene(ROOT / "scenes" / name)
    for obj in scene.objects:
        assert _gripper_gap(scene, obj) >= CLEARANCE, obj.name


def test_the_open_hand_gap_is_measured():
    scene = load_scene(ROOT / "scenes" / "serving.toml")
    jar = next(o for o in scene.objects if o.name == "tipjar")
    assert _gripper_gap(scene, jar) == pytest.approx(0.04 - jar.geometry.radius, abs=1e-9)
