#!/usr/bin/env python3
"""Measures how a batch scales on this machine (docs/scale.md): rows per second of
``affgrasp batch`` at 1 and 2 threads and of ``affgrasp.ray.grasp_dataset`` at 1 and 2 workers on
a local Ray, all on the same job in the same run, and where a row's time goes (the CNN, the
planner, the arm's motion, physics) from the rows' own timings. Run from ``python/`` with the
release binary and module built:

    python -m bench.scale --affgrasp ../target/release/affgrasp --meshes ../../shared/meshes \\
        --seeds 0-1 --json ../docs/scale/scaling.json

Each configuration starts from an empty output folder; the rows of every configuration are
checked to be the same (timings aside) before any rate is reported. Ray's figure includes starting
its actors and loading one pipeline per actor (not ``ray.init``).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

STAGES = {
    "CNN (voxelize, AFF-CNN windows, CO-CNN)": ("voxelize_s", "detect_s", "classify_s"),
    "observe (read, sample the surface)": ("observe_s",),
    "O_t and D": ("constraints_s",),
    "fingertip planner (less the arm)": ("plan_s", "-motion_s"),
    "arm: reach checks and motion": ("motion_s",),
    "physics (rapier)": ("settle_s",),
}


def untimed(row: dict) -> dict:
    return {k: v for k, v in row.items() if k != "digest" and not (k.endswith("_s") and k != "motion_duration_s")}


def keyed(rows: list[dict]) -> dict:
    return {(r["input"], r["task"], r["seed"]): untimed(r) for r in rows}


def run_cli(binary: str, meshes: str, seeds: str, threads: int) -> tuple[float, list[dict], dict]:
    with tempfile.TemporaryDirectory() as out:
        command = [binary, "batch", meshes, "--seeds", seeds, "--threads", str(threads), "--out", out, "--json"]
        started = time.perf_counter()
        report = json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
        wall = time.perf_counter() - started
        rows = [json.loads(line) for line in (pathlib.Path(out) / "rows.jsonl").read_text().splitlines()]
    return wall, rows, report


def run_ray(meshes: str, seeds: str, workers: int) -> tuple[float, list[dict]]:
    from affgrasp.ray import grasp_dataset

    started = time.perf_counter()
    rows = grasp_dataset(meshes, seeds=seeds, workers=workers).take_all()
    return time.perf_counter() - started, rows


def stage_shares(rows: list[dict]) -> dict[str, float]:
    total = sum(r["total_s"] for r in rows)
    shares = {}
    for name, fields in STAGES.items():
        seconds = sum(sum(-r[f[1:]] if f.startswith("-") else r[f] for f in fields) for r in rows)
        shares[name] = seconds / total
    return shares


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--affgrasp", required=True, help="the release binary")
    parser.add_argument("--meshes", default="../../shared/meshes")
    parser.add_argument("--seeds", default="0-1")
    parser.add_argument("--json", type=pathlib.Path, help="also write the results here")
    a = parser.parse_args()

    import ray

    results = []
    reference = None
    for threads in (1, 2):
        wall, rows, report = run_cli(a.affgrasp, a.meshes, a.seeds, threads)
        reference = reference or keyed(rows)
        assert keyed(rows) == reference, f"batch --threads {threads}: other rows"
        results.append({"runner": "affgrasp batch", "parallel": threads, "rows": len(rows), "wall_s": wall, "rows_per_s": len(rows) / wall})
        if threads == 1:
            shares = stage_shares(rows)
            row_seconds = statistics.fmean(r["total_s"] for r in rows)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    ray.data.DataContext.get_current().enable_progress_bars = False
    for workers in (1, 2):
        wall, rows = run_ray(a.meshes, a.seeds, workers)
        assert keyed(rows) == reference, f"Ray with {workers} workers: other rows"
        results.append({"runner": "affgrasp.ray", "parallel": workers, "rows": len(rows), "wall_s": wall, "rows_per_s": len(rows) / wall})
    ray.shutdown()
    base = results[0]["rows_per_s"]
    for r in results:
        r["speed_up"] = r["rows_per_s"] / base
    summary = {"job": {"meshes": a.meshes, "seeds": a.seeds, "rows": len(reference)}, "runs": results,
               "mean_row_s_one_thread": row_seconds, "time_shares_one_thread": shares}
    print("| runner | threads / workers | rows | wall s | rows/s | speed-up |\n|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r['runner']} | {r['parallel']} | {r['rows']} | {r['wall_s']:.1f} | {r['rows_per_s']:.3f} | {r['speed_up']:.2f} |")
    print(f"\nmean row at 1 thread: {row_seconds:.2f} s; shares: " + ", ".join(f"{k} {v:.1%}" for k, v in shares.items()))
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps(summary, indent=1) + "\n")


if __name__ == "__main__":
    main()
