#!/usr/bin/env bash
# Set up, build, and run one of the paper's cases end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release
case_file=cases/paper/fig06_payout_nonlinear_gravity.toml
out=out/quickstart/$(basename "$case_file" .toml)
./target/release/drumline run "$case_file" --out "$out"
echo
echo "Outputs of $case_file:"
for f in probes.csv summary.json state.json probes.svg; do
    echo "  $out/$f"
done
