"""`affgrasp.Pipeline` end to end: one generated object per class through `grasp`, detect /
classify / plan on arrays, meshes and files, the errors of bad input, the MCAP log of a run,
determinism (same call, other thread count) and the GIL being released."""

import base64
import json
import os
import pathlib
import subprocess
import sys
import threading
import types
from collections import Counter

import jsonschema
import mcap.reader as mcap_reader
import numpy as np
import pytest

import affgrasp
from rust_tools import affgrasp_cli

REPO = pathlib.Path(__file__).resolve().parents[2]
ASSETS = REPO / "assets"
# A task each class affords (ψ, paper Fig. 3).
TASK_OF = {
    "bottle": "pour", "can": "pour", "mug": "pour", "wine_glass": "pour", "hammer": "pound",
    "knife": "cut", "pan": "support", "pen": "poke", "screwdriver": "poke", "spoon": "support",
}
STAGES = {"observe", "voxelize", "detect", "classify", "constraints", "plan", "motion", "settle", "log", "total"}
_M64 = (1 << 64) - 1


def _mix(x):
    """SplitMix64, as `affgrasp_dataset::split::mix`."""
    x = (x + 0x9E3779B97F4A7C15) & _M64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _M64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _M64
    return x ^ (x >> 31)


def first_test_instance(class_name):
    """The first instance seed of the 30 % test split (`affgrasp_dataset::split_of`): objects
    the networks were not trained on."""
    c = affgrasp.CLASSES.index(class_name)
    return next(s for s in range(1000) if _mix(s ^ _mix(c + 1)) % 100 >= 70)


def mesh_of(class_name, seed=None):
    v, f, *_ = affgrasp.synth(class_name, first_test_instance(class_name) if seed is None else seed)
    return v, f


@pytest.fixture(scope="module")
def pipeline():
    return affgrasp.Pipeline()


@pytest.fixture(scope="module")
def mug():
    return mesh_of("mug")


def assert_consistent(r, task, physics):
    assert r.task == task
    assert r.class_name in affgrasp.CLASSES and 0 <= r.orientation_bin < 36
    m = len(r.planner_points)
    assert r.planner_points.shape == (m, 3) and r.planner_indices.shape == (m,) and r.affords.shape == (m,)
    assert len(r.allowed) in (0, m) and r.allowed.dtype == np.bool_
    assert set(r.timings) == STAGES and all(t >= 0 for t in r.timings.values())
    assert r.timings["total"] >= r.timings["detect"] + r.timings["plan"]
    if r.found:
        assert r.reason == "found"
        assert r.epsilon > 0, "a found grasp is force closure"
        assert r.contacts.shape == (3, 3) and r.contact_normals.shape == (3, 3)
        assert np.allclose(np.linalg.norm(r.contact_normals, axis=1), 1)
        assert r.contact_indices.shape == (3,)
        assert np.allclose(r.planner_points[r.contact_indices], r.contacts)
        assert r.contacts_in_allowed_region is True and r.allowed[r.contact_indices].all()
        assert r.joints.shape == (7,) and len(affgrasp.JOINT_NAMES) == 7
        pose = r.palm_pose
        assert pose.shape == (4, 4) and np.allclose(pose[3], [0, 0, 0, 1])
        assert np.allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-9)
        assert r.approach.shape == (3,) and np.isclose(np.linalg.norm(r.approach), 1)
        assert r.approach_error_deg <= r.approach_tolerance_deg + 1e-9, "the planner keeps e inside D"
        assert r.arm_reachable is True and r.arm_joints.shape == (6,), "a grasp is found only where the arm reaches it"
        assert "elbow" in r.ik_branch and r.arm_reason is None
        path = r.arm_path
        assert path.shape[1] == 7 and path.shape[0] >= 3 and np.all(np.diff(path[:, 0]) > 0)
        assert r.arm_path_phases[0] == "transit" and r.arm_path_phases[-1] == "lift"
        assert np.isclose(r.arm_duration_s, path[-1, 0]) and r.arm_path_length_rad > 0 and r.arm_planning_s >= 0
        assert r.timings["plan"] > 0
        if physics:
            s = r.settle
            assert s is not None and isinstance(s.success, bool)
            assert s.drift_m >= 0 and s.rotation_deg >= 0 and 0 <= s.fingers_in_contact <= 3
            names = [p["name"] for p in s.phases]
            assert names[:4] == ["table settle", "approach", "close", "lift"] and len(names) == 11
            assert isinstance(s.lifted, bool) and s.raised_m is not None
            assert not s.success or s.lifted, "the whole protocol includes the lift"
            assert r.timings["settle"] > 0
        else:
            assert r.settle is None and r.timings["settle"] == 0
    else:
        assert r.reason and r.reason != "found"
        for missing in (r.epsilon, r.contacts, r.contact_normals, r.contact_indices, r.joints, r.palm_pose,
                        r.approach, r.approach_error_deg, r.contacts_in_allowed_region, r.arm_reachable, r.settle):
            assert missing is None


