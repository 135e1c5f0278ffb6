#!/usr/bin/env bash
# Every test of the repository: the Rust workspace, then the Python package (built by maturin
# and installed into a virtual environment, then its pytest suite).
#   tools/test_all.sh            # venv in target/python-venv (reused between runs)
#   HYFLIGHT_VENV=DIR tools/test_all.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace --release
venv="${HYFLIGHT_VENV:-target/python-venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
# The package with its test extras (pytest, pandas, polars) and RocketPy for the RocketPy tests.
"$venv/bin/python" -m pip install --quiet "./python[test,rocketpy]"
# Run from python/tests so that the installed package is imported, not the source folder.
cd python/tests
"$venv/bin/python" -m pytest -q -p no:cacheprovider .
