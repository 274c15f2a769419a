# The benchmark's station case (docs/performance.md, issue 5), shared by the benchmark scripts:
# `flexdyn mesh station` (docs/deck.md "Generated models", the report's Tables 5-6 proportions):
#   core (free-free, core tube + power boom + docking stubs): elastic modes 7-50, 44 modes,
#     5.03-136.9 Hz;
#   2 solar-array wings hinged about their span at grids 60 and 70, 4 cantilever modes each
#     (Table 6: 0.064, 0.0925, 0.0974, 1.35 Hz = modes 1, 2, 3, 17), slewed by a hinge torque
#     (+20 lbf in at 0 s, removed at 90 s);
#   4 fixed modules at grids 121, 122, 131, 132, 2 cantilever modes each (8.48, 8.48 Hz);
# 60 modes, 68 speeds; structural damping g = 0.1% (the report's 3-minute run, Figure 32); the
# report's symmetric triangular docking pulse (1000 lbf peak, 1 s) along x at the core's end,
# grid 11; 180 s, output every 0.1 s.
# Usage (sourced): bench_workdir makes a scratch directory (removed on exit) the current one,
# with one BLAS thread; station_case FLEXDYN INTEGRATOR [EXTRA [FILE]] writes decks/, station.h5
# and FILE (default station.toml) into the current directory; EXTRA: more [simulation] lines.
bench_workdir() {
  WORK=$(mktemp -d)
  trap 'rm -rf "$WORK"' EXIT
  cd "$WORK"
  export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
}

station_case() {
  FLEXDYN=$1
  INTEGRATOR=$2
  EXTRA=${3:-}
  FILE=${4:-station.toml}
  if [ ! -f station.h5 ]; then
    "$FLEXDYN" mesh station --out decks >/dev/null
    "$FLEXDYN" modes decks/core.bdf --out station.h5 --component core --nmodes 50 --damping 0.001 -q >/dev/null
    "$FLEXDYN" modes decks/array.bdf --out station.h5 --component array --nmodes 17 --interface 1000 --damping 0.001 -q >/dev/null
    "$FLEXDYN" modes decks/module.bdf --out station.h5 --component module --nmodes 2 --interface 2000 --damping 0.001 -q >/dev/null
  fi
  modes=$(seq -s, 7 50)
  cat > "$FILE" <<TOML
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

TOML
  # The wings on +y (grid 60) and -y (grid 70), hinged about their span, slewed by the torque;
  # then the modules, off the core along -x (grids 121, 131) and +x (122, 132).
  for a in "1 60 1" "2 70 -1"; do
    set -- $a
    cat >> "$FILE" <<TOML
[[appendage]]
name = "array_$1"
database = "station.h5"
component = "array"
modes = [1, 2, 3, 17]
attach_grid = $2
orientation = { matrix = [[0.0, 1.0, 0.0], [0.0, 0.0, $3.0], [$3.0, 0.0, 0.0]] }
hinge_axes = [[1.0, 0.0, 0.0]]
hinge_torque = ["step:20 + step:-20@90"]

TOML
  done
  for m in "1 121 -1" "2 122 1" "3 131 -1" "4 132 1"; do
    set -- $m
    cat >> "$FILE" <<TOML
[[appendage]]
name = "module_$1"
database = "station.h5"
component = "module"
modes = "all"
attach_grid = $2
orientation = { matrix = [[0.0, 0.0, $3.0], [0.0, 1.0, 0.0], [$(( -$3 )).0, 0.0, 0.0]] }

TOML
  done
  cat >> "$FILE" <<TOML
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
}