@pytest.mark.parametrize("class_name", affgrasp.CLASSES)
def test_grasp_one_object_per_class(pipeline, class_name):
    task = TASK_OF[class_name]
    r = pipeline.grasp(mesh_of(class_name), task)
    assert r.class_name == class_name, f"the bundled CO-CNN calls a {class_name} a {r.class_name}"
    assert r.collision_source == "mesh"
    assert_consistent(r, task, physics=True)
    assert r.approach_tolerance_deg is not None, f"a {class_name} affords {task}: D is defined"


def test_detect_on_array_mesh_and_files_agree(pipeline, tmp_path):
    v, f = mesh_of("knife")
    points, normals, _ = affgrasp.sample_surface(v, f, 30000, seed=3)
    on_array = pipeline.detect(points, "cut")
    assert on_array.task == "cut" and on_array.threshold == pipeline.affordance_thresholds["cut"]
    assert on_array.scores.shape == (30000, 5) and on_array.scores.dtype == np.float32
    assert ((on_array.scores >= 0) & (on_array.scores <= 1)).all()
    assert on_array.afforded.dtype == np.bool_
    assert (on_array.afforded == (on_array.scores[:, affgrasp.TASKS.index("cut")] > on_array.threshold)).all()
    assert np.array_equal(pipeline.detect(points, "cut", normals=normals).scores, on_array.scores), "normals do not change scores"

    on_mesh = pipeline.detect((v, f), "cut", seed=3)
    assert np.array_equal(on_mesh.points, points), "a mesh is observed by the same seeded surface samples"
    assert np.array_equal(on_mesh.scores, on_array.scores)

    obj = tmp_path / "knife.obj"
    with open(obj, "w") as out:
        out.writelines("v %.17g %.17g %.17g\n" % tuple(p) for p in v)
        out.writelines("f %d %d %d\n" % tuple(t) for t in f + 1)
    on_obj = pipeline.detect(obj, "cut", seed=3)  # the OBJ reader may order faces otherwise
    assert on_obj.scores.shape == (30000, 5)
    assert np.allclose(on_obj.points.min(axis=0), v.min(axis=0), atol=1e-3)
    assert np.allclose(on_obj.points.max(axis=0), v.max(axis=0), atol=1e-3)
    np.save(tmp_path / "knife.npy", points)
    on_npy = pipeline.detect(str(tmp_path / "knife.npy"), "cut")
    assert np.array_equal(on_npy.scores, on_array.scores)

    partial = pipeline.detect((v, f), "cut", partial=True, view_seed=2)
    assert 0 < len(partial) < 30000 and partial.scores.shape == (len(partial), 5)


