#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Builds FIBER with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-sanitize/ and runs the unit and physics tests (ctest label
# 'sanitize'). Leak checking is off: Open MPI and the uninstrumented
# liblammps keep allocations until exit. scripts/run_tests.sh runs it after
# the whole suite (so CI does); about 8-15 min on two cores, most of it the
# build. Extra arguments go to ctest. The LAMMPS source headers are taken
# from the main build's cache when there is one.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$top/scripts/install_deps.sh"
dir="$top/build-sanitize"
cache=${FIBER_LAMMPS_SOURCE_CACHE:-}
if [ -z "$cache" ] && [ -d "$top/build/_lammps_source" ]; then cache=$top/build/_lammps_source; fi
cmake -S "$top" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFIBER_SANITIZE=ON -DFIBER_BUILD_BENCH=OFF \
      ${cache:+-DFIBER_LAMMPS_SOURCE_CACHE=$cache} >/dev/null
cmake --build "$dir" -j2 --target test_numerics test_lammps >/dev/null
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$dir" -L sanitize --output-on-failure "$@"
