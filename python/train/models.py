"""AFF-CNN and CO-CNN (paper Fig. 6, 8, 9) in PyTorch, with the module layout the Rust engine
(crates/affgrasp-cnn) imports: ``conv1``, ``pool1``, ``conv2``, ``pool2``, then one ``Tower`` per
head, named by the head (``affordance``; or ``class`` and ``orientation``), each
``fc1`` (hidden 64) → ReLU → ``fc2`` → softmax.

``forward`` returns the softmax probabilities, exactly what is exported (safetensors + card, ONNX);
training uses ``logits`` so the cross entropy is computed from log-softmax without the
round trip through probabilities.
"""

from __future__ import annotations

import torch
import torch.nn as nn

from train.labels import AFF_LABELS, CLASSES, GRID, ORIENTATION_BINS, SYMMETRIC_CLASSES, TASKS  # noqa: F401 (re-exported)

HIDDEN = 64


def architecture(kind: str, pool_rounding: str = "ceil") -> dict:
    """The paper's architecture as a model-card ``architecture`` entry (Caffe's ceil rounding:
    50 → conv 52 → pool 13 → conv 15 → pool 4, so the towers see 64·4³ = 4096 features;
    ``pool_rounding="floor"`` for PyTorch's default). Training and the CNN benchmark
    (python/bench/bench_cnn.py) build their networks from it."""
    if kind == "aff-cnn":
        heads = [{"name": "affordance", "hidden": HIDDEN, "labels": AFF_LABELS}]
    elif kind == "co-cnn":
        heads = [
            {"name": "class", "hidden": HIDDEN, "labels": CLASSES},
            {"name": "orientation", "hidden": HIDDEN, "labels": ORIENTATION_BINS},
        ]
    else:
        raise ValueError(f"unknown network kind {kind!r} (expected 'aff-cnn' or 'co-cnn')")
    conv = lambda channels: {"channels": channels, "kernel": 5, "padding": 3}
    return {
        "kind": kind,
        "grid_size": GRID,
        "conv1": conv(32),
        "pool1": {"kernel": 4, "stride": 4},
        "conv2": conv(64),
        "pool2": {"kernel": 4, "stride": 4},
        "pool_rounding": pool_rounding,
        "heads": heads,
    }


def _conv_len(n: int, conv: dict) -> int:
    return n + 2 * conv["padding"] - conv["kernel"] + 1


def _pool_len(n: int, pool: dict, ceil: bool) -> int:
    """Output length of a max pool; with ceil rounding the last window must start inside the input."""
    span = n - pool["kernel"]
    if not ceil:
        return span // pool["stride"] + 1
    out = -(-span // pool["stride"]) + 1
    return out - 1 if (out - 1) * pool["stride"] >= n else out


class Tower(nn.Module):
    """One head: fc1 → ReLU → fc2 (→ softmax in ``forward``)."""

    def __init__(self, features: int, hidden: int, labels: int):
        super().__init__()
        self.fc1 = nn.Linear(features, hidden)
        self.fc2 = nn.Linear(hidden, labels)

    def logits(self, x: torch.Tensor) -> torch.Tensor:
        return self.fc2(torch.relu(self.fc1(x)))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.softmax(self.logits(x), dim=1)


class Net(nn.Module):
    """The shared convolutional trunk and one tower per head of ``arch``."""

    def __init__(self, arch: dict):
        super().__init__()
        self.arch = arch
        ceil = arch["pool_rounding"] == "ceil"
        c1, c2 = arch["conv1"], arch["conv2"]
        self.conv1 = nn.Conv3d(1, c1["channels"], c1["kernel"], padding=c1["padding"])
        self.pool1 = nn.MaxPool3d(arch["pool1"]["kernel"], arch["pool1"]["stride"], ceil_mode=ceil)
        self.conv2 = nn.Conv3d(c1["channels"], c2["channels"], c2["kernel"], padding=c2["padding"])
        self.pool2 = nn.MaxPool3d(arch["pool2"]["kernel"], arch["pool2"]["stride"], ceil_mode=ceil)
        side = _pool_len(_conv_len(_pool_len(_conv_len(arch["grid_size"], c1), arch["pool1"], ceil), c2), arch["pool2"], ceil)
        self.features = c2["channels"] * side**3
        self.head_names = [h["name"] for h in arch["heads"]]
        for h in arch["heads"]:
            setattr(self, h["name"], Tower(self.features, h["hidden"], len(h["labels"])))

    def trunk(self, x: torch.Tensor) -> torch.Tensor:
        x = self.pool1(torch.relu(self.conv1(x)))
        x = self.pool2(torch.relu(self.conv2(x)))
        return torch.flatten(x, 1)

    def logits(self, x: torch.Tensor) -> tuple[torch.Tensor, ...]:
        f = self.trunk(x)
        return tuple(getattr(self, name).logits(f) for name in self.head_names)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, ...]:
        f = self.trunk(x)
        return tuple(getattr(self, name)(f) for name in self.head_names)


TRUNK_PREFIXES = ("conv1.", "conv2.")


def copy_trunk(source: Net, target: Net) -> None:
    """Initialises ``target``'s convolutions from ``source`` (AFF-CNN from the CO-CNN, paper Sec. VI-B)."""
    own = target.state_dict()
    for name, tensor in source.state_dict().items():
        if name.startswith(TRUNK_PREFIXES):
            if own[name].shape != tensor.shape:
                raise ValueError(f"trunk tensor {name} has shape {tuple(tensor.shape)}, target expects {tuple(own[name].shape)}")
            own[name] = tensor.clone()
    target.load_state_dict(own)
