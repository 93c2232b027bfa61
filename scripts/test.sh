#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds natively, runs every ctest
# test (C++ unit tests, command-line tests, firmware checks), then the JavaScript and
# browser tests; then the unit tests under AddressSanitizer + UndefinedBehaviorSanitizer
# and each parser's fuzz target for a few seconds (scripts/sanitize-and-fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
if [ -f package-lock.json ]; then
  npm test
fi
bash scripts/sanitize-and-fuzz.sh
