#!/usr/bin/env bash
# flexdyn sweep under mpirun -n 2 against the same sweep run by one process: sweep.csv and
# envelope.csv the same bytes (the reference is the serial run; both into the same DIR path,
# one after the other, so that nothing but the ranks differs), rank 1's progress tagged, the
# cases split between the ranks (case k on rank (k - 1) mod 2). The case: the report's Table 3
# (data/scenarios/table3_simulate.toml, 0.5 s) over 3 centre masses and 2 step magnitudes, one
# mass invalid (a failed case must gather too).
# usage: sweep_mpirun.sh FLEXDYN MPIEXEC [mpiexec flags...]
set -euo pipefail
flexdyn=$(realpath "$1") mpiexec=$2
shift 2
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$flexdyn" modes "$source_dir/data/decks/table1_table3_cantilever.bdf" --out cantilever.h5 \
  --component cantilever --nmodes 10 --interface 1 --normalize grid:41,2 -q >/dev/null
sed -e 's/^duration = 2.0/duration = 0.5/' -e 's/table1_table3_cantilever.h5/cantilever.h5/' \
  "$source_dir/data/scenarios/table3_simulate.toml" >base.toml
cat >s.toml <<'TOML'
scenario = "base.toml"
[[parameter]]
key = "station.mass"
values = [2.0, -1.0, 5.0]
[[parameter]]
key = "load.magnitude"
values = [5.0, 10.0]
TOML
"$flexdyn" sweep s.toml --out out --jobs 1 -q 2>serial.err
mv out serial
"$mpiexec" -n 2 "$@" "$flexdyn" sweep s.toml --out out 2>mpi.err
for f in sweep.csv envelope.csv; do
  cmp "serial/$f" "out/$f" || { echo "FAIL: $f differs from the serial run's"; diff "serial/$f" "out/$f" | head; exit 1; }
done
grep -q '^flexdyn sweep \[rank 1\]: case 2 ok' mpi.err ||
  { echo "FAIL: case 2 did not run on rank 1"; cat mpi.err; exit 1; }
grep -q '^flexdyn sweep \[rank 0\]: case 1 ok' mpi.err ||
  { echo "FAIL: case 1 did not run on rank 0"; cat mpi.err; exit 1; }
[ "$(grep -c '^flexdyn sweep: 6 cases: 4 ok, 2 failed (3, 4)' mpi.err)" -eq 1 ] ||
  { echo "FAIL: the summary is not rank 0's alone"; cat mpi.err; exit 1; }
echo "ok: 6 cases on 2 ranks, sweep.csv and envelope.csv as the serial run's"
