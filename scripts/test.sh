#!/usr/bin/env bash
# Set up and run the whole test suite (the command CI runs). One profile (release) for
# the build and the tests, so nothing is compiled twice.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo test --release "$@"
