"""One training stage (CO-CNN on full views, its partial-view fine-tune, AFF-CNN on part crops):
seeded, checkpointed every few minutes, resumable, logging one JSON line per step."""

from __future__ import annotations

import json
import random
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import safetensors.torch
import torch
import torch.nn.functional as F

from train import labels
from train.data import BatchStream, Source, grids_tensor, label_counts, mix, source_seed
from train.models import Net, architecture, copy_trunk

SYMMETRIC_IDS = torch.tensor(labels.SYMMETRIC_IDS)
CHECKPOINT_EVERY_S = 180.0


@dataclass(frozen=True)
class StageConfig:
    name: str
    kind: str  # "co-cnn" or "aff-cnn"
    sources: list[tuple[Source, int]]  # interleaved by step with these weights
    samples: int  # total training samples (steps = samples // batch_size)
    batch_size: int
    optimizer: str  # "adam" or "sgd"
    lr: float
    lr_step: int  # step policy: lr *= gamma every lr_step steps
    gamma: float
    seed: int
    init_from: str | None = None  # final.pt of an earlier stage, or exported .safetensors weights
    init_mode: str = "all"  # "all" (fine-tune) or "trunk" (convolutions only)
    bf16: bool = True
    momentum: float = 0.9
    # The data epoch every stream starts at: a run that continues trained weights starts past the
    # epochs they were trained on, so it sees new views and windows of the training objects.
    first_epoch: int = 0
    # aff-cnn: each label's cross entropy is weighted by its training frequency to the power
    # -task_balance (0: plain cross entropy; 1: every label counts as much as every other). The
    # headline affordance F1 is a mean over tasks, while sliding windows are mostly pour and support.
    task_balance: float = 0.0
    extra: dict = field(default_factory=dict)

    @property
    def steps(self) -> int:
        return self.samples // self.batch_size


def orientation_loss(logits: torch.Tensor, orientations: torch.Tensor, classes: torch.Tensor) -> torch.Tensor:
    """Cross entropy over the samples whose class has a defined orientation (bottle, can and wine
    glass are masked); zero when a batch holds none."""
    keep = ~torch.isin(classes, SYMMETRIC_IDS)
    if not keep.any():
        return logits.sum() * 0.0
    return F.cross_entropy(logits[keep], orientations[keep])


def task_weights(counts: np.ndarray, power: float) -> torch.Tensor:
    """Cross-entropy weights ``f ** -power`` from label counts (frequencies ``f``, add-one smoothed
    so a label the estimate missed gets a finite weight), scaled so that their mean over the
    training distribution is 1: the loss keeps its scale and learning rate its meaning."""
    f = (np.asarray(counts, dtype=np.float64) + 1.0) / (np.sum(counts) + len(counts))
    w = f**-power
    return torch.tensor(w / np.sum(f * w), dtype=torch.float32)


def losses(net: Net, kind: str, batch: dict, bf16: bool, weights: torch.Tensor | None = None) -> dict[str, torch.Tensor]:
    """The stage's loss (``"loss"``, what is minimised) and its parts; for aff-cnn with ``weights``
    (per label, see :func:`task_weights`) also the unweighted cross entropy, comparable across runs."""
    x = grids_tensor(batch["grids"])
    with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
        out = net.logits(x)
    out = tuple(o.float() for o in out)
    if kind == "co-cnn":
        classes = torch.from_numpy(batch["classes"])
        orientations = torch.from_numpy(batch["orientations"])
        lc = F.cross_entropy(out[0], classes)
        lo = orientation_loss(out[1], orientations, classes)
        return {"loss": lc + lo, "class_loss": lc, "orientation_loss": lo}
    tasks = torch.from_numpy(batch["tasks"])
    la = F.cross_entropy(out[0], tasks, weight=weights)
    parts = {"loss": la, "affordance_loss": la}
    if weights is not None:
        parts["unweighted_affordance_loss"] = F.cross_entropy(out[0].detach(), tasks)
    return parts


def make_optimizer(cfg: StageConfig, net: Net) -> torch.optim.Optimizer:
    if cfg.optimizer == "adam":
        return torch.optim.Adam(net.parameters(), lr=cfg.lr)
    if cfg.optimizer == "sgd":
        return torch.optim.SGD(net.parameters(), lr=cfg.lr, momentum=cfg.momentum)
    raise ValueError(f"unknown optimizer {cfg.optimizer!r} (expected 'adam' or 'sgd')")


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def rng_state() -> dict:
    return {"python": random.getstate(), "numpy": np.random.get_state(), "torch": torch.get_rng_state()}


def set_rng_state(state: dict) -> None:
    random.setstate(state["python"])
    np.random.set_state(state["numpy"])
    torch.set_rng_state(state["torch"])


def build_net(cfg: StageConfig) -> Net:
    net = Net(architecture(cfg.kind))
    if cfg.init_from is not None:
        if cfg.init_from.endswith(".safetensors"):
            source_state = safetensors.torch.load_file(cfg.init_from)
        else:
            source_state = torch.load(cfg.init_from, map_location="cpu", weights_only=True)
        if cfg.init_mode == "all":
            net.load_state_dict(source_state)
        elif cfg.init_mode == "trunk":
            donor_kind = "co-cnn" if "class.fc1.weight" in source_state else "aff-cnn"
            donor = Net(architecture(donor_kind))
            donor.load_state_dict(source_state)
            copy_trunk(donor, net)
        else:
            raise ValueError(f"unknown init_mode {cfg.init_mode!r} (expected 'all' or 'trunk')")
    return net.to(memory_format=torch.channels_last_3d)


