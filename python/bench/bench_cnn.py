#!/usr/bin/env python3
"""Times the AFF-CNN sliding-window pass over one real object with three engines on the same
weights and the same windows: affgrasp's Rust engine, PyTorch CPU at its best setting and ONNX
Runtime. Not part of CI (needs torch, onnx, onnxruntime, safetensors and the built affgrasp module).

    python python/bench/bench_cnn.py --mesh ../shared/meshes/mug/<file>.obj [--partial] [--json]

The network is the paper's AFF-CNN (Fig. 6) with random weights (seeded), Caffe's ceil rounding
unless --rounding floor. The object is sampled (or seen from one viewpoint with --partial),
voxelised to 50³, cut into the paper's sliding windows (λ ∈ {15..40}, rescaled to 50³); empty
windows affect no voxel and are left out for every engine. Each engine is timed best-of-N over
the whole pass:

* ours: ``affgrasp.CnnModel.forward`` on all windows at once (it parallelises internally);
* PyTorch: ``torch.no_grad``, batches of --batch, threads = cores, contiguous and
  channels_last_3d memory formats, the faster of the two;
* ONNX Runtime: CPU provider, all graph optimisations, intra-op threads = cores, batches of --batch.

Prints ms per window, ms per object, the speed-up over the faster of PyTorch and ONNX Runtime and
the largest |Δ| between our probabilities and theirs; --json prints one JSON object instead.
"""

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

FIXTURE_SCRIPT = Path(__file__).resolve().parents[2] / "crates" / "affgrasp-cnn" / "tests" / "fixtures"


def best_time(run, repeats):
    best = float("inf")
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        best = min(best, time.perf_counter() - start)
    return best, result


def object_windows(affgrasp, mesh, partial, seed):
    v, f = affgrasp.load_mesh(mesh)
    if partial:
        points = affgrasp.partial_view(v, f, affgrasp.viewpoint_on_sphere(seed))[0]
    else:
        points = affgrasp.sample_surface(v, f, 30000, seed=seed)[0]
    grid, _, _ = affgrasp.voxelize(points)
    windows, empty = affgrasp.extract_windows(grid)
    return windows, empty


def build_networks(directory, rounding, seed):
    """A random paper-size AFF-CNN in PyTorch, saved as safetensors + card and as ONNX."""
    sys.path.insert(0, str(FIXTURE_SCRIPT))
    import make_fixtures as fx  # the fixture script's network definition and exporters
    import torch
    from safetensors.torch import save_file

    arch = fx.architecture("aff-cnn", 50, 32, 64, 64, rounding)
    net = fx.Net(arch).eval()
    fx.randomise(net, seed)
    weights = Path(directory) / "aff.safetensors"
    save_file({k: v.contiguous() for k, v in net.state_dict().items()}, str(weights))
    card = {"card_version": 1, "architecture": arch,
            "weights": {"file": weights.name, "format": "safetensors", "sha256": fx.sha256(weights)}}
    (Path(directory) / "aff.json").write_text(json.dumps(card))
    fx.export_onnx(net, arch, Path(directory) / "aff.onnx")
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


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mesh", required=True, help="OBJ/STL/PLY mesh of one object")
    parser.add_argument("--partial", action="store_true", help="a single-viewpoint partial view instead of the full surface")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--rounding", choices=["ceil", "floor"], default="ceil")
    parser.add_argument("--batch", type=int, default=32)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    import affgrasp
    import onnxruntime as ort

    windows, empty = object_windows(affgrasp, args.mesh, args.partial, args.seed)
    work = np.ascontiguousarray(windows[~empty])
    with tempfile.TemporaryDirectory() as tmp:
        net, card, onnx_path, torch = build_networks(tmp, args.rounding, args.seed)
        ours_model = affgrasp.CnnModel.load(str(card))
        ours_model.forward(work[:2])  # warm-up
        ours_s, ours = best_time(lambda: ours_model.forward(work)["affordance"], args.repeats)

        torch.set_num_threads(args.threads)
        torch_runs = {}
        for channels_last in (True, False):
            run_torch(torch, net, work[:args.batch], args.batch, channels_last)  # warm-up
            torch_runs[channels_last] = best_time(lambda: run_torch(torch, net, work, args.batch, channels_last), args.repeats)
        torch_channels_last = min(torch_runs, key=lambda k: torch_runs[k][0])
        torch_s, theirs_torch = torch_runs[torch_channels_last]

        options = ort.SessionOptions()
        options.intra_op_num_threads = args.threads
        options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        session = ort.InferenceSession(str(onnx_path), options, providers=["CPUExecutionProvider"])
        run_ort(session, work[:args.batch], args.batch)  # warm-up
        ort_s, theirs_ort = best_time(lambda: run_ort(session, work, args.batch), args.repeats)

    count = max(len(work), 1)
    best_other = min(torch_s, ort_s)
    result = {
        "mesh": str(args.mesh),
        "partial": args.partial,
        "rounding": args.rounding,
        "threads": args.threads,
        "batch": args.batch,
        "windows": int(len(work)),
        "empty_windows_skipped": int(empty.sum()),
        "ours_ms_per_window": 1e3 * ours_s / count,
        "torch_ms_per_window": 1e3 * torch_s / count,
        "torch_channels_last_3d": torch_channels_last,
        "ort_ms_per_window": 1e3 * ort_s / count,
        "ours_ms_per_object": 1e3 * ours_s,
        "torch_ms_per_object": 1e3 * torch_s,
        "ort_ms_per_object": 1e3 * ort_s,
        "speedup_vs_best": best_other / ours_s if ours_s > 0 else float("inf"),
        "max_abs_diff": float(max(np.abs(ours - theirs_torch).max(initial=0.0), np.abs(ours - theirs_ort).max(initial=0.0))),
        "max_abs_diff_torch": float(np.abs(ours - theirs_torch).max(initial=0.0)),
        "max_abs_diff_ort": float(np.abs(ours - theirs_ort).max(initial=0.0)),
    }
    if args.json:
        print(json.dumps(result))
        return
    print(f"{args.mesh} ({'partial' if args.partial else 'full'} view, {args.rounding} rounding, {args.threads} threads): "
          f"{result['windows']} windows ({result['empty_windows_skipped']} empty skipped)")
    for engine in ("ours", "torch", "ort"):
        print(f"  {engine:>5}: {result[engine + '_ms_per_window']:8.3f} ms/window  {result[engine + '_ms_per_object']:9.1f} ms/object")
    print(f"  speed-up vs best of PyTorch/ORT: {result['speedup_vs_best']:.1f}x   max |Δ| = {result['max_abs_diff']:.2e}")


if __name__ == "__main__":
    main()
