#!/usr/bin/env bash
# Benchmark: the whole `flexdyn modes` command (deck in, Sturm-checked modes, HDF5 out) against
# the single-vector limit driver ../shared/bench/cholmod_arpack.cpp (one CHOLMOD supernodal LLᵀ,
# ARPACK mode 3; no Sturm check, no deck, no HDF5) on the same exported matrices, alternating,
# in one run, for clamped steel-tube lattices. Prints wall time and peak RSS of both, their
# ratios, the load before every run, and flexdyn's factorisations and Krylov runs.
#   usage: tools/bench/modes_vs_limit.sh [CELLS...]      (default 25; 43 is 5e5 DOF, 10 GiB)
#   env:   NMODES (default 50), REPEATS (default 2), FLEXDYN (binary), WORK (output folder),
#          DRIVER_SRC (default ../shared/bench/cholmod_arpack.cpp), OPENBLAS_NUM_THREADS (2)
# Needs /usr/bin/time (Debian package "time") and g++ with CHOLMOD and ARPACK (tools/setup-deps).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${FLEXDYN:-build/bin/flexdyn}
work=${WORK:-out/bench/limit}
nmodes=${NMODES:-50}
repeats=${REPEATS:-2}
driver_src=${DRIVER_SRC:-../shared/bench/cholmod_arpack.cpp}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-2}
mkdir -p "$work"
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(25)

[ -f "$driver_src" ] || {
  echo "modes_vs_limit: no driver source at $driver_src (set DRIVER_SRC)" >&2
  exit 1
}
# The build line from the driver's header.
driver=$work/cholmod_arpack
g++ -O2 -march=native -o "$driver" "$driver_src" -I/usr/include/suitesparse -lcholmod -larpack \
  -llapack -lblas

# shellcheck source=tools/bench/measure.sh
. tools/bench/measure.sh

echo "OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS, $(nproc) cores," \
  "$(awk '/MemTotal/{printf "%.0f GiB", $2/1048576}' /proc/meminfo), $nmodes modes, $repeats runs each"
printf '%5s %7s %3s | %9s %7s %14s | %9s %7s %14s | %6s %6s\n' cells dofs run \
  "flexdyn_s" "RSS_MB" "load" "driver_s" "RSS_MB" "load" "time" "RSS"
for n in "${sizes[@]}"; do
  deck="$work/lattice_$n.bdf"
  "$bin" mesh lattice --nx "$n" --ny "$n" --nz "$n" --clamp-base --out "$deck" 2>/dev/null
  rm -rf "$work/mtx_$n"
  "$bin" modes "$deck" --export-matrices "$work/mtx_$n" --quiet
  dofs=$(($(wc -l <"$work/mtx_$n/dofs.csv") - 1))
  for r in $(seq 1 "$repeats"); do
    rm -f "$work/db_$n.h5"
    lf=$(load)
    read -r fw fr frc < <(measure "$work/flexdyn_${n}_$r" "$bin" modes "$deck" \
      --out "$work/db_$n.h5" --component lattice --nmodes "$nmodes")
    [ "$frc" = 0 ] || echo "flexdyn failed (exit $frc): see $work/flexdyn_${n}_$r.err" >&2
    ld=$(load)
    read -r dw dr drc < <(measure "$work/driver_${n}_$r" "$driver" "$work/mtx_$n/K.mtx" \
      "$work/mtx_$n/M.mtx" "$nmodes")
    [ "$drc" = 0 ] || echo "driver failed (exit $drc): see $work/driver_${n}_$r.err" >&2
    printf '%5s %7s %3s | %9.2f %7s %14s | %9.2f %7s %14s | %6.2f %6.2f\n' "$n" "$dofs" "$r" \
      "$fw" "$fr" "$lf" "$dw" "$dr" "$ld" "$(echo "$fw / $dw" | bc -l)" \
      "$(echo "$fr / $dr" | bc -l)"
  done
  grep -E "factor K|Krylov-Schur|Sturm:" "$work/flexdyn_${n}_$repeats.err" |
    sed 's/^flexdyn modes: /    flexdyn: /'
  grep -E "^factor|^arpack|^TIMES" "$work/driver_${n}_$repeats.out" | sed 's/^/    driver: /'
done
echo "ratios: time = flexdyn/driver wall time, RSS = flexdyn/driver peak RSS (targets 0.6 and 1.3" \
  "at 25 cells); load = /proc/loadavg 1/5/15 min before each run"
