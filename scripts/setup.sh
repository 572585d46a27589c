#!/usr/bin/env bash
# Installs what radar-ppi needs on a fresh Debian 12 machine and sets up the environment.
# Sourced by scripts/demo.sh and scripts/test.sh; safe to run again (installs only what is missing).
set -euo pipefail

# Vulkan on the CPU (Mesa lavapipe); tshark, the independent ASTERIX decoder the CAT240 tests
# check ours against; Xvfb (with xauth for xvfb-run) for the viewer's window test; the X11
# client libraries the viewer's window opens through.
need=()
for pkg in mesa-vulkan-drivers libvulkan1 tshark xvfb xauth libx11-6 libxcursor1 libxrandr2 libxi6 libxkbcommon-x11-0; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
    echo "setup: installing ${need[*]}" >&2
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    # tshark's package asks whether non-root users may capture; the answer is no.
    echo "wireshark-common wireshark-common/install-setuid boolean false" | $sudo debconf-set-selections
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
fi

if ! command -v cargo >/dev/null 2>&1; then
    [ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
fi
command -v cargo >/dev/null 2>&1 || { echo "setup: cargo not found: install Rust 1.95 or newer (rustup)" >&2; exit 1; }

# Mesa complains on every start without a private runtime directory.
if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -d "$XDG_RUNTIME_DIR" ]; then
    export XDG_RUNTIME_DIR="${TMPDIR:-/tmp}/radar-ppi-xdg-$(id -u)"
    mkdir -p "$XDG_RUNTIME_DIR"
    chmod 700 "$XDG_RUNTIME_DIR"
fi
