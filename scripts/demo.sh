#!/usr/bin/env bash
# Installs what is missing, builds, and renders the default scenario to ppi.png.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --locked
./target/release/radar-ppi render --scenario assets/scenarios/harbour.toml --out ppi.png --palette day "$@"
