# SPDX-License-Identifier: GPL-2.0-only
find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(FIBER_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's lammps module")

add_executable(test_numerics unit/test_resistance.cpp unit/test_kinematics.cpp unit/test_chain_solver.cpp unit/test_chain.cpp unit/test_segment_contact.cpp)
target_link_libraries(test_numerics PRIVATE fiber_numerics GTest::gtest_main)
add_test(NAME numerics COMMAND test_numerics)

add_executable(test_lammps lammps/test_main.cpp lammps/test_inertialess.cpp lammps/test_stress.cpp lammps/test_atom_style.cpp lammps/test_joint.cpp lammps/test_pair.cpp)
target_link_libraries(test_lammps PRIVATE fiber GTest::gtest)
set_target_properties(test_lammps PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
add_test(NAME lammps_physics COMMAND test_lammps)
set_tests_properties(lammps_physics PROPERTIES
  ENVIRONMENT "FIBER_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp;OMP_NUM_THREADS=1" TIMEOUT 900)

# script tests: lmp_fiber as a subprocess (errors exit the process; MPI runs)
foreach(t errors mpi)
  add_test(NAME ${t} COMMAND ${FIBER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_${t}.py)
  set_tests_properties(${t} PROPERTIES TIMEOUT 900
    ENVIRONMENT "FIBER_BUILD_DIR=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1")
endforeach()
set_tests_properties(mpi PROPERTIES LABELS mpi)

# the Python module (lammps_fiber) under Debian's interpreter
foreach(t module builders)
  add_test(NAME python_${t} COMMAND ${FIBER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${t}.py)
  set_tests_properties(python_${t} PROPERTIES TIMEOUT 600
    ENVIRONMENT "FIBER_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/python;OMP_NUM_THREADS=1")
endforeach()
