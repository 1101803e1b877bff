#!/usr/bin/env python3
"""Times the AFF-CNN sliding-window pass over one real object with up to three engines on the same
weights and the same windows, and checks that they agree: affgrasp's Rust engine, ONNX Runtime
and PyTorch CPU at its best setting. Run from ``python/`` (needs the built affgrasp module and
onnxruntime; PyTorch, onnx and safetensors only for the random network):

    python -m bench.bench_cnn --mesh ../assets/examples/mug.ply [--partial] [--json]
    python -m bench.bench_cnn --mesh ../assets/examples/mug.ply \\
        --model ../crates/affgrasp-cnn/tests/fixtures/paper_aff_ceil.json --windows 8 --json

Without ``--model`` the network is the paper's AFF-CNN (Fig. 6; ``train.models.architecture``)
with random weights (seeded), Caffe's ceil rounding unless ``--rounding floor``, written as a
model card + safetensors and as ONNX by ``train.export``; all three engines run. With ``--model``
(a model card, or an ``.onnx`` file) no PyTorch is needed: ours loads the model, ONNX Runtime the
``.onnx`` of the same name beside it (or ``--onnx``), and PyTorch is left out.

The object is sampled (or seen from one viewpoint with --partial), voxelised to 50³, cut into the
paper's sliding windows (λ ∈ {15..40}, rescaled to 50³); empty windows affect no voxel and are
left out for every engine, and ``--windows N`` keeps the first N of the others. Each engine is
timed best-of-N over the whole pass:

* ours: ``affgrasp.CnnModel.forward`` on all windows at once (it parallelises internally);
* ONNX Runtime: CPU provider, all graph optimisations, intra-op threads = cores, batches of --batch;
* PyTorch: ``torch.no_grad``, batches of --batch, threads = cores, contiguous and
  channels_last_3d memory formats, the faster of the two.

Prints ms per window, ms per object, the speed-up over the fastest other engine and the largest
|Δ| between our probabilities and each other engine's; --json prints one JSON object instead.
Exits with status 1 when a difference exceeds --tolerance (1e-5).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import affgrasp

TOLERANCE = 1e-5


def best_time(run, repeats):
    best = float("inf")
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        best = min(best, time.perf_counter() - start)
    return best, result


def object_windows(mesh, partial, seed):
    """The sliding windows of the object's grid and which of them are empty."""
    v, f = affgrasp.load_mesh(mesh)
    if partial:
        points = affgrasp.partial_view(v, f, affgrasp.viewpoint_on_sphere(seed))[0]
    else:
        points = affgrasp.sample_surface(v, f, affgrasp.DENSE_SURFACE_POINTS, seed=seed)[0]
    grid, _, _ = affgrasp.voxelize(points)
    return affgrasp.extract_windows(grid)


def spread_weights(torch, net, seed):
    """Uniform weights in ±2/√fan_in (twice PyTorch's default, so that the softmax outputs spread
    and the engines' agreement means something)."""
    gen = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for module in net.modules():
            if isinstance(module, (torch.nn.Conv3d, torch.nn.Linear)):
                bound = 2.0 / module.weight[0].numel() ** 0.5
                module.weight.copy_((torch.rand(module.weight.shape, generator=gen) * 2 - 1) * bound)
                module.bias.copy_((torch.rand(module.bias.shape, generator=gen) * 2 - 1) * bound)


def random_network(directory, rounding, seed, check_grids):
    """A random paper-size AFF-CNN in PyTorch, exported as card + safetensors and as ONNX."""
    try:
        import torch
    except ImportError:
        raise SystemExit("the random network needs PyTorch; pass --model CARD.json for a run against ONNX Runtime alone") from None

    from train.export import export
    from train.models import Net, architecture

    net = Net(architecture("aff-cnn", pool_rounding=rounding)).eval()
    spread_weights(torch, net, seed)
    export(net, Path(directory), "aff", check_grids)
    return net, Path(directory) / "aff.json", Path(directory) / "aff.onnx", torch


def run_torch(torch, net, windows, batch, channels_last):
    fmt = torch.channels_last_3d if channels_last else torch.contiguous_format
    model = net.to(memory_format=fmt)
    outs = []
    with torch.no_grad():
        for i in range(0, len(windows), batch):
            x = torch.from_numpy(windows[i:i + batch]).float().unsqueeze(1).contiguous(memory_format=fmt)
            outs.append(model(x)[0].numpy())
    return np.concatenate(outs)


def run_ort(session, windows, batch):
    name = session.get_inputs()[0].name
    return np.concatenate([session.run(None, {name: windows[i:i + batch, None].astype(np.float32)})[0]
                           for i in range(0, len(windows), batch)])


