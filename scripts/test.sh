#!/usr/bin/env bash
# Every test: installs what is missing, builds, runs the unit tests and the HIL tests (the HIL
# ones inside user-mode-linux when this kernel has no CAN), plus a short fuzz run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
BUILD_DIR=${WAVECUE_BUILD_DIR:-build}
cd "$BUILD_DIR"
ctest --output-on-failure --timeout 900 -j"$(nproc)"
