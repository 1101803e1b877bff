"""affgrasp.ferrari_canny against scipy's qhull on the same wrenches, and its speed.

The wrenches are rebuilt here in numpy with the crate's conventions (docs/quality.md): outward
normals in, force direction n = -normal, tangent basis t1 = +z projected on the tangent plane
(+x when n is within 1e-6 of +-z), t2 = n x t1, edges f_j = n + mu (cos th_j t1 + sin th_j t2),
wrench (f, s (p - c) x f). The hull's `equations` are [normal, offset] with normal.x + offset <= 0
inside, so eps = min(-offset) when the origin is inside. A set that is not full-dimensional
(qhull refuses it) is not force closure, like an origin outside the hull: eps <= 0.
"""

import time

import numpy as np
import pytest

import affgrasp
import scipy.spatial as scipy_spatial

SEED = 20240611
GRASPS = 1200
INSIDE = 1e-9  # qhull offsets below this count as the origin on the boundary


def tangent_basis(n):
    ref = np.array([0.0, 0.0, 1.0])
    if np.linalg.norm(np.cross(n, ref)) <= 1e-6:
        ref = np.array([1.0, 0.0, 0.0])
    t1 = ref - n * n.dot(ref)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def wrenches(points, normals, mu, edges, torque_scale, center):
    rows = []
    for p, outward in zip(points, normals):
        n = -outward
        t1, t2 = tangent_basis(n)
        for j in range(edges):
            th = 2.0 * np.pi * j / edges
            f = n + mu * (np.cos(th) * t1 + np.sin(th) * t2)
            rows.append(np.concatenate([f, torque_scale * np.cross(p - center, f)]))
    return np.array(rows)


def scipy_epsilon(w):
    """eps > 0 from qhull when the origin is strictly inside, else None (not force closure)."""
    try:
        hull = scipy_spatial.ConvexHull(w)
    except scipy_spatial.QhullError:
        return None
    eps = float(np.min(-hull.equations[:, -1]))
    return eps if eps > INSIDE else None


def surface_point(rng, shape, dims):
    """A point and its outward unit normal on an ellipsoid, a box or a z-cylinder."""
    if shape == "ellipsoid":
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        p, n = dims * d, d / dims
    elif shape == "box":
        axis, sign = rng.integers(3), rng.choice([-1.0, 1.0])
        p = rng.uniform(-dims, dims)
        p[axis] = sign * dims[axis]
        n = np.zeros(3)
        n[axis] = sign
    else:
        r, h = dims[0], dims[2]
        side, caps = 4.0 * np.pi * r * h, 2.0 * np.pi * r * r
        a = rng.uniform(0.0, 2.0 * np.pi)
        if rng.uniform() < side / (side + caps):
            p = np.array([r * np.cos(a), r * np.sin(a), rng.uniform(-h, h)])
            n = np.array([np.cos(a), np.sin(a), 0.0])
        else:
            rr, sign = r * np.sqrt(rng.uniform()), rng.choice([-1.0, 1.0])
            p = np.array([rr * np.cos(a), rr * np.sin(a), sign * h])
            n = np.array([0.0, 0.0, sign])
    return p, n / np.linalg.norm(n)


def random_grasps(seed, count):
    rng = np.random.default_rng(seed)
    grasps = []
    for _ in range(count):
        shape = ["ellipsoid", "box", "cylinder"][rng.integers(3)]
        dims = rng.uniform(0.02, 0.15, size=3)
        m = int(rng.integers(3, 5))
        pts, nrm = zip(*[surface_point(rng, shape, dims) for _ in range(m)])
        radius = {"ellipsoid": dims.max(), "box": np.linalg.norm(dims), "cylinder": np.hypot(dims[0], dims[2])}[shape]
        grasps.append(
            dict(
                points=np.array(pts),
                normals=np.array(nrm),
                mu=float(rng.uniform(0.2, 1.0)),
                edges=int(rng.choice([4, 6, 8])),
                torque_scale=float(1.0 / radius),
                center=rng.uniform(-0.2, 0.2, size=3) * dims,
            )
        )
    return grasps


@pytest.fixture(scope="module")
def grasps():
    return random_grasps(SEED, GRASPS)


def ours(g):
    return affgrasp.ferrari_canny(
        g["points"], g["normals"], mu=g["mu"], edges=g["edges"], torque_scale=g["torque_scale"], center=g["center"]
    )


def test_matches_qhull_on_random_grasps(grasps):
    closure = 0
    for i, g in enumerate(grasps):
        ref = scipy_epsilon(wrenches(g["points"], g["normals"], g["mu"], g["edges"], g["torque_scale"], g["center"]))
        eps = ours(g)
        if ref is None:
            assert eps <= 1e-9, f"grasp {i}: ours {eps}, qhull says not force closure"
        else:
            closure += 1
            assert abs(eps - ref) <= 1e-6, f"grasp {i}: ours {eps}, qhull {ref}"
    # both branches must be exercised for the comparison to mean anything
    assert 100 < closure < len(grasps) - 100, f"{closure} force-closure grasps of {len(grasps)}"


def test_reference_vector_and_defaults():
    a = np.deg2rad([0.0, 120.0, 240.0])
    pts = np.stack([np.cos(a), np.sin(a), np.zeros(3)], axis=1)
    # points' mean is the origin and torque scale defaults to 1: the sphere test vector
    assert abs(affgrasp.ferrari_canny(pts, pts) - 0.275925) < 1e-6
    assert abs(affgrasp.ferrari_canny(pts, pts, edges=4) - 0.257904) < 1e-6
    antipodal = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    assert affgrasp.ferrari_canny(antipodal, antipodal) == 0.0


def test_speed_against_scipy(grasps):
    sample = grasps[:300]
    start = time.perf_counter()
    for g in sample:
        ours(g)
    t_ours = (time.perf_counter() - start) / len(sample)
    start = time.perf_counter()
    for g in sample:
        scipy_epsilon(wrenches(g["points"], g["normals"], g["mu"], g["edges"], g["torque_scale"], g["center"]))
    t_scipy = (time.perf_counter() - start) / len(sample)
    ratio = t_scipy / t_ours
    print(f"\nferrari_canny per grasp: ours {t_ours * 1e6:.1f} us, scipy {t_scipy * 1e6:.1f} us, ratio {ratio:.1f}x (target 20x)")
    # The requirement. Measured 39-96x on a heavily loaded 2-core machine, so a noisy
    # CI run keeps a margin.
    assert ratio >= 20.0
