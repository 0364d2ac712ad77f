#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the monitor.
# (Until the monitor exists - issue 4 - it runs the geometry self-check.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target octoguard_cli
./build/release/src/cli/octoguard selfcheck --verbose
