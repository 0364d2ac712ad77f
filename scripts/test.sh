#!/usr/bin/env bash
# The test command: installs what is missing, builds (release preset) and runs
# the default ctest suite (unit tests, properties, fuzz-corpus replays, the
# find_package consumer). Under CI=true, warnings are errors.
#   scripts/test.sh [extra ctest arguments, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
cmake --preset release -DOCTOGUARD_WERROR="$werror" >/dev/null
cmake --build --preset release
ctest --preset release "$@"
