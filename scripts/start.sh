#!/usr/bin/env bash
# The main job: installs what is missing, builds the WebAssembly trainer and the page,
# and serves the browser trainer on localhost (it prints the URL; Ctrl+C stops it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
exec npm start
