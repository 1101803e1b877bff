"""The Rust MCAP logger's output: readable with the `mcap` package, every message valid against
the JSON schema embedded in its channel's schema record, and covering every stage's topic."""

import base64
import json
import pathlib
import subprocess
from collections import Counter

import pytest

import jsonschema
import mcap.reader as mcap_reader
from rust_tools import write_demo_log

REPO = pathlib.Path(__file__).resolve().parents[2]

EXPECTED_TOPICS = {
    "/object/points": ("foxglove.PointCloud", 1),
    "/object/voxels": ("foxglove.VoxelGrid", 1),
    "/detect/classification": ("affgrasp.Classification", 1),
    "/constraints/approach": ("foxglove.SceneUpdate", 1),
    "/planner/progress": ("affgrasp.PlannerProgress", 5),
    "/tf": ("foxglove.FrameTransforms", 6),
    "/sim/settling": ("foxglove.SceneUpdate", 5),
}


@pytest.fixture(scope="module")
def demo_log(tmp_path_factory):
    out = tmp_path_factory.mktemp("mcap") / "demo.mcap"
    subprocess.run(
        [*write_demo_log(), str(out)],
        cwd=REPO,
        check=True,
    )
    with open(out, "rb") as f:
        reader = mcap_reader.make_reader(f)
        return list(reader.iter_messages())


def test_every_message_validates_against_its_embedded_schema(demo_log):
    validators = {}
    for schema, channel, message in demo_log:
        assert schema.encoding == "jsonschema"
        assert channel.message_encoding == "json"
        if schema.id not in validators:
            schema_json = json.loads(schema.data)
            jsonschema.Draft202012Validator.check_schema(schema_json)
            assert schema_json["title"] == schema.name
            validators[schema.id] = jsonschema.Draft202012Validator(schema_json)
        validators[schema.id].validate(json.loads(message.data))
        assert message.log_time == message.publish_time


def test_topics_schemas_and_counts(demo_log):
    counts = Counter((c.topic, s.name) for s, c, _ in demo_log)
    assert dict(counts) == {(t, name): n for t, (name, n) in EXPECTED_TOPICS.items()}


def test_point_cloud_has_position_and_task_score_fields(demo_log):
    msg = next(json.loads(m.data) for _, c, m in demo_log if c.topic == "/object/points")
    names = [f["name"] for f in msg["fields"]]
    assert names == ["x", "y", "z", "score_cut", "score_poke", "score_pound", "score_pour", "score_support"]
    data = base64.b64decode(msg["data"])
    assert len(data) == 2000 * msg["point_stride"]


def test_voxel_grid_data_matches_its_strides(demo_log):
    msg = next(json.loads(m.data) for _, c, m in demo_log if c.topic == "/object/voxels")
    data = base64.b64decode(msg["data"])
    assert msg["column_count"] == msg["row_count"] == 50
    assert len(data) == 50 * msg["slice_stride"]
    assert msg["slice_stride"] == msg["row_count"] * msg["row_stride"]
