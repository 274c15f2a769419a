#!/usr/bin/env bash
# flexdyn modes --engine slepc under mpirun -n 2 against the default engine, through the program:
# the same mode table, database layout and Sturm count; rank 1 prints nothing.
# usage: slepc_modes_cli.sh FLEXDYN MPIEXEC [mpiexec flags...]
set -euo pipefail
flexdyn=$(realpath "$1") mpiexec=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$flexdyn" mesh lattice --nx 4 --ny 4 --nz 6 --out free.bdf >/dev/null 2>&1
for request in "--nmodes 14" "--band 20,60"; do
  rm -f a.h5 b.h5
  # shellcheck disable=SC2086 # the request is two words
  "$flexdyn" modes free.bdf --out a.h5 --component c $request -q >a.txt
  # shellcheck disable=SC2086
  "$mpiexec" -n 2 "$@" "$flexdyn" modes free.bdf --out b.h5 --component c $request --engine slepc \
    >b.txt 2>b.err
  # The mode table (frequencies to 6 decimals) and the Sturm count, not the path or timings.
  table() { grep -E '^ +[0-9]+ ' "$1"; grep -o 'Sturm count [0-9]*' "$1"; }
  diff <(table a.txt) <(table b.txt) || { echo "FAIL: $request: mode tables differ"; exit 1; }
  if command -v h5ls >/dev/null; then # hdf5-tools, when installed
    diff <(h5ls -r a.h5) <(h5ls -r b.h5) || { echo "FAIL: $request: layouts differ"; exit 1; }
  fi
  [ "$(grep -c 'SLEPc engine on 2 MPI rank' b.err)" -eq 1 ] ||
    { echo "FAIL: $request: progress not from rank 0 alone"; cat b.err; exit 1; }
  echo "ok: $request ($(grep -cE '^ +[0-9]+ ' a.txt) modes)"
done
