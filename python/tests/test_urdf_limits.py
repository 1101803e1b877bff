"""The bundled robot descriptions, read by a standard URDF parser from PyPI (yourdfpy), as a
tool that imports them (PyBullet, MoveIt, Isaac) would: every actuated joint has position,
velocity and effort limits, and they are the published figures (docs/robots.md)."""

import math
from pathlib import Path

import pytest
import yourdfpy

ROBOTS = Path(__file__).resolve().parents[2] / "assets" / "robots"

# KUKA's KR 5 sixx specification, A1 ... A6 (deg/s).
KR5_SPEED_DEG_S = [375.0, 300.0, 375.0, 410.0, 410.0, 660.0]
# SCHUNK's SDH data: 2.1 N m proximal, 1.4 N m distal, 210 deg/s.
SDH_PROXIMAL_NM, SDH_DISTAL_NM, SDH_SPEED_DEG_S = 2.1, 1.4, 210.0


def actuated(path: Path) -> dict[str, yourdfpy.Joint]:
    robot = yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=False)
    return {j.name: j for j in robot.robot.joints if j.type != "fixed"}


@pytest.mark.parametrize("name", ["sdh.urdf", "kr5_sixx_r850_sdh.urdf"])
def test_every_actuated_joint_can_move(name: str) -> None:
    joints = actuated(ROBOTS / name)
    assert joints
    for joint in joints.values():
        limit = joint.limit
        assert limit is not None, joint.name
        assert limit.lower < limit.upper, joint.name
        assert limit.velocity > 0 and math.isfinite(limit.velocity), joint.name
        assert limit.effort > 0 and math.isfinite(limit.effort), joint.name


@pytest.mark.parametrize("name", ["sdh.urdf", "kr5_sixx_r850_sdh.urdf"])
def test_the_hand_has_the_sdh_data(name: str) -> None:
    joints = actuated(ROBOTS / name)
    fingers = [j for n, j in joints.items() if n.startswith("sdh_")]
    assert len(fingers) == 8
    for joint in fingers:
        assert joint.limit.velocity == pytest.approx(math.radians(SDH_SPEED_DEG_S), rel=1e-5), joint.name
        expected = SDH_DISTAL_NM if "distal" in joint.name else SDH_PROXIMAL_NM
        assert joint.limit.effort == pytest.approx(expected), joint.name


def test_the_arm_moves_at_its_specified_speeds() -> None:
    joints = actuated(ROBOTS / "kr5_sixx_r850_sdh.urdf")
    for axis, speed in enumerate(KR5_SPEED_DEG_S, start=1):
        joint = joints[f"kr5_joint_a{axis}"]
        assert joint.limit.velocity == pytest.approx(math.radians(speed), rel=1e-5), joint.name
