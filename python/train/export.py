"""Writes a trained network the way the Rust engine (crates/affgrasp-cnn) imports it: a
safetensors state dict + JSON model card (card_version 1, sha256 of the weights), and the same
network as ONNX (softmax outputs, one per head, labels in the metadata), checked against
ONNX Runtime."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import onnx
import torch
from safetensors.torch import save_file

if TYPE_CHECKING:  # only annotations: the engine's fixture script imports this module on its own
    from train.models import Net

CARD_VERSION = 1
ONNX_TOLERANCE = 1e-5


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def write_card(arch: dict, weights: Path, fmt: str, card: Path) -> None:
    entry = {"file": weights.name, "format": fmt, "sha256": _sha256(weights)}
    card.write_text(json.dumps({"card_version": CARD_VERSION, "architecture": arch, "weights": entry}, indent=2) + "\n")


def export_onnx(net: Net, path: Path) -> None:
    n = net.arch["grid_size"]
    names = net.head_names
    torch.onnx.export(
        net, torch.zeros(1, 1, n, n, n), str(path),
        input_names=["grid"], output_names=names,
        dynamic_axes={"grid": {0: "batch"}, **{h: {0: "batch"} for h in names}},
        opset_version=17, dynamo=False,
    )
    model = onnx.load(str(path))
    for h in net.arch["heads"]:
        entry = model.metadata_props.add()
        entry.key, entry.value = f"affgrasp.labels.{h['name']}", ",".join(h["labels"])
    onnx.save(model, str(path))


def max_onnx_difference(net: Net, path: Path, grids: np.ndarray) -> float:
    """Largest absolute difference between PyTorch's and ONNX Runtime's probabilities on ``grids``."""
    import onnxruntime

    x = torch.from_numpy(grids).unsqueeze(1).float()
    with torch.no_grad():
        expected = [o.numpy() for o in net(x)]
    session = onnxruntime.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    found = session.run(None, {"grid": x.numpy()})
    return max(float(np.abs(a - b).max()) for a, b in zip(expected, found))


def export(net: Net, out_dir: Path, stem: str, check_grids: np.ndarray) -> dict:
    """Writes ``stem.safetensors``, ``stem.json``, ``stem.onnx`` in ``out_dir``; returns what was written
    and the ONNX check. Raises if ONNX Runtime disagrees with PyTorch beyond 1e-5."""
    out_dir.mkdir(parents=True, exist_ok=True)
    net = net.to(memory_format=torch.contiguous_format).eval()
    weights = out_dir / f"{stem}.safetensors"
    save_file({k: v.detach().contiguous() for k, v in net.state_dict().items()}, str(weights))
    write_card(net.arch, weights, "safetensors", out_dir / f"{stem}.json")
    onnx_path = out_dir / f"{stem}.onnx"
    export_onnx(net, onnx_path)
    diff = max_onnx_difference(net, onnx_path, check_grids)
    if diff > ONNX_TOLERANCE:
        raise RuntimeError(f"ONNX Runtime differs from PyTorch by {diff:g} on {onnx_path} (tolerance {ONNX_TOLERANCE:g})")
    return {
        "safetensors": weights.name, "card": f"{stem}.json", "onnx": onnx_path.name,
        "sha256": _sha256(weights), "onnx_max_abs_difference": diff, "onnx_check_grids": int(len(check_grids)),
    }
