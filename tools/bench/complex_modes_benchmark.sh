#!/usr/bin/env bash
# Benchmark: `flexdyn modes --spin-rate` (20 complex mode pairs with the Sturm check) against the
# real modes (20 modes) of the same clamped steel-tube lattice, in the same run of the same
# command, and against the CHOLMOD + ARPACK real-mode comparator on the exported K, M.
# Prints the time and peak memory of each part and the ratio complex / real.
#   usage: tools/bench/complex_modes_benchmark.sh [CELLS]    (default 25: 101 400 DOF)
#   env:   FLEXDYN (binary), WORK (output folder), RUNS (runs of the command, default 2),
#          NMODES (default 20), SPIN (rad/s; default half the first real frequency: 7.4121),
#          OPENBLAS_NUM_THREADS (default 2), COMPARATOR (binary; default: built into WORK from
#          /work/shared/bench/cholmod_arpack.cpp, the build line of its header)
# Needs /usr/bin/time (Debian package "time") and bc. The lattice spins about its vertical
# axis (z, through the centre of its base) with Coriolis, softening and stiffening (default).
# Each progress line of flexdyn (stderr) is stamped with the seconds since the start and the
# process's peak RSS so far (VmHWM): the parts are the differences between the stamps.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${FLEXDYN:-build/bin/flexdyn}
work=${WORK:-out/bench/complex}
runs=${RUNS:-2}
nmodes=${NMODES:-20}
cells=${1:-25}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-2}
mkdir -p "$work"
work=$(cd "$work" && pwd)
comparator_src=/work/shared/bench/cholmod_arpack.cpp
comparator=${COMPARATOR:-$work/cholmod_arpack}
if [ ! -x "$comparator" ]; then
  g++ -O2 -march=native -o "$comparator" "$comparator_src" -I/usr/include/suitesparse \
    -lcholmod -larpack -llapack -lblas
fi

load() { awk '{printf "%s %s %s", $1, $2, $3}' /proc/loadavg; }

# stamp PIDFILE: "seconds peak_rss_MB line" for each line of stdin; PIDFILE holds the pid of
# /usr/bin/time, whose only child is the measured process.
stamp() {
  local t0 now child hwm
  t0=$(date +%s.%N)
  while IFS= read -r line; do
    now=$(date +%s.%N)
    hwm=0
    child=$(cat "/proc/$(cat "$1")/task/"*/children 2>/dev/null | awk '{print $1}') || true
    [ -n "$child" ] && hwm=$(awk '/VmHWM/{printf "%.0f", $2/1024}' "/proc/$child/status" 2>/dev/null)
    printf '%8.2f %6s %s\n' "$(echo "$now - $t0" | bc)" "${hwm:-0}" "$line"
  done
}

# measure NAME CMD...: CMD under /usr/bin/time -v, stderr stamped into NAME.err, stdout NAME.out
measure() {
  local name=$1
  shift
  (
    (
      echo "$BASHPID" >"$name.pid"
      exec /usr/bin/time -v -o "$name.time" "$@"
    ) 2>&1 >"$name.out" | stamp "$name.pid" >"$name.err"
  ) || true
}
wall() { awk -F': ' '/Elapsed \(wall clock\)/{print $2}' "$1.time" |
  awk -F: '{ if (NF == 3) print $1*3600+$2*60+$3; else print $1*60+$2 }'; }
rss() { awk -F': ' '/Maximum resident set size/{printf "%.0f", $2/1024}' "$1.time"; }
at() { awk -v p="$2" 'index($0, p) {print $1; exit}' "$1.err"; } # stamp of the first line with p
hwm() { awk -v p="$2" 'index($0, p) {print $2; exit}' "$1.err"; }
sub() { echo "$1 - $2" | bc -l; }

deck="$work/lattice_$cells.bdf"
"$bin" mesh lattice --nx "$cells" --ny "$cells" --nz "$cells" --clamp-base --out "$deck" 2>/dev/null
rm -rf "$work/mtx_$cells"
"$bin" modes "$deck" --export-matrices "$work/mtx_$cells" --quiet
dofs=$(($(wc -l <"$work/mtx_$cells/dofs.csv") - 1))
half=$(printf '%g' "$(echo "$cells / 2" | bc -l)")
# Half the first real frequency: 2.3593474 Hz at 25 cells (docs/performance.md), else computed.
[ -n "${SPIN:-}" ] || [ "$cells" != 25 ] || SPIN=$(echo "3.141592653589793 * 2.3593474" | bc -l)
if [ -z "${SPIN:-}" ]; then
  "$bin" modes "$deck" --out "$work/f1.h5" --component lattice --nmodes 1 --quiet >"$work/f1.out"
  f1=$(awk '$1 == 1 && NF >= 2 {print $2; exit}' "$work/f1.out")
  SPIN=$(echo "3.141592653589793 * $f1" | bc -l)
