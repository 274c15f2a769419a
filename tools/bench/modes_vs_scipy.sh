#!/usr/bin/env bash
# Benchmark: `flexdyn modes --nmodes 50` against SciPy's eigsh(K, 50, M, sigma=0) on the same
# exported matrices, in one run, for clamped steel-tube lattices of about 1e4, 1e5 and 5e5 DOF.
# Reports wall time and peak memory of both and their ratios, the machine load before each run,
# and flexdyn's time split (factorisations, Lanczos solves).
#   usage: tools/bench/modes_vs_scipy.sh [SIZES...]    (sizes: 11 25 43 = cells per side)
#   env:   FLEXDYN (binary), WORK (output folder), OPENBLAS_NUM_THREADS (default 2, both tools),
#          PEER_TIMEOUT (seconds for SciPy, default 2400)
# Needs /usr/bin/time (Debian package "time"), coreutils timeout and python3-scipy.
# SciPy's shift-invert uses SuperLU (splu), which is single-threaded; OpenBLAS threads only
# reach its ARPACK vector operations.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${FLEXDYN:-build/bin/flexdyn}
work=${WORK:-out/bench/modes}
peer_timeout=${PEER_TIMEOUT:-2400}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-2}
nmodes=50
mkdir -p "$work"
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(11 25 43)

# shellcheck source=tools/bench/measure.sh
. tools/bench/measure.sh

echo "OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS, SciPy timeout ${peer_timeout} s, $(nproc) cores," \
  "$(awk '/MemTotal/{printf "%.0f GiB", $2/1048576}' /proc/meminfo)"
printf '%6s %8s | %9s %8s %7s | %9s %8s %7s | %6s %6s %5s | %s\n' cells dofs \
  "flexdyn_s" "eig_s" "RSS_MB" "scipy_s" "eig_s" "RSS_MB" "total" "eigen" "mem" "load 1/5/15 min"
for n in "${sizes[@]}"; do
  deck="$work/lattice_$n.bdf"
  "$bin" mesh lattice --nx "$n" --ny "$n" --nz "$n" --clamp-base --out "$deck" 2>/dev/null
  rm -rf "$work/mtx_$n" "$work/db_$n.h5"
  "$bin" modes "$deck" --export-matrices "$work/mtx_$n" --quiet
  dofs=$(($(wc -l <"$work/mtx_$n/dofs.csv") - 1))
  load_f=$(load)
  read -r fw fr frc < <(measure "$work/flexdyn_$n" "$bin" modes "$deck" --out "$work/db_$n.h5" \
    --component lattice --nmodes "$nmodes")
  [ "$frc" = 0 ] || echo "flexdyn failed (exit $frc): see $work/flexdyn_$n.err" >&2
  feig=$(awk '/factorisations,/{for (i = 1; i <= NF; ++i) if ($i == "s") print $(i-1)}' \
    "$work/flexdyn_$n.out")
  load_s=$(load)
  read -r sw sr src < <(measure "$work/scipy_$n" timeout "$peer_timeout" /usr/bin/python3 \
    tools/bench/scipy_eigsh.py "$work/mtx_$n" "$nmodes" 0.0)
  seig=$(sed -n 's/.*solve_s=\([0-9.]*\).*/\1/p' "$work/scipy_$n.out")
  if [ "$src" = 0 ] && [ -n "$seig" ]; then
    printf '%6s %8s | %9.2f %8.2f %7s | %9.2f %8.2f %7s | %6.2f %6.2f %5.2f | %s ; %s\n' \
      "$n" "$dofs" "$fw" "$feig" "$fr" "$sw" "$seig" "$sr" "$(echo "$sw / $fw" | bc -l)" \
      "$(echo "$seig / $feig" | bc -l)" "$(echo "$fr / $sr" | bc -l)" "$load_f" "$load_s"
  else
    case $src in
    124) why="timed out after ${peer_timeout} s" ;;
    137) why="killed (SIGKILL: out of memory?)" ;;
    *) why="failed, exit $src" ;;
    esac
    printf '%6s %8s | %9.2f %8.2f %7s | SciPy %s (peak RSS %s MB at the end) | %s ; %s\n' \
      "$n" "$dofs" "$fw" "$feig" "$fr" "$why" "$sr" "$load_f" "$load_s"
  fi
  grep -h "f1=" "$work/scipy_$n.out" | sed 's/^/    scipy: /' || true
  awk 'NR > 4 && NR <= 5' "$work/flexdyn_$n.out" | sed 's/^/    flexdyn first mode: /'
  grep -E "factor K|Krylov-Schur at" "$work/flexdyn_$n.err" | sed 's/^flexdyn modes: /    flexdyn: /'
done
echo "ratios: total = scipy/flexdyn wall time, eigen = scipy/flexdyn eigensolve time," \
  "mem = flexdyn/scipy peak RSS; load = /proc/loadavg before flexdyn ; before SciPy"