def test_classify_on_array_mesh_and_file(pipeline, mug, tmp_path):
    v, f = mug
    c = pipeline.classify((v, f))
    assert c.class_name in affgrasp.CLASSES
    assert c.class_probabilities.shape == (10,) and c.class_probabilities.dtype == np.float32
    assert np.isclose(c.class_probabilities.sum(), 1, atol=1e-4)
    assert affgrasp.CLASSES[int(np.argmax(c.class_probabilities))] == c.class_name
    assert c.orientation_probabilities.shape == (36,)
    assert int(np.argmax(c.orientation_probabilities)) == c.orientation_bin
    assert c.orientation_deg == 10.0 * c.orientation_bin
    runner_up, runner_up_p = c.runner_up
    assert runner_up != c.class_name and runner_up_p <= c.class_probabilities.max()
    (read, p_read), (opposite, p_opposite) = c.orientation_candidates
    assert read == c.orientation_bin and abs(p_read + p_opposite - 1) < 1e-4 and p_read >= 0.5
    assert abs((opposite - read) % 36 - 18) <= 9, "the opposite half circle"
    points, _, _ = affgrasp.sample_surface(v, f, 30000, seed=0)
    on_array = pipeline.classify(points)
    assert on_array.class_name == c.class_name
    assert np.array_equal(on_array.class_probabilities, c.class_probabilities)
    np.save(tmp_path / "mug.npy", points)
    assert np.array_equal(pipeline.classify(tmp_path / "mug.npy").class_probabilities, c.class_probabilities)


def test_plan_on_a_cloud_a_mesh_and_a_partial_view(pipeline, mug):
    v, f = mug
    points, normals, _ = affgrasp.sample_surface(v, f, 30000, seed=0)
    for r, source in [
        (pipeline.plan(points, "pour", normals=normals), "voxel_shell"),
        (pipeline.plan(points, "pour"), "voxel_shell"),  # normals estimated
        (pipeline.plan((v, f), "pour"), "mesh"),
        (pipeline.plan((v, f), "pour", partial=True, view_seed=1), "voxel_shell"),
    ]:
        assert r.collision_source == source
        assert r.settle is None
        assert_consistent(r, "pour", physics=False)
    assert len(pipeline.plan((v, f), "pour").detection) == 30000


def test_a_task_the_class_does_not_afford_is_a_result_without_a_grasp(pipeline, mug):
    r = pipeline.grasp(mug, "cut")
    if r.class_name == "mug":  # ψ(cut, mug) is undefined
        assert not r.found and "does not afford cut" in r.reason
        assert len(r.allowed) == 0 and r.preferred_approach is None
    assert_consistent(r, "cut", physics=True)


