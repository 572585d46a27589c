#!/usr/bin/env bash
# The real-GPU check (issue 13, item 3): on a machine with a GPU — or here, on lavapipe —
# build, run the GPU-vs-CPU exactness tests and the golden images on the adapter, and
# `radar-ppi bench --json` (throughput, CPU cost, frame latency p50/p99, readback), well inside
# 5 minutes; print one JSON summary on stdout (the rest goes to stderr). Exit 1 when a test
# fails or no adapter is found.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh >&2
started=$(date +%s)
cargo build --release --locked --workspace >&2
bin="${CARGO_TARGET_DIR:-target}/release/radar-ppi"
# The whole report first, then its first line: piping into `head` would close the pipe early
# and, under pipefail, fail the check on the adapter's own EPIPE.
report=$("$bin" adapter 2>&1) || { echo "gpu-check: no GPU adapter: $report" >&2; exit 1; }
adapter=${report%%$'\n'*}
# GPU = CPU word for word, and the golden images, on this adapter: failing loudly without one.
export RADAR_PPI_REQUIRE_GPU=1
tests="pass"
cargo test --release --locked --workspace --test gpu_vs_cpu --test range_resampling --test motion --test geometry >&2 \
    || tests="fail"
bench=$("$bin" bench --json --seconds 1)
seconds=$(( $(date +%s) - started ))
# The adapter's name as a JSON string (it holds no quote or backslash in practice; escape them anyway).
name=$(printf '%s' "$adapter" | sed 's/\\/\\\\/g; s/"/\\"/g')
printf '{"adapter":"%s","exactness_and_golden_tests":"%s","bench":%s,"seconds":%d}\n' \
    "$name" "$tests" "$bench" "$seconds"
[ "$tests" = "pass" ]
