#!/usr/bin/env bash
# Installs what is missing, then runs the whole test suite (optimised: tests share the release
# build with the demo). CI runs this with RADAR_PPI_REQUIRE_GPU=1, so a GPU test that finds no
# adapter fails instead of skipping.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --locked --workspace
# Which adapter the GPU tests will get (their own output is captured when they pass), from
# wherever cargo builds.
"${CARGO_TARGET_DIR:-target}/release/radar-ppi" adapter || echo "no GPU adapter: GPU tests will skip (or fail under RADAR_PPI_REQUIRE_GPU=1)"
# The tests' scratch files go to a directory of this run's own, which must be empty after them:
# a suite that leaves its files behind fills a machine's disk, run after run.
scratch=$(mktemp -d "${TMPDIR:-/tmp}/radar-ppi-tests.XXXXXX")
TMPDIR=$scratch cargo test --release --locked --workspace "$@"
# The parsers' tests again in the dev profile, where integer overflow panics instead of
# wrapping: a count taken from input that could wrap fails here.
TMPDIR=$scratch cargo test --locked -p radar-ppi --test damage --test recording --test navico --test asterix \
    --test nmea --test streaming --test geometry
# The vendor decoders likewise, on damaged datagrams of every brand (decoding only: the brands'
# pictures are drawn in the optimised run).
TMPDIR=$scratch cargo test --locked -p radar-ppi --test brands damaged_vendor_datagrams
if [ -n "$(ls -A "$scratch")" ]; then
    echo "the tests left files behind in $scratch: $(ls -A "$scratch" | head -5 | tr '\n' ' ')" >&2
    exit 1
fi
rmdir "$scratch"
