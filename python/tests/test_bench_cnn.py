"""Smoke test of the CNN benchmark (python/bench/bench_cnn.py, run as `python -m bench.bench_cnn`
from python/): a paper-size fixture network on a few windows of a real object, with ONNX Runtime
alone as the reference (no PyTorch). The benchmark exits with 1 when the engines disagree, which
the second test provokes with another network's ONNX file."""

import json
import pathlib
import subprocess
import sys

PYTHON_DIR = pathlib.Path(__file__).resolve().parents[1]
REPO = PYTHON_DIR.parent
FIXTURES = REPO / "crates" / "affgrasp-cnn" / "tests" / "fixtures"
MESH = REPO / "assets" / "examples" / "mug.ply"


def bench(*extra):
    command = [sys.executable, "-m", "bench.bench_cnn", "--mesh", str(MESH), "--model", str(FIXTURES / "paper_aff_ceil.json"),
               "--windows", "6", "--repeats", "1", "--json", *extra]
    return subprocess.run(command, cwd=PYTHON_DIR, capture_output=True, text=True)


def test_bench_cnn_runs_and_our_engine_agrees_with_onnxruntime():
    out = bench()
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["engines"] == ["ours", "ort"] and result["windows"] == 6
    assert result["max_abs_diff_ort"] <= 1e-5 and result["agree"] is True
    assert result["ours_ms_per_window"] > 0 and result["ort_ms_per_window"] > 0


def test_bench_cnn_fails_when_the_engines_disagree():
    out = bench("--onnx", str(FIXTURES / "reduced_aff_floor.onnx"))  # another network of the same shape
    assert out.returncode == 1, out.stdout + out.stderr
    assert "differ" in out.stderr and json.loads(out.stdout)["agree"] is False
