#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Builds if needed, then runs the whole test suite with ctest (unit, physics,
# MPI, error, Python tests). Extra arguments go to ctest (e.g. -L mpi).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$top/scripts/build.sh"
ctest --test-dir "$top/build" --output-on-failure "$@"
