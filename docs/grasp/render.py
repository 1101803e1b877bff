#!/usr/bin/env python3
"""Renders a grasp from an `affgrasp grasp --log` MCAP file as a PNG (the picture in the README).

    cargo run --release -- grasp assets/examples/mug.ply --task pour --log out/mug.mcap
    python docs/grasp/render.py out/mug.mcap docs/grasp/mug_pour.png

Needs numpy, matplotlib and mcap. Draws what the log holds: the observed points coloured by
A_t of the task (afforded: orange, not: blue), the planned hand's link boxes placed by their
/tf frames, the three contacts with their normals, and the approach direction a.
"""

from __future__ import annotations

import base64
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mcap.reader import make_reader  # noqa: E402


def quat_matrix(q: dict) -> np.ndarray:
    x, y, z, w = q["x"], q["y"], q["z"], q["w"]
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def pose(p: dict) -> tuple[np.ndarray, np.ndarray]:
    t = p.get("position") or p.get("translation")
    return quat_matrix(p.get("orientation") or p.get("rotation")), np.array([t["x"], t["y"], t["z"]])


def points(msg: dict) -> dict[str, np.ndarray]:
    raw = np.frombuffer(base64.b64decode(msg["data"]), dtype=np.float32)
    stride = msg["point_stride"] // 4
    table = raw.reshape(-1, stride)
    return {f["name"]: table[:, f["offset"] // 4] for f in msg["fields"]}


def main(log: str, out: str) -> None:
    first: dict[str, dict] = {}
    frames: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    with open(log, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages():
            msg = json.loads(message.data)
            if channel.topic == "/tf":
                # The planned hand: the first transform of each link (the settling frames come later, under sim/).
                for t in msg["transforms"]:
                    if t["parent_frame_id"] == "object" and not t["child_frame_id"].startswith("sim/"):
                        frames.setdefault(t["child_frame_id"], pose({"translation": t["translation"], "rotation": t["rotation"]}))
            else:
                first.setdefault(channel.topic, msg)
    cloud = points(first["/object/points"])
    xyz = np.stack([cloud["x"], cloud["y"], cloud["z"]], 1)
    afforded = cloud["afforded"] > 0.5
    fig = plt.figure(figsize=(7, 6), dpi=110)
    ax = fig.add_subplot(projection="3d")
    keep = np.arange(len(xyz)) % max(1, len(xyz) // 6000) == 0
    ax.scatter(*xyz[keep & ~afforded].T, s=1, c="#4a7bd0", alpha=0.5, label="not afforded")
    ax.scatter(*xyz[keep & afforded].T, s=1, c="#f08c28", alpha=0.6, label="A_t: afforded")
    for entity in first.get("/hand/links", {}).get("entities", []):
        if entity["frame_id"] not in frames:
            continue
        r_link, t_link = frames[entity["frame_id"]]
        for cube in entity["cubes"]:
            r_c, t_c = pose(cube["pose"])
            size = np.array([cube["size"][k] for k in "xyz"]) / 2
            corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * size
            world = (r_link @ (r_c @ corners.T + t_c[:, None]) + t_link[:, None]).T
            for i in range(8):
                for j in range(i + 1, 8):
                    if bin(i ^ j).count("1") == 1:
                        ax.plot(*world[[i, j]].T, color="#555555", lw=0.8)
    for arrow in first.get("/grasp/contacts", {}).get("entities", [{}])[0].get("arrows", []):
        r, t = pose(arrow["pose"])
        d = r @ np.array([arrow["shaft_length"], 0, 0])
        ax.quiver(*t, *d, color="#10b030", lw=2)
        ax.scatter(*t, s=30, c="#10b030")
    approach = first.get("/constraints/approach", {}).get("entities", [{}])[0].get("arrows", [])
    if approach:
        r, t = pose(approach[0]["pose"])
        ax.quiver(*t, *(r @ np.array([approach[0]["shaft_length"], 0, 0])), color="#d02020", lw=2, label="approach a")
    lo, hi = xyz.min(0), xyz.max(0)
    centre, half = (lo + hi) / 2, (hi - lo).max() * 0.9
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    c = first["/detect/classification"]
    ax.set_title(f"{c['class']} at {c['orientation_deg']:.0f}°: planned SDH grasp", fontsize=10)
    ax.legend(loc="upper left", fontsize=8, markerscale=6)
    ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.set_zlabel("z (m)")
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: render.py LOG.mcap OUT.png")
    main(sys.argv[1], sys.argv[2])
