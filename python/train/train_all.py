#!/usr/bin/env python3
"""Trains CO-CNN and AFF-CNN end to end and exports them for the Rust engine.

    cd python
    python -m train.train_all --out ../assets/weights            # fresh run
    python -m train.train_all --out ../assets/weights --resume   # continue after an interruption

Stages (each checkpointed in RUNS/<stage>/, resumable), in this order:
  1. co_full     CO-CNN from scratch on full views, L = L_class + L_ort (symmetric classes masked)
  2. aff         AFF-CNN (tasks + "none"), convolutions initialised from co_full, on augmented
                 part crops and sliding windows of whole full and partial objects
  3. co_partial  a copy of co_full fine-tuned on partial views (3 of every 4 batches; 1 full batch
                 keeps the full-view skill)
Each network is evaluated on the test split and exported as soon as its stage ends: aff_cnn.*,
and co_cnn.* from whichever CO-CNN has the best mean of its four accuracies (class and
orientation, full and partial views); with loss curves and eval.json. The sample budget
(--budget-samples, default 100k: about 2 h on 2 idle cores at the measured ~70 ms per sample,
data generation included) is split 45 / 25 / 30 % between co_full, co_partial and aff unless
--co-full-samples / --co-partial-samples / --aff-samples say otherwise.
--stages trains some of the stages only (e.g. `--stages aff --init-aff W` continues one network):
the other networks' files in --out stay, and eval.json keeps their records, with the command
that produced each stage under `stage_commands`; `--stages co_partial --init-co-partial W`
continues a fine-tune, and the shipped co_cnn is then picked among the new co_partial and the
co_full exported earlier.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from pathlib import Path

import numpy as np
import safetensors.torch
import torch

from train.data import Source, test_samples
from train.evaluate import evaluate_aff, evaluate_co
from train.export import export
from train.models import Net, architecture
from train.plot import plot_aff, plot_co, read_log
from train.stage import StageConfig, run_stage

HERE = Path(__file__).resolve().parent

SHARES = {"co_full": 0.45, "co_partial": 0.25, "aff": 0.30}
LR_DECAYS_PER_STAGE = 20  # step policy: gamma applied this many times over a stage
# co_partial: batches per period of sphere partial views (the paper's), table-top camera views,
# full views and scan-like full views (--co-partial-mix).
FINE_TUNE_MIX = (3, 0, 1, 0)
FINE_TUNE_VIEWS = ("partial", "table", "full", "scan")
# aff: batches of part crops (the paper's data), then of windows of full views, sphere partial
# views, table-top camera views and scan-like full views, per period: crops alone do not teach
# what a window over several parts looks like, nor clean views what a real sensor's surface does.
AFF_MIX = (1, 1, 1, 0, 0)
AFF_WINDOW_VIEWS = ("full", "partial", "table", "scan")
AFF_SOURCE_LABELS = (
    "part crops", "windows, full views", "windows, partial views", "windows, table-top views", "windows, scan-like views",
)  # in --aff-mix order


def parse_stages(text: str) -> list[str]:
    stages = [s.strip() for s in text.split(",") if s.strip()]
    unknown = [s for s in stages if s not in SHARES]
    if unknown or not stages:
        raise argparse.ArgumentTypeError(f"unknown stage(s) {unknown or text!r}; choose from {', '.join(SHARES)}")
    return stages


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, help="where the weights, cards, curves and eval.json go")
    p.add_argument("--runs", type=Path, default=HERE / "runs", help="checkpoints and logs (default python/train/runs)")
    p.add_argument("--resume", action="store_true", help="continue the runs in --runs")
    p.add_argument("--budget-samples", type=int, default=100_000, help="training samples over all stages (about 2 h on 2 idle cores)")
    p.add_argument("--co-full-samples", type=int, help="override co_full's share of the budget")
    p.add_argument("--co-partial-samples", type=int, help="override co_partial's share of the budget")
    p.add_argument("--aff-samples", type=int, help="override aff's share of the budget")
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--objects-per-class", type=int, default=1000, help="instances per class before the 70/30 split")
    p.add_argument("--optimizer", choices=["adam", "sgd"], default="adam")
    p.add_argument("--lr", type=float, default=1e-3, help="base learning rate (co_full and aff; co_partial uses 0.3×)")
    p.add_argument("--gamma", type=float, default=0.95)
    p.add_argument("--fp32", action="store_true", help="train in float32 instead of bfloat16 autocast")
    p.add_argument("--init-co", type=Path, help="start co_full from these CO-CNN weights (safetensors) instead of from scratch; aff then takes its trunk from them and runs first")
    p.add_argument("--init-co-partial", type=Path, help="start co_partial from these CO-CNN weights (safetensors) instead of this run's co_full, e.g. to continue the shipped co_cnn_partial with --stages co_partial")
    p.add_argument("--init-aff", type=Path, help="continue aff from these AFF-CNN weights (safetensors, all layers) instead of from a CO-CNN trunk")
    p.add_argument("--aff-mix", type=parse_mix, default=AFF_MIX, help="aff batches per period from part crops and windows of full, partial, table-top and scan-like views (default 1,1,1,0,0; three weights leave the last two 0)")
    p.add_argument("--co-partial-mix", type=parse_fine_tune_mix, default=FINE_TUNE_MIX, help="co_partial batches per period from sphere partial views, table-top camera views, full views and scan-like full views (default 3,0,1,0)")
    p.add_argument("--aff-balance", type=non_negative, default=0.0, help="weight aff's cross entropy per label by its training frequency to this power, negated (0: unweighted, 1: fully balanced)")
    p.add_argument("--eval-samples", type=int, default=500, help="test samples per evaluation set")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=20170)
    p.add_argument("--first-epoch", type=int, default=0, help="data epoch the streams start at; a run continuing trained weights should start past the epochs they saw")
    p.add_argument("--stages", type=parse_stages, default=list(SHARES), help="which stages to run (comma list, default all); the other networks' files and records in --out are kept")
    return p.parse_args()


def non_negative(text: str) -> float:
    value = float(text)
    if not value >= 0.0:  # also rejects nan
        raise argparse.ArgumentTypeError(f"wants a number >= 0 (got {text!r})")
    return value


def parse_weights(text: str, count: int, flag: str) -> tuple[int, ...]:
    weights = tuple(int(w) for w in text.split(","))
    if len(weights) != count or min(weights) < 0 or sum(weights) == 0:
        raise argparse.ArgumentTypeError(f"{flag} wants {count} non-negative weights, not all zero (got {text!r})")
    return weights


def parse_mix(text: str) -> tuple[int, ...]:
    """Five weights, or three (the runs before table-top and scan-like windows: those two 0)."""
    if len(text.split(",")) == 3:
        return parse_weights(text, 3, "--aff-mix") + (0, 0)
    return parse_weights(text, 5, "--aff-mix")


def parse_fine_tune_mix(text: str) -> tuple[int, ...]:
    return parse_weights(text, 4, "--co-partial-mix")


def stage_samples(a: argparse.Namespace, stage: str) -> int:
    override = {"co_full": a.co_full_samples, "co_partial": a.co_partial_samples, "aff": a.aff_samples}.get(stage)
    return override if override is not None else int(a.budget_samples * SHARES[stage])


def lr_step(a: argparse.Namespace, stage: str) -> int:
    return max(1, stage_samples(a, stage) // a.batch_size // LR_DECAYS_PER_STAGE)


def stage_configs(a: argparse.Namespace) -> list[StageConfig]:
    objects = lambda view: Source("objects", "train", a.objects_per_class, view=view)
    crops = Source("crops", "train", a.objects_per_class)
    windows = lambda view: Source("windows", "train", a.objects_per_class, view=view)
    co_init = str(a.init_co) if a.init_co else None
    common = dict(batch_size=a.batch_size, optimizer=a.optimizer, gamma=a.gamma, bf16=not a.fp32, first_epoch=a.first_epoch)

    full = StageConfig(
        name="co_full", kind="co-cnn", sources=[(objects("full"), 1)], samples=stage_samples(a, "co_full"),
        lr=a.lr, lr_step=lr_step(a, "co_full"), seed=a.seed, init_from=co_init, init_mode="all", **common,
    )
    partial = StageConfig(
        name="co_partial", kind="co-cnn", sources=[(objects(v), w) for v, w in zip(FINE_TUNE_VIEWS, a.co_partial_mix) if w > 0],
        samples=stage_samples(a, "co_partial"), lr=0.3 * a.lr, lr_step=lr_step(a, "co_partial"),
        seed=a.seed + 1, init_from=str(a.init_co_partial or a.runs / "co_full" / "final.pt"), init_mode="all", **common,
    )
    aff_sources = [(crops, a.aff_mix[0])] + [(windows(v), w) for v, w in zip(AFF_WINDOW_VIEWS, a.aff_mix[1:])]
    aff = StageConfig(
        name="aff", kind="aff-cnn", sources=[(s, w) for s, w in aff_sources if w > 0],
        samples=stage_samples(a, "aff"), lr=a.lr, lr_step=lr_step(a, "aff"), seed=a.seed + 2,
        init_from=str(a.init_aff) if a.init_aff else co_init or str(a.runs / "co_full" / "final.pt"),
        init_mode="all" if a.init_aff else "trunk", task_balance=a.aff_balance, **common,
    )
    # AFF-CNN needs only a CO-CNN trunk, so it runs as early as it can: both networks are
    # exported as early as possible.
    return [aff, full, partial] if co_init else [full, aff, partial]


def load(kind: str, path: Path) -> Net:
    """A network from a stage's final.pt or from exported .safetensors weights."""
    net = Net(architecture(kind))
    state = safetensors.torch.load_file(str(path)) if path.suffix == ".safetensors" else torch.load(path, map_location="cpu", weights_only=True)
    net.load_state_dict(state)
    return net.to(memory_format=torch.channels_last_3d).eval()