def test_bad_input_raises_clear_errors(pipeline, mug, tmp_path):
    v, f = mug
    points, normals, _ = affgrasp.sample_surface(v, f, 2000, seed=0)
    cloud_file = tmp_path / "cloud.npy"
    np.save(cloud_file, points)
    cases = [
        (lambda: pipeline.detect(np.zeros((0, 3)), "pour"), affgrasp.GeometryInputError, "empty or too small"),
        (lambda: pipeline.plan(np.array([[0, 0, 0], [np.nan, 1, 1], [1, 0, 0], [0, 1, 0.0]]), "pour"),
         affgrasp.GeometryInputError, "non-finite"),
        (lambda: pipeline.classify(np.zeros((10, 2))), affgrasp.GeometryInputError, "N×3"),
        (lambda: pipeline.detect(np.zeros(6), "pour"), affgrasp.GeometryInputError, "N×3"),
        (lambda: pipeline.detect(points.astype(complex), "pour"), affgrasp.GeometryInputError, "real numbers"),
        (lambda: pipeline.detect(points, "stab"), affgrasp.VocabularyInputError, "unknown task `stab`"),
        (lambda: pipeline.grasp(points, "pour", partial=True), affgrasp.GeometryInputError, "partial=True"),
        (lambda: pipeline.detect(cloud_file, "pour", partial=True), affgrasp.GeometryInputError, "is a point cloud"),
        (lambda: pipeline.plan(points, "pour", seed=-1), OverflowError, "negative"),
        (lambda: pipeline.plan(points, 3), TypeError, "task"),
        (lambda: pipeline.grasp(affgrasp.synth("mug", 1), "pour"), affgrasp.GeometryInputError, r"\[:2\]"),
        (lambda: pipeline.plan((v, f.astype(float)), "pour"), affgrasp.GeometryInputError, "integer"),
        (lambda: pipeline.plan((v, f + len(v)), "pour"), affgrasp.GeometryInputError, "vertex"),
        (lambda: pipeline.plan((v, f), "pour", normals=normals), affgrasp.GeometryInputError, "point cloud only"),
        (lambda: pipeline.plan(points, "pour", normals=normals[:10]), affgrasp.GeometryInputError, "normals"),
        (lambda: pipeline.plan(points[:3], "pour"), affgrasp.GeometryInputError, "at least 4 points"),
        (lambda: pipeline.detect(points.tolist(), "pour"), TypeError, "got list"),
        (lambda: pipeline.grasp(tmp_path / "missing.obj", "pour"), FileNotFoundError, "missing.obj"),
        (lambda: pipeline.plan(points, "pour", log=cloud_file / "log.mcap"), OSError, "log's folder"),
        (lambda: affgrasp.Pipeline(weights=tmp_path / "none"), FileNotFoundError, "weights folder"),
        (lambda: affgrasp.Pipeline(weights=tmp_path), affgrasp.PipelineError, "affordance_threshold.json"),
        (lambda: affgrasp.Pipeline(affordance_thresholds=1.5), affgrasp.PipelineError, r"affordance threshold: must lie in \[0, 1\), got 1.5"),
        (lambda: affgrasp.Pipeline(affordance_thresholds={t: 0.5 for t in affgrasp.TASKS} | {"pour": -0.1}), affgrasp.PipelineError, "pour: must lie"),
        (lambda: affgrasp.Pipeline(affordance_thresholds=types.MappingProxyType({t: 0.5 for t in affgrasp.TASKS})), TypeError, "float or a dict"),
        (lambda: affgrasp.Pipeline(affordance_thresholds={"cut": 0.5}), affgrasp.PipelineError, "no threshold for task poke"),
        (lambda: affgrasp.Pipeline(affordance_thresholds={t: 0.5 for t in [*affgrasp.TASKS, "stir"]}), affgrasp.PipelineError, "unknown task `stir`"),
        (lambda: affgrasp.Pipeline(affordance_thresholds="0.5"), TypeError, "float or a dict"),
    ]
    for call, exception, message in cases:
        with pytest.raises(exception, match=message):
            call()
    assert issubclass(affgrasp.PipelineError, affgrasp.AffgraspError)


def test_every_error_is_an_affgrasp_error_or_a_documented_builtin():
    """docs/python.md: AffgraspError subclasses, FileNotFoundError / OSError for files, TypeError /
    OverflowError for arguments of the wrong Python type or range; nothing else."""
    subclasses = {name for name in dir(affgrasp) if isinstance(getattr(affgrasp, name), type)
                  and issubclass(getattr(affgrasp, name), BaseException)}
    assert subclasses == {"AffgraspError", "GeometryInputError", "VoxelGridError", "VocabularyInputError", "SynthesisError",
                          "DatasetGenerationError", "GraspQualityError", "CnnModelError", "PipelineError", "EvaluationError",
                          "BatchJobError"}
    assert all(issubclass(getattr(affgrasp, name), affgrasp.AffgraspError) for name in subclasses)
    assert issubclass(affgrasp.AffgraspError, ValueError)
    with pytest.raises(FileNotFoundError, match="missing.json"):
        affgrasp.CnnModel.load("missing.json")


def plain_floats(x):
    """Float32 values as the report writes them (shortest float32 repr) for comparison."""
    return float(np.float32(x)) if x is not None else None


