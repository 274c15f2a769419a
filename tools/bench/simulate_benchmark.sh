#!/bin/sh
# flexdyn simulate benchmark (docs/performance.md, issue 5): the generated station
# (`flexdyn mesh station`, docs/deck.md "Generated models"; the report's Tables 5-6 proportions):
#   core (free-free, core tube + power boom + docking stubs): elastic modes 7-50, 44 modes,
#     5.03-136.9 Hz;
#   2 solar-array wings hinged about their span at grids 60 and 70, 4 cantilever modes each
#     (Table 6: 0.064, 0.0925, 0.0974, 1.35 Hz = modes 1, 2, 3, 17), slewed by a hinge torque;
#   4 fixed modules at grids 121, 122, 131, 132, 2 cantilever modes each (8.48, 8.48 Hz);
# 60 modes, 68 speeds; structural damping g = 0.1% (the report's 3-minute run, Figure 32); the
# report's symmetric triangular docking pulse (1000 lbf peak, 1 s) along x at the core's end,
# grid 11; 180 s.
# Usage: tools/bench/simulate_benchmark.sh [BUILD_DIR] [adams|bdf] [extra simulation keys]
#   (default build-speed, adams). Prints steps, evaluations, wall time and simulated / wall on
#   one core (OPENBLAS_NUM_THREADS=1, pinned with taskset when it is available).
# Then the same station with the arrays fixed at zero hinge angle (no hinge axes, no hinge torque:
# the linear case a direct transient can run) against `flexdyn transient` on the full FE model
# (decks/full.bdf, 143 grids, 858 DOF) under the same docking pulse over the same 180 s:
# Newmark at 0.5 ms (14 steps per period of the 136.9 Hz top retained mode, as Adams takes),
# Rayleigh damping B = 3.2e-5 s (zeta = 0.05 % = g/2 at 5 Hz), output every 0.1 s.
set -eu
BUILD=${1:-build-speed}
INTEGRATOR=${2:-adams}
EXTRA=${3:-}
FLEXDYN=$(cd "$BUILD/bin" && pwd)/flexdyn
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
PIN=""
if command -v taskset >/dev/null 2>&1 && taskset -c 0 true 2>/dev/null; then PIN="taskset -c 0"; fi
"$FLEXDYN" mesh station --out decks >/dev/null
"$FLEXDYN" modes decks/core.bdf --out station.h5 --component core --nmodes 50 --damping 0.001 -q >/dev/null
"$FLEXDYN" modes decks/array.bdf --out station.h5 --component array --nmodes 17 --interface 1000 --damping 0.001 -q >/dev/null
"$FLEXDYN" modes decks/module.bdf --out station.h5 --component module --nmodes 2 --interface 2000 --damping 0.001 -q >/dev/null
modes=$(seq -s, 7 50)
cat > station.toml <<TOML
[units]
length = "in"
mass = "lb-s^2/in"
time = "s"
force = "lbf"

[station]
name = "core"
database = "station.h5"
component = "core"
modes = [$modes]

[[appendage]]
name = "array_1"
database = "station.h5"
component = "array"
modes = [1, 2, 3, 17]
attach_grid = 60
orientation = { matrix = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]] }
hinge_axes = [[1.0, 0.0, 0.0]]
hinge_torque = ["step:20 + step:-20@90"]

[[appendage]]
name = "array_2"
database = "station.h5"
component = "array"
modes = [1, 2, 3, 17]
attach_grid = 70
orientation = { matrix = [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]] }
hinge_axes = [[1.0, 0.0, 0.0]]
hinge_torque = ["step:20 + step:-20@90"]

[[appendage]]
name = "module_1"
database = "station.h5"
component = "module"
modes = "all"
attach_grid = 121
orientation = { matrix = [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]] }

[[appendage]]
name = "module_2"
database = "station.h5"
component = "module"
modes = "all"
attach_grid = 122
orientation = { matrix = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]] }

[[appendage]]
name = "module_3"
database = "station.h5"
component = "module"
modes = "all"
attach_grid = 131
orientation = { matrix = [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]] }

[[appendage]]
name = "module_4"
database = "station.h5"
component = "module"
modes = "all"
attach_grid = 132
orientation = { matrix = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]] }

[[force]]
grid = 11
force = [1000.0, 0.0, 0.0]
history = "triangle:1.0:1.0"

[simulation]
duration = 180.0
output_interval = 0.1
integrator = "$INTEGRATOR"
rtol = 1e-6
atol = 1e-8
$EXTRA
TOML
echo "flexdyn simulate station.toml --out results.h5   ($INTEGRATOR, 60 modes, 68 speeds, 180 s${PIN:+, $PIN})"
$PIN "$FLEXDYN" simulate station.toml --out results.h5 -q # warm-up (page cache, libraries)
start=$(date +%s.%N)
$PIN "$FLEXDYN" simulate station.toml --out results.h5 2>&1 | tail -1
end=$(date +%s.%N)
echo "total wall time including set-up and output: $(echo "$end - $start" | bc) s"

echo "same case with the arrays fixed, against the direct transient of decks/full.bdf:"
sed -e '/^hinge_axes/d' -e '/^hinge_torque/d' station.toml > fixed.toml
wall() { # wall time of the whole command, seconds
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>"$WORK/last.err" || { cat "$WORK/last.err" >&2; exit 1; }
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
s=$(wall $PIN "$FLEXDYN" simulate fixed.toml --out fixed.h5)
t=$(wall $PIN "$FLEXDYN" transient decks/full.bdf --load 11,1,triangle:1000:1.0 --dt 0.0005 \
  --duration 180 --rayleigh 0,3.2e-5 --output-interval 0.1 --grids 11,60,70,121 --elements 50 \
  --out fe.h5)
printf 'simulate %.2f s (%.0fx real time), transient %.2f s (%.0fx real time), transient / simulate %.1f\n' \
  "$s" "$(echo "180 / $s" | bc -l)" "$t" "$(echo "180 / $t" | bc -l)" "$(echo "$t / $s" | bc -l)"
