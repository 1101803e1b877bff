#!/usr/bin/env python3
"""Short-run check behind the choice of optimizer: the paper's SGD (lr 0.001, momentum 0.9) on
the first CO-CNN stage, against the Adam (lr 0.001) run that train.train_all made with the same
seed, data stream, initial weights and batch size (its co_full log). Prints and writes the mean
class / orientation loss over the first and last ten of the compared steps.

    cd python && python -m train.compare_optimizers --steps 30 --batch-size 16 --adam-log train/runs/co_full/log.jsonl

The Adam run must use --batch-size equal to this one's, the default seed, and start at step 0 of
a fresh co_full stage (its learning rate decays by step policy; over the first steps compared here
that is at most a few per cent).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from train.data import Source
from train.plot import read_log
from train.stage import StageConfig, run_stage

HERE = Path(__file__).resolve().parent

WINDOW = 10
SEED = 20170  # train.train_all's default --seed, which seeds co_full


def summarise(rows: list[dict]) -> dict:
    return {
        f"{key}_{part}": float(np.mean([r[key] for r in chunk]))
        for key in ("class_loss", "orientation_loss")
        for part, chunk in (("first", rows[:WINDOW]), ("last", rows[-WINDOW:]))
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--batch-size", type=int, default=16)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--adam-log", type=Path, default=HERE / "runs" / "co_full" / "log.jsonl")
    p.add_argument("--out", type=Path, default=HERE / "runs" / "optimizer_sgd")
    a = p.parse_args()
    if a.steps < 2 * WINDOW:
        p.error(f"--steps must be at least {2 * WINDOW} (first and last {WINDOW} steps are compared)")
    adam_rows = [r for r in read_log(a.adam_log) if r["step"] < a.steps]
    if len(adam_rows) < a.steps or adam_rows[0]["samples"] != a.batch_size:
        p.error(f"{a.adam_log} must hold the first {a.steps} steps of a batch-{a.batch_size} co_full run")
    torch.set_num_threads(a.threads)
    sgd = StageConfig(
        name="co_full_sgd", kind="co-cnn", sources=[(Source("objects", "train", 1000), 1)], samples=a.steps * a.batch_size,
        batch_size=a.batch_size, optimizer="sgd", lr=1e-3, lr_step=1000, gamma=0.95, seed=SEED,
    )
    sgd_rows = read_log(run_stage(sgd, a.out, resume=True).parent / "log.jsonl")
    summary = {
        "sgd_lr0.001_momentum0.9": summarise(sgd_rows),
        "adam_lr0.001": summarise(adam_rows),
        "settings": {"steps": a.steps, "batch_size": a.batch_size, "window": WINDOW},
    }
    print(json.dumps(summary, indent=2), flush=True)
    (a.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")


if __name__ == "__main__":
    main()
