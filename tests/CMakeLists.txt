# SPDX-License-Identifier: GPL-2.0-only
find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(FIBER_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's lammps module")

add_executable(test_numerics unit/test_resistance.cpp unit/test_kinematics.cpp unit/test_block_tridiagonal.cpp unit/test_chain.cpp unit/test_chain_batch.cpp unit/test_segment_contact.cpp unit/test_cluster.cpp unit/test_sparse_cholesky.cpp unit/test_conjugate_gradients.cpp unit/test_ghost_message.cpp unit/test_ghost_picks.cpp unit/test_velocity_solve.cpp)
target_link_libraries(test_numerics PRIVATE fiber_numerics GTest::gtest_main)
add_test(NAME numerics COMMAND test_numerics)

add_executable(test_lammps lammps/test_main.cpp lammps/test_inertialess.cpp lammps/test_stress.cpp lammps/test_atom_style.cpp lammps/test_joint.cpp lammps/test_pair.cpp lammps/test_friction.cpp lammps/test_replicate.cpp lammps/test_potentials.cpp lammps/test_continuity.cpp)
target_link_libraries(test_lammps PRIVATE fiber GTest::gtest)
set_target_properties(test_lammps PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:fiber>")
target_compile_definitions(test_lammps PRIVATE FIBER_BENCH_DATA="${CMAKE_SOURCE_DIR}/bench/data")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
add_test(NAME lammps_physics COMMAND test_lammps)
# the unit and physics tests are what scripts/sanitize.sh runs (ctest -L sanitize)
set_tests_properties(numerics PROPERTIES LABELS sanitize)
set_tests_properties(lammps_physics PROPERTIES
  ENVIRONMENT "FIBER_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp;OMP_NUM_THREADS=1" TIMEOUT 900 LABELS sanitize)

# script tests: lmp_fiber as a subprocess (errors exit the process; MPI runs;
# the seeded fuzz test of bad data files and input scripts)
foreach(t errors mpi keywords fuzz install)
  add_test(NAME ${t} COMMAND ${FIBER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_${t}.py)
  set_tests_properties(${t} PROPERTIES TIMEOUT 900
    ENVIRONMENT "FIBER_BUILD_DIR=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1")
endforeach()
# 4 ranks oversubscribed on 2 cores: ~110 s idle, ~800 s beside other jobs;
# the timeout is a guard against hangs, not a measure of speed
set_tests_properties(mpi PROPERTIES LABELS mpi TIMEOUT 1800)
# every time-integration keyword combination on 1 and 2 ranks, with restarts (~1 min)
set_tests_properties(keywords PROPERTIES LABELS mpi)
# frictional suspensions at reduced strain: stability, paper Figs. 4 and 5 (~10 min)
add_test(NAME friction_validation COMMAND ${FIBER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_friction_validation.py)
set_tests_properties(friction_validation PROPERTIES TIMEOUT 3600 LABELS validation
  ENVIRONMENT "FIBER_BUILD_DIR=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1")

# the Python module (lammps_fiber) under Debian's interpreter
foreach(t module builders render analysis study)
  add_test(NAME python_${t} COMMAND ${FIBER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${t}.py)
  set_tests_properties(python_${t} PROPERTIES TIMEOUT 600
    ENVIRONMENT "FIBER_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/python;OMP_NUM_THREADS=1")
endforeach()

# the examples, as a user runs them (exit status = their own PASS/FAIL
# against theory); the main one of the README in full, the others shortened
set(FIBER_EXAMPLE_ENV "FIBER_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/python;OMP_NUM_THREADS=1;MPLBACKEND=Agg")
add_test(NAME example_jeffery COMMAND ${FIBER_PYTHON} run.py WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/jeffery)
add_test(NAME example_rods COMMAND ${FIBER_PYTHON} run.py --no-plot WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/rods)
add_test(NAME example_orbit_nseg COMMAND ${FIBER_PYTHON} run.py --rp 75 150 --nseg 5 --no-plot
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/orbit_nseg)
add_test(NAME example_shapes COMMAND ${FIBER_PYTHON} run.py --strain 20 --no-plot
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/shapes)
add_test(NAME example_friction COMMAND ${FIBER_PYTHON} run.py --no-plot WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/friction)
add_test(NAME example_suspension COMMAND ${FIBER_PYTHON} run.py WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/suspension)
set_tests_properties(example_jeffery example_rods example_orbit_nseg example_shapes example_friction example_suspension PROPERTIES
  TIMEOUT 600 LABELS examples ENVIRONMENT "${FIBER_EXAMPLE_ENV}")

# every study of the paper in --quick mode: reduced strain and set, one seed,
# its checks of the trends a short run shows, and the CSV/PNG it writes
# (about 2.5 min for all of them on one core)
foreach(f fig4 fig5 fig6 fig7 fig8 fig9 fig10 fig11 fig12)
  add_test(NAME study_${f} COMMAND ${FIBER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_study_quick.py
           ${f} ${CMAKE_BINARY_DIR}/studies_quick)
  set_tests_properties(study_${f} PROPERTIES TIMEOUT 900 LABELS studies
    ENVIRONMENT "FIBER_BUILD_DIR=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1;MPLBACKEND=Agg")
endforeach()
