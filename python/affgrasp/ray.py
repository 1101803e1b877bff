"""affgrasp on a Ray cluster (``pip install affgrasp[ray]``): the batch of ``affgrasp batch`` as a
Ray Data job, and the training shards of ``affgrasp dataset`` as Ray tasks.

``grasp_dataset`` plans the rows on the driver (``Pipeline.batch_jobs``: the same objects, tasks
and seeds as the command line) and computes them with ``map_batches`` on a pool of actors, each of
which loads one ``Pipeline`` (the weights once per worker) and calls ``Pipeline.batch_row``. The
rows are those that ``affgrasp batch`` writes to ``rows.parquet`` — the same columns and types
(``row_schema``), the same values apart from the timings — in no particular order (sort by
``input, task, seed``). Ray does the scheduling, retries and back-pressure: a worker that dies is
restarted and its rows are computed again, so every row comes out once. docs/scale.md has the
recipe for a multi-node cluster.

``generate_dataset`` makes each shard of ``affgrasp dataset`` in a Ray task (``write_dataset_shard``)
and writes the index on the driver when all are done: the folder is byte for byte the one
``affgrasp dataset`` writes with the same options. The folder must be one that every worker can
write (a shared filesystem on a cluster).

``evaluate`` is ``affgrasp eval`` with its per-object work (the affordance counts on every
generated object, the class and orientation of every test object) in Ray tasks of ``part_size``
objects, assembled on the driver: the report equals ``affgrasp.evaluate``'s.
"""

from __future__ import annotations

import os
from typing import Any, Sequence, Union

import pyarrow as pa
import ray
import ray.data

from . import (
    BATCH_ROW_COLUMNS,
    DENSE_SURFACE_POINTS,
    Pipeline,
    assemble_evaluation,
    dataset_shards,
    evaluate_part,
    evaluation_parts,
    write_dataset_index,
    write_dataset_shard,
)

_ARROW_TYPES = {"string": pa.string(), "int64": pa.int64(), "double": pa.float64(), "bool": pa.bool_()}

Paths = Union[str, "os.PathLike[str]", Sequence[Union[str, "os.PathLike[str]"]]]


def row_schema() -> pa.Schema:
    """The Arrow schema of a batch row: the columns of ``rows.parquet``, in order."""
    return pa.schema([pa.field(name, _ARROW_TYPES[kind], nullable=nullable) for name, kind, nullable in BATCH_ROW_COLUMNS])


class _GraspWorker:
    """One Ray actor: a pipeline loaded once, then rows for the jobs it is given."""

    def __init__(self, weights: str | None, object_pose: tuple[float, float, float] | None) -> None:
        self._pipeline = Pipeline(weights)
        self._object_pose = object_pose
        self._schema = row_schema()

    def __call__(self, jobs: pa.Table) -> pa.Table:
        rows = [
            self._pipeline.batch_row(
                job["input"], job["task"], seed=job["seed"], true_class=job["true_class"], object_pose=self._object_pose
            )
            for job in jobs.to_pylist()
        ]
        return pa.Table.from_pylist(rows, schema=self._schema)


