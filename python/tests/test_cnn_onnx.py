"""The Rust CNN engine (``affgrasp.CnnModel``) against ONNX Runtime on the same ONNX files.

The ONNX files are the random-weight fixtures written by
``crates/affgrasp-cnn/tests/fixtures/make_fixtures.py`` (both pooling roundings, one network of
the paper's full size) and the trained networks in ``assets/weights/``. Inputs are made here: random grids and surface-like grids (shells and, when
the voxeliser is available, sliding windows of a real object).
"""

from pathlib import Path

import numpy as np
import pytest

import affgrasp

import onnxruntime as ort

FIXTURES = Path(__file__).resolve().parents[2] / "crates" / "affgrasp-cnn" / "tests" / "fixtures"
MESHES = Path(__file__).resolve().parents[3] / "shared" / "meshes"
WEIGHTS = Path(__file__).resolve().parents[2] / "assets" / "weights"
TOLERANCE = 1e-5

# (fixture, pooling rounding) — both roundings, AFF-CNN and CO-CNN, reduced and paper-size channels.
MODELS = [
    ("tiny_aff_ceil", "ceil"),
    ("tiny_co_floor", "floor"),
    ("reduced_aff_floor", "floor"),
    ("reduced_co_ceil", "ceil"),
    ("paper_aff_ceil", "ceil"),
]


def onnx_grid_size(session):
    return session.get_inputs()[0].shape[2]


def shells(n, count, seed):
    """Sphere and ellipsoid shells one voxel thick at random centres: surface-like inputs."""
    rng = np.random.default_rng(seed)
    c = np.arange(n, dtype=np.float64)
    x, y, z = np.meshgrid(c, c, c, indexing="ij")
    out = []
    for _ in range(count):
        centre = rng.uniform(0.2 * n, 0.8 * n, 3)
        axes = rng.uniform(0.2 * n, 0.5 * n, 3)
        r = np.sqrt(((x - centre[0]) / axes[0]) ** 2 + ((y - centre[1]) / axes[1]) ** 2 + ((z - centre[2]) / axes[2]) ** 2)
        out.append((np.abs(r - 1.0) * axes.min() < 0.5).astype(np.uint8))
    return np.stack(out)


def random_grids(n, count, seed):
    rng = np.random.default_rng(seed)
    densities = rng.choice([0.0, 0.01, 0.05, 0.3], count)
    return np.stack([(rng.random((n, n, n)) < d).astype(np.uint8) for d in densities])


def object_windows(count):
    """Non-empty sliding windows of a real mesh, voxelised by affgrasp (None if unavailable)."""
    if not MESHES.is_dir() or not hasattr(affgrasp, "extract_windows"):
        return None
    mesh = sorted(MESHES.glob("mug/*.obj")) or sorted(MESHES.glob("*/*.obj"))
    v, f = affgrasp.load_mesh(mesh[0])
    points, _, _ = affgrasp.sample_surface(v, f, 20000, seed=3)
    grid, _, _ = affgrasp.voxelize(points)
    windows, empty = affgrasp.extract_windows(grid)
    return windows[~empty][:count]


def check(model, session, grids):
    ours = model.forward(grids)
    theirs = session.run(None, {session.get_inputs()[0].name: grids[:, None].astype(np.float32)})
    names = [o.name for o in session.get_outputs()]
    assert sorted(ours) == sorted(names)
    for name, expected in zip(names, theirs):
        got = np.asarray(ours[name])
        assert got.shape == expected.shape and got.dtype == np.float32
        diff = float(np.abs(got - expected).max())
        assert diff <= TOLERANCE, f"{name}: max |Δ| = {diff:.3g}"


@pytest.mark.parametrize("name,rounding", MODELS)
def test_random_and_surface_grids_match_onnxruntime(name, rounding):
    path = FIXTURES / f"{name}.onnx"
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    model = affgrasp.CnnModel.load(str(path))
    n = onnx_grid_size(session)
    count = 2 if name.startswith("paper") else 6
    check(model, session, random_grids(n, count, seed=len(name)))
    check(model, session, shells(n, count, seed=len(name) + 1))


@pytest.mark.parametrize("name", ["reduced_co_ceil", "paper_aff_ceil"])
def test_windows_of_a_real_object_match_onnxruntime(name):
    windows = object_windows(3)
    if windows is None or len(windows) == 0:
        pytest.skip("no meshes or no voxeliser here")
    path = FIXTURES / f"{name}.onnx"
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    check(affgrasp.CnnModel.load(str(path)), session, windows)


@pytest.mark.parametrize("name", ["aff_cnn", "co_cnn", "co_cnn_full", "co_cnn_partial"])
def test_shipped_weights_from_their_cards_match_their_onnx_export_in_onnxruntime(name):
    """The trained networks as the pipeline loads them (card + safetensors) against the ONNX file
    PyTorch exported beside them, on windows of a real object."""
    windows = object_windows(4)
    if windows is None or len(windows) == 0:
        pytest.skip("no meshes or no voxeliser here")
    session = ort.InferenceSession(str(WEIGHTS / f"{name}.onnx"), providers=["CPUExecutionProvider"])
    check(affgrasp.CnnModel.load(str(WEIGHTS / f"{name}.json")), session, windows)


@pytest.mark.parametrize("name", ["tiny_aff_ceil", "reduced_co_ceil"])
def test_card_and_onnx_files_give_the_same_model(name):
    from_card = affgrasp.CnnModel.load(str(FIXTURES / f"{name}.json"))
    from_onnx = affgrasp.CnnModel.load(str(FIXTURES / f"{name}.onnx"))
    n = onnx_grid_size(ort.InferenceSession(str(FIXTURES / f"{name}.onnx"), providers=["CPUExecutionProvider"]))
    grids = shells(n, 3, seed=7)
    a, b = from_card.forward(grids), from_onnx.forward(grids)
    for head in a:
        assert np.array_equal(a[head], b[head])


def test_non_binary_grid_is_refused():
    model = affgrasp.CnnModel.load(str(FIXTURES / "tiny_aff_ceil.onnx"))
    grids = np.zeros((2, 16, 16, 16), np.uint8)
    grids[1, 3, 4, 5] = 7
    with pytest.raises(ValueError, match="binary"):
        model.forward(grids)