def balance_weights(cfg: StageConfig, run_dir: Path) -> torch.Tensor | None:
    """The label weights of a balanced aff stage, estimated once from the first training batches
    it will see and kept in ``task_weights.json`` (a resumed run reads them back)."""
    if cfg.kind != "aff-cnn" or cfg.task_balance == 0.0:
        return None
    path = run_dir / "task_weights.json"
    if not path.exists():
        counts = label_counts(cfg.sources, cfg.batch_size, cfg.first_epoch, cfg.seed)
        weights = task_weights(counts, cfg.task_balance)
        record = {"power": cfg.task_balance, "label_counts": counts.tolist(), "weights": [round(float(w), 6) for w in weights]}
        path.write_text(json.dumps(record, indent=2) + "\n")
    record = json.loads(path.read_text())
    print(f"[{cfg.name}] label counts {record['label_counts']} -> cross-entropy weights {record['weights']}", flush=True)
    return torch.tensor(record["weights"], dtype=torch.float32)


def final_path(run_dir: Path) -> Path:
    return run_dir / "final.pt"


def _truncate_log(log: Path, step: int) -> None:
    """Drops the log lines written after the checkpoint a resumed run restarts from."""
    if not log.exists():
        return
    kept = [line for line in log.read_text().splitlines() if line and json.loads(line)["step"] < step]
    log.write_text("".join(line + "\n" for line in kept))


def run_stage(cfg: StageConfig, run_dir: Path, resume: bool) -> Path:
    """Trains ``cfg`` in ``run_dir`` (resuming from its checkpoint if asked) and returns the path
    of the final state dict."""
    run_dir.mkdir(parents=True, exist_ok=True)
    done = final_path(run_dir)
    checkpoint = run_dir / "checkpoint.pt"
    log = run_dir / "log.jsonl"
    if done.exists() and resume:
        print(f"[{cfg.name}] already finished: {done}", flush=True)
        return done
    if (checkpoint.exists() or done.exists()) and not resume:
        raise FileExistsError(f"{run_dir} holds an earlier run: pass --resume to continue it, or remove the directory")

    seed_everything(cfg.seed)
    net = build_net(cfg)
    optimizer = make_optimizer(cfg, net)
    scheduler = torch.optim.lr_scheduler.StepLR(optimizer, step_size=cfg.lr_step, gamma=cfg.gamma)
    step = 0
    positions = [(cfg.first_epoch, 0)] * len(cfg.sources)
    if resume and checkpoint.exists():
        state = torch.load(checkpoint, map_location="cpu", weights_only=False)
        net.load_state_dict(state["model"])
        optimizer.load_state_dict(state["optimizer"])
        scheduler.load_state_dict(state["scheduler"])
        set_rng_state(state["rng"])
        step, positions = state["step"], state["positions"]
        print(f"[{cfg.name}] resuming at step {step}/{cfg.steps}", flush=True)
    weights = balance_weights(cfg, run_dir)
    _truncate_log(log, step)
    (run_dir / "config.json").write_text(json.dumps(asdict(cfg), indent=2, default=str) + "\n")

    streams = [
        BatchStream(src, cfg.batch_size, epoch=pos[0], skip=pos[1], seed=source_seed(cfg.seed, i))
        for i, ((src, _), pos) in enumerate(zip(cfg.sources, positions))
    ]
    pick = mix([(s, w) for s, (_, w) in zip(streams, cfg.sources)])

    def save() -> None:
        state = {
            "model": net.state_dict(), "optimizer": optimizer.state_dict(), "scheduler": scheduler.state_dict(),
            "rng": rng_state(), "step": step, "positions": [s.position for s in streams],
        }
        torch.save(state, run_dir / "checkpoint.tmp")
        (run_dir / "checkpoint.tmp").replace(checkpoint)

    net.train()
    first_step = step
    started = last_save = time.time()
    with log.open("a") as out:
        while step < cfg.steps:
            t0 = time.time()
            batch = pick(step).next()
            t_data = time.time() - t0
            parts = losses(net, cfg.kind, batch, cfg.bf16, weights)
            optimizer.zero_grad(set_to_none=True)
            parts["loss"].backward()
            optimizer.step()
            scheduler.step()
            entry = {"step": step, "samples": (step + 1) * cfg.batch_size, "lr": optimizer.param_groups[0]["lr"]}
            entry.update({k: round(float(v.detach()), 5) for k, v in parts.items()})
            entry.update({"s_per_step": round(time.time() - t0, 3), "s_data_wait": round(t_data, 3)})
            out.write(json.dumps(entry) + "\n")
            out.flush()
            step += 1
            if step % 10 == 0:
                rate = (time.time() - started) / (step - first_step)
                print(f"[{cfg.name}] step {step}/{cfg.steps} loss {entry['loss']:.4f} ({rate:.2f} s/step)", flush=True)
            if time.time() - last_save > CHECKPOINT_EVERY_S:
                save()
                last_save = time.time()
    save()
    for s in streams:
        s.close()
    torch.save(net.state_dict(), run_dir / "final.tmp")
    (run_dir / "final.tmp").replace(done)
    print(f"[{cfg.name}] finished {cfg.steps} steps in {time.time() - started:.0f} s", flush=True)
    return done
