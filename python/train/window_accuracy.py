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

import numpy as np

import affgrasp
from train.data import Source, test_samples
from train.labels import AFF_LABELS
from train.view_accuracy import compare_on_views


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
    compare_on_views(__doc__, "AFF-CNN", 1000, accuracy, "window accuracy", lambda r: f"{r['accuracy']:.3f}")


if __name__ == "__main__":
    main()
