"""`affgrasp.ray` on a real local Ray (two CPUs): the rows of `grasp_dataset` are those of
`Pipeline.batch` for the same inputs and seeds (a broken file's error rows included), they write to
Parquet with the same schema as rows.parquet, and a worker killed mid-job still yields every row
once; `generate_dataset` writes the folder `affgrasp dataset` writes, byte for byte, and
`evaluate` gives `affgrasp.evaluate`'s report."""

import json
import os
import pathlib
import signal
import threading
import time

import pyarrow.parquet as pq
import pytest
import ray

import affgrasp
from affgrasp.ray import evaluate, generate_dataset, grasp_dataset, row_schema

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "assets" / "examples"
KEY = ("input", "task", "seed")


def untimed(row):
    """A row without its wall-clock timings and digest (which covers them)."""
    return {k: v for k, v in row.items() if k != "digest" and not (k.endswith("_s") and k != "motion_duration_s")}


def by_key(rows):
    return {tuple(r[k] for k in KEY): untimed(r) for r in rows}


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    ray.data.DataContext.get_current().enable_progress_bars = False
    yield ray
    ray.shutdown()


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    broken = tmp_path_factory.mktemp("objects") / "broken.obj"
    broken.write_text("v 0 0 0\nv 1 0 nan\nf 1 2 3\n")
    return [str(EXAMPLES / "knife.ply"), str(EXAMPLES / "can.ply"), str(broken)]


@pytest.fixture(scope="module")
def batch_rows(inputs, tmp_path_factory):
    out = tmp_path_factory.mktemp("batch")
    affgrasp.Pipeline().batch(inputs, out, tasks="cut,pour", seeds="0-1")
    return out, [json.loads(line) for line in (out / "rows.jsonl").read_text().splitlines()]


def test_ray_rows_equal_the_batch_rows_and_write_the_same_parquet_schema(local_ray, inputs, batch_rows, tmp_path):
    out, expected = batch_rows
    dataset = grasp_dataset(inputs, tasks="cut,pour", seeds="0-1", workers=2)
    dataset.write_parquet(str(tmp_path / "ray"))
    rows = pq.read_table(tmp_path / "ray").to_pylist()
    assert len(rows) == len(expected) == 12
    assert by_key(rows) == by_key(expected)
    assert sum(r["error"] is not None for r in rows) == 4, "the broken file's rows carry its error"
    written = pq.read_table(tmp_path / "ray").schema
    assert [(f.name, f.type) for f in written] == [(f.name, f.type) for f in pq.read_schema(out / "rows.parquet")]
    assert [(f.name, f.type) for f in written] == [(f.name, f.type) for f in row_schema()]


def _grasp_worker_pids():
    """Processes of the live `_GraspWorker` actors (Ray titles a worker process after its actor)."""
    pids = []
    for proc in pathlib.Path("/proc").iterdir():
        try:
            title = (proc / "cmdline").read_bytes().decode(errors="replace")
        except OSError:
            continue
        if proc.name.isdigit() and title.startswith("ray::") and "_GraspWorker" in title:
            pids.append(int(proc.name))
    return pids


def _kill_one(pids, deadline):
    """SIGKILLs the first of `pids` still alive, looking again while none is (a worker seen a moment
    ago may have been replaced by Ray since: regression, the kill once met a pid already gone)."""
    while time.monotonic() < deadline:
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
                return True
            except ProcessLookupError:
                continue
        time.sleep(0.2)
        pids = _grasp_worker_pids()
    return False


def test_a_worker_killed_mid_job_still_yields_every_row_once(local_ray, inputs, batch_rows):
    _, expected = batch_rows
    result = {}
    dataset = grasp_dataset(inputs[:2], tasks="cut,pour", seeds="0-3", workers=2)
    runner = threading.Thread(target=lambda: result.setdefault("rows", dataset.take_all()))
    runner.start()
    deadline = time.monotonic() + 120
    victims = []
    while not victims and time.monotonic() < deadline and runner.is_alive():
        victims = _grasp_worker_pids()
        time.sleep(0.2)
    assert victims, "no worker came up"
    time.sleep(1.0)  # let it start on a row
    assert runner.is_alive(), "the job ended before a worker could be killed"
    assert _kill_one(victims, deadline), "no live worker to kill"
    runner.join(timeout=300)
    assert not runner.is_alive(), "the job did not finish after a worker was killed"
    rows = result["rows"]
    keys = [tuple(r[k] for k in KEY) for r in rows]
    assert len(keys) == len(set(keys)) == 16, "every row once"
    seeds_0_1 = {k: v for k, v in by_key(expected).items() if k[0] in inputs[:2]}
    assert {k: v for k, v in by_key(rows).items() if k[2] in (0, 1)} == seeds_0_1, "the same rows as the batch"


def test_ray_shards_are_byte_for_byte_those_of_affgrasp_dataset(local_ray, tmp_path):
    options = {"shard_size": 4, "augmented_crops": 1, "surface_points": 3000}
    local = affgrasp.write_dataset(tmp_path / "local", 4, **options)  # the function behind `affgrasp dataset`
    distributed = generate_dataset(tmp_path / "ray", 4, **options)
    assert distributed == local and distributed["kept_shards"] == 0
    files = {p.name: p.read_bytes() for p in (tmp_path / "local").iterdir()}
    assert len(files) == 1 + 6 * len(local["shards"]), "index, and per shard five arrays and a record"
    assert {p.name: p.read_bytes() for p in (tmp_path / "ray").iterdir()} == files
    again = generate_dataset(tmp_path / "ray", 4, **options)
    assert again["kept_shards"] == len(local["shards"]), "a rerun keeps the finished shards"


def test_ray_evaluation_is_the_evaluation(local_ray, tmp_path):
    weights = pathlib.Path(__file__).resolve().parents[2] / "assets" / "weights"
    options = {"objects_per_class": 2, "affordance_objects_per_class": 2, "meshes": tmp_path / "no-meshes"}
    whole = affgrasp.evaluate(weights, **options)
    distributed = evaluate(weights, part_size=2, **options)
    assert distributed == whole
    assert len(affgrasp.evaluation_parts(objects_per_class=2, affordance_objects_per_class=2, part_size=2)) > 6
