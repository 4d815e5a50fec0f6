#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Obtains the LAMMPS source tree that matches the installed Debian liblammps
# (its headers such as atom_vec.h, fmt/, lammpsplugin.h are not installed).
# Usage: fetch_lammps_source.sh DEST_DIR  -> prints the path of the src/ dir.
# Idempotent: reuses DEST_DIR/<version>/ when it is already there.
set -euo pipefail
dest=${1:?destination directory}
ver=$(dpkg-query -W -f='${Version}' liblammps-dev 2>/dev/null) || {
  echo "fetch_lammps_source: liblammps-dev is not installed" >&2; exit 1; }
upstream=${ver%-*}; upstream=${upstream#*:}
dir="$dest/lammps-$upstream"
stamp="$dir/.fiber-version"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$ver" ]; then echo "$dir/src"; exit 0; fi
mkdir -p "$dest"
work=$(mktemp -d "$dest/.fetch.XXXXXX")
trap 'rm -rf "$work"' EXIT
src_list=/etc/apt/sources.list.d/debian.sources
if ! apt-get source --print-uris "lammps=$ver" >/dev/null 2>&1; then
  # enable deb-src entries (Debian 12 deb822 format), then refresh the lists
  if [ -f "$src_list" ] && ! grep -q 'deb-src' "$src_list"; then
    sed -i 's/^Types: deb$/Types: deb deb-src/' "$src_list"
  fi
  apt-get update -qq >&2
fi
( cd "$work" && apt-get source -qq --download-only "lammps=$ver" >&2 &&
  dpkg-source --no-check -x lammps_*.dsc extracted >/dev/null 2>&1 ) || {
  echo "fetch_lammps_source: could not get Debian source package lammps=$ver" >&2; exit 1; }
rm -rf "$dir"; mv "$work/extracted" "$dir"
# the headers must be the ones the installed library was built from
for h in atom.h pointers.h lmptype.h; do
  cmp -s "$dir/src/$h" "/usr/include/lammps/$h" || {
    echo "fetch_lammps_source: $h of source $ver differs from the installed header" >&2; exit 1; }
done
echo "$ver" > "$stamp"
echo "$dir/src"
