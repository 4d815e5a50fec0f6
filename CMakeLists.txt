# SPDX-License-Identifier: GPL-2.0-only
cmake_minimum_required(VERSION 3.16)
project(FIBER VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# the small fixed-size solves of every step gain ~30 % from the host's
# vector and FMA instructions; FIBER is built where it runs (like the
# SIMD=AUTO choice of other MD codes). OFF for a portable build.
option(FIBER_NATIVE "Build for the host CPU (-march=native)" ON)
if(FIBER_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" FIBER_HAS_MARCH_NATIVE)
  if(FIBER_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

option(FIBER_BUILD_TESTS "Build the test suite" ON)
option(FIBER_BUILD_BENCH "Build the benchmarks" ON)
option(FIBER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
if(FIBER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
set(CMAKE_INSTALL_LIBDIR lib)    # P/lib, as documented (not lib/<multiarch>)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(LAMMPS REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(LammpsSource)   # sets LAMMPS_SOURCE_DIR (matching Debian source, src/)

# ---- LAMMPS-free numerics ------------------------------------------------
add_library(fiber_numerics STATIC
  src/FIBER/fiber_resistance.cpp
  src/FIBER/fiber_flow.cpp
  src/FIBER/fiber_chain.cpp
  src/FIBER/fiber_chain_batch.cpp
  src/FIBER/fiber_segment_contact.cpp
  src/FIBER/fiber_sparse_cholesky.cpp
  src/FIBER/fiber_cluster.cpp
  src/FIBER/fiber_velocity_solve.cpp
  src/FIBER/fiber_data_check.cpp)
target_include_directories(fiber_numerics PUBLIC src/FIBER)
target_link_libraries(fiber_numerics PUBLIC Eigen3::Eigen)

# ---- the styles: libfiber -------------------------------------------------
add_library(fiber SHARED
  src/FIBER/atom_vec_fiberseg.cpp
  src/FIBER/fix_fiber_inertialess.cpp
  src/FIBER/fix_fiber_inertialess_substep.cpp
  src/FIBER/fix_fiber_joint.cpp
  src/FIBER/pair_fiber_friction.cpp
  src/FIBER/fiber_solve_exchange.cpp
  src/FIBER/compute_stress_slenderbody.cpp
  src/FIBER/compute_fiber_contact_atom.cpp
  src/FIBER/fiber_register.cpp
  src/FIBER/fiber_replicate.cpp
  src/FIBER/fiber_fix_checks.cpp
  src/FIBER/pair_fiber_friction_file.cpp)
# the matching source tree first: it has the headers Debian does not install
target_include_directories(fiber PUBLIC $<BUILD_INTERFACE:${LAMMPS_SOURCE_DIR}>
                                        $<INSTALL_INTERFACE:include/fiber>)
target_link_libraries(fiber PUBLIC $<BUILD_INTERFACE:fiber_numerics> LAMMPS::lammps MPI::MPI_CXX)
target_link_options(fiber PRIVATE "LINKER:-z,nodelete")
# pair_coeff ... file NAME: the repository's potentials/ (an installed
# libfiber also looks in <prefix>/share/fiber/potentials)
target_compile_definitions(fiber PRIVATE FIBER_SOURCE_POTENTIALS="${CMAKE_CURRENT_SOURCE_DIR}/potentials")
set_target_properties(fiber PROPERTIES CXX_VISIBILITY_PRESET default)

# ---- lmp_fiber: a drop-in lmp with the styles and the plugin command ------
add_executable(lmp_fiber src/lmp_fiber.cpp ${LAMMPS_SOURCE_DIR}/PLUGIN/plugin.cpp)
target_compile_definitions(lmp_fiber PRIVATE LMP_PLUGIN)
target_include_directories(lmp_fiber PRIVATE ${LAMMPS_SOURCE_DIR}/PLUGIN)
target_link_libraries(lmp_fiber PRIVATE fiber ${CMAKE_DL_LIBS})
set_target_properties(lmp_fiber PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>"
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

include(FiberInstall)    # cmake --install: bin, lib, Python package, share, CMake config

if(FIBER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FIBER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
