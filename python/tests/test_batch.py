"""`Pipeline.batch`: the command-line batch from Python — rows.parquet read back by pyarrow with
the documented columns, a rerun that computes nothing, rows equal to `batch_row`'s, and the
errors of a bad job."""

import json
import pathlib

import pyarrow.parquet as pq
import pytest

import affgrasp

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "assets" / "examples"
INPUTS = [str(EXAMPLES / "knife.ply"), str(EXAMPLES / "can.ply")]


def untimed(row):
    """A row without its wall-clock timings and digest (which covers them)."""
    return {k: v for k, v in row.items() if k != "digest" and not (k.endswith("_s") and k != "motion_duration_s")}


@pytest.fixture(scope="module")
def pipeline():
    return affgrasp.Pipeline()


# Seeds at which the planner's grasp of the generated can (1.1 kg, near what the SDH's drives
# hold) holds in physics: 1 and 5 of 0–5 since the hold check is part of the search's objective
# (at the others the search says the drives hold none of its grasps); 0 and 3 before, 0 and 1
# before the planner dropped the contacts no fingertip reaches above the table.
SEEDS = [1, 5]


@pytest.fixture(scope="module")
def batch_out(pipeline, tmp_path_factory):
    out = tmp_path_factory.mktemp("batch")
    report = pipeline.batch(INPUTS, out, tasks="cut,pour", seeds="1,5", threads=2)
    return out, report


def test_rows_parquet_reads_back_with_every_column_and_row(batch_out):
    out, report = batch_out
    assert (report["objects"], report["rows"], report["computed"], report["resumed"]) == (2, 8, 8, 0)
    table = pq.read_table(out / "rows.parquet")
    assert table.num_rows == 8
    assert [f.name for f in table.schema] == [name for name, _, _ in affgrasp.BATCH_ROW_COLUMNS]
    jsonl = [json.loads(line) for line in (out / "rows.jsonl").read_text().splitlines()]
    assert table.to_pylist() == jsonl, "the Parquet rows are the JSON Lines rows, in the same order"
    keys = [(r["input"], r["task"], r["seed"]) for r in jsonl]
    assert keys == sorted(keys) and len(set(keys)) == 8
    can_pour = [r for r in jsonl if r["input"].endswith("can.ply") and r["task"] == "pour"]
    assert all(r["found"] and r["held"] and r["stage"] == "held" and r["palm_qw"] is not None for r in can_pour)
    not_afforded = [r for r in jsonl if (r["input"].endswith("can.ply")) == (r["task"] == "cut")]
    assert all(not r["found"] and "does not afford" in r["reason"] and r["epsilon"] is None for r in not_afforded)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["summary"]["total"]["rows"] == 8
    assert "| can | pour | 2 | 2 |" in (out / "summary.md").read_text()


def test_a_rerun_into_the_same_folder_computes_nothing(pipeline, batch_out):
    out, _ = batch_out
    again = pipeline.batch(INPUTS, out, tasks=["cut", "pour"], seeds=SEEDS, threads=1)
    assert (again["computed"], again["resumed"], again["dropped"]) == (0, 8, 0)


def test_batch_row_is_the_row_batch_wrote(pipeline, batch_out):
    out, _ = batch_out
    jobs = pipeline.batch_jobs(INPUTS, tasks="cut,pour", seeds="1,5")
    assert [(j["input"], j["task"], j["seed"]) for j in jobs] == [
        (i, t, s) for i in sorted(INPUTS) for t in ["cut", "pour"] for s in SEEDS
    ]
    written = {(r["input"], r["task"], r["seed"]): r for r in map(json.loads, (out / "rows.jsonl").read_text().splitlines())}
    job = next(j for j in jobs if j["task"] == "cut" and j["input"].endswith("knife.ply"))
    row = pipeline.batch_row(job["input"], job["task"], seed=job["seed"], true_class=job["true_class"])
    assert untimed(row) == untimed(written[(job["input"], job["task"], job["seed"])])


def test_afforded_tasks_come_from_the_class_the_cnn_reads(pipeline):
    jobs = pipeline.batch_jobs(str(EXAMPLES / "mug.ply"), seeds="2")
    assert jobs == [{"input": str(EXAMPLES / "mug.ply"), "task": "pour", "seed": 2, "true_class": None}]


def test_a_bad_job_is_refused_naming_the_problem(pipeline, tmp_path):
    with pytest.raises(affgrasp.BatchJobError, match="missing.obj"):
        pipeline.batch(str(tmp_path / "missing.obj"), tmp_path / "out")
    with pytest.raises(affgrasp.BatchJobError, match="3-1"):
        pipeline.batch(INPUTS, tmp_path / "out", seeds="3-1")
    with pytest.raises(affgrasp.VocabularyInputError, match="slice"):
        pipeline.batch(INPUTS, tmp_path / "out", tasks=["slice"])
    with pytest.raises(TypeError, match="seeds"):
        pipeline.batch(INPUTS, tmp_path / "out", seeds=1.5)
    assert not (tmp_path / "out").exists(), "nothing is written for a job that cannot run"
