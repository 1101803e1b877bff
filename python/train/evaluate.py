"""Sanity evaluation on the held-out test split (instances never seen in training), in float32 as
the Rust engine runs it: CO-CNN class accuracy and orientation accuracy (symmetric classes
excluded), AFF-CNN accuracy on plain (unaugmented) part crops and on sliding windows of whole objects."""

from __future__ import annotations

import numpy as np
import torch

from train.data import Source, grids_tensor, test_samples
from train.labels import AFF_LABELS, CLASSES, ORIENTATION_BIN_COUNT, SYMMETRIC_IDS
from train.models import Net

CHUNK = 25


def _predict(net: Net, grids: np.ndarray) -> list[np.ndarray]:
    outs = []
    with torch.no_grad():
        for i in range(0, len(grids), CHUNK):
            outs.append([o.argmax(1).numpy() for o in net.logits(grids_tensor(grids[i : i + CHUNK]))])
    return [np.concatenate(parts) for parts in zip(*outs)]


def evaluate_co(net: Net, source: Source, limit: int) -> dict:
    net = net.eval()
    classes, orientations, pc, po = [], [], [], []
    for batch in test_samples(source, limit):
        c, o = _predict(net, batch["grids"])
        classes.append(batch["classes"]); orientations.append(batch["orientations"]); pc.append(c); po.append(o)
    classes, orientations, pc, po = map(np.concatenate, (classes, orientations, pc, po))
    oriented = ~np.isin(classes, SYMMETRIC_IDS)
    per_class = {
        name: {
            "samples": int((classes == i).sum()),
            "class_accuracy": float((pc[classes == i] == i).mean()),
            **({} if i in SYMMETRIC_IDS else {"orientation_accuracy": float((po[classes == i] == orientations[classes == i]).mean())}),
        }
        for i, name in enumerate(CLASSES) if (classes == i).any()
    }
    # Within one bin either side (±10°): how far the misses are.
    bin_error = np.minimum((po - orientations) % ORIENTATION_BIN_COUNT, (orientations - po) % ORIENTATION_BIN_COUNT)
    return {
        "samples": int(len(classes)),
        "class_accuracy": float((pc == classes).mean()),
        "orientation_accuracy": float((po[oriented] == orientations[oriented]).mean()),
        "orientation_within_one_bin": float((bin_error[oriented] <= 1).mean()),
        "per_class": per_class,
    }


def evaluate_aff(net: Net, source: Source, limit: int) -> dict:
    net = net.eval()
    tasks, predicted = [], []
    for batch in test_samples(source, limit):
        (p,) = _predict(net, batch["grids"])
        tasks.append(batch["tasks"]); predicted.append(p)
    tasks, predicted = np.concatenate(tasks), np.concatenate(predicted)
    confusion = np.zeros((len(AFF_LABELS), len(AFF_LABELS)), dtype=int)
    np.add.at(confusion, (tasks, predicted), 1)
    return {
        "samples": int(len(tasks)),
        "accuracy": float((predicted == tasks).mean()),
        "per_label_accuracy": {t: float(confusion[i, i] / confusion[i].sum()) for i, t in enumerate(AFF_LABELS) if confusion[i].sum()},
        "confusion_rows_true_cols_predicted": {"labels": AFF_LABELS, "counts": confusion.tolist()},
    }
