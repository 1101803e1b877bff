#!/usr/bin/env python3
"""Renders affgrasp-synth objects (and the real reference meshes) coloured by affordance.

    cargo run -p affgrasp-synth --example gallery -- target/synth-gallery 6
    python3 docs/gallery/render_gallery.py --synth target/synth-gallery --out docs/gallery/gallery.png
    python3 docs/gallery/render_gallery.py --real ../shared/meshes --out docs/gallery/real.png

Synthetic OBJs carry one `usemtl aff_<id>` group per affordance label. Real meshes are read
from `manifest.json`: the OBJ gives the geometry, the PLY beside it a per-vertex `label`
(a face takes its vertices' majority label); they are turned back by `rotation_deg_about_z`
into the nominal frame so both pictures show the same pose. Needs numpy and matplotlib.
"""

import argparse
import collections
import json
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

CLASSES = ["bottle", "can", "hammer", "knife", "mug", "pan", "pen", "screwdriver", "spoon", "wine_glass"]
LABELS = {0: "none", 1: "cut", 2: "poke", 3: "pound", 4: "pour", 5: "support"}
COLOURS = {
    0: (0.62, 0.62, 0.62),
    1: (0.86, 0.16, 0.16),
    2: (0.98, 0.6, 0.1),
    3: (0.2, 0.38, 0.85),
    4: (0.1, 0.7, 0.65),
    5: (0.75, 0.2, 0.75),
}
LIGHT = np.array([0.35, -0.5, 0.8]) / np.linalg.norm([0.35, -0.5, 0.8])


def read_synth_obj(path):
    vertices, faces, labels = [], [], []
    label = 0
    for line in path.read_text().splitlines():
        if line.startswith("v "):
            vertices.append([float(t) for t in line.split()[1:4]])
        elif line.startswith("usemtl aff_"):
            label = int(line.split("_")[-1])
        elif line.startswith("f "):
            faces.append([int(t.split("/")[0]) - 1 for t in line.split()[1:4]])
            labels.append(label)
    return np.array(vertices), np.array(faces), np.array(labels)


def read_real(meshes, entry):
    vertices, faces = [], []
    for line in (meshes / entry["file"]).read_text().splitlines():
        if line.startswith("v "):
            vertices.append([float(t) for t in line.split()[1:4]])
        elif line.startswith("f "):
            faces.append([int(t.split("/")[0]) - 1 for t in line.split()[1:4]])
    ply = (meshes / entry["labels"]).read_text().splitlines()
    count = next(int(l.split()[2]) for l in ply if l.startswith("element vertex"))
    start = ply.index("end_header") + 1
    vertex_labels = np.array([int(l.split()[3]) for l in ply[start : start + count]])
    faces = np.array(faces)
    face_labels = np.array([collections.Counter(vertex_labels[f]).most_common(1)[0][0] for f in faces])
    a = -math.radians(entry["rotation_deg_about_z"])
    rot = np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]])
    return np.array(vertices) @ rot.T, faces, face_labels


def draw(ax, vertices, faces, labels, title):
    tris = vertices[faces]
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-20)
    shade = 0.35 + 0.65 * np.abs(normals @ LIGHT)
    colours = np.array([COLOURS[int(l)] for l in labels]) * shade[:, None]
    ax.add_collection3d(Poly3DCollection(tris, facecolors=np.clip(colours, 0, 1), edgecolors="none"))
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=28, azim=-58)
    ax.set_axis_off()
    ext = hi - lo
    ax.set_title(f"{title}\n{ext[0]*100:.1f}×{ext[1]*100:.1f}×{ext[2]*100:.1f} cm", fontsize=7)


def legend(fig):
    handles = [Patch(color=COLOURS[i], label=LABELS[i]) for i in sorted(LABELS)]
    fig.legend(handles=handles, loc="lower center", ncol=6, fontsize=8, frameon=False)


def render_synth(directory, out, per_class):
    fig = plt.figure(figsize=(2.0 * per_class, 1.9 * len(CLASSES)))
    for row, name in enumerate(CLASSES):
        for col in range(per_class):
            path = directory / f"{name}_{col}.obj"
            ax = fig.add_subplot(len(CLASSES), per_class, row * per_class + col + 1, projection="3d")
            draw(ax, *read_synth_obj(path), f"{name} seed {col}")
    fig.suptitle("affgrasp-synth: generated objects coloured by part affordance (x right, y back, z up)", fontsize=9, y=0.998)
    legend(fig)
    fig.subplots_adjust(left=0, right=1, top=0.975, bottom=0.025, wspace=0, hspace=0.25)
    fig.savefig(out, dpi=110)


def render_real(meshes, out):
    manifest = json.loads((meshes / "manifest.json").read_text())
    entries = {e["class"]: e for e in manifest["meshes"]}
    fig = plt.figure(figsize=(10, 4.6))
    for i, name in enumerate(CLASSES):
        ax = fig.add_subplot(2, 5, i + 1, projection="3d")
        draw(ax, *read_real(meshes, entries[name]), name)
    fig.suptitle(
        "Real meshes in the nominal frame, coloured by part label — YCB / GSO / Sketchfab, see shared/meshes/SOURCES.md",
        fontsize=8,
    )
    legend(fig)
    fig.subplots_adjust(left=0, right=1, top=0.9, bottom=0.06, wspace=0, hspace=0.25)
    fig.savefig(out, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--synth", type=pathlib.Path, help="directory written by the gallery example")
    parser.add_argument("--per-class", type=int, default=6)
    parser.add_argument("--real", type=pathlib.Path, help="shared/meshes directory (with manifest.json)")
    parser.add_argument("--out", type=pathlib.Path, required=True)
    args = parser.parse_args()
    if args.synth:
        render_synth(args.synth, args.out, args.per_class)
    elif args.real:
        render_real(args.real, args.out)
    else:
        parser.error("give --synth or --real")


if __name__ == "__main__":
    main()
