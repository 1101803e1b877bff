"""Benchmarks of affgrasp against other engines; run as modules from ``python/``, e.g.
``python -m bench.bench_cnn --mesh ../assets/examples/mug.ply``."""
