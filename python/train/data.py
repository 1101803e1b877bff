"""Training batches from the Rust generator (``affgrasp.Dataset`` / ``affgrasp.PartCrops``), so
that training and inference share one voxelizer.

A ``BatchStream`` turns the generator's per-epoch iterators into an endless sequence of fixed-size
batches and knows its position ``(epoch, samples consumed in that epoch)``, which is stored in the
checkpoint: resuming rebuilds the epoch's iterator (deterministic for a given epoch) and drops the
samples already trained on. A background thread generates the next batch while the network trains
(the Rust side releases the GIL).
"""

from __future__ import annotations

import queue
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Iterable, Iterator

import numpy as np

import affgrasp
from train.labels import AFF_LABELS, NONE_LABEL

if TYPE_CHECKING:
    import torch


@dataclass(frozen=True)
class Source:
    """Which generator to draw from. ``kind`` is ``"objects"`` (whole objects: grid, class,
    orientation), ``"crops"`` (AFF-CNN part crops: grid, task) or ``"windows"`` (AFF-CNN sliding
    windows of whole objects: grid, label; see ``window_samples``)."""

    kind: str
    split: str
    objects_per_class: int
    view: str = "full"  # affgrasp.Dataset's view: full, partial, table or scan
    surface_points: int = affgrasp.DENSE_SURFACE_POINTS
    crop_objects_per_batch: int = 16
    crop_augmented: int = 2
    windows_per_object: int = 4

    def epoch_batches(self, epoch: int, shuffle: bool = True) -> Iterable[dict]:
        if self.kind == "objects":
            return affgrasp.Dataset(
                self.split, self.objects_per_class, view=self.view, epoch=epoch,
                batch_size=50, shuffle=shuffle, surface_points=self.surface_points,
            )
        if self.kind == "crops":
            return affgrasp.PartCrops(
                self.split, self.objects_per_class, view=self.view, epoch=epoch,
                batch_objects=self.crop_objects_per_batch, augmented=self.crop_augmented,
                shuffle=shuffle, surface_points=self.surface_points,
            )
        if self.kind == "windows":
            objects = affgrasp.Dataset(
                self.split, self.objects_per_class, view=self.view, epoch=epoch,
                batch_size=self.crop_objects_per_batch, shuffle=shuffle, surface_points=self.surface_points,
            )
            return (window_samples(raw, self.windows_per_object, epoch) for raw in objects)
        raise ValueError(f"unknown source kind {self.kind!r} (expected 'objects', 'crops' or 'windows')")

    def targets(self) -> tuple[str, ...]:
        """The per-sample target arrays a batch of this source carries."""
        return ("classes", "orientations") if self.kind == "objects" else ("tasks",)


def window_samples(raw: dict, per_object: int, epoch: int) -> dict:
    """``per_object`` of the 240 sliding windows of every object in a ``Dataset`` batch, drawn
    uniformly from its non-empty ones (what inference sees), extracted and resized by the Rust
    engine's own ``extract_windows``, each labelled by the engine's ``window_labels`` (the
    majority affordance of the window's occupied voxels: task index 0-4 for affordance ids 1-5,
    ``NONE_LABEL`` (the AFF-CNN's output ``none``) for id 0). Reproducible from the objects' (class, instance) and ``epoch``."""
    grids, tasks = [], []
    for grid, labels, cls, instance in zip(raw["grids"], raw["labels"], raw["classes"], raw["instances"]):
        cells, empty = affgrasp.extract_windows(grid)
        ids = affgrasp.window_labels(grid, labels)
        candidates = np.flatnonzero(~empty)
        rng = np.random.default_rng([int(cls), int(instance), int(epoch), 0xAFF])
        for w in rng.choice(candidates, size=min(per_object, len(candidates)), replace=False):
            grids.append(cells[w])
            tasks.append(NONE_LABEL if ids[w] == 0 else int(ids[w]) - 1)
    return {"grids": np.stack(grids), "tasks": np.asarray(tasks, dtype=np.int64)}


def source_seed(stage_seed: int, index: int) -> int:
    """The shuffling seed of a stage's ``index``-th source (its training stream and its label counts)."""
    return stage_seed + 1000 * index


NUM_AFF_LABELS = len(AFF_LABELS)
BALANCE_BATCHES_PER_WEIGHT = 12


