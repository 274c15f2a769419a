#!/usr/bin/env bash
# Figure 49: Figure 48's case (fig48_cmg.toml) for a list of CMG gains K (every `gain = ...`
# line, all three axes), each over 100 s, and per K the maxima the report plots: the station's
# attitude error (max over x, y, z of /control/cmg/attitude_error_*), the interaction torque
# about the hinge axis (/loads/array_1/modal_acceleration/moment, x), the largest transverse
# interaction moment (its y and z) and the CMG torque (/control/cmg/torque_*), from
# `flexdyn peaks --csv`. Writes OUTDIR/fig49.csv and OUTDIR/fig49.png (gnuplot, log K axis);
# the runs' files go to OUTDIR/runs. docs/validation.md, "Figure 49".
# Usage: fig49_cmg_gain_sweep.sh [--gains "K ..."] [--scenario FILE] [--database FILE] OUTDIR
#   --gains     K values, 1/time^2 (default 0.001 0.002 0.005 0.01 0.02 0.05 0.1)
#   --scenario  default: fig48_cmg.toml beside this script
#   --database  the wing's modal database, for every `database = ...` line (default: station.h5
#               beside the scenario)
# FLEXDYN names the flexdyn binary (default: flexdyn on PATH).
set -euo pipefail
usage="usage: $0 [--gains \"K ...\"] [--scenario FILE] [--database FILE] OUTDIR"
gains="0.001 0.002 0.005 0.01 0.02 0.05 0.1"
scenario="$(cd "$(dirname "$0")" && pwd)/fig48_cmg.toml"
database=""
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --gains) gains=${2:?$usage}; shift 2 ;;
    --scenario) scenario=${2:?$usage}; shift 2 ;;
    --database) database=${2:?$usage}; shift 2 ;;
    -h | --help) echo "$usage"; exit 0 ;;
    -*) echo "$usage" >&2; exit 2 ;;
    *) [ -z "$out" ] || { echo "$usage" >&2; exit 2; }; out=$1; shift ;;
  esac
done
[ -n "$out" ] || { echo "$usage" >&2; exit 2; }
flexdyn=${FLEXDYN:-flexdyn}
[ -n "${gains// /}" ] || { echo "$0: no gains" >&2; exit 2; }
[ -f "$scenario" ] || { echo "$0: no scenario $scenario" >&2; exit 1; }
grep -q '^gain = ' "$scenario" || { echo "$0: no 'gain = ' line in $scenario" >&2; exit 1; }
[ -n "$database" ] || database="$(dirname "$scenario")/station.h5"
[ -f "$database" ] || { echo "$0: no modal database $database (see $scenario)" >&2; exit 1; }
database=$(cd "$(dirname "$database")" && pwd)/$(basename "$database")
time_unit=$(sed -n 's/^time = "\(.*\)".*/\1/p' "$scenario")
mkdir -p "$out/runs"
out=$(cd "$out" && pwd)

csv="$out/fig49.csv"
units=""
rows=""
for k in $gains; do
  run="$out/runs/k_$k"
  sed -e "s/^gain = .*/gain = $k/" -e "s/^duration = .*/duration = 100.0/" \
    -e "s|^database = .*|database = \"$database\"|" "$scenario" >"$run.toml"
  "$flexdyn" simulate "$run.toml" --out "$run.h5" -q
  "$flexdyn" peaks "$run.h5" --path /control/cmg --path /loads/array_1/modal_acceleration/moment \
    --csv "$run.peaks.csv" >/dev/null 2>"$run.peaks.err" || { cat "$run.peaks.err" >&2; exit 1; }
  # path,column,peak,signed,time,units: the maxima per quantity, and their units.
  line=$(awk -F, -v k="$k" '
    function keep(i, p, u) { if (p > v[i]) v[i] = p; unit[i] = u }
    NR > 1 && $1 ~ /^\/control\/cmg\/attitude_error_/ { keep(1, $3, $6) }
    NR > 1 && $1 == "/loads/array_1/modal_acceleration/moment" && $2 == "x" { keep(2, $3, $6) }
    NR > 1 && $1 == "/loads/array_1/modal_acceleration/moment" && $2 != "x" { keep(3, $3, $6) }
    NR > 1 && $1 ~ /^\/control\/cmg\/torque_[xyz]$/ { keep(4, $3, $6) }
    END {
      for (i = 1; i <= 4; ++i) if (!(i in unit)) { print "missing quantity " i > "/dev/stderr"; exit 1 }
      printf "%s,%.9g,%.9g,%.9g,%.9g;%s,%s,%s,%s\n", k, v[1], v[2], v[3], v[4],
             unit[1], unit[2], unit[3], unit[4]
    }' "$run.peaks.csv")
  rows+="${line%%;*}"$'\n'
  units=${line#*;}
done
IFS=, read -r u_err u_hinge u_trans u_cmg <<<"$units"
{
  echo "K [1/${time_unit}^2],attitude_error [$u_err],hinge_torque [$u_hinge],transverse_moment [$u_trans],cmg_torque [$u_cmg]"
  printf '%s' "$rows"
} >"$csv"

gnuplot <<EOF
set terminal pngcairo noenhanced size 800,900 font 'Sans,10'
set output '$out/fig49.png'
set datafile separator ','
set key autotitle columnhead
set logscale x
set autoscale xfix
set grid
set multiplot layout 2,1 title 'Figure 49: maxima over 100 s against the CMG gain K'
set ylabel 'max attitude error [$u_err]'
plot '$csv' using 1:2 with linespoints title 'station attitude error'
set xlabel 'K [1/${time_unit}^2]'
set ylabel 'max torque [$u_hinge]'
set logscale y
plot '$csv' using 1:3 with linespoints title 'interaction torque, hinge axis', \
     '' using 1:4 with linespoints title 'interaction moment, transverse', \
     '' using 1:5 with linespoints title 'CMG torque'
unset multiplot
EOF
echo "$0: wrote $csv and $out/fig49.png"
