#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Builds if needed, then runs the main example: a suspension of 160 flexible,
# frictional fibers sheared for 30 strain units (prints eta_sp, contacts per
# fiber and sticking contacts over strain, writes suspension.png).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$top/scripts/build.sh"
cd "$top/examples/suspension"
PYTHONPATH="$top/python${PYTHONPATH:+:$PYTHONPATH}" FIBER_BUILD_DIR="$top/build" /usr/bin/python3 run.py
