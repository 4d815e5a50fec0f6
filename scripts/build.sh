#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Installs what is missing (Debian packages, the matching LAMMPS source
# headers) and builds FIBER in build/. Idempotent: a second run only
# rebuilds what changed.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$top/scripts/install_deps.sh"
if [ ! -f "$top/build/CMakeCache.txt" ]; then
  cmake -S "$top" -B "$top/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$top/build" -j2 >/dev/null
echo "FIBER build: $top/build (lmp_fiber, libfiber.so)"
