"""Procedural objects and the training-data iterators."""

import numpy as np
import pytest

import affgrasp


@pytest.mark.parametrize("name", affgrasp.CLASSES)
def test_synth_gives_labelled_objects_in_the_nominal_frame(name):
    v, f, labels, parts, names = affgrasp.synth(name, 5)
    assert v.shape[1] == 3 and f.shape[1] == 3 and len(labels) == len(f) == len(parts)
    assert np.allclose((v.min(0) + v.max(0)) / 2, 0, atol=1e-9), "bounding box centred at the origin"
    assert set(np.unique(parts)) <= set(range(len(names)))
    assert labels.max() <= 5
    v2, *_ = affgrasp.synth(name, 5)
    assert np.array_equal(v, v2), "same seed, same object"


def test_unknown_class_is_an_error():
    with pytest.raises(affgrasp.VocabularyInputError, match="teapot"):
        affgrasp.synth("teapot", 0)


def test_dataset_batches():
    ds = affgrasp.Dataset("train", objects_per_class=3, batch_size=8, surface_points=5000)
    batches = list(ds)
    total = sum(len(b["classes"]) for b in batches)
    assert total == len(ds) > 0
    b = batches[0]
    assert b["grids"].shape[1:] == (50, 50, 50) and b["grids"].dtype == np.uint8
    assert ((b["labels"] > 0) <= (b["grids"] > 0)).all(), "labels only on occupied voxels"
    assert b["orientations"].max() < 36 and b["classes"].max() < 10
    again = next(iter(affgrasp.Dataset("train", objects_per_class=3, batch_size=8, surface_points=5000)))
    assert np.array_equal(again["grids"], b["grids"]), "deterministic"
    test = affgrasp.Dataset("test", objects_per_class=3, batch_size=8, view="partial")
    assert len(test) + len(ds) == 30


@pytest.mark.parametrize("view", ["table", "scan"])
def test_scan_like_views_are_batches_of_the_same_objects(view):
    plain = next(iter(affgrasp.Dataset("train", objects_per_class=3, batch_size=8, view="partial", shuffle=False)))
    seen = next(iter(affgrasp.Dataset("train", objects_per_class=3, batch_size=8, view=view, shuffle=False)))
    for key in ("classes", "orientations", "instances"):
        assert np.array_equal(plain[key], seen[key]), f"{view}: the same samples, seen another way"
    assert seen["grids"].shape == (8, 50, 50, 50) and (seen["grids"].reshape(8, -1).sum(1) > 0).all()
    assert not np.array_equal(plain["grids"], seen["grids"])
    with pytest.raises(affgrasp.DatasetGenerationError, match="view must be"):
        affgrasp.Dataset("train", objects_per_class=1, view="sideways")


def test_part_crops_batches():
    crops = next(iter(affgrasp.PartCrops("train", objects_per_class=2, batch_objects=4, augmented=1, surface_points=5000)))
    assert crops["grids"].shape[0] == len(crops["tasks"]) > 0
    assert crops["tasks"].max() < 5
    with pytest.raises(affgrasp.DatasetGenerationError, match="split"):
        affgrasp.Dataset("validation", objects_per_class=1)


def test_dataset_shards_made_one_by_one_are_the_dataset_and_bad_steps_are_refused(tmp_path):
    options = {"shard_size": 8, "augmented_crops": 0, "surface_points": 2000}
    whole = affgrasp.write_dataset(tmp_path / "whole", 2, **options)
    prefixes = affgrasp.dataset_shards(tmp_path / "steps", 2, shard_size=8)
    assert prefixes == [s["prefix"] for s in whole["shards"]]
    made = [affgrasp.write_dataset_shard(tmp_path / "steps", p, 2, **options) for p in reversed(prefixes)]
    entries = [m["entry"] for m in reversed(made)]
    with pytest.raises(affgrasp.DatasetGenerationError, match="in this order"):
        affgrasp.write_dataset_index(tmp_path / "steps", entries[::-1], 2, **options)
    index = affgrasp.write_dataset_index(tmp_path / "steps", entries, 2, **options)
    assert index == whole
    files = lambda d: {p.name: p.read_bytes() for p in d.iterdir()}  # noqa: E731
    assert files(tmp_path / "steps") == files(tmp_path / "whole"), "shards made in any order: the same bytes"
    with pytest.raises(affgrasp.DatasetGenerationError, match="no shard"):
        affgrasp.write_dataset_shard(tmp_path / "steps", "train-full-99999", 2, **options)
    with pytest.raises(affgrasp.DatasetGenerationError, match="objects_per_class"):
        affgrasp.write_dataset(tmp_path / "zero", 0)
