# SPDX-License-Identifier: GPL-2.0-only
# Benchmarks: run by hand (bench/README.md), not part of the test suite.
add_executable(bench_inertialess bench_inertialess.cpp)
target_link_libraries(bench_inertialess PRIVATE fiber)
set_target_properties(bench_inertialess PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")

add_executable(bench_joint bench_joint.cpp)
target_include_directories(bench_joint PRIVATE ${CMAKE_SOURCE_DIR}/tests/lammps)
target_link_libraries(bench_joint PRIVATE fiber)
set_target_properties(bench_joint PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")

add_executable(bench_friction bench_friction.cpp)
target_compile_definitions(bench_friction PRIVATE FIBER_PYTHON_DIR="${CMAKE_SOURCE_DIR}/python")
target_link_libraries(bench_friction PRIVATE fiber)
set_target_properties(bench_friction PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")

add_executable(bench_step bench_step.cpp)
target_compile_definitions(bench_step PRIVATE FIBER_PYTHON_DIR="${CMAKE_SOURCE_DIR}/python")
target_link_libraries(bench_step PRIVATE fiber)
set_target_properties(bench_step PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")

add_executable(bench_chain bench_chain.cpp)
target_link_libraries(bench_chain PRIVATE fiber_numerics)

add_executable(bench_floc bench_floc.cpp)
target_compile_definitions(bench_floc PRIVATE FIBER_PYTHON_DIR="${CMAKE_SOURCE_DIR}/python"
                           FIBER_BENCH_DATA="${CMAKE_SOURCE_DIR}/bench/data")
target_link_libraries(bench_floc PRIVATE fiber)
set_target_properties(bench_floc PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")
