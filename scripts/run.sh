#!/usr/bin/env bash
# README command (1): install what is missing, build dtmpc and the dashboard page, and start the
# dashboard — `dtmpc serve` on the default scenario (phantom_cleared). It prints the URL
# (http://127.0.0.1:8080/) and serves until Ctrl-C. Arguments go to `dtmpc serve`, e.g.
#   bash scripts/run.sh s_shape_two_groups --port 8081
# The headless closed-loop run is `build/release/src/dtmpc run` (see README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
targets=(dtmpc)
if [ -f web/CMakeLists.txt ]; then
  targets+=(dtmpc_web)  # npm ci (when the lockfile changed) and the page build into web/dist/
else
  echo "run.sh: web/ has no build yet; the API is served, the page at / says how to build it" >&2
fi
cmake --build --preset release -j "$(nproc)" --target "${targets[@]}"
exec ./build/release/src/dtmpc serve "$@"
