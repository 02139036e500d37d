"""InputReader finds every file a run opens, reads each once; lay_out rebuilds them elsewhere."""

from __future__ import annotations

import shutil

import pytest
from _batch_fixtures import mesh_problem, small_problem, write_manifest

from ltlmanip.api import load_problem
from ltlmanip.batch import load_manifest
from ltlmanip.batch._inputs import InputReader, RunInputs, lay_out
from ltlmanip.errors import InputError
from ltlmanip.robot import load_robot

MANIFEST = """
[[sweep]]
scenes = ["../scenes/meshbot.toml", "../small.toml"]
specs = "../carry.ltl"
seeds = [0, 1]
"""


def test_a_mesh_scene_travels_whole_and_each_file_is_read_once(tmp_path):
    src = tmp_path / "src"
    (src / "bench").mkdir(parents=True)
    mesh_problem(src)
    small_problem(src)
    manifest = load_manifest(write_manifest(src / "bench", MANIFEST))
    reader = InputReader()
    staged = [reader.inputs(run) for run in manifest.runs]
    mesh = staged[0]
    assert {rel for rel, _ in mesh.files} == {
        "carry.ltl",
        "scenes/meshbot.toml",
        "scenes/meshes/post.stl",
        "robots/pkgs/meshbot/meshbot.urdf",
        "robots/pkgs/meshbot/meshes/base.stl",
        "robots/pkgs/meshbot/meshes/arm.stl",
    }
    assert (mesh.scene, mesh.spec, mesh.root) == ("scenes/meshbot.toml", "carry.ltl", str(src))
    assert staged[1] == mesh  # seeds share their inputs
    assert {rel for rel, _ in staged[2].files} == {"small.toml", "carry.ltl"}
    assert len(reader.blobs) == 7  # one copy per distinct file over the four runs
    assert RunInputs.from_dict(mesh.to_dict()) == mesh
    shutil.rmtree(src / "robots")  # the copy must not lean on the original
    with pytest.raises(InputError):
        load_problem(src / "scenes" / "meshbot.toml", src / "carry.ltl")
    scene_path, spec_path = lay_out(mesh, reader.blobs, tmp_path / "elsewhere")
    problem = load_problem(scene_path, spec_path)
    robot = problem.scene.robot
    dirs = robot.package_dirs
    model = load_robot(robot.urdf, ee_link="tip", joints=robot.joints, package_dirs=dirs)
    assert [s.kind for s in model.shapes] == ["mesh", "mesh"]
    assert str(tmp_path / "elsewhere") in str(robot.urdf)


def test_a_changed_file_changes_the_digest(tmp_path):
    _, spec = small_problem(tmp_path)
    manifest = load_manifest(
        write_manifest(tmp_path, '[[sweep]]\nscenes = "small.toml"\nspecs = "serve.ltl"\n')
    )
    before = InputReader().inputs(manifest.runs[0])
    spec.write_text(spec.read_text() + "\n")
    assert InputReader().inputs(manifest.runs[0]).digest != before.digest