def grasp_dataset(
    paths: Paths,
    tasks: str | Sequence[str] = "afforded",
    seeds: str | int | Sequence[int] = 0,
    *,
    weights: str | os.PathLike[str] | None = None,
    object_pose: tuple[float, float, float] | None = None,
    workers: int | None = None,
    rows_per_task: int = 1,
) -> ray.data.Dataset:
    """The rows of ``affgrasp batch`` for ``paths`` (folders, manifests, globs, files) × ``tasks``
    (``"afforded"``, ``"all"``, ``"cut,poke"`` or a list) × ``seeds`` (``"0-3"``, an int or a list)
    as a lazy Ray dataset: call ``.write_parquet(path)`` (any filesystem Ray supports),
    ``.to_pandas()`` or ``.take_all()`` on it. ``workers``: actors in the pool (default: one per
    CPU of the cluster); each uses one CPU and one thread, and loads the bundled weights or those
    of ``weights``. ``rows_per_task``: rows an actor computes per Ray task (more: less overhead,
    coarser retries). Ray must be initialised (``ray.init``) or it starts a local instance."""
    weights_dir = None if weights is None else os.fspath(weights)
    jobs = Pipeline(weights_dir).batch_jobs(paths, tasks=tasks, seeds=seeds)
    if not jobs:
        raise ValueError("the batch has no rows")
    size = workers if workers is not None else max(1, int(ray.cluster_resources().get("CPU", 1)))
    items = ray.data.from_items(jobs, override_num_blocks=max(1, len(jobs) // rows_per_task))
    return items.map_batches(
        _GraspWorker,
        fn_constructor_kwargs={"weights": weights_dir, "object_pose": object_pose},
        batch_size=rows_per_task,
        batch_format="pyarrow",
        compute=ray.data.ActorPoolStrategy(size=size),
        num_cpus=1,
        # One thread per actor: the actor is the unit of parallelism, as a thread is in `batch`.
        # Ray Data restarts an actor that dies and retries its tasks (max_restarts and
        # max_task_retries default to -1 for actor pools): every row comes out once.
        runtime_env={"env_vars": {"RAYON_NUM_THREADS": "1"}},
    )


@ray.remote(num_cpus=1, runtime_env={"env_vars": {"RAYON_NUM_THREADS": "1"}})
def _make_shard(out: str, prefix: str, objects_per_class: int, options: dict[str, int]) -> dict[str, Any]:
    return write_dataset_shard(out, prefix, objects_per_class, **options)


def generate_dataset(
    out: str | os.PathLike[str],
    objects_per_class: int,
    *,
    shard_size: int = 500,
    augmented_crops: int = 2,
    surface_points: int = DENSE_SURFACE_POINTS,
) -> dict[str, Any]:
    """``affgrasp dataset`` with one Ray task per shard: the train and test splits, full and
    partial views (and ``augmented_crops`` part crops per part) as NumPy shards in ``out``, then
    ``index.json``. The files are those of ``affgrasp dataset --objects-per-class … --out out`` with
    the same options, byte for byte; shards an interrupted run finished are kept. Returns the index
    as a dict, with ``kept_shards``. Ray retries a task whose worker dies."""
    out = os.fspath(out)
    options = {"shard_size": shard_size, "augmented_crops": augmented_crops, "surface_points": surface_points}
    prefixes = dataset_shards(out, objects_per_class, shard_size=shard_size)
    made = ray.get([_make_shard.remote(out, prefix, objects_per_class, options) for prefix in prefixes])
    kept = sum(1 for m in made if m["kept"])
    return write_dataset_index(out, [m["entry"] for m in made], objects_per_class, kept_shards=kept, **options)


@ray.remote(num_cpus=1, runtime_env={"env_vars": {"RAYON_NUM_THREADS": "1"}})
def _evaluate_part(weights: str, part: dict[str, Any], options: dict[str, int]) -> dict[str, Any]:
    return evaluate_part(weights, part, **options)


def evaluate(
    weights: str | os.PathLike[str],
    *,
    objects_per_class: int = 1000,
    affordance_objects_per_class: int = 100,
    meshes: str | os.PathLike[str] | None = None,
    out: str | os.PathLike[str] | None = None,
    part_size: int = 50,
) -> dict[str, Any]:
    """``affgrasp.evaluate`` (``affgrasp eval``) with the per-object work in Ray tasks of at most
    ``part_size`` objects; the real meshes of ``meshes`` are evaluated on the driver. Returns the
    same report as a dict (``out`` writes its files); every worker needs ``weights``."""
    weights = os.fspath(weights)
    options = {"objects_per_class": objects_per_class, "affordance_objects_per_class": affordance_objects_per_class}
    parts = evaluation_parts(part_size=part_size, **options)
    results = ray.get([_evaluate_part.remote(weights, part, options) for part in parts])
    return assemble_evaluation(weights, results, meshes=meshes, out=out, **options)