def parse_args(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mesh", required=True, type=Path, help="OBJ/STL/PLY mesh of one object")
    parser.add_argument("--partial", action="store_true", help="a single-viewpoint partial view instead of the full surface")
    parser.add_argument("--model", type=Path, help="an AFF-CNN model card (.json) or .onnx to run instead of a random network (no PyTorch)")
    parser.add_argument("--onnx", type=Path, help="the ONNX file ONNX Runtime runs with --model (default: the model's name with .onnx)")
    parser.add_argument("--windows", type=int, help="keep only the first N non-empty windows")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--rounding", choices=["ceil", "floor"], default="ceil", help="pooling rounding of the random network")
    parser.add_argument("--batch", type=int, default=32)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--tolerance", type=float, default=TOLERANCE, help="largest |Δ| of a probability allowed (default 1e-5)")
    args = parser.parse_args(argv)
    if args.onnx and not args.model:
        parser.error("--onnx goes with --model")
    if args.windows is not None and args.windows < 1:
        parser.error("--windows must be at least 1")
    return args


def main(argv=None):
    args = parse_args(argv)
    import onnxruntime as ort

    windows, empty = object_windows(args.mesh, args.partial, args.seed)
    work = np.ascontiguousarray(windows[~empty][:args.windows])
    if len(work) == 0:
        raise SystemExit(f"{args.mesh}: no non-empty window")
    with tempfile.TemporaryDirectory() as tmp:
        if args.model:
            net, torch = None, None
            card = args.model
            onnx_path = args.onnx or args.model.with_suffix(".onnx")
        else:
            net, card, onnx_path, torch = random_network(tmp, args.rounding, args.seed, work[:2])
        ours_model = affgrasp.CnnModel.load(card)
        (head, _), = ours_model.heads
        ours_model.forward(work[:2])  # warm-up
        ours_s, ours = best_time(lambda: ours_model.forward(work)[head], args.repeats)

        options = ort.SessionOptions()
        options.intra_op_num_threads = args.threads
        options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        session = ort.InferenceSession(str(onnx_path), options, providers=["CPUExecutionProvider"])
        run_ort(session, work[:args.batch], args.batch)  # warm-up
        ort_s, theirs_ort = best_time(lambda: run_ort(session, work, args.batch), args.repeats)

        torch_s, theirs_torch, torch_channels_last = None, None, None
        if net is not None:
            torch.set_num_threads(args.threads)
            torch_runs = {}
            for channels_last in (True, False):
                run_torch(torch, net, work[:args.batch], args.batch, channels_last)  # warm-up
                torch_runs[channels_last] = best_time(lambda: run_torch(torch, net, work, args.batch, channels_last), args.repeats)
            torch_channels_last = min(torch_runs, key=lambda k: torch_runs[k][0])
            torch_s, theirs_torch = torch_runs[torch_channels_last]

    def max_diff(theirs):
        if theirs is None:
            return None
        if theirs.shape != ours.shape:
            return float("inf")
        return float(np.abs(ours - theirs).max(initial=0.0))

    count = len(work)
    others = [s for s in (torch_s, ort_s) if s is not None]
    diffs = [d for d in (max_diff(theirs_torch), max_diff(theirs_ort)) if d is not None]
    result = {
        "mesh": str(args.mesh),
        "partial": args.partial,
        "model": str(args.model) if args.model else f"random paper-size AFF-CNN ({args.rounding} rounding)",
        "engines": ["ours", "ort"] + (["torch"] if net is not None else []),
        "threads": args.threads,
        "batch": args.batch,
        "windows": int(count),
        "empty_windows_skipped": int(empty.sum()),
        "non_empty_windows": int((~empty).sum()),
        "ours_ms_per_window": 1e3 * ours_s / count,
        "ort_ms_per_window": 1e3 * ort_s / count,
        "torch_ms_per_window": None if torch_s is None else 1e3 * torch_s / count,
        "torch_channels_last_3d": torch_channels_last,
        "ours_ms_per_object": 1e3 * ours_s,
        "ort_ms_per_object": 1e3 * ort_s,
        "torch_ms_per_object": None if torch_s is None else 1e3 * torch_s,
        "speedup_vs_best": min(others) / ours_s if ours_s > 0 else float("inf"),
        "max_abs_diff": max(diffs),
        "max_abs_diff_ort": max_diff(theirs_ort),
        "max_abs_diff_torch": max_diff(theirs_torch),
        "tolerance": args.tolerance,
        "agree": max(diffs) <= args.tolerance,
    }
    if args.json:
        print(json.dumps(result))
    else:
        print(f"{args.mesh} ({'partial' if args.partial else 'full'} view, {result['model']}, {args.threads} threads): "
              f"{result['windows']} windows ({result['empty_windows_skipped']} empty skipped)")
        for engine in result["engines"]:
            print(f"  {engine:>5}: {result[engine + '_ms_per_window']:8.3f} ms/window  {result[engine + '_ms_per_object']:9.1f} ms/object")
        print(f"  speed-up vs the fastest other engine: {result['speedup_vs_best']:.1f}x   max |Δ| = {result['max_abs_diff']:.2e}")
    if not result["agree"]:
        print(f"our engine and the reference differ by {result['max_abs_diff']:.3g} > {args.tolerance:g}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
