# SPDX-License-Identifier: GPL-2.0-only
# cmake --install <build> --prefix P:
#   P/bin/lmp_fiber (RUNPATH $ORIGIN/../lib), P/lib/libfiber.so,
#   P/lib/python3.X/dist-packages/lammps_fiber (found by /usr/bin/python3
#   with PYTHONPATH=P/lib/python3.X/dist-packages; by default for P = /usr/local),
#   P/share/fiber/{potentials,examples}, P/share/doc/fiber,
#   P/include/fiber/fiber_register.h and P/lib/cmake/FIBER (find_package(FIBER)).
set(FIBER_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's lammps module")
execute_process(COMMAND ${FIBER_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE _fiber_pyver OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _fiber_pyrc)
if(NOT _fiber_pyrc EQUAL 0)
  set(_fiber_pyver 3)
endif()
set(FIBER_INSTALL_PYTHONDIR "lib/python${_fiber_pyver}/dist-packages"
    CACHE STRING "Where cmake --install puts the lammps_fiber package (relative to the prefix)")

install(TARGETS fiber EXPORT FIBERTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS lmp_fiber RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES src/FIBER/fiber_register.h DESTINATION include/fiber)

# the package, and where it finds libfiber and lmp_fiber relative to itself
file(RELATIVE_PATH _fiber_lib_rel "/P/${FIBER_INSTALL_PYTHONDIR}/lammps_fiber" "/P/${CMAKE_INSTALL_LIBDIR}")
file(RELATIVE_PATH _fiber_bin_rel "/P/${FIBER_INSTALL_PYTHONDIR}/lammps_fiber" "/P/${CMAKE_INSTALL_BINDIR}")
file(RELATIVE_PATH _fiber_pot_rel "/P/${FIBER_INSTALL_PYTHONDIR}/lammps_fiber" "/P/share/fiber/potentials")
file(WRITE ${CMAKE_BINARY_DIR}/python/_installed.py
     "# SPDX-License-Identifier: GPL-2.0-only\n"
     "\"\"\"Written by cmake --install: the installed FIBER, relative to this package.\"\"\"\n"
     "LIBDIR = \"${_fiber_lib_rel}\"\nBINDIR = \"${_fiber_bin_rel}\"\nPOTENTIALS = \"${_fiber_pot_rel}\"\n")
install(DIRECTORY python/lammps_fiber DESTINATION ${FIBER_INSTALL_PYTHONDIR}
        PATTERN "__pycache__" EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/python/_installed.py DESTINATION ${FIBER_INSTALL_PYTHONDIR}/lammps_fiber)

install(DIRECTORY potentials/ DESTINATION share/fiber/potentials)
install(DIRECTORY examples/ DESTINATION share/fiber/examples FILES_MATCHING
        PATTERN "in.*" PATTERN "data.*" PATTERN "run.py" PATTERN "README.md" PATTERN "out" EXCLUDE)
install(DIRECTORY doc/ DESTINATION share/doc/fiber)
install(FILES README.md LICENSE DESTINATION share/doc/fiber)

include(CMakePackageConfigHelpers)
install(EXPORT FIBERTargets NAMESPACE FIBER:: DESTINATION lib/cmake/FIBER)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/FIBERConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/FIBERConfig.cmake INSTALL_DESTINATION lib/cmake/FIBER)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/FIBERConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/FIBERConfig.cmake ${CMAKE_BINARY_DIR}/FIBERConfigVersion.cmake
        DESTINATION lib/cmake/FIBER)
