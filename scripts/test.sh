#!/usr/bin/env bash
# Installs what is missing, then runs the whole test suite (optimised: tests share the release
# build with the demo). CI runs this with RADAR_PPI_REQUIRE_GPU=1, so a GPU test that finds no
# adapter fails instead of skipping.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --locked --workspace
# Which adapter the GPU tests will get (their own output is captured when they pass).
./target/release/radar-ppi adapter || echo "no GPU adapter: GPU tests will skip (or fail under RADAR_PPI_REQUIRE_GPU=1)"
cargo test --release --locked --workspace "$@"
