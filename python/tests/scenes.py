"""Scenes the Python tests share."""

import pathlib

import numpy as np

import affgrasp

ASSETS = pathlib.Path(__file__).resolve().parents[2] / "assets"


def can_on_table():
    """The bundled can resting at (0.55, 0.05) on the table z = 0, the half of its surface that
    faces a camera at (0.2, 0.05, 0.45), and the table around it (5 mm grid, none under the can)."""
    vertices, faces = affgrasp.load_mesh(ASSETS / "examples" / "can.ply")
    points, normals, _ = affgrasp.sample_surface(vertices, faces, 20000, seed=0)
    lo, hi = points.min(axis=0), points.max(axis=0)
    points = points - [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]] + [0.55, 0.05, 0.0]
    camera = np.array([0.2, 0.05, 0.45])
    seen = points[((camera - points) * normals).sum(axis=1) > 0]
    radius = (hi[0] - lo[0]) / 2
    xs, ys = np.meshgrid(np.arange(0.2, 0.9, 0.005), np.arange(-0.3, 0.4, 0.005))
    table = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)])
    table = table[np.hypot(table[:, 0] - 0.55, table[:, 1] - 0.05) > radius]
    # The object is what stands at least 5 mm above the table, and below that down to 2 mm what
    # lies inside its footprint (docs/sensor.md): here every seen point 2 mm up or more.
    return np.vstack([table, seen]), camera, int((seen[:, 2] >= 0.002).sum())
