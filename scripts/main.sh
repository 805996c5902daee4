#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the controller against six emulated
# CiA 402 legs on vcan (inside user-mode-linux when this kernel has no CAN) on the buoy circuit
# with a scripted helm. Leaves the recording, the candump log and plots in out/main/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
BUILD_DIR=${WAVECUE_BUILD_DIR:-build}
WAVECUE_BUILD_DIR="$BUILD_DIR" exec hil/main/run-main.sh
