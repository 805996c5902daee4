#!/usr/bin/env bash
# Configures and builds wavecue in build/ (Release with debug info, warnings as errors).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${WAVECUE_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWAVECUE_WERROR=ON >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
