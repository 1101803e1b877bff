#!/usr/bin/env python3
"""Renders docs/robots/robots.png from the link boxes that our Rust forward kinematics writes:

    cargo run -p affgrasp-robot --example dump_link_boxes > docs/robots/link_boxes.json
    python3 docs/robots/render.py
"""
import json
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

HERE = os.path.dirname(os.path.abspath(__file__))
FACES = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]


def colour(link):
    if "distal" in link or "proximal" in link:
        return (0.25, 0.4, 0.8, 0.6)
    if link.startswith("sdh"):
        return (0.6, 0.6, 0.6, 0.6)
    return (0.9, 0.55, 0.1, 0.5)


def draw(ax, boxes, title):
    for b in boxes:
        c = b["corners"]
        ax.add_collection3d(Poly3DCollection([[c[i] for i in f] for f in FACES], facecolor=colour(b["link"]),
                                             edgecolor="k", linewidths=0.3))
    pts = [p for b in boxes for p in b["corners"]]
    lo = [min(p[k] for p in pts) for k in range(3)]
    hi = [max(p[k] for p in pts) for k in range(3)]
    half = max(h - l for l, h in zip(lo, hi)) / 2
    mid = [(l + h) / 2 for l, h in zip(lo, hi)]
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title)


def main():
    with open(os.path.join(HERE, "link_boxes.json")) as f:
        data = json.load(f)
    fig = plt.figure(figsize=(15, 5))
    draw(fig.add_subplot(131, projection="3d"), data["hand_zero"], "SDH, all joints 0 (palm frame)")
    draw(fig.add_subplot(132, projection="3d"), data["hand_tripod"], "SDH, swivel 60°, flexion 0.5/0.6")
    draw(fig.add_subplot(133, projection="3d"), data["arm"], "KR5 + SDH, q = (0, 0.3, 0.6, 0, 0.7, 0)")
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "robots.png"), dpi=110)


if __name__ == "__main__":
    main()
