#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-only
# What a floc costs against its size: the flocs of the studies written from
# their restart files (bench/data), each run for a few steps with the
# settings of its study, one rank. Prints per floc, averaged over the steps
# (fix fiber/inertialess outputs 7, 10, 14, 19, 21-23; the solve's values
# are those of the last solve of each step, passes the largest over clusters): the segments of the
# largest cluster, its contact rows, the entries of its factor (and per
# row), the multiply-adds of one factorisation, sub-steps per step,
# active-set passes and factorisations per solve, and the loop time per step.
#
#   bash bench/floc_size.sh <build dir> [<steps scale>]
#   (steps scale 1: 200, 100, 20, 400 and 400 steps of the five flocs; ~1-2 min)
# The fourth is still growing: a Fig. 6 helix floc at mu_s 20 (strain 75 of
# a run of that point), 665 segments in its cluster, ~3 passes per solve.
# The fifth is another run of that point at strain 1200: 765 segments, every
# contact sticking, and one near-parallel contact whose point jumps between
# the ends of its overlap from step to step (bench/README.md).
set -u
build=$(cd "$1" && pwd); scale=${2:-1}
here=$(cd "$(dirname "$0")" && pwd)
work=${FIBER_FLOC_SIZE_DIR:-/tmp/fiber_floc_size}
mkdir -p "$work" && cd "$work" || exit 1
export LD_LIBRARY_PATH=$build${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
cat > in.size <<'IN'
units           lj
atom_style      fiberseg
bond_style      zero
read_data       ${data}
bond_coeff      *
special_bonds   lj 0.0 1.0 1.0
pair_style      fiber/friction normal implicit
pair_coeff      * * scaled 900 20 20 0.0
timestep        0.004
fix             flow all deform 1 xz erate 1.0 remap v flip yes
fix             move all fiber/inertialess eta0 1.0 ${move}
fix             joint all fiber/joint seff ${seff}
fix             size all ave/time 1 ${n} ${n} f_move[10] f_move[21] f_move[22] f_move[23] f_move[14] f_move[7] f_move[19] &
                file size.txt
thermo          0
run             ${n}
IN
echo "| floc | segments in the cluster | contact rows | entries of L (per row) | multiply-adds per factorisation | sub-steps per step | passes per solve | factorisations per solve | ms per step |"
echo "|---|---|---|---|---|---|---|---|---|"
# name, data file, seff, fix fiber/inertialess keywords (% for a space), steps
while read -r name data seff move steps; do
  move=${move//%/ }
  n=$(( steps * scale ))
  [ "$n" -ge 1 ] || n=1
  log=$work/log.$name
  "$build/lmp_fiber" -in in.size -log none -var data "$here/data/$data" -var seff "$seff" -var move "$move" \
    -var n "$n" > "$log" 2>&1 || { echo "| $name | failed: $(grep -m1 ERROR "$log") |"; continue; }
  loop=$(awk '/^Loop time of/ {print $4}' "$log")
  # size.txt: the averages over the n steps of the values of each step's last solve
  tail -n 1 size.txt | awk -v name="$name" -v loop="$loop" -v n="$n" '{
    printf "| %s | %.0f | %.0f | %.3g (%.0f) | %.3g | %.1f | %.1f | %.1f | %.1f |\n",
      name, $2, $3, $4, ($3 > 0 ? $4 / $3 : 0), $5, $6, $7, $8, 1000 * loop / n }'
done <<'FLOCS'
fig5_theta0.6 floc_theta0.6.data 0.05 substep%2 200
fig7_rp150_3e-9 floc_fig7_rp150_rate3e-9.data.gz 0.0323209 substep%2%drift%0.0005 100
fig7_rp150_1e-9 floc_fig7_rp150_rate1e-9.data.gz 0.0969627 substep%2%drift%0.0005 20
fig6_helix_growing floc_helix_growing.data.gz 0.05 substep%2%drift%0.0005 400
fig6_helix_chatter floc_helix_chatter.data.gz 0.05 substep%2%drift%0.0005 400
FLOCS