CO_STEMS = {"co_full": "co_cnn_full", "co_partial": "co_cnn_partial"}


def co_candidate_weights(a: argparse.Namespace, name: str, trained_here: set[str]) -> Path:
    """Where the weights of CO-CNN candidate ``name`` are: its final.pt if this invocation trained
    it, else the copy an earlier run exported to --out (a run of some stages may find the best
    candidate among networks it did not train, whose checkpoints are elsewhere or gone)."""
    if name in trained_here:
        return a.runs / name / "final.pt"
    exported = a.out / f"{CO_STEMS[name]}.safetensors"
    if not exported.exists():
        raise SystemExit(f"the best CO-CNN is {name} of an earlier run, but {exported} does not exist")
    return exported


def check_grids(a: argparse.Namespace, kind: str) -> np.ndarray:
    """A few held-out inputs on which the ONNX export is compared with PyTorch."""
    source = Source("crops", "test", a.objects_per_class, crop_augmented=0) if kind == "aff-cnn" else Source("objects", "test", a.objects_per_class, view="partial")
    return next(test_samples(source, 8))["grids"]


def cached_eval(run_dir: Path, compute) -> dict:
    """A stage's test results, computed once per final.pt (a resumed invocation reuses them)."""
    path = run_dir / "eval.json"
    if path.exists() and path.stat().st_mtime >= (run_dir / "final.pt").stat().st_mtime:
        return json.loads(path.read_text())
    result = compute()
    path.write_text(json.dumps(result, indent=2) + "\n")
    return result


