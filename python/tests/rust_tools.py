"""The Rust programs some tests compare against: the command-line tool and the example that writes
a demo log. `tests/run_all.sh` names the ones its `cargo test` has just built (in AFFGRASP_CLI and
AFFGRASP_DEMO_LOG), so that the suite does not build them a second time; without those variables
the tests build and run them through cargo."""

import os


def affgrasp_cli():
    """The command that runs `affgrasp` (arguments follow)."""
    built = os.environ.get("AFFGRASP_CLI")
    return [built] if built else ["cargo", "run", "--release", "-q", "-p", "affgrasp-cli", "--"]


def write_demo_log():
    """The command that runs affgrasp-log's `write_demo_log` example (the output path follows)."""
    built = os.environ.get("AFFGRASP_DEMO_LOG")
    return [built] if built else ["cargo", "run", "-q", "-p", "affgrasp-log", "--example", "write_demo_log", "--"]
