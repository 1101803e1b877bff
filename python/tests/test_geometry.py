"""The geometry and voxel functions on numpy arrays, and their errors."""

from pathlib import Path

import numpy as np
import pytest

import affgrasp

SHARED = Path(__file__).resolve().parents[3] / "shared" / "meshes"


def box(hx=0.05, hy=0.03, hz=0.02):
    v = np.array([[sx * hx, sy * hy, sz * hz] for sz in (-1, 1) for sy in (-1, 1) for sx in (-1, 1)], dtype=np.float64)
    f = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                  [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]], dtype=np.int64)
    return v, f


def test_sample_voxelize_and_get_voxel_agree():
    v, f = box()
    points, normals, faces = affgrasp.sample_surface(v, f, 5000, seed=1)
    assert points.shape == (5000, 3) and normals.shape == (5000, 3) and faces.shape == (5000,)
    grid, origin, size = affgrasp.voxelize(points)
    assert grid.shape == (50, 50, 50) and grid.dtype == np.uint8
    assert size == pytest.approx(0.1 / 50)
    idx = affgrasp.voxel_of(points, origin, size)
    assert (idx >= 0).all()
    assert grid[idx[:, 0], idx[:, 1], idx[:, 2]].all(), "every point's voxel is occupied"


def test_partial_view_sees_one_side():
    v, f = box()
    points, normals, faces, camera = affgrasp.partial_view(v, f, [0, 0, 1], resolution=64)
    assert len(points) > 100
    assert np.allclose(points[:, 2], 0.02, atol=1e-6), "from above only the top face is visible"
    assert (normals @ np.array([0, 0, 1.0]) > 0.99).all()
    assert camera[2] > 0.02


def test_windows_enumeration_and_extraction():
    sizes, starts = affgrasp.sliding_windows()
    assert len(sizes) == 240 and starts.shape == (240, 3)
    assert sorted(set(sizes.tolist())) == [15, 20, 25, 30, 35, 40]
    grid = np.zeros((50, 50, 50), dtype=np.uint8)
    grid[0, 0, 0] = 1
    windows, empty = affgrasp.extract_windows(grid)
    assert windows.shape == (240, 50, 50, 50)
    holds_origin = (starts == 0).all(axis=1)
    assert (~empty == holds_origin).all()


def test_window_labels_are_the_majority_of_occupied_voxels():
    rng = np.random.default_rng(7)
    grid = (rng.random((50, 50, 50)) < 0.02).astype(np.uint8)
    grid[:20, :20, :20] = 0  # windows at the origin corner are empty
    labels = rng.integers(0, 6, size=(50, 50, 50), dtype=np.uint8)
    labels[30:, :, :] = 3  # a region where one label dominates
    sizes, starts = affgrasp.sliding_windows()
    ids = affgrasp.window_labels(grid, labels)
    assert ids.shape == (240,) and ids.dtype == np.int64
    for i, (size, start) in enumerate(zip(sizes, starts)):
        x, y, z = (slice(s, s + size) for s in start)
        inside = labels[x, y, z][grid[x, y, z] > 0]
        expected = -1 if inside.size == 0 else int(np.argmax(np.bincount(inside, minlength=6)))  # ties: lower id
        assert ids[i] == expected, (i, size, start)
    assert (ids == -1).any() and (ids == 3).any()
    with pytest.raises(affgrasp.VoxelGridError, match="labels must have shape"):
        affgrasp.window_labels(grid, labels[:10])


def test_errors_are_python_exceptions_with_clear_messages(tmp_path):
    with pytest.raises(affgrasp.GeometryInputError, match="empty or too small"):
        affgrasp.voxelize(np.zeros((0, 3)))
    with pytest.raises(affgrasp.GeometryInputError, match="non-finite"):
        affgrasp.voxelize(np.array([[0, 0, 0], [np.nan, 1, 1]], dtype=np.float64))
    with pytest.raises(affgrasp.GeometryInputError, match="N×3"):
        affgrasp.voxelize(np.zeros((4, 2)))
    with pytest.raises(FileNotFoundError):
        affgrasp.load_mesh(tmp_path / "missing.obj")
    bad = tmp_path / "bad.stl"
    bad.write_bytes(b"\0" * 80 + (5).to_bytes(4, "little"))
    with pytest.raises(affgrasp.GeometryInputError, match="truncated"):
        affgrasp.load_mesh(bad)
    with pytest.raises(affgrasp.VoxelGridError):
        affgrasp.extract_windows(np.zeros((10, 10, 10), dtype=np.uint8))
    assert issubclass(affgrasp.AffgraspError, ValueError)


@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/meshes not present")
def test_real_meshes_load_and_voxelize():
    for obj in sorted(SHARED.glob("*/*.obj")):
        v, f = affgrasp.load_mesh(obj)
        points, _, _ = affgrasp.sample_surface(v, f, 20000)
        grid, _, _ = affgrasp.voxelize(points)
        assert grid.sum() > 200, obj.name
