"""`Pipeline.grasp_scene`: a can standing on a table, seen from one side, segmented from the
table, completed and grasped; a depth image with nothing on the table; bad scene arguments."""

import numpy as np
import pytest

import affgrasp
from scenes import can_on_table


@pytest.fixture(scope="module")
def pipeline():
    return affgrasp.Pipeline()


def test_a_can_seen_from_one_side_is_cut_out_of_the_table_completed_and_grasped(pipeline):
    scene, camera, seen = can_on_table()
    r = pipeline.grasp_scene(scene, "pour", camera_pose=(tuple(camera), (0.0, 0.0, 0.0, 1.0)))
    doc = r.report()
    assert doc["scene"]["objects"] == 1 and abs(doc["scene"]["object_points"] - seen) <= seen // 100, (doc["scene"], seen)
    assert abs(doc["scene"]["table_z_m"]) < 1e-3, "the table found within a millimetre"
    assert doc["scene"]["completion"]["kind"] == "revolved"
    axis = doc["scene"]["completion"]["axis_xy_m"]
    centroid = doc["scene"]["object_centroid_m"]
    # The axis in the object frame: the can's true axis (0.55, 0.05) minus the centroid's x, y.
    assert np.hypot(axis[0] - (0.55 - centroid[0]), axis[1] - (0.05 - centroid[1])) < 0.003, (axis, centroid)
    assert r.class_name == "can"
    assert r.found, r.reason
    again = pipeline.grasp_scene(scene, "pour", camera_pose=(tuple(camera), (0.0, 0.0, 0.0, 1.0)))
    assert again.report()["grasp"] == doc["grasp"], "same seed, same grasp"


def test_a_depth_image_of_an_empty_table_says_nothing_stands_on_it(pipeline):
    depth = np.full((60, 80), 0.7)
    # Looking straight down from 0.7 m above (0.55, 0, 0): the optical z along the world's −z.
    down = ((0.55, 0.0, 0.7), (1.0, 0.0, 0.0, 0.0))
    with pytest.raises(affgrasp.PipelineError, match="no object stands on the table"):
        pipeline.grasp_scene(depth, "pour", intrinsics=(70.0, 70.0, 39.5, 29.5), camera_pose=down)


def test_bad_scene_arguments_are_value_errors(pipeline):
    scene, camera, _ = can_on_table()
    pose = (tuple(camera), (0.0, 0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="pick"):
        pipeline.grasp_scene(scene, "pour", camera_pose=pose, pick="smallest")
    with pytest.raises(ValueError, match="camera_pose"):
        pipeline.grasp_scene(np.full((4, 4), 0.7), "pour", intrinsics=(1.0, 1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="quaternion"):
        pipeline.grasp_scene(scene, "pour", camera_pose=(tuple(camera), (0.0, 0.0, 0.0, 0.0)))
