#!/usr/bin/env bash
# Installs everything Blendface needs beyond Node, Rust and Python as shipped. Idempotent: each step
# is skipped when its tool is already there, so `npm start` / `npm test` can always call it.
set -euo pipefail
cd "$(dirname "$0")/.."

log() { echo "[setup] $*"; }

# npm packages (exact versions from package-lock.json)
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  log "npm ci"
  npm ci --no-audit --no-fund
fi

# Rust: the wasm32 target and wasm-bindgen-cli matching the crate's pinned wasm-bindgen (=0.2.129)
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
if ! command -v wasm-bindgen >/dev/null || [ "$(wasm-bindgen --version | awk '{print $2}')" != "0.2.129" ]; then
  log "cargo install wasm-bindgen-cli 0.2.129 (about 3 minutes, once)"
  cargo install wasm-bindgen-cli --version 0.2.129 --locked
fi

# Python venv for the model converter (tools/models) and its tests
if [ ! -x .cache/venv/bin/python ] || ! cmp -s tools/models/requirements.txt .cache/venv/requirements.txt; then
  log "python venv for tools/models"
  python3 -m venv .cache/venv
  .cache/venv/bin/pip install -q --disable-pip-version-check -r tools/models/requirements.txt
  cp tools/models/requirements.txt .cache/venv/requirements.txt
fi

# Debian's Chromium for the headless tests and benchmarks, ffmpeg for the fake-camera video
need=()
[ -x /usr/bin/chromium ] || need+=(chromium)
command -v ffmpeg >/dev/null || need+=(ffmpeg)
if [ ${#need[@]} -gt 0 ]; then
  log "apt-get install ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi
log "ok"
