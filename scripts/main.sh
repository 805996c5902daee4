#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the most complete thing wavecue does.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
BUILD_DIR=${WAVECUE_BUILD_DIR:-build}
exec "$BUILD_DIR/wavecue" check-config config/boat/brio620.yaml
