#!/usr/bin/env python3
"""How much of the mug's partial-view orientation error is a handle the camera cannot see.

    cd python && python -m train.mug_handle_views      # needs the affgrasp module, not PyTorch

A mug's body is rotationally symmetric about z, so its orientation bin is observable only through
the handle. For the held-out partial views of mugs (test split, epoch 0, 300 objects per class
before the split) this counts the handle's occupied voxels in each view (the handle affords
nothing: label 0 on an occupied voxel) and scores the shipped CO-CNN's orientation separately for
views with and without a visible handle.
"""

from pathlib import Path

import numpy as np

import affgrasp
from train.labels import CLASSES, ORIENTATION_BIN_COUNT

WEIGHTS = Path(__file__).resolve().parents[2] / "assets" / "weights" / "co_cnn.json"
MUG = CLASSES.index("mug")
BINS = ORIENTATION_BIN_COUNT


def main() -> None:
    co = affgrasp.CnnModel.load(str(WEIGHTS))
    handle_voxels, errors = [], []
    for batch in affgrasp.Dataset("test", 300, view="partial", batch_size=50, shuffle=False):
        mugs = batch["classes"] == MUG
        if not mugs.any():
            continue
        grids, labels = batch["grids"][mugs], batch["labels"][mugs]
        predicted = co.forward(grids)["orientation"].argmax(1)
        for grid, label, truth, guess in zip(grids, labels, batch["orientations"][mugs], predicted):
            handle_voxels.append(int(((grid > 0) & (label == 0)).sum()))
            errors.append(min((guess - truth) % BINS, (truth - guess) % BINS))
    handle_voxels, errors = np.array(handle_voxels), np.array(errors)
    print(f"{len(errors)} partial views of held-out mugs: exact bin {np.mean(errors == 0):.3f}")
    for name, views in [("handle not visible", handle_voxels == 0), ("handle visible", handle_voxels > 0)]:
        if views.any():
            print(f"{name}: {views.sum()} views, exact bin {np.mean(errors[views] == 0):.3f}, within one bin {np.mean(errors[views] <= 1):.3f}")


if __name__ == "__main__":
    main()
