#!/bin/sh
# Accuracy of the integrators on the benchmark's station case (tools/bench/station_case.sh):
# a reference by CVODE Adams at rtol 1e-8 / atol 1e-10, then Adams at the benchmark's rtol 1e-6
# and Newmark and generalized-alpha (rho_infinity = RHO, default 0.8) at each STEP, all compared
# with the reference by tools/bench/compare_results.py
# (max and RMS difference and peak difference over the 1801 outputs, relative to the
# reference's peak, for the interaction loads of array_1 and module_1 by both methods, hinge
# angle, attitude, body rate and modal coordinates).
# Usage: [RHO=r] tools/bench/integrator_accuracy.sh BUILD_DIR [STEP ...]   (default steps 0.005
# 0.01 0.02)
set -eu
BUILD=${1:?usage: $0 BUILD_DIR [STEP ...]}
RHO=${RHO:-0.8}
shift
[ $# -gt 0 ] || set -- 0.005 0.01 0.02
HERE=$(cd "$(dirname "$0")" && pwd)
FLEXDYN=$(cd "$BUILD/bin" && pwd)/flexdyn
. "$HERE/station_case.sh"
bench_workdir
station_case "$FLEXDYN" adams "" ref.toml
sed -e 's/^rtol = .*/rtol = 1e-8/' -e 's/^atol = .*/atol = 1e-10/' ref.toml > tight.toml
"$FLEXDYN" simulate tight.toml --out ref.h5 2>&1 | tail -1
"$FLEXDYN" simulate ref.toml --out adams.h5 2>&1 | tail -1
files="adams.h5"
for h in "$@"; do
  station_case "$FLEXDYN" newmark "step = $h" "newmark_$h.toml"
  "$FLEXDYN" simulate "newmark_$h.toml" --out "newmark_$h.h5" 2>&1 | tail -1
  station_case "$FLEXDYN" generalized-alpha "step = $h
rho_infinity = $RHO" "alpha_$h.toml"
  "$FLEXDYN" simulate "alpha_$h.toml" --out "alpha_$h.h5" 2>&1 | tail -1
  files="$files newmark_$h.h5 alpha_$h.h5"
done
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3 # Debian's, with h5py
$PY "$HERE/compare_results.py" ref.h5 $files
