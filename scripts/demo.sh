#!/usr/bin/env bash
# Installs what is missing, builds, renders the default scenario to ppi.png, and opens the
# operator viewer on the built-in harbour scene when there is a display (else says how:
# under Xvfb, `radar-ppi view --screenshot view.png --frames 120` writes a picture of it).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --locked --workspace
# Wherever cargo builds.
bin="${CARGO_TARGET_DIR:-target}/release/radar-ppi"
"$bin" render --scenario assets/scenarios/harbour.toml --out ppi.png --palette day "$@"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
    exec "$bin" view
else
    echo "no display: for the viewer run $bin view where there is one, or" \
        "xvfb-run -a $bin view --screenshot view.png --frames 120"
fi