fi
spin=$(printf '%.4f' "$SPIN")
echo "lattice $cells^3 cells, clamped base, $dofs DOF; spin $spin rad/s about z through" \
  "($half, $half, 0), Coriolis + softening + stiffening; $nmodes modes / pairs;" \
  "OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS, $(nproc) cores"
for r in $(seq 1 "$runs"); do
  l0=$(load)
  n="$work/cmp_$r"
  measure "$n" "$comparator" "$work/mtx_$cells/K.mtx" "$work/mtx_$cells/M.mtx" "$nmodes"
  l1=$(load)
  n="$work/run_$r"
  rm -f "$work/db_$r.h5"
  measure "$n" "$bin" modes "$deck" --out "$work/db_$r.h5" --component lattice --nmodes "$nmodes" \
    --spin-rate "${spin}rad/s" --spin-axis 0,0,1 --spin-point "$half,$half,0"
  l2=$(load)
  t_r1=$(at "$n" "modes: $nmodes returned")
  real=$(sed -n 's/.* factorisations, \([0-9.]*\) s$/\1/p' "$n.out" | head -1) # RealModeSolver's
  t_r0=$(sub "$t_r1" "$real")
  t_k=$(at "$n" "factor K: ")
  t_kf=$(sed -n 's/.*analysis \([0-9.e+-]*\) s, factorisation \([0-9.e+-]*\) s.*/\1 \2/p' "$n.err")
  t_a=$(at "$n" "Arnoldi run 1")
  t_f=$(at "$n" "refinement")
  t_s=$(at "$n" "inertia of H")
  t_end=$(wall "$n")
  read -r ka kf <<<"$t_kf"
  complex=$(sub "$t_s" "$t_r1")
  echo
  echo "run $r (load before comparator ; flexdyn ; after: $l0 ; $l1 ; $l2)"
  printf '  %-66s %9s %9s\n' part "wall s" "peak MB"
  row() { printf '  %-66s %9.2f %9s\n' "$1" "$2" "$3"; }
  row "deck, assembly, constraints" "$t_r0" "-"
  row "real modes: eigensolve (LLt, Lanczos, MUMPS Sturm count)" "$real" "$(hwm "$n" "modes: $nmodes returned")"
  row "spin matrices + static solve (CHOLMOD K+K_c) + K_G + K' analysis" "$(sub "$(sub "$t_k" "$t_r1")" "$kf")" "-"
  row "factor K' (CHOLMOD LLt)" "$kf" "$(hwm "$n" "factor K: ")"
  row "Arnoldi (ARPACK dnaupd/dneupd + solves)" "$(sub "$t_a" "$t_k")" "$(hwm "$n" "Arnoldi run 1")"
  row "refinement (block purification, Rayleigh quotients, R-R)" "$(sub "$t_f" "$t_a")" "$(hwm "$n" "refinement")"
  row "Sturm count (MUMPS LDLt of the 2n real form of H(omega))" "$(sub "$t_s" "$t_f")" "$(hwm "$n" "inertia of H")"
  row "complex modes: all of the spin's work" "$complex" "-"
  row "output (HDF5), exit" "$(sub "$t_end" "$t_s")" "-"
  row "whole command (/usr/bin/time)" "$t_end" "$(rss "$n")"
  printf '  ratio complex / real eigensolve: %.2f\n' "$(echo "$complex / $real" | bc -l)"
  grep -h "analysis\|Arnoldi run\|inertia of H" "$n.err" | cut -c17- | sed 's/^/    /'
  c="$work/cmp_$r"
  c_total=$(sed -n 's/.*total=\([0-9.]*\).*/\1/p' "$c.out")
  c_load=$(sed -n 's/TIMES load=\([0-9.]*\).*/\1/p' "$c.out")
  printf '  comparator cholmod_arpack (real, %s modes): %s s total (%s s reading), wall %s s, %s MB;' \
    "$nmodes" "$c_total" "$c_load" "$(wall "$c")" "$(rss "$c")"
  printf ' flexdyn real eigensolve / comparator (excl. reading): %.2f\n' \
    "$(echo "$real / ($c_total - $c_load)" | bc -l)"
  grep -h "^TIMES\|^arpack" "$c.out" | sed 's/^/    /'
done
