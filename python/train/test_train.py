"""Checks of the training code: the model imports the Rust engine's fixture weights (same module
layout), the orientation loss ignores symmetric classes, a resumed data stream continues exactly
where it stopped, and an export is a card the engine's format describes.

    python -m pytest python/train/test_train.py
"""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

import torch

from train.labels import CLASSES
from train.models import Net, architecture, copy_trunk
from train.stage import losses, orientation_loss, task_weights

FIXTURES = Path(__file__).resolve().parents[2] / "crates" / "affgrasp-cnn" / "tests" / "fixtures"


@pytest.mark.parametrize("name", ["tiny_co_floor", "reduced_co_ceil", "tiny_aff_ceil", "reduced_aff_floor"])
def test_net_loads_the_engine_fixtures_and_matches_their_outputs(name):
    from safetensors.torch import load_file

    card = json.loads((FIXTURES / f"{name}.json").read_text())
    net = Net(card["architecture"]).eval()
    net.load_state_dict(load_file(str(FIXTURES / f"{name}.safetensors")))  # strict: same names and shapes
    n = card["architecture"]["grid_size"]
    grids = np.unpackbits(np.load(FIXTURES / f"{name}.inputs.npy"), axis=-1)[..., :n]
    with torch.no_grad():
        outputs = net(torch.from_numpy(grids).unsqueeze(1).float())
    for head, probs in zip(net.head_names, outputs):
        expected = np.load(FIXTURES / f"{name}.expected.{head}.npy")
        np.testing.assert_allclose(probs.numpy(), expected, atol=1e-5)


def test_paper_architecture_has_4096_features_with_ceil_pooling():
    assert Net(architecture("co-cnn")).features == 64 * 4**3
    assert Net(architecture("aff-cnn")).head_names == ["affordance"]


def test_orientation_loss_ignores_symmetric_classes():
    logits = torch.zeros(3, 36)
    logits[0, 5] = 10.0  # a confident, correct mug
    classes = torch.tensor([CLASSES.index("mug"), CLASSES.index("bottle"), CLASSES.index("can")])
    wrong_bins = torch.tensor([5, 20, 30])  # the bottle's and can's bins are not what the logits say
    masked = orientation_loss(logits, wrong_bins, classes)
    alone = torch.nn.functional.cross_entropy(logits[:1], wrong_bins[:1])
    assert torch.isclose(masked, alone)
    only_symmetric = orientation_loss(logits[1:], wrong_bins[1:], classes[1:])
    assert only_symmetric.item() == 0.0


def test_copy_trunk_copies_convolutions_only():
    co, aff = Net(architecture("co-cnn")), Net(architecture("aff-cnn"))
    before = aff.affordance.fc1.weight.clone()
    copy_trunk(co, aff)
    assert torch.equal(aff.conv1.weight, co.conv1.weight) and torch.equal(aff.conv2.bias, co.conv2.bias)
    assert torch.equal(aff.affordance.fc1.weight, before)


def test_resumed_stream_continues_at_its_position():
    from train.data import BatchStream, Source

    source = Source("crops", "train", 3, surface_points=3000)
    stream = BatchStream(source, batch_size=16, seed=1)
    first = [stream.next() for _ in range(3)]
    position = stream.position
    stream.close()
    resumed = BatchStream(source, batch_size=16, epoch=position[0], skip=position[1], seed=1)
    uninterrupted = BatchStream(source, batch_size=16, seed=1)
    for _ in range(3):
        uninterrupted.next()
    for _ in range(4):
        a, b = resumed.next(), uninterrupted.next()
        assert np.array_equal(a["grids"], b["grids"]) and np.array_equal(a["tasks"], b["tasks"])
    assert resumed.position[0] > position[0], "the comparison should cross into the next epoch"
    assert not np.array_equal(first[0]["grids"], first[1]["grids"])
    resumed.close()
    uninterrupted.close()


def test_export_writes_a_card_with_the_weights_hash(tmp_path):
    pytest.importorskip("onnxruntime")
    import hashlib

    from train.export import export

    torch.manual_seed(0)
    net = Net(architecture("aff-cnn"))
    grids = (np.random.default_rng(0).random((2, 50, 50, 50)) < 0.05).astype(np.uint8)
    written = export(net, tmp_path, "aff_cnn", grids)
    card = json.loads((tmp_path / "aff_cnn.json").read_text())
    assert card["card_version"] == 1 and card["architecture"]["pool_rounding"] == "ceil"
    assert card["weights"] == {
        "file": "aff_cnn.safetensors", "format": "safetensors",
        "sha256": hashlib.sha256((tmp_path / "aff_cnn.safetensors").read_bytes()).hexdigest(),
    }
    assert written["onnx_max_abs_difference"] <= 1e-5


def test_stages_are_checked_and_a_subset_keeps_the_earlier_records(tmp_path):
    import argparse

    from train import train_all

    with pytest.raises(argparse.ArgumentTypeError, match="unknown stage"):
        train_all.parse_stages("aff,co_half")
    assert train_all.parse_stages("aff, co_partial") == ["aff", "co_partial"]
    a = argparse.Namespace(out=tmp_path, stages=["aff"])
    with pytest.raises(SystemExit, match="does not exist"):
        train_all.previous_report(a)
    (tmp_path / "eval.json").write_text('{"command": "python old", "stages": {"co_full": {}, "aff": {}}}')
    report = train_all.previous_report(a)
    assert report["stage_commands"] == {"co_full": "python old", "aff": "python old"}


