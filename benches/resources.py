"""Time and peak memory of `affgrasp grasp` on large inputs: a closed cylinder the size of a
drinks can (r 3.3 cm, h 12 cm) tessellated into 0.25 M … 2 M triangles (binary PLY), and clouds
of 0.625 M … 5 M points sampled on it (.npy), each size doubled from the last, so that a linear
cost doubles too. Each run is its own process, timed and measured (peak resident memory) by GNU
time; the grasp document's stage timings say where the time goes.

    cargo build --release
    python benches/resources.py --affgrasp target/release/affgrasp --out docs/reliability/resources.json

Needs numpy; prints a Markdown table (docs/reliability.md). `--table-from FILE` prints the table of
an earlier run's JSON without measuring again."""

import argparse
import json
import pathlib
import subprocess
import tempfile

import numpy as np

RADIUS_M, HEIGHT_M = 0.033, 0.12
MESH_TRIANGLES = [250_000, 500_000, 1_000_000, 2_000_000]
CLOUD_POINTS = [625_000, 1_250_000, 2_500_000, 5_000_000]


def cylinder(triangles):
    """A closed cylinder with about `triangles` triangles: `segs` around, `rings` bands of the
    side (2·segs·rings triangles), two fan caps (2·segs)."""
    segs = int(np.sqrt(triangles * np.pi * RADIUS_M / (2 * HEIGHT_M)))
    rings = max(1, (triangles - 2 * segs) // (2 * segs))
    a = np.linspace(0, 2 * np.pi, segs, endpoint=False)
    z = np.linspace(0, HEIGHT_M, rings + 1)
    ring = np.stack([RADIUS_M * np.cos(a), RADIUS_M * np.sin(a)], axis=1)
    side = np.concatenate([np.column_stack([ring, np.full(segs, zi)]) for zi in z])
    centres = np.array([[0, 0, 0], [0, 0, HEIGHT_M]])
    vertices = np.concatenate([side, centres]).astype(np.float32)
    i = np.arange(segs)
    j = (i + 1) % segs
    faces = []
    for r in range(rings):
        lo, hi = r * segs, (r + 1) * segs
        faces.append(np.column_stack([lo + i, lo + j, hi + j]))
        faces.append(np.column_stack([lo + i, hi + j, hi + i]))
    bottom, top = len(side), len(side) + 1
    faces.append(np.column_stack([np.full(segs, bottom), j, i]))
    faces.append(np.column_stack([np.full(segs, top), rings * segs + i, rings * segs + j]))
    return vertices, np.concatenate(faces).astype(np.uint32)


def write_ply(path, vertices, faces):
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\nproperty list uchar uint vertex_indices\nend_header\n"
    )
    rows = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<u4", 3)])
    rows["n"], rows["v"] = 3, faces
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(vertices.astype("<f4").tobytes())
        f.write(rows.tobytes())


def surface_points(count, seed=0):
    """Points uniform on the cylinder's surface (side and caps by area)."""
    rng = np.random.default_rng(seed)
    side, cap = 2 * np.pi * RADIUS_M * HEIGHT_M, np.pi * RADIUS_M**2
    on_side = rng.random(count) < side / (side + 2 * cap)
    a = rng.random(count) * 2 * np.pi
    r = np.where(on_side, RADIUS_M, RADIUS_M * np.sqrt(rng.random(count)))
    z = np.where(on_side, rng.random(count) * HEIGHT_M, np.where(rng.random(count) < 0.5, 0.0, HEIGHT_M))
    return np.column_stack([r * np.cos(a), r * np.sin(a), z]).astype(np.float32)


def measure(affgrasp, path):
    cmd = ["/usr/bin/time", "-f", "%e %M", affgrasp, "grasp", str(path), "--task", "pour", "--seed", "0", "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    seconds, kib = out.stderr.strip().splitlines()[-1].split()
    doc = json.loads(out.stdout) if out.stdout.strip() else {}
    return {
        "exit_code": out.returncode,
        "seconds": float(seconds),
        "peak_mib": int(kib) / 1024,
        "class": doc.get("class"),
        "found": doc.get("found"),
        "timings_s": doc.get("timings_s"),
        "error": None if out.returncode in (0, 3) else out.stderr.strip().splitlines()[0],
    }


def print_table(rows):
    """The Markdown table: each size against the one before it, and the three slowest stages."""
    print("| input | size | exit | class | time (s) | × previous | peak memory (MiB) | × previous | slowest stages (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    previous = None
    for r in rows:
        same = previous is not None and previous["input"] == r["input"]
        t_ratio = f"{r['seconds'] / previous['seconds']:.2f}" if same else "–"
        m_ratio = f"{r['peak_mib'] / previous['peak_mib']:.2f}" if same else "–"
        stages = sorted(((k, v) for k, v in (r["timings_s"] or {}).items() if k != "total"), key=lambda kv: -kv[1])
        slow = ", ".join(f"{k} {v:.2f}" for k, v in stages[:3]) if stages else (r["error"] or "")
        print(f"| {r['input']} | {r['size']:,} {r['unit']} | {r['exit_code']} | {r['class']} | {r['seconds']:.2f} | {t_ratio} "
              f"| {r['peak_mib']:.0f} | {m_ratio} | {slow} |")
        previous = r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--affgrasp", default="target/release/affgrasp")
    ap.add_argument("--out", type=pathlib.Path)
    ap.add_argument("--table-from", type=pathlib.Path, help="print the table of this earlier JSON and stop")
    args = ap.parse_args()
    if args.table_from:
        print_table(json.loads(args.table_from.read_text()))
        return
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in MESH_TRIANGLES:
            vertices, faces = cylinder(n)
            path = pathlib.Path(tmp) / f"cylinder_{n}.ply"
            write_ply(path, vertices, faces)
            rows.append({"input": "mesh", "size": len(faces), "unit": "triangles", **measure(args.affgrasp, path)})
            path.unlink()
        for n in CLOUD_POINTS:
            path = pathlib.Path(tmp) / f"cloud_{n}.npy"
            np.save(path, surface_points(n))
            rows.append({"input": "cloud", "size": n, "unit": "points", **measure(args.affgrasp, path)})
            path.unlink()
    print_table(rows)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
