# SPDX-License-Identifier: GPL-2.0-only
# Install/uninstall the FIBER package into a LAMMPS source tree (src/FIBER of
# a LAMMPS checkout of the matching version, then 'make yes-fiber'). Files are
# copied from this directory into the LAMMPS src/ directory; the LAMMPS-free
# numerics need Eigen (add its include path, e.g. -I/usr/include/eigen3, to
# the LAMMPS build; CMake builds of LAMMPS find it for the EIGEN-using
# packages already).

mode=$1

action () {
  if (test $mode = 0) then
    rm -f ../$1
  elif (! cmp -s $1 ../$1) then
    if (test -z "$2" || test -e ../$2) then
      cp $1 ..
      if (test $mode = 2) then
        echo "  updating src/$1"
      fi
    fi
  elif (test -n "$2") then
    if (test ! -e ../$2) then
      rm -f ../$1
    fi
  fi
}

# every source of the package but the plugin's registration (fiber_register.*,
# which a LAMMPS build does through the style macros of the headers)
for file in *.cpp *.h; do
  case $file in
    fiber_register.*) ;;
    *) action $file ;;
  esac
done
