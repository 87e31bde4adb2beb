#!/usr/bin/env bash
# README command (1): install what is missing, build, and run the main job on its
# built-in default (the closed-loop run of the default scenario).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target dtmpc
exec ./build/release/src/dtmpc run "$@"
