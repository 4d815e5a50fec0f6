# SPDX-License-Identifier: GPL-2.0-only
# Locates the LAMMPS source tree matching the installed Debian liblammps.
# Debian installs only part of the headers (no atom_vec.h, fmt/, lammpsplugin.h,
# PLUGIN/plugin.cpp), so the build obtains Debian's source package of exactly
# the installed version (scripts/fetch_lammps_source.sh checks the version and
# that its headers are byte-identical to the installed ones). The tree is kept
# in FIBER_LAMMPS_SOURCE_CACHE (default: <build>/_lammps_source), never in the
# repository.
set(FIBER_LAMMPS_SOURCE_CACHE "${CMAKE_BINARY_DIR}/_lammps_source"
    CACHE PATH "Where the matching LAMMPS source package is unpacked")
execute_process(
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/../scripts/fetch_lammps_source.sh
          ${FIBER_LAMMPS_SOURCE_CACHE}
  OUTPUT_VARIABLE _fiber_src OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _fiber_rc)
if(NOT _fiber_rc EQUAL 0 OR NOT EXISTS "${_fiber_src}/atom_vec.h")
  message(FATAL_ERROR "FIBER: could not obtain the LAMMPS source matching the "
          "installed liblammps (see scripts/fetch_lammps_source.sh; needs root "
          "for apt-get source on a fresh machine)")
endif()
set(LAMMPS_SOURCE_DIR "${_fiber_src}")
message(STATUS "FIBER: LAMMPS source headers in ${LAMMPS_SOURCE_DIR}")
