"""Reading the robot's URDF for the 3D view, and the rotation helpers."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import viser.transforms as vtf

from agr.app.dashboard.server import DEFAULT_URDF, load_default_robot
from agr.app.dashboard.urdf import (
    load_robot,
    quat_from_axis_angle,
    quat_from_rpy,
    resolve,
    wxyz_from_xyzw,
)


def test_the_mobile_panda_urdf_reads_with_meshes_from_pybullet_data() -> None:
    robot = load_default_robot()
    assert robot is not None
    assert robot.root == "base_link"
    assert {f"panda_joint{i}" for i in range(1, 8)} <= set(robot.movable)
    assert {"head_pan", "head_tilt"} <= set(robot.movable)
    meshes = [v.mesh for vs in robot.visuals.values() for v in vs if v.geometry == "mesh"]
    assert meshes and all(m is not None and m.is_file() for m in meshes)
    boxes = [v for v in robot.visuals["base_link"] if v.geometry == "box"]
    assert boxes[0].size == (0.64, 0.48, 0.40)
    assert DEFAULT_URDF.is_file()


def test_a_urdf_without_a_root_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "loop.urdf"
    path.write_text(
        '<robot name="r"><link name="a"/><link name="b"/>'
        '<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>'
        '<joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>'
    )
    with pytest.raises(ValueError, match="no root link"):
        load_robot(path, {})


def test_mesh_paths_resolve_packages_and_relative_names(tmp_path: Path) -> None:
    assert resolve("package://p/m.obj", tmp_path, {"p": Path("/x")}) == Path("/x/m.obj")
    assert resolve("meshes/m.obj", tmp_path, {}) == tmp_path / "meshes" / "m.obj"
    with pytest.raises(FileNotFoundError, match="package 'q'"):
        resolve("package://q/m.obj", tmp_path, {})


def test_rotations_agree_with_viser_transforms() -> None:
    rpy = (0.3, -0.7, 1.9)
    expected = (
        vtf.SO3.from_z_radians(rpy[2])
        @ vtf.SO3.from_y_radians(rpy[1])
        @ vtf.SO3.from_x_radians(rpy[0])
    )
    assert np.allclose(vtf.SO3(np.array(quat_from_rpy(rpy))).as_matrix(), expected.as_matrix())
    q = quat_from_axis_angle((0.0, 0.0, 2.0), math.pi / 2)
    assert np.allclose(q, (math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)))
    assert wxyz_from_xyzw([0.1, 0.2, 0.3, 0.9]) == (0.9, 0.1, 0.2, 0.3)
