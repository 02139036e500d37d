"""urdf_files / mesh_files list what loading a robot opens, found by the loader's own resolver."""

from __future__ import annotations

from test_robot_urdf import write_mesh_robot

from ltlmanip.robot import mesh_files, urdf_files


def test_a_mesh_urdf_lists_itself_and_its_collision_meshes(tmp_path):
    urdf, pkgs = write_mesh_robot(tmp_path)
    meshes = urdf.parent / "meshes"
    assert urdf_files(urdf, [pkgs]) == (urdf, meshes / "base.stl", meshes / "arm.stl")
    # without the package folder the package:// mesh is still found next to the URDF's package
    assert urdf_files(urdf) == (urdf, meshes / "base.stl", meshes / "arm.stl")
    (meshes / "base.stl").unlink()  # a mesh that cannot be found is left to the run's error
    assert urdf_files(urdf, [pkgs]) == (urdf, meshes / "arm.stl")
    assert urdf_files(tmp_path / "none.urdf") == ()


def test_an_obj_brings_its_material_library_and_textures(tmp_path):
    (tmp_path / "tex").mkdir()
    (tmp_path / "tex" / "wood.png").write_bytes(b"png")
    (tmp_path / "m.mtl").write_text("newmtl wood\nmap_Kd tex/wood.png\nmap_Ks missing.png\n")
    obj = tmp_path / "box.obj"
    obj.write_text("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl wood\nf 1 2 3\n")
    assert mesh_files(obj) == (obj, tmp_path / "m.mtl", tmp_path / "tex" / "wood.png")
    stl = tmp_path / "a.stl"
    stl.write_bytes(b"solid a\nendsolid a\n")
    assert mesh_files(stl) == (stl,)
