#!/usr/bin/env bash
# Set up, build, and run the 1000 m ocean deployment end to end, with its plots.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release
case_file=cases/ocean/deploy-1000m-body.toml
out=out/quickstart/$(basename "$case_file" .toml)
./target/release/drumline run "$case_file" --out "$out"
echo
echo "Outputs of $case_file:"
for f in probes.png shape.png probes.csv shape.csv summary.json case.toml; do
    echo "  $out/$f"
done
