#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Builds if needed, then runs the whole test suite with ctest (unit, physics,
# MPI, error, Python tests), then the unit and physics tests again in an
# AddressSanitizer + UndefinedBehaviorSanitizer build (scripts/sanitize.sh,
# ~10 min more; FIBER_NO_SANITIZE=1 skips it). Extra arguments go to ctest;
# with a selection (-L, -LE, -R, -E, -I: a part of the suite) only that part
# runs, without the sanitizer build.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$top/scripts/build.sh"
ctest --test-dir "$top/build" --output-on-failure "$@"
whole=1
for a in "$@"; do
  case "$a" in -L*|-LE*|-R*|-E*|-I*) whole=0 ;; esac
done
if [ "$whole" = 1 ] && [ "${FIBER_NO_SANITIZE:-0}" != 1 ]; then
  echo "FIBER: the unit and physics tests under ASan + UBSan (scripts/sanitize.sh)"
  bash "$top/scripts/sanitize.sh" "$@"
fi
