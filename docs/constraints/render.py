"""Renders docs/constraints/<class>.png: a simple outline of each class in its nominal frame with
the nominal approach direction a_n(c, t) of every task it affords (the direction the hand moves).

Run from the repository root: python docs/constraints/render.py
The directions are copied from crates/affgrasp-constraints/src/approach.rs (test-covered there).
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

OUT = Path(__file__).resolve().parent
X, Y, Z = np.eye(3)

# class -> list of (task, a_n, point on the object the arrow ends at)
APPROACH = {
    "bottle": [("pour", X, (-0.035, 0, 0.0))],
    "can": [("pour", X, (-0.033, 0, 0.0))],
    "wine_glass": [("pour", X, (-0.04, 0, 0.05))],
    "mug": [("pour", X, (-0.04, 0, 0.0))],
    "pan": [("support", -Z, (0.2, 0, 0.02))],
    "hammer": [("pound", -Z, (-0.08, 0, 0.012))],
    "knife": [("cut", -Z, (-0.06, 0, 0.01)), ("pound", -Z, (-0.06, 0, 0.01))],
    "pen": [("poke", -Y, (-0.02, 0.006, 0))],
    "screwdriver": [("poke", -Y, (-0.06, 0.015, 0)), ("pound", -Y, (-0.06, 0.015, 0))],
    "spoon": [("poke", -Y, (-0.06, 0.008, 0)), ("support", -Y, (-0.06, 0.008, 0))],
}


def cylinder(ax, r, z0, z1, axis="z", x0=0.0, color="0.4"):
    t = np.linspace(0, 2 * np.pi, 40)
    for z in (z0, z1):
        if axis == "z":
            ax.plot(x0 + r * np.cos(t), r * np.sin(t), np.full_like(t, z), color=color, lw=1)
        else:
            ax.plot(np.full_like(t, z), r * np.cos(t), r * np.sin(t), color=color, lw=1)
    for a in np.linspace(0, 2 * np.pi, 9)[:-1]:
        if axis == "z":
            ax.plot([x0 + r * np.cos(a)] * 2, [r * np.sin(a)] * 2, [z0, z1], color=color, lw=0.6)
        else:
            ax.plot([z0, z1], [r * np.cos(a)] * 2, [r * np.sin(a)] * 2, color=color, lw=0.6)


def box(ax, lo, hi, color="0.4"):
    lo, hi = np.array(lo), np.array(hi)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    for i in range(8):
        for j in range(i + 1, 8):
            if np.sum(corners[i] != corners[j]) == 1:
                ax.plot(*zip(corners[i], corners[j]), color=color, lw=1)


def outline(ax, name):
    if name == "bottle":
        cylinder(ax, 0.035, -0.12, 0.06)
        cylinder(ax, 0.013, 0.09, 0.12)
        ax.plot([0.035, 0.013], [0, 0], [0.06, 0.09], color="0.4")
        ax.plot([-0.035, -0.013], [0, 0], [0.06, 0.09], color="0.4")
    elif name == "can":
        cylinder(ax, 0.033, -0.06, 0.06)
    elif name == "wine_glass":
        cylinder(ax, 0.04, 0.0, 0.09)
        ax.plot([0, 0], [0, 0], [-0.09, 0.0], color="0.4", lw=2)
        cylinder(ax, 0.035, -0.09, -0.088)
    elif name == "mug":
        cylinder(ax, 0.04, -0.05, 0.05)
        t = np.linspace(-np.pi / 2, np.pi / 2, 30)
        ax.plot(0.04 + 0.03 * np.cos(t), 0 * t, 0.03 * np.sin(t), color="0.4", lw=2)
    elif name == "pan":
        cylinder(ax, 0.12, -0.02, 0.02, x0=-0.05)
        box(ax, (0.07, -0.012, 0.005), (0.27, 0.012, 0.02))
    elif name == "hammer":
        box(ax, (-0.16, -0.012, -0.012), (0.1, 0.012, 0.012))
        box(ax, (0.09, -0.06, -0.015), (0.13, 0.06, 0.015))
        ax.text(0.11, 0.07, 0.0, "face +y", fontsize=7)
    elif name == "knife":
        box(ax, (-0.12, -0.012, -0.008), (0.0, 0.012, 0.008))
        box(ax, (0.0, -0.015, -0.001), (0.14, 0.012, 0.001))
        ax.text(0.07, -0.05, 0.0, "edge -y", fontsize=7)
    elif name == "pen":
        cylinder(ax, 0.006, -0.07, 0.06, axis="x")
        ax.plot([0.06, 0.075], [0, 0], [0, 0], color="0.4", lw=2)
    elif name == "screwdriver":
        cylinder(ax, 0.015, -0.12, -0.02, axis="x")
        cylinder(ax, 0.003, -0.02, 0.1, axis="x")
    elif name == "spoon":
        box(ax, (-0.12, -0.008, -0.002), (0.04, 0.008, 0.002))
        t = np.linspace(0, 2 * np.pi, 40)
        ax.plot(0.08 + 0.04 * np.cos(t), 0.025 * np.sin(t), 0 * t, color="0.4", lw=1)


def render(name, entries):
    fig = plt.figure(figsize=(3.2 * len(entries), 3.2))
    for k, (task, a, target) in enumerate(entries):
        ax = fig.add_subplot(1, len(entries), k + 1, projection="3d")
        outline(ax, name)
        target = np.array(target)
        start = target - 0.1 * a
        ax.quiver(*start, *(0.1 * a), color="magenta", lw=2.5, arrow_length_ratio=0.3)
        label = {tuple(X): "+x", tuple(-X): "-x", tuple(Y): "+y", tuple(-Y): "-y", tuple(Z): "+z", tuple(-Z): "-z"}
        ax.set_title(f"{name}, {task}: a_n = {label[tuple(a)]}", fontsize=9)
        ax.set_xlim(-0.15, 0.15)
        ax.set_ylim(-0.15, 0.15)
        ax.set_zlim(-0.15, 0.15)
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
        ax.tick_params(labelsize=5)
        ax.view_init(elev=25, azim=-60)
    fig.tight_layout()
    fig.savefig(OUT / f"{name}.png", dpi=90)
    plt.close(fig)


if __name__ == "__main__":
    for name, entries in APPROACH.items():
        render(name, entries)
