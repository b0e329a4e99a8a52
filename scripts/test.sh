#!/usr/bin/env bash
# Set up and run the whole test suite (the command CI runs). One profile (release) for
# the build and the tests, so nothing is compiled twice.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo test --release "$@"

# The Python package (python/, docs/python.md): a virtual environment with the build and
# test dependencies from PyPI, the package built by maturin into the same target dir
# (the drumline crate is compiled once), then pytest.
python3 -m venv .venv
.venv/bin/pip install -q --disable-pip-version-check maturin pytest pandas xarray dask distributed numpy
PATH="$PWD/.venv/bin:$PATH" .venv/bin/pip install -q --disable-pip-version-check --no-build-isolation ./python
.venv/bin/python -m pytest -q python/tests