def evaluate_co_stage(a: argparse.Namespace, run_dir: Path) -> dict:
    def compute() -> dict:
        net = load("co-cnn", run_dir / "final.pt")
        test = lambda view: Source("objects", "test", a.objects_per_class, view=view)
        result = {"full": evaluate_co(net, test("full"), a.eval_samples), "partial": evaluate_co(net, test("partial"), a.eval_samples)}
        result["mean_accuracy"] = float(np.mean([result[v][m] for v in ("full", "partial") for m in ("class_accuracy", "orientation_accuracy")]))
        return result

    result = cached_eval(run_dir, compute)
    print(f"[eval] {run_dir.name}: " + ", ".join(f"{v} class {result[v]['class_accuracy']:.3f} ort {result[v]['orientation_accuracy']:.3f}" for v in ("full", "partial")), flush=True)
    return result


def evaluate_aff_stage(a: argparse.Namespace, run_dir: Path) -> dict:
    def compute() -> dict:
        net = load("aff-cnn", run_dir / "final.pt")
        test = lambda kind, view: Source(kind, "test", a.objects_per_class, view=view, crop_augmented=0)
        return {
            "crops": evaluate_aff(net, test("crops", "full"), a.eval_samples),
            "windows_full": evaluate_aff(net, test("windows", "full"), a.eval_samples),
            "windows_partial": evaluate_aff(net, test("windows", "partial"), a.eval_samples),
        }

    result = cached_eval(run_dir, compute)
    print(f"[eval] {run_dir.name}: " + ", ".join(f"{k} accuracy {v['accuracy']:.3f}" for k, v in result.items()), flush=True)
    return result


def check_starting_weights(a: argparse.Namespace, configs: list[StageConfig]) -> None:
    """Stops before training when a stage starts from weights that neither exist nor come from a
    stage of this invocation (a subset of --stages whose predecessor is missing in --runs)."""
    made_here = {str(a.runs / c.name / "final.pt") for c in configs}
    missing = [f"{c.name} starts from {c.init_from}" for c in configs if c.init_from and c.init_from not in made_here and not Path(c.init_from).exists()]
    if missing:
        raise SystemExit("cannot start: " + "; ".join(missing) + ", which does not exist (run that stage too, or pass --init-co / --init-aff)")


