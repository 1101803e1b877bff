"""The networks' label lists, in one place and without PyTorch: the classes, tasks, symmetric
classes and orientation bins are the Rust crates' own (``affgrasp.CLASSES``, ``affgrasp.TASKS``,
``affgrasp.SYMMETRIC_CLASSES``, ``affgrasp.ORIENTATION_BIN_COUNT``); what training adds is the
AFF-CNN's sixth output ``none`` and the label names written into the model cards."""

from __future__ import annotations

import affgrasp

CLASSES: list[str] = list(affgrasp.CLASSES)
TASKS: list[str] = list(affgrasp.TASKS)
# AFF-CNN outputs: the tasks and "none" (windows whose parts afford nothing; docs/training.md).
AFF_LABELS: list[str] = [*TASKS, "none"]
NONE_LABEL: int = AFF_LABELS.index("none")
# CO-CNN orientation outputs: one label per bin about z, named by its angle in degrees.
ORIENTATION_BIN_COUNT: int = affgrasp.ORIENTATION_BIN_COUNT
ORIENTATION_BINS: list[str] = [str(360 * b // ORIENTATION_BIN_COUNT) for b in range(ORIENTATION_BIN_COUNT)]
# Rotationally symmetric about z: their orientation bin is undefined, so its loss is masked.
SYMMETRIC_CLASSES: list[str] = list(affgrasp.SYMMETRIC_CLASSES)
SYMMETRIC_IDS: list[int] = [CLASSES.index(c) for c in SYMMETRIC_CLASSES]
GRID: int = affgrasp.GRID
