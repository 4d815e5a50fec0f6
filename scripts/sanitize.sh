#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Builds FIBER with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-sanitize/ and runs the unit and physics tests (ctest label
# 'sanitize'). Leak checking is off: Open MPI and the uninstrumented
# liblammps keep allocations until exit. Not part of CI (it takes longer
# than the CI budget allows on two cores). Extra arguments go to ctest.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$top/scripts/install_deps.sh"
dir="$top/build-sanitize"
cmake -S "$top" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFIBER_SANITIZE=ON -DFIBER_BUILD_BENCH=OFF \
      ${FIBER_LAMMPS_SOURCE_CACHE:+-DFIBER_LAMMPS_SOURCE_CACHE=$FIBER_LAMMPS_SOURCE_CACHE} >/dev/null
cmake --build "$dir" -j2 --target test_numerics test_lammps >/dev/null
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$dir" -L sanitize --output-on-failure "$@"
