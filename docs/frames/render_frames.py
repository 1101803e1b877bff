"""Renders docs/frames/nominal_frames.png (every class in its nominal frame, with axes) and
docs/frames/pipeline.png (mesh → dense cloud → 50³ voxel grid → one sliding window).

    python docs/frames/render_frames.py      # needs the affgrasp wheel and matplotlib
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import affgrasp

HERE = Path(__file__).resolve().parent
COLOURS = ["#9e9e9e", "#d62728", "#ff9f1c", "#3366cc", "#17a589", "#b43fbf"]


def draw_mesh(ax, v, f, labels):
    tris = v[f]
    light = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-12
    shade = 0.55 + 0.45 * np.clip(n @ light, 0, 1)
    base = np.array([matplotlib.colors.to_rgb(COLOURS[l]) for l in labels])
    ax.add_collection3d(Poly3DCollection(tris, facecolors=base * shade[:, None], linewidths=0))


def axes_arrows(ax, r):
    for d, c, name in [((1, 0, 0), "r", "x"), ((0, 1, 0), "g", "y"), ((0, 0, 1), "b", "z")]:
        ax.quiver(0, 0, 0, *(np.array(d) * r), color=c, linewidth=1.5, arrow_length_ratio=0.15)
        ax.text(*(np.array(d) * r * 1.15), name, color=c, fontsize=9)


def set_box(ax, r):
    ax.set_xlim(-r, r), ax.set_ylim(-r, r), ax.set_zlim(-r, r)
    ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()


def nominal_frames():
    fig = plt.figure(figsize=(15, 6.5))
    for i, name in enumerate(affgrasp.CLASSES):
        v, f, labels, _, _ = affgrasp.synth(name, 0)
        r = np.abs(v).max() * 1.1
        ax = fig.add_subplot(2, 5, i + 1, projection="3d")
        draw_mesh(ax, v, f, labels)
        axes_arrows(ax, r * 0.9)
        set_box(ax, r)
        ax.view_init(elev=25, azim=-60)
        ax.set_title(name, fontsize=11)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLOURS]
    fig.legend(handles, ["none", "cut", "poke", "pound", "pour", "support"], loc="lower center", ncol=6)
    fig.suptitle("Nominal class frames: z up, origin at the bounding-box centre; tools point +x, mug and pan handles toward +x")
    fig.savefig(HERE / "nominal_frames.png", dpi=90, bbox_inches="tight")


def pipeline():
    v, f, labels, _, _ = affgrasp.synth("mug", 0)
    points, _, faces = affgrasp.sample_surface(v, f, 30000, seed=0)
    grid, origin, size = affgrasp.voxelize(points)
    sizes, starts = affgrasp.sliding_windows()
    windows, empty = affgrasp.extract_windows(grid)
    pick = int(np.flatnonzero((sizes == 25) & ~empty)[4])
    fig = plt.figure(figsize=(16, 4.4))
    ax = fig.add_subplot(1, 4, 1, projection="3d")
    draw_mesh(ax, v, f, labels)
    set_box(ax, np.abs(v).max())
    ax.set_title("1. mesh with part labels")
    ax = fig.add_subplot(1, 4, 2, projection="3d")
    sub = points[::6]
    ax.scatter(*sub.T, s=0.3, c=[COLOURS[l] for l in labels[faces[::6]]])
    set_box(ax, np.abs(v).max())
    ax.set_title("2. dense cloud O (30 000 points)")
    ax = fig.add_subplot(1, 4, 3, projection="3d")
    ax.voxels(grid.astype(bool), facecolors="#17a58988", edgecolor="#0b5345", linewidth=0.1)
    s, o = int(sizes[pick]), starts[pick]
    box = np.zeros_like(grid, dtype=bool)
    box[o[0]:o[0] + s, o[1]:o[1] + s, o[2]:o[2] + s] = True
    ax.voxels(box & (grid == 0), facecolors="#ff000010", edgecolor="none")
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(f"3. VOXELIZE: {int(grid.sum())} voxels of 50³")
    ax = fig.add_subplot(1, 4, 4, projection="3d")
    ax.voxels(windows[pick].astype(bool), facecolors="#3366cc88", edgecolor="#1a3366", linewidth=0.1)
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(f"4. a λ={s} window, rescaled to 50³")
    fig.savefig(HERE / "pipeline.png", dpi=80, bbox_inches="tight")


if __name__ == "__main__":
    nominal_frames()
    pipeline()