def previous_report(a: argparse.Namespace) -> dict:
    """The records of an earlier run in --out, which a run of some stages only updates.

    `stage_commands` then says which command produced each network (runs before this flag
    recorded one `command` for all stages)."""
    path = a.out / "eval.json"
    if not path.exists():
        raise SystemExit(f"--stages {','.join(a.stages)} keeps the other networks of an earlier run, but {path} does not exist")
    report = json.loads(path.read_text())
    report.setdefault("stage_commands", {name: report["command"] for name in report.get("stages", {})})
    return report


def main() -> None:
    a = parse_args()
    torch.set_num_threads(a.threads)
    a.runs.mkdir(parents=True, exist_ok=True)
    a.out.mkdir(parents=True, exist_ok=True)
    configs = [c for c in stage_configs(a) if c.name in a.stages]
    check_starting_weights(a, configs)
    # A fresh run with these arguments reproduces the files (--resume only continues one).
    # Relative paths in the arguments are relative to where the run started.
    where = os.path.relpath(Path.cwd(), HERE.parents[1])
    command = ("" if where == "." else f"cd {where} && ") + " ".join(
        ["python", "-m", "train.train_all", *(x for x in sys.argv[1:] if x != "--resume")]
    )
    report = previous_report(a) if set(a.stages) != set(SHARES) else {"stages": {}, "co_cnn_candidates": {}, "exported": {}, "stage_commands": {}}
    report.update({
        "command": command,
        "test_split": {"objects_per_class": a.objects_per_class, "samples_per_set": a.eval_samples, "epoch": 0},
        "environment": {"torch": torch.__version__, "python": platform.python_version(), "threads": a.threads},
    })

    def write_report() -> None:
        (a.out / "eval.json").write_text(json.dumps(report, indent=2) + "\n")

    # Each network is exported as soon as its stage is done (and CO-CNN again if the fine-tune
    # beats it), so an interrupted run still leaves usable weights.
    trained_co: set[str] = set()
    for cfg in configs:
        final = run_stage(cfg, a.runs / cfg.name, resume=a.resume)
        report["stages"][cfg.name] = {
            "steps": cfg.steps, "samples": cfg.steps * cfg.batch_size, "optimizer": cfg.optimizer, "lr": cfg.lr,
            "lr_step": cfg.lr_step, "gamma": cfg.gamma, "batch_size": cfg.batch_size, "bf16": cfg.bf16,
            # Over every invocation (a resumed stage logs only the steps it ran).
            "train_s_logged": round(sum(r["s_per_step"] for r in read_log(a.runs / cfg.name / "log.jsonl")), 1),
        }
        balance = a.runs / cfg.name / "task_weights.json"
        if cfg.kind == "aff-cnn" and balance.exists() and cfg.task_balance:
            report["stages"][cfg.name]["task_weights"] = json.loads(balance.read_text())
        report["stage_commands"][cfg.name] = command
        if cfg.kind == "co-cnn":
            report["co_cnn_candidates"][cfg.name] = evaluate_co_stage(a, final.parent)
            # Every CO-CNN stage is also kept under its own name: `affgrasp eval` reports the
            # paper's three rows (trained full / tested full, full / partial, partial / partial).
            stem = CO_STEMS[cfg.name]
            report["exported"][stem] = export(load("co-cnn", final), a.out, stem, check_grids(a, "co-cnn"))
            trained_co.add(cfg.name)
            chosen = max(report["co_cnn_candidates"], key=lambda n: report["co_cnn_candidates"][n]["mean_accuracy"])
            # A retrained candidate is exported again even if it keeps its title.
            if report.get("co_cnn_shipped") != chosen or chosen == cfg.name:
                report["exported"]["co_cnn"] = export(load("co-cnn", co_candidate_weights(a, chosen, trained_co)), a.out, "co_cnn", check_grids(a, "co-cnn"))
                report["co_cnn_shipped"] = chosen
            plot_co(a.runs / "co_full" / "log.jsonl", a.runs / "co_partial" / "log.jsonl", a.out / "co_cnn_loss.png", [(v, w) for v, w in zip(FINE_TUNE_VIEWS, a.co_partial_mix) if w > 0])
        else:
            report["aff_cnn"] = evaluate_aff_stage(a, final.parent)
            report["exported"]["aff_cnn"] = export(load("aff-cnn", final), a.out, "aff_cnn", check_grids(a, "aff-cnn"))
            plot_aff(a.runs / "aff" / "log.jsonl", a.out / "aff_cnn_loss.png", [(l, w) for l, w in zip(AFF_SOURCE_LABELS, a.aff_mix) if w > 0])
        write_report()
    print(f"[done] shipped {report.get('co_cnn_shipped', '(no CO-CNN)')} as co_cnn; wrote {a.out}", flush=True)


if __name__ == "__main__":
    main()