def assert_result_is_its_report(r, physics):
    doc = r.report()
    assert doc == json.loads(r.to_json())
    assert doc["version"] == 8 and doc["task"] == r.task and doc["class"] == r.class_name
    runner_up, runner_up_p = r.classification.runner_up
    assert doc["runner_up_class"] == runner_up and plain_floats(doc["runner_up_probability"]) == plain_floats(runner_up_p)
    assert doc["class_uncertain"] == (doc["class_probability"] < 0.8)
    assert [(c["bin"], plain_floats(c["probability"])) for c in doc["orientation_candidates"]] == [
        (b, plain_floats(p)) for b, p in r.classification.orientation_candidates
    ]
    assert doc["approach_tilt_deg"] == r.approach_tilt_deg
    arm = doc["arm"]
    assert (arm["object_pose"]["x_m"], arm["object_pose"]["y_m"], arm["object_pose"]["yaw_deg"]) == r.object_pose
    assert arm["ik_branch"] == r.ik_branch and arm["duration_s"] == r.arm_duration_s
    assert arm["hand_opening"] in (None, "full", "distal", "narrow") and (arm["hand_opening"] is None) == (doc["grasp"] is None)
    assert [[p["t"], *p["joints"]] for p in arm["path"]] == r.arm_path.tolist()
    for key in ("found", "reason", "orientation_bin", "epsilon", "contacts_in_allowed_region", "approach_error_deg", "arm_reachable"):
        assert doc[key] == getattr(r, key), key
    assert plain_floats(doc["affordance_threshold"]) == plain_floats(r.affordance_threshold)
    assert plain_floats(doc["class_probability"]) == plain_floats(r.classification.class_probabilities.max())
    assert doc["orientation_deg"] == r.classification.orientation_deg
    assert doc["planner_points"] == len(r.planner_points)
    assert doc["afforded_points"] == int(r.affords.sum()) and doc["allowed_points"] == int(r.allowed.sum())
    assert {k: v for k, v in doc["timings_s"].items() if k != "load"} == r.timings and doc["timings_s"]["load"] == 0
    if r.found:
        g = doc["grasp"]
        assert g["joints_rad"] == r.joints.tolist() and g["joint_names"] == affgrasp.JOINT_NAMES
        assert doc["arm"]["joints"] == r.arm_joints.tolist() and g["ik_residual_m"] == r.ik_residual_m
        assert g["approach"] == r.approach.tolist()
        assert [c["position_m"] for c in g["contacts"]] == r.contacts.tolist()
        assert [c["point_index"] for c in g["contacts"]] == r.planner_indices[r.contact_indices].tolist()
        assert np.allclose(g["palm_position_m"], r.palm_pose[:3, 3])
        assert g["drive_load"] == r.drive_load and 0.0 < r.drive_load <= 1.0
    else:
        assert doc["grasp"] is None
    if doc["load"] is not None:
        assert doc["load"]["mass_kg"] == r.mass_kg and tuple(doc["load"]["center_of_mass_m"]) == r.center_of_mass
    trials = doc["physics_trials"]
    assert trials == [] if not physics else (not r.found or trials[-1]["held"]), trials
    assert all(t["hand_opening"] in ("full", "distal", "narrow") for t in trials), trials
    s = r.settle
    if physics and r.found:
        assert {k: doc["settle"][k] for k in ("success", "drift_m", "rotation_deg", "fingers_in_contact", "object_mass_kg")} == \
            {"success": s.success, "drift_m": s.drift_m, "rotation_deg": s.rotation_deg,
             "fingers_in_contact": s.fingers_in_contact, "object_mass_kg": s.object_mass_kg}
        assert doc["settle"]["phases"] == s.phases
    else:
        assert doc["settle"] is None and s is None
    return doc


def test_a_result_is_its_grasp_report(pipeline, mug, tmp_path):
    doc = assert_result_is_its_report(pipeline.grasp(mug, "pour", seed=2), physics=True)
    assert doc["input"] is None and doc["partial"] is False and doc["view_seed"] is None and doc["seed"] == 2 and doc["log"] is None
    log = tmp_path / "plan.mcap"
    path = ASSETS / "examples" / "mug.ply"
    doc = assert_result_is_its_report(pipeline.plan(path, "pour", partial=True, view_seed=3, log=log), physics=False)
    assert doc["input"] == str(path) and doc["partial"] is True and doc["view_seed"] == 3 and doc["log"] == str(log)
    doc = assert_result_is_its_report(pipeline.grasp(mug, "cut"), physics=True)
    if doc["class"] == "mug":  # ψ(cut, mug) is undefined: a report without a grasp
        assert doc["found"] is False and doc["grasp"] is None


