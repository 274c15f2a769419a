#!/bin/sh
# flexdyn simulate benchmark (docs/performance.md, issue 5) on the generated station of
# tools/bench/station_case.sh (60 modes, 68 speeds, two slewing wings, docking pulse, 180 s).
# Usage: tools/bench/simulate_benchmark.sh [BUILD_DIR] [adams|bdf|newmark] [extra simulation keys]
#   (default build-speed, adams; newmark needs "step = H"). Prints steps, evaluations, wall time
#   and simulated / wall on one core (OPENBLAS_NUM_THREADS=1, pinned with taskset when it is
#   available), best and median of RUNS (default 5) timed runs after a warm-up.
# Then the same station with the arrays fixed at zero hinge angle (no hinge axes, no hinge torque:
# the linear case a direct transient can run) against `flexdyn transient` on the full FE model
# (decks/full.bdf, 143 grids, 858 DOF) under the same docking pulse over the same 180 s, Rayleigh
# damping B = 3.2e-5 s (zeta = 0.05 % = g/2 at 5 Hz), output every 0.1 s: Newmark at 0.5 ms (14
# steps per period of the 136.9 Hz top retained mode, as Adams takes) or, for newmark, at the
# same step H as the synthesis.
set -eu
BUILD=${1:-build-speed}
INTEGRATOR=${2:-adams}
EXTRA=${3:-}
RUNS=${RUNS:-5}
HERE=$(cd "$(dirname "$0")" && pwd)
FLEXDYN=$(cd "$BUILD/bin" && pwd)/flexdyn
PIN=""
if command -v taskset >/dev/null 2>&1 && taskset -c 0 true 2>/dev/null; then PIN="taskset -c 0"; fi
. "$HERE/station_case.sh"
bench_workdir
station_case "$FLEXDYN" "$INTEGRATOR" "$EXTRA"

median() { sort -n | awk '{v[NR] = $1} END {print v[1], v[int((NR + 1) / 2)]}'; }
echo "flexdyn simulate station.toml   ($INTEGRATOR${EXTRA:+, $EXTRA}, 60 modes, 68 speeds, 180 s${PIN:+, $PIN})"
$PIN "$FLEXDYN" simulate station.toml --out results.h5 -q # warm-up (page cache, libraries)
i=0
: > walls
while [ "$i" -lt "$RUNS" ]; do
  $PIN "$FLEXDYN" simulate station.toml --out results.h5 2> last.log
  tail -1 last.log
  sed -n 's/.* in \([0-9.]*\) s wall.*/\1/p' last.log >> walls
  i=$((i + 1))
done
set -- $(median < walls)
printf 'solver wall (integration and output snapshots): best %.3f s (%.0fx real time), median %.3f s (%.0fx)\n' \
  "$1" "$(echo "180 / $1" | bc -l)" "$2" "$(echo "180 / $2" | bc -l)"

echo "same case with the arrays fixed, against the direct transient of decks/full.bdf:"
sed -e '/^hinge_axes/d' -e '/^hinge_torque/d' station.toml > fixed.toml
wall() { # wall time of the whole command, seconds
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>"$WORK/last.err" || { cat "$WORK/last.err" >&2; exit 1; }
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
DT=0.0005
if [ "$INTEGRATOR" = newmark ]; then DT=$(sed -n 's/^step *= *\([0-9.eE+-]*\).*/\1/p' station.toml); fi
s=$(wall $PIN "$FLEXDYN" simulate fixed.toml --out fixed.h5)
t=$(wall $PIN "$FLEXDYN" transient decks/full.bdf --load 11,1,triangle:1000:1.0 --dt "$DT" \
  --duration 180 --rayleigh 0,3.2e-5 --output-interval 0.1 --grids 11,60,70,121 --elements 50 \
  --out fe.h5)
printf 'whole commands: simulate %.2f s (%.0fx real time), transient (dt %s) %.2f s (%.0fx real time), transient / simulate %.1f\n' \
  "$s" "$(echo "180 / $s" | bc -l)" "$DT" "$t" "$(echo "180 / $t" | bc -l)" "$(echo "$t / $s" | bc -l)"
