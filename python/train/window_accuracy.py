#!/usr/bin/env python3
"""An AFF-CNN's held-out window accuracy on every kind of view the generator makes.

    cd python && python -m train.window_accuracy ../assets/weights/aff_cnn.json [OTHER.json ...]

For each weights file: one forward pass (the Rust engine, float32) over the first ``--samples``
sliding windows of the test split (instances never trained on; the windows drawn as training
draws them, labelled by the majority affordance of their voxels) of full views, sphere partial
views, table-top depth-camera views with the sensor's noise and scan-like full views. Prints the
accuracy and the accuracy per label. Needs the affgrasp module, not PyTorch.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import affgrasp
from train.data import Source, test_samples
from train.labels import AFF_LABELS

VIEWS = ("full", "partial", "table", "scan")


def accuracy(model: affgrasp.CnnModel, view: str, samples: int, objects_per_class: int) -> dict:
    source = Source("windows", "test", objects_per_class, view=view)
    truth, guess = [], []
    for batch in test_samples(source, samples):
        truth.append(batch["tasks"])
        guess.append(model.forward(batch["grids"])["affordance"].argmax(1))
    t, g = np.concatenate(truth), np.concatenate(guess)
    per_label = {label: float((g[t == i] == i).mean()) for i, label in enumerate(AFF_LABELS) if (t == i).any()}
    return {"samples": int(len(t)), "accuracy": float((g == t).mean()), "per_label_accuracy": per_label}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("weights", nargs="+", type=Path, help="AFF-CNN weights (the .json the engine loads)")
    p.add_argument("--samples", type=int, default=1000, help="held-out windows per view")
    p.add_argument("--objects-per-class", type=int, default=1000, help="instances per class before the 70/30 split")
    p.add_argument("--json", type=Path, help="also write the results here")
    a = p.parse_args()
    results = {}
    for path in a.weights:
        model = affgrasp.CnnModel.load(str(path))
        results[str(path)] = {v: accuracy(model, v, a.samples, a.objects_per_class) for v in VIEWS}
        row = "  ".join(f"{v} {r['accuracy']:.3f}" for v, r in results[str(path)].items())
        print(f"{path}: window accuracy  {row}", flush=True)
    if a.json:
        a.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
