#!/usr/bin/env python3
"""Whether the AFF-CNN gains from reading each sliding window in four quarter turns, as the
CO-CNN does (``affgrasp_detect::classify``).

    cd python && python -m train.quarter_turn_windows   # needs the affgrasp module, not PyTorch

For held-out objects (test split, epoch 0, 300 objects per class before the split) it draws 8
windows per object as training does (``data.window_samples``), runs the shipped AFF-CNN on each
window and on its three quarter turns about z (a window's label does not change when it turns),
and compares the single pass with the mean of the four distributions: accuracy, and recall
averaged over the labels present.
"""

from pathlib import Path

import numpy as np

import affgrasp
from train.data import window_samples

WEIGHTS = Path(__file__).resolve().parents[2] / "assets" / "weights" / "aff_cnn.json"
WINDOWS = 640


def scores(truth: np.ndarray, predicted: np.ndarray) -> str:
    recall = np.mean([np.mean(predicted[truth == c] == c) for c in np.unique(truth)])
    return f"accuracy {np.mean(predicted == truth):.3f}, mean recall over labels {recall:.3f}"


def main() -> None:
    aff = affgrasp.CnnModel.load(str(WEIGHTS))
    for partial in (False, True):
        truth, single, four = [], [], []
        for raw in affgrasp.Dataset("test", 300, view="partial" if partial else "full", batch_size=16, shuffle=True):
            windows = window_samples(raw, 8, 0)
            poses = [aff.forward(np.ascontiguousarray(np.rot90(windows["grids"], k, axes=(1, 2))))["affordance"] for k in range(4)]
            truth.append(windows["tasks"])
            single.append(poses[0].argmax(1))
            four.append(sum(poses).argmax(1))
            if sum(map(len, truth)) >= WINDOWS:
                break
        truth, single, four = (np.concatenate(x)[:WINDOWS] for x in (truth, single, four))
        view = "partial" if partial else "full"
        print(f"{view} views, {len(truth)} windows: one pass {scores(truth, single)}; four quarter turns {scores(truth, four)}")


if __name__ == "__main__":
    main()