def test_a_fine_tune_alone_starts_from_given_weights_and_finds_earlier_candidates_in_out(tmp_path, monkeypatch):
    from train import train_all

    monkeypatch.setattr(sys, "argv", ["train_all.py", "--out", str(tmp_path / "out"), "--runs", str(tmp_path / "runs"),
                                      "--stages", "co_partial", "--init-co-partial", str(tmp_path / "shipped.safetensors")])
    a = train_all.parse_args()
    (partial,) = [c for c in train_all.stage_configs(a) if c.name in a.stages]
    assert partial.init_from == str(tmp_path / "shipped.safetensors")
    with pytest.raises(SystemExit, match="shipped.safetensors, which does not exist"):
        train_all.check_starting_weights(a, [partial])
    assert train_all.co_candidate_weights(a, "co_partial", {"co_partial"}) == tmp_path / "runs" / "co_partial" / "final.pt"
    with pytest.raises(SystemExit, match="co_cnn_full.safetensors does not exist"):
        train_all.co_candidate_weights(a, "co_full", {"co_partial"})
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "co_cnn_full.safetensors").write_bytes(b"")
    assert train_all.co_candidate_weights(a, "co_full", {"co_partial"}) == tmp_path / "out" / "co_cnn_full.safetensors"


def test_task_weights_favour_rare_labels_and_keep_the_mean_loss_scale():
    counts = np.array([40, 100, 60, 550, 200, 50])
    f = (counts + 1) / (counts.sum() + len(counts))
    assert torch.allclose(task_weights(counts, 0.0), torch.ones(6))
    for power in (0.5, 1.0):
        w = task_weights(counts, power).double().numpy()
        assert np.isclose(np.sum(f * w), 1.0)
        assert np.all(np.diff(w[np.argsort(counts)]) < 0), "the rarer the label, the larger its weight"
    balanced = task_weights(counts, 1.0).double().numpy()
    assert np.allclose(f * balanced, f[0] * balanced[0]), "power 1 gives every label the same total weight"
    assert torch.isfinite(task_weights(np.array([0, 5, 5, 5, 5, 5]), 1.0)).all()


def test_a_weighted_affordance_loss_counts_rare_labels_more_and_logs_the_plain_one():
    torch.manual_seed(0)
    net = Net(architecture("aff-cnn"))
    grids = (np.random.default_rng(1).random((4, 50, 50, 50)) < 0.05).astype(np.uint8)
    batch = {"grids": grids, "tasks": np.array([0, 3, 3, 3])}
    plain = losses(net, "aff-cnn", batch, bf16=False)
    assert "unweighted_affordance_loss" not in plain
    weighted = losses(net, "aff-cnn", batch, bf16=False, weights=torch.tensor([3.0, 1, 1, 1, 1, 1]))
    assert torch.isclose(weighted["unweighted_affordance_loss"], plain["loss"])
    per_sample = torch.nn.functional.cross_entropy(net.logits(torch.from_numpy(grids).unsqueeze(1).float())[0], torch.from_numpy(batch["tasks"]), reduction="none")
    expected = (3 * per_sample[0] + per_sample[1:].sum()) / 6
    assert torch.isclose(weighted["loss"], expected, atol=1e-5)


def test_aff_balance_must_be_a_non_negative_number(monkeypatch):
    from train import train_all

    for bad in ("-0.5", "nan"):
        monkeypatch.setattr(sys, "argv", ["train_all.py", "--out", "x", "--aff-balance", bad])
        with pytest.raises(SystemExit):
            train_all.parse_args()
    monkeypatch.setattr(sys, "argv", ["train_all.py", "--out", "x", "--aff-balance", "0.5"])
    (aff,) = [c for c in train_all.stage_configs(train_all.parse_args()) if c.name == "aff"]
    assert aff.task_balance == 0.5


def test_aff_mix_takes_windows_of_every_view_and_the_three_weights_of_earlier_runs(monkeypatch):
    from train import train_all

    assert train_all.parse_mix("1,3,3") == (1, 3, 3, 0, 0), "earlier runs' commands keep their meaning"
    for bad in ("1,3,3,1", "0,0,0,0,0", "1,-1,1,1,1"):
        with pytest.raises(Exception, match="--aff-mix"):
            train_all.parse_mix(bad)
    monkeypatch.setattr(sys, "argv", ["train_all.py", "--out", "x", "--aff-mix", "1,0,2,1,3"])
    (aff,) = [c for c in train_all.stage_configs(train_all.parse_args()) if c.name == "aff"]
    assert [(s.kind, s.view, w) for s, w in aff.sources] == [
        ("crops", "full", 1), ("windows", "partial", 2), ("windows", "table", 1), ("windows", "scan", 3),
    ]


def test_label_counts_count_the_batches_training_starts_with():
    from train.data import BALANCE_BATCHES_PER_WEIGHT, BatchStream, Source, label_counts

    source = Source("crops", "train", 3, surface_points=3000)
    counts = label_counts([(source, 1)], batch_size=8, epoch=0, seed=7)
    stream = BatchStream(source, batch_size=8, seed=7)
    seen = np.concatenate([stream.next()["tasks"] for _ in range(BALANCE_BATCHES_PER_WEIGHT)])
    stream.close()
    assert np.array_equal(counts, np.bincount(seen, minlength=6))
