#!/usr/bin/env bash
# Starts clearway in a window when a display is available, else the headless demo.
set -euo pipefail
exe=$1; shift
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
  exec "$exe" "$@"
fi
echo "run: no display (DISPLAY is unset): running the headless demo instead"
mkdir -p out
exec "$exe" demo --headless --seconds 5 --out out "$@"
