#!/usr/bin/env python3
"""A CO-CNN's held-out class and orientation accuracy on every kind of view the generator makes.

    cd python && python -m train.view_accuracy ../assets/weights/co_cnn.json [OTHER.json ...]

For each weights file: one forward pass (the Rust engine, float32) over the first ``--samples``
samples of the test split (instances never trained on; epoch 0, shuffled by class) seen as a full
view, a sphere partial view (the paper's), a table-top depth-camera view with the sensor's noise,
and a scan-like full view (sparser, uneven, holes, up to 2 mm of noise). Orientation is scored on
the seven classes whose bin is defined. Needs the affgrasp module, not PyTorch.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Callable

import numpy as np

import affgrasp
from train.labels import SYMMETRIC_IDS

VIEWS = ("full", "partial", "table", "scan")


def accuracy(model: affgrasp.CnnModel, view: str, samples: int, objects_per_class: int) -> dict:
    truth_c, truth_o, guess_c, guess_o = [], [], [], []
    seen = 0
    for batch in affgrasp.Dataset("test", objects_per_class, view=view, batch_size=50, shuffle=True):
        out = model.forward(batch["grids"])
        truth_c.append(batch["classes"]); truth_o.append(batch["orientations"])
        guess_c.append(out["class"].argmax(1)); guess_o.append(out["orientation"].argmax(1))
        seen += len(batch["classes"])
        if seen >= samples:
            break
    tc, to, gc, go = (np.concatenate(x)[:samples] for x in (truth_c, truth_o, guess_c, guess_o))
    oriented = ~np.isin(tc, SYMMETRIC_IDS)
    return {"samples": int(len(tc)), "class_accuracy": float((gc == tc).mean()), "orientation_accuracy": float((go[oriented] == to[oriented]).mean())}


def compare_on_views(description: str, network: str, default_samples: int, accuracy: Callable, heading: str, summary: Callable[[dict], str]) -> None:
    """The command line of this tool and of ``window_accuracy``: ``accuracy(model, view, samples,
    objects_per_class)`` of every weights file given on every view in ``VIEWS``, one line per file
    (``heading``, then ``summary`` of each view's result), and the results as JSON where ``--json`` asks."""
    p = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("weights", nargs="+", type=Path, help=f"{network} weights (the .json the engine loads)")
    p.add_argument("--samples", type=int, default=default_samples, help="held-out samples per view")
    p.add_argument("--objects-per-class", type=int, default=1000, help="instances per class before the 70/30 split")
    p.add_argument("--json", type=Path, help="also write the results here")
    a = p.parse_args()
    results = {}
    for path in a.weights:
        model = affgrasp.CnnModel.load(str(path))
        results[str(path)] = {v: accuracy(model, v, a.samples, a.objects_per_class) for v in VIEWS}
        row = "  ".join(f"{v} {summary(r)}" for v, r in results[str(path)].items())
        print(f"{path}: {heading}  {row}", flush=True)
    if a.json:
        a.json.write_text(json.dumps(results, indent=2) + "\n")


def main() -> None:
    compare_on_views(__doc__, "CO-CNN", 500, accuracy, "class / orientation", lambda r: f"{r['class_accuracy']:.3f} / {r['orientation_accuracy']:.3f}")


if __name__ == "__main__":
    main()
