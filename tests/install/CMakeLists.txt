# SPDX-License-Identifier: GPL-2.0-only
# A project that uses an installed FIBER: find_package(FIBER), link FIBER::fiber.
cmake_minimum_required(VERSION 3.16)
project(fiber_consumer LANGUAGES CXX)
find_package(FIBER 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE FIBER::fiber)
target_compile_definitions(consumer PRIVATE FIBER_POTENTIALS="${FIBER_POTENTIALS_DIR}"
                                            LMP_FIBER="${FIBER_LMP_FIBER}")