@pytest.mark.parametrize("view", [[], ["--partial", "--view-seed", "3"]], ids=["full", "partial"])
def test_the_report_is_the_document_of_the_command_line_tool(pipeline, view):
    """`GraspResult.to_json()` and `affgrasp grasp --json` are one document (timings aside)."""
    path = "assets/examples/mug.ply"
    out = subprocess.run(
        [*affgrasp_cli(), "grasp", path, "--task", "pour", "--seed", "1", "--json", *view],
        cwd=REPO, capture_output=True, text=True,
    )
    assert out.returncode in (0, 3), out.stderr  # 3: no grasp, the document is printed all the same
    cli = json.loads(out.stdout)
    ours = pipeline.grasp(REPO / path, "pour", seed=1, partial=bool(view), view_seed=3 if view else 0).report()
    assert cli.pop("timings_s").keys() == ours.pop("timings_s").keys()
    assert ours.pop("input") == str(REPO / path) and cli.pop("input") == path
    # The motion planner's wall-clock time is a timing too.
    assert (cli["arm"].pop("planning_s") is None) == (ours["arm"].pop("planning_s") is None)
    assert cli == ours


def test_the_bundled_thresholds_are_those_eval_chose_per_task():
    with open(ASSETS / "weights" / "affordance_threshold.json") as f:
        shipped = json.load(f)["epsilon"]
    assert affgrasp.Pipeline().affordance_thresholds == pytest.approx(shipped, abs=1e-6)
    assert sorted(shipped) == sorted(affgrasp.TASKS)


def test_the_bundled_class_temperature_is_the_one_eval_fitted():
    with open(ASSETS / "weights" / "class_calibration.json") as f:
        shipped = json.load(f)["temperature"]
    p = affgrasp.Pipeline()
    assert p.class_temperature == pytest.approx(shipped, abs=1e-12)
    assert affgrasp.Pipeline(weights=ASSETS / "weights").class_temperature == p.class_temperature
    assert p.uncertain_class_below == pytest.approx(0.8)


def test_affordance_threshold_override(mug):
    p = affgrasp.Pipeline(affordance_thresholds=0.25)
    assert p.affordance_thresholds == {t: 0.25 for t in affgrasp.TASKS}
    d = p.detect(mug, "pour")
    assert d.threshold == 0.25 and (d.afforded == (d.scores[:, affgrasp.TASKS.index("pour")] > 0.25)).all()
    per_task = {"cut": 0.5, "poke": 0.25, "pound": 0.5, "pour": 0.75, "support": 0.125}
    p = affgrasp.Pipeline(affordance_thresholds=per_task)
    assert p.affordance_thresholds == per_task
    assert p.detect(mug, "pour").threshold == 0.75 and p.detect(mug, "support").threshold == 0.125
    assert "'poke': 0.25" in repr(p)


def read_log(path):
    with open(path, "rb") as f:
        return list(mcap_reader.make_reader(f).iter_messages())


def assert_every_message_valid(messages):
    """As test_mcap_log.py: each message validates against the JSON schema in its channel's
    schema record."""
    validators = {}
    for schema, channel, message in messages:
        assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
        if schema.id not in validators:
            schema_json = json.loads(schema.data)
            jsonschema.Draft202012Validator.check_schema(schema_json)
            assert schema_json["title"] == schema.name
            validators[schema.id] = jsonschema.Draft202012Validator(schema_json)
        validators[schema.id].validate(json.loads(message.data))


