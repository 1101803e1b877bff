"""Loss curves from the stages' JSON-lines logs: CO-CNN class and orientation loss over iterations
(the paper's Fig. 11; the partial-view fine-tune continues the full-view curve), and the AFF-CNN loss."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

SMOOTHING = 25  # steps in the moving average drawn over the raw per-step losses


def read_log(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line]


def _smooth(values: np.ndarray) -> np.ndarray:
    k = min(SMOOTHING, len(values))
    return np.convolve(values, np.ones(k) / k, mode="valid") if k else values


def _curve(ax, steps: np.ndarray, values: np.ndarray, label: str, color: str) -> None:
    ax.plot(steps, values, color=color, alpha=0.25, linewidth=0.8)
    smooth = _smooth(values)
    ax.plot(steps[len(steps) - len(smooth):], smooth, color=color, label=label, linewidth=1.6)


def plot_co(full_log: Path, partial_log: Path | None, out: Path, fine_tune_mix: list[tuple[str, int]]) -> None:
    """``fine_tune_mix``: (view, batches per period) of the fine-tune's sources in the order the
    stage interleaves them, so each kind of batch is drawn as its own curve. Either log may be
    missing (a run of the fine-tune alone has no ``co_full`` log)."""
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    curves = []
    full_rows = read_log(full_log) if full_log.exists() else []
    curves.append(("full views", full_rows, 0, "tab:blue"))
    if partial_log is not None and partial_log.exists():
        rows = read_log(partial_log)
        period = sum(w for _, w in fine_tune_mix)
        offset = len(full_rows)
        start = 0
        for (view, w), color in zip(fine_tune_mix, ("tab:orange", "tab:purple", "tab:green", "tab:red")):
            picked = [r for r in rows if start <= r["step"] % period < start + w]
            curves.append((f"fine-tune: {view}-view batches", picked, offset, color))
            start += w
    for label, rows, offset, color in curves:
        if not rows:
            continue
        steps = np.array([r["step"] for r in rows]) + offset
        _curve(axes[0], steps, np.array([r["class_loss"] for r in rows]), label, color)
        _curve(axes[1], steps, np.array([r["orientation_loss"] for r in rows]), label, color)
    axes[0].set_ylabel("class loss (cross entropy)")
    axes[1].set_ylabel("orientation loss (cross entropy)")
    axes[1].set_xlabel("iteration")
    axes[0].set_title("CO-CNN training loss (faint: per step; bold: moving average)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_aff(log: Path, out: Path, sources: list[tuple[str, int]]) -> None:
    """``sources`` = (label, batches per period) in the stage's interleaving order, so each
    kind of batch (part crops, full-view windows, partial-view windows) is its own curve."""
    rows = read_log(log)
    fig, ax = plt.subplots(figsize=(7, 3.2))
    period = sum(w for _, w in sources)
    slot_of = [i for i, (_, w) in enumerate(sources) for _ in range(w)]
    for i, ((label, _), color) in enumerate(zip(sources, ["tab:green", "tab:blue", "tab:orange", "tab:purple"])):
        mine = [r for r in rows if slot_of[r["step"] % period] == i]
        if mine:
            _curve(ax, np.array([r["step"] for r in mine]), np.array([r["affordance_loss"] for r in mine]), label, color)
    ax.set_xlabel("iteration")
    ax.set_ylabel("affordance loss (cross entropy)")
    ax.set_title("AFF-CNN training loss (faint: per step; bold: moving average)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