def label_counts(sources: list[tuple[Source, int]], batch_size: int, epoch: int, seed: int) -> np.ndarray:
    """How often each AFF-CNN label occurs in the first batches a stage mixing ``sources`` trains
    on: ``BALANCE_BATCHES_PER_WEIGHT`` batches per unit of each source's mix weight, drawn exactly
    as the training streams draw them (same epoch, same per-source seeds)."""
    counts = np.zeros(NUM_AFF_LABELS, dtype=np.int64)
    for i, (source, weight) in enumerate(sources):
        batches = _fixed_batches(source, batch_size, epoch, 0, source_seed(seed, i))
        for _ in range(weight * BALANCE_BATCHES_PER_WEIGHT):
            batch, _ = next(batches)
            counts += np.bincount(batch["tasks"], minlength=NUM_AFF_LABELS)
    return counts


def _shuffled(raw: dict, keys: tuple[str, ...], rng: np.random.Generator) -> dict:
    """Part crops come grouped by object; mixing them within a generator batch keeps one object's
    crops from filling a training batch."""
    order = rng.permutation(len(raw[keys[0]]))
    return {k: raw[k][order] for k in ("grids", *keys)}


def _fixed_batches(source: Source, batch_size: int, epoch: int, skip: int, seed: int) -> Iterator[tuple[dict, tuple[int, int]]]:
    """Endless batches of exactly ``batch_size`` samples starting ``skip`` samples into ``epoch``,
    each with the stream position after it."""
    keys = source.targets()
    while True:
        rng = np.random.default_rng([seed, epoch])
        pending: list[dict] = []
        held = 0
        consumed = 0
        for raw in source.epoch_batches(epoch):
            if source.kind in ("crops", "windows"):
                raw = _shuffled(raw, keys, rng)
            n = len(raw[keys[0]])
            if consumed + n <= skip:
                consumed += n
                continue
            start = max(0, skip - consumed)
            consumed += n
            pending.append({k: raw[k][start:] for k in ("grids", *keys)})
            held += n - start
            while held >= batch_size:
                merged = {k: np.concatenate([p[k] for p in pending]) for k in pending[0]}
                batch = {k: v[:batch_size] for k, v in merged.items()}
                rest = {k: v[batch_size:] for k, v in merged.items()}
                pending = [rest]
                held -= batch_size
                yield batch, (epoch, consumed - held)
        # The tail of an epoch that does not fill a batch is dropped.
        epoch += 1
        skip = 0


class BatchStream:
    """Fixed-size training batches, generated one ahead in a background thread."""

    def __init__(self, source: Source, batch_size: int, epoch: int = 0, skip: int = 0, seed: int = 0):
        self.source = source
        self.position = (epoch, skip)
        self._queue: queue.Queue = queue.Queue(maxsize=2)
        self._stop = threading.Event()
        self._thread = threading.Thread(
            target=self._produce, args=(_fixed_batches(source, batch_size, epoch, skip, seed),), daemon=True
        )
        self._thread.start()

    def _produce(self, batches: Iterator) -> None:
        try:
            for item in batches:
                while not self._stop.is_set():
                    try:
                        self._queue.put(item, timeout=0.5)
                        break
                    except queue.Full:
                        continue
                if self._stop.is_set():
                    return
        except BaseException as error:  # handed to the consumer, which re-raises it
            self._queue.put(error)

    def next(self) -> dict:
        item = self._queue.get()
        if isinstance(item, BaseException):
            raise RuntimeError(f"data generation failed for {self.source}") from item
        batch, self.position = item
        return batch

    def close(self) -> None:
        self._stop.set()
        while self._thread.is_alive():
            try:
                self._queue.get(timeout=0.1)
            except queue.Empty:
                pass


def grids_tensor(grids: np.ndarray) -> torch.Tensor:
    """(B, 50, 50, 50) uint8 grid indexed [x, y, z] → (B, 1, 50, 50, 50) float32, channels_last_3d.
    (PyTorch is imported here: the data streams themselves need only numpy and affgrasp.)"""
    import torch

    x = torch.from_numpy(np.ascontiguousarray(grids)).unsqueeze(1).float()
    return x.contiguous(memory_format=torch.channels_last_3d)


def test_samples(source: Source, limit: int) -> Iterator[dict]:
    """At most ``limit`` samples of the held-out split, in the generator's fixed epoch-0 order
    (shuffled, so a prefix covers all classes)."""
    keys = source.targets()
    left = limit
    for raw in source.epoch_batches(0):
        if left <= 0:
            return
        n = min(left, len(raw[keys[0]]))
        left -= n
        yield {k: raw[k][:n] for k in ("grids", *keys)}


def mix(streams: list[tuple[BatchStream, int]]) -> Callable[[int], BatchStream]:
    """Interleaves streams by step: ``[(a, 3), (b, 1)]`` takes steps 0-2 of every 4 from ``a``, step 3
    from ``b``. Deterministic in the step, so a resumed run sees the same sequence."""
    period = sum(w for _, w in streams)
    table = [s for s, w in streams for _ in range(w)]
    return lambda step: table[step % period]
