"""How far the centre of a slice's fitted section lies from the truth, on the arc a camera sees.

Reproduces the simulation quoted in docs/sensor.md ("Geometric section fits"): 300 points drawn
uniformly over an arc facing the camera, 0.5 mm of Gaussian noise on each coordinate, 50 draws
per row, the section turned at random. Compares Fitzgibbon's direct ellipse (in Halir and
Flusser's form, as crates/affgrasp-pipeline/src/ellipse_fit.rs starts with) against that
ellipse refined by Levenberg-Marquardt on the points' Sampson distances (as it is shipped).

Needs numpy only:  python docs/sensor/section_fit_bias.py
"""

import numpy as np


def direct_ellipse(points):
    """Fitzgibbon's ellipse as (centre, semi-axes, turn), in the points' coordinates."""
    origin = points.mean(axis=0)
    scale = np.sqrt(((points - origin) ** 2).sum(axis=1).mean())
    x, y = ((points - origin) / scale).T
    quadratic = np.stack([x * x, x * y, y * y], axis=1)
    linear = np.stack([x, y, np.ones_like(x)], axis=1)
    s1, s2, s3 = quadratic.T @ quadratic, quadratic.T @ linear, linear.T @ linear
    t = -np.linalg.solve(s3, s2.T)
    m = s1 + s2 @ t
    reduced = np.array([m[2] / 2, -m[1], m[0] / 2])
    _, vectors = np.linalg.eig(reduced)
    vectors = np.real(vectors)
    k = next(i for i in range(3) if 4 * vectors[0, i] * vectors[2, i] - vectors[1, i] ** 2 > 0)
    a, b, c = vectors[:, k]
    d, e, f = t @ vectors[:, k]
    centre = np.linalg.solve([[2 * a, b], [b, 2 * c]], [-d, -e])
    at_centre = a * centre[0] ** 2 + b * centre[0] * centre[1] + c * centre[1] ** 2 + d * centre[0] + e * centre[1] + f
    eigenvalues, eigenvectors = np.linalg.eigh([[a, b / 2], [b / 2, c]])
    semi_axes = np.sqrt(-at_centre / eigenvalues) * scale
    turn = np.arctan2(eigenvectors[1, 0], eigenvectors[0, 0])
    return np.array([*(origin + centre * scale), *semi_axes, turn])


def sampson(ellipse, points):
    cx, cy, a, b, turn = ellipse
    dx, dy = points[:, 0] - cx, points[:, 1] - cy
    u = np.cos(turn) * dx + np.sin(turn) * dy
    v = -np.sin(turn) * dx + np.cos(turn) * dy
    value = u * u / a**2 + v * v / b**2 - 1
    gradient = 2 * np.sqrt(u * u / a**4 + v * v / b**4)
    return value / gradient


def refined(ellipse, points, iterations=40):
    damping, residual = 1e-3, sampson(ellipse, points)
    cost = residual @ residual
    for _ in range(iterations):
        jacobian = np.empty((len(points), 5))
        for k in range(5):
            step = np.zeros(5)
            step[k] = 1e-6 * max(abs(ellipse[k]), 0.01)
            jacobian[:, k] = (sampson(ellipse + step, points) - sampson(ellipse - step, points)) / (2 * step[k])
        normal, gradient = jacobian.T @ jacobian, jacobian.T @ residual
        while damping < 1e10:
            candidate = ellipse + np.linalg.solve(normal + damping * np.diag(np.diag(normal)), -gradient)
            candidate_residual = sampson(candidate, points)
            if candidate_residual @ candidate_residual < cost:
                ellipse, residual, cost, damping = candidate, candidate_residual, candidate_residual @ candidate_residual, damping / 3
                break
            damping *= 4
        else:
            break
    return ellipse


def main():
    rng = np.random.default_rng(0)
    print("section (mm)   arc   direct: median / p90 mm   refined: median / p90 mm")
    for semi_axes in [(0.033, 0.033), (0.0475, 0.029)]:
        for arc_deg in [120, 150, 180]:
            direct, better = [], []
            for _ in range(50):
                turn = rng.uniform(0, np.pi)
                angles = np.pi + np.deg2rad(rng.uniform(-arc_deg / 2, arc_deg / 2, 300))
                own = np.stack([semi_axes[0] * np.cos(angles), semi_axes[1] * np.sin(angles)], axis=1)
                rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
                points = own @ rotation.T + rng.normal(0, 0.0005, own.shape)
                start = direct_ellipse(points)
                direct.append(np.linalg.norm(start[:2]) * 1e3)
                better.append(np.linalg.norm(refined(start, points)[:2]) * 1e3)
            size = f"{2e3 * semi_axes[0]:.0f} x {2e3 * semi_axes[1]:.0f}"
            print(
                f"{size:12}  {arc_deg:4}°   {np.median(direct):5.1f} / {np.percentile(direct, 90):5.1f}"
                f"               {np.median(better):5.1f} / {np.percentile(better, 90):5.1f}"
            )


if __name__ == "__main__":
    main()
