#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Builds if needed, then runs the main example: the Jeffery orbit of one rigid
# fiber in shear against theory (prints the comparison, writes jeffery.png).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$top/scripts/build.sh"
cd "$top/examples/jeffery"
PYTHONPATH="$top/python${PYTHONPATH:+:$PYTHONPATH}" FIBER_BUILD_DIR="$top/build" /usr/bin/python3 run.py