def test_log_writes_a_valid_mcap_of_the_run(pipeline, mug, tmp_path):
    path = tmp_path / "mug.mcap"
    r = pipeline.grasp(mug, "pour", log=path)
    assert r.timings["log"] > 0
    messages = read_log(path)
    assert_every_message_valid(messages)
    topics = Counter(c.topic for _, c, _ in messages)
    stages = {"/object/points", "/object/voxels", "/detect/classification", "/constraints/allowed",
              "/constraints/approach", "/planner/progress", "/tf", "/workcell/table", "/hand/links", "/grasp/contacts",
              "/arm/path", "/sim/object", "/sim/settling", "/sim/verdict"}
    with_grasp = {"/hand/links", "/grasp/contacts", "/arm/path", "/sim/object", "/sim/settling", "/sim/verdict"}
    assert set(topics) == (stages if r.found else stages - with_grasp)
    cloud = next(json.loads(m.data) for _, c, m in messages if c.topic == "/object/points")
    names = [f["name"] for f in cloud["fields"]]
    assert names == ["x", "y", "z"] + [f"score_{t}" for t in affgrasp.TASKS] + ["afforded"]
    assert len(base64.b64decode(cloud["data"])) == len(r.detection) * cloud["point_stride"]
    cls = next(json.loads(m.data) for _, c, m in messages if c.topic == "/detect/classification")
    assert cls["class"] == r.class_name

    plan_path = tmp_path / "new" / "folder" / "plan.mcap"  # the folder is created, as by `grasp --log`
    planned = pipeline.plan(mug, "pour", log=str(plan_path))
    plan_messages = read_log(plan_path)
    assert_every_message_valid(plan_messages)
    assert not any(c.topic.startswith("/sim/") for _, c, _ in plan_messages), "plan has no physics to log"
    assert planned.found == r.found


def summary(r):
    """Everything of a result but its timings, as plain values."""
    def plain(x):
        return x.tolist() if isinstance(x, np.ndarray) else x
    keys = ["found", "reason", "class_name", "orientation_bin", "epsilon", "contacts", "contact_normals",
            "contact_indices", "joints", "palm_pose", "approach", "approach_error_deg", "arm_reachable", "arm_path", "ik_branch",
            "allowed", "affords", "planner_indices"]
    out = {k: plain(getattr(r, k)) for k in keys}
    out["scores"] = r.detection.scores.tolist()
    s = r.settle
    out["settle"] = None if s is None else [s.success, s.drift_m, s.rotation_deg, s.fingers_in_contact, s.phases]
    return out


def test_same_call_same_result(pipeline, mug):
    assert summary(pipeline.grasp(mug, "pour", seed=4)) == summary(pipeline.grasp(mug, "pour", seed=4))
    points, _, _ = affgrasp.sample_surface(*mug, 5000, seed=1)
    assert summary(pipeline.plan(points, "pour", seed=2)) == summary(pipeline.plan(points, "pour", seed=2))


def test_same_result_on_one_thread(pipeline, mug):
    """The planner and the networks run on rayon: a one-thread process gives the same grasp."""
    script = (
        "import json, affgrasp\n"
        f"v, f, *_ = affgrasp.synth('mug', {first_test_instance('mug')})\n"
        "r = affgrasp.Pipeline().plan((v, f), 'pour', seed=5)\n"
        "print(json.dumps([r.found, r.epsilon, None if r.joints is None else r.joints.tolist()]))\n"
    )
    env = {**os.environ, "RAYON_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    r = pipeline.plan(mug, "pour", seed=5)
    here = [r.found, r.epsilon, None if r.joints is None else r.joints.tolist()]
    assert json.loads(out.stdout) == here


def test_heavy_calls_release_the_gil(pipeline, mug):
    done = []
    worker = threading.Thread(target=lambda: done.append(pipeline.detect(mug, "pour")))
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
    worker.join()
    assert done and ticks > 10_000, f"the main thread ran only {ticks} loop iterations during detect"


def test_object_pose_places_the_object_on_the_table(pipeline, mug):
    far = pipeline.plan(mug, "pour", object_pose=(1.25, 0.0, 0.0))
    assert not far.found and "arm reaches none" in far.reason, far.reason
    assert far.object_pose == (1.25, 0.0, 0.0)
    turned = pipeline.plan(mug, "pour", object_pose=(0.5, 0.1, 40.0))
    assert turned.object_pose == (0.5, 0.1, 40.0)
    if turned.found:
        assert turned.arm_reachable is True
    for bad, words in (((float("nan"), 0.0, 0.0), "finite"), ((2.0, 0.0, 0.0), "beyond the table"), ((0.05, 0.0, 0.0), "keep-out")):
        with pytest.raises(affgrasp.PipelineError, match=words):
            pipeline.plan(mug, "pour", object_pose=bad)
