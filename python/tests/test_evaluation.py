"""The evaluation and benchmarks from Python: the same reports as the command-line tool."""

import json
import subprocess
from pathlib import Path

import pytest

import affgrasp

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "crates" / "affgrasp-cnn" / "tests" / "fixtures"


def test_bench_planner_returns_the_report_the_cli_prints(tmp_path):
    report = affgrasp.bench_planner(instances=1, rotations=1, ablations=False)
    assert report["runs"] == 13, "one run per defined (class, task) pair"
    # The planner alone with the arm checked only at the end (the design the 0.8 was set for) ...
    assert 0.8 <= report["arm_at_end"]["success_rate"] <= 1.0
    # ... and with the arm in the search, every grasp found is one the arm reaches.
    assert report["arm_reachable_rate"] == 1.0
    assert {r["constraints"] for r in report["details"]} == {"both"}
    assert {r["arm_check"] for r in report["details"]} == {"in_search", "at_end"}
    again = affgrasp.bench_planner(instances=1, rotations=1, ablations=False)
    strip = lambda r: [{k: v for k, v in run.items() if k not in ("time_s", "stats")} for run in r["details"]]
    assert strip(again) == strip(report), "deterministic in the seed"


def test_bench_grasp_without_objects_reports_no_rates_and_writes_its_files(tmp_path):
    report = affgrasp.bench_grasp(meshes=tmp_path / "no_meshes", instances=0, out=tmp_path / "out")
    assert report["summary"]["real_meshes"]["meshes"] == 0
    assert report["summary"]["real_meshes"]["grasped_and_held_rate"] is None, "a rate over nothing is null, not 0"
    assert report["summary"]["generated"]["objects"] == 0
    written = json.loads((tmp_path / "out" / "report.json").read_text())
    assert written == report
    assert "None were run" in (tmp_path / "out" / "report.md").read_text()


# The failure stages of bench-grasp, in pipeline order, then `error` (a run the pipeline returned an error on).
STAGES = {"detection", "constraint", "search", "reach", "closing", "lift", "shake", "task", "held", "error"}


def test_bench_grasp_failure_taxonomy_places_every_run_at_one_stage(tmp_path):
    report = affgrasp.bench_grasp(meshes=tmp_path / "no_meshes", instances=1, arm_ablation=False, out=tmp_path / "out")
    generated = report["summary"]["generated"]
    table = generated["failures"]
    assert len(table) == 10, "one row per class"
    for row in table.values():
        assert set(row) == STAGES
        assert sum(row.values()) == 1, "one constrained run per class, counted once"
    held = sum(row["held"] for row in table.values())
    assert held == round(generated["constrained"]["held_with_task"] * generated["constrained"]["runs"])
    assert "Where the constrained runs stopped" in (tmp_path / "out" / "report.md").read_text()


def test_evaluate_needs_all_four_networks_and_names_the_missing_one(tmp_path):
    with pytest.raises(FileNotFoundError, match="aff_cnn.json"):
        affgrasp.evaluate(tmp_path)
    with pytest.raises(affgrasp.EvaluationError, match="need at least one instance"):
        affgrasp.bench_planner(instances=0)
