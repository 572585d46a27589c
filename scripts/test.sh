#!/usr/bin/env bash
# Installs what is missing, then runs the whole test suite (optimised: tests share the release
# build with the demo). CI runs this with RADAR_PPI_REQUIRE_GPU=1, so a GPU test that finds no
# adapter fails instead of skipping.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo test --release --locked "$@"
