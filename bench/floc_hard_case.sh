#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-only
# The frictional floc hard case: helices (N_seg 5, r_p 75, theta_eq 0.8,
# phi_eq 0.7, nL^3 20, zeta 2 = 160 fibers, S_eff 0.05) at dt gdot 0.004,
# normal implicit, heun, run to a given strain with and without sub-steps.
# Prints per case: strain reached, largest joint gap over the run (before
# the step's projection, every 10th step), sub-stepped steps, wall time, and
# the ERROR that ended the run if one did.
#
#   bash bench/floc_hard_case.sh <build dir> <strain> "<mu_s> <substep> [<drift>]" ...
#   e.g. bash bench/floc_hard_case.sh build 200 "20 2" "20 no" "100 2" "20 2 5e-4"
set -u
build=$(cd "$1" && pwd); strain=$2; shift 2
here=$(cd "$(dirname "$0")/.." && pwd)
work=${FIBER_HARDCASE_DIR:-/tmp/fiber_floc_hard_case}
mkdir -p "$work" && cd "$work" || exit 1
PYTHONPATH=$here/python /usr/bin/python3 -m lammps_fiber.build fibers --nseg 5 --rp 75 --nl3 20 --zeta 2 \
  --theta 0.8 --phi 0.7 --seed 1 -o helix.data > /dev/null || exit 1
cat > in.hard <<'IN'
units           lj
atom_style      fiberseg
bond_style      zero
read_data       helix.data
bond_coeff      *
special_bonds   lj 0.0 1.0 1.0
pair_style      fiber/friction normal implicit
pair_coeff      * * scaled 900 20 ${mu}
timestep        0.004
fix             flow all deform 1 xz erate 1.0 remap v flip yes
fix             move all fiber/inertialess eta0 1.0 substep ${sub} ${extra}
fix             joint all fiber/joint seff 0.05
variable        n equal round(${strain}/0.004)
thermo_style    custom step atoms f_joint[3] f_move[10] f_move[15] f_move[13] f_move[18]
thermo_modify   norm no lost error
thermo          10
run             ${n}
IN
printf "%-6s %-8s %-6s %-8s %-10s %-12s %-8s %-8s %s\n" mu_s substep drift strain "max gap/l" "sub-stepped" "for drift" "wall s" "ended by"
for case in "$@"; do
  set -- $case
  drift=${3:-no}
  extra=""
  [ "$drift" != no ] && extra="drift $drift"
  log=log.mu$1_sub$2_drift$drift
  t0=$(date +%s.%N)
  "$build/lmp_fiber" -in in.hard -var mu "$1" -var sub "$2" -var extra "$extra" -var strain "$strain" -log "$log" > /dev/null 2>&1
  t1=$(date +%s.%N)
  err=$(grep -m1 "ERROR" "$log" | cut -c1-100)
  last=$(awk '$1 ~ /^[0-9]+$/ && NF == 7 {s = $1; if ($3 + 0 > g + 0) g = $3; sub_ = $5; d = $7} END {printf "%g %g %d %d", s * 0.004, g, sub_, d}' "$log")
  set -- $1 $2 $drift $last
  printf "%-6s %-8s %-6s %-8s %-10.3g %-12s %-8s %-8.0f %s\n" "$1" "$2" "$3" "$4" "$5" "$6" "$7" "$(echo "$t1 - $t0" | bc)" "${err:-the end of the run}"
done
