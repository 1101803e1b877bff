#!/usr/bin/env bash
# Every test of affgrasp, Rust and Python, with all set-up done on the way:
#   bash tests/run_all.sh
# Needs only the Rust toolchain and Python ≥ 3.10 with pip; makes .venv/ in the repository.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

echo "== Python environment (.venv)"
[ -x .venv/bin/python ] || python3 -m venv .venv
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install --quiet --disable-pip-version-check -r python/requirements-test.txt

# CI builds once from a clean tree: incremental caches would only double the disk that target/ takes
# (1.5 of 5.5 GB), and CI machines have run out of disk with them.
if [ "${CI:-}" = true ]; then export CARGO_INCREMENTAL=0; fi

echo "== Format (rustfmt.toml)"
cargo fmt --all -- --check

echo "== Lints (workspace lints, clippy; the rust-version is checked by clippy's incompatible_msrv)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

echo "== Rust tests (with CI=true, a test that needs ../shared/meshes fails when it is missing)"
# affgrasp-py has no Rust tests: the Python tests below test it, built for release by maturin.
cargo test --workspace --exclude affgrasp-py --quiet
# The programs the Python tests compare against, as the Rust tests just built them (no second build).
export AFFGRASP_CLI="$PWD/target/debug/affgrasp" AFFGRASP_DEMO_LOG="$PWD/target/debug/examples/write_demo_log"

echo "== Python module (release build)"
(cd python && maturin develop --release --quiet)

echo "== Python tests"
python -m pytest python/tests -q

echo "== .pyi stub matches the compiled module"
python -m mypy.stubtest affgrasp._affgrasp
