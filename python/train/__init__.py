"""Training of AFF-CNN and CO-CNN in PyTorch on data from the Rust generator (docs/training.md).

A package: run its tools as modules from ``python/`` (where ``maturin develop`` also puts it on
the path), e.g. ``python -m train.train_all --out ../assets/weights``; its modules import each
other as ``train.<module>``. Labels and vocabularies come from ``train.labels``, which reads them
from the compiled module ``affgrasp``.
"""
