# SPDX-License-Identifier: GPL-2.0-only
# Benchmarks: run by hand (bench/README.md), not part of the test suite.
add_executable(bench_inertialess bench_inertialess.cpp)
target_link_libraries(bench_inertialess PRIVATE fiber)
set_target_properties(bench_inertialess PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")
