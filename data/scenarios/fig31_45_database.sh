#!/usr/bin/env bash
# Figures 31-45: the decks and the modal database of the report's load studies with the rollup
# array, for fig31_array_modes.toml, fig34_flexible_core.toml, fig38_pulse_magnitude.toml,
# fig40_zero_g_station.toml, fig42_in_plane.toml, fig43_out_of_plane.toml,
# fig44_two_modules.toml, fig45_four_modules.toml, fig45_twelve_appendages.toml and the sweeps
# fig39_sweep.toml and fig41_sweep.toml (flexdyn sweep). In OUTDIR (default: this
# script's folder):
#   decks/             flexdyn mesh station (core.bdf, module.bdf, ...) and
#                      decks/full_noarrays.bdf (the zero-G station without its wings: the rigid
#                      station of fig40_zero_g_station.toml)
#   decks/wing.bdf     flexdyn mesh rollup-array: the report's rollup wing (Table 4; x along the
#                      boom from the root grid 1, y across, z normal; 2930 lbf, in with WTMASS)
#   rollup.h5          core: 20 modes (6 rigid + 14 elastic, 5.03 .. 37.3 Hz), free-free;
#                      array: 100 cantilever modes at grid 1 (0.065 .. 7.0 Hz: the four symmetry
#                      sets of the whole wing, their strip families, boom and supports);
#                      module: 2 cantilever modes at grid 2000 (the 8.48 Hz bending pair)
# The array modes the scenarios keep are ranked by `flexdyn select rollup.h5 --component array`
# (interface participation, Table 2): in-plane (the wing's y, station x) 3, 84, 43, 83 by m_eff,y
# (3.05, 0.52, 0.21, 0.18 lb-s^2/in of the wing's 7.59); out-of-plane (the wing's z, station y)
# 2, 42, 82 by m_eff,z (3.37, 0.34, 0.20) and by MPF_ry, and 22 (MPF_ry 0.16) before 95 (m_eff,z
# 0.37), whose twin at the same 4.3967 Hz is a twist mode: the split of a degenerate pair is the
# eigensolver's, so one of them alone is not a mode of either symmetry set.
# Usage: fig31_45_database.sh [OUTDIR]     FLEXDYN names the flexdyn binary (default: flexdyn).
set -euo pipefail
out=${1:-$(cd "$(dirname "$0")" && pwd)}
flexdyn=${FLEXDYN:-flexdyn}
mkdir -p "$out/decks"
cd "$out"
"$flexdyn" mesh station --array none --out decks >/dev/null
"$flexdyn" mesh rollup-array --out decks/wing.bdf >/dev/null
rm -f rollup.h5
"$flexdyn" modes decks/core.bdf --out rollup.h5 --component core --nmodes 20 -q >/dev/null
"$flexdyn" modes decks/wing.bdf --out rollup.h5 --component array --nmodes 100 --interface 1 -q >/dev/null
"$flexdyn" modes decks/module.bdf --out rollup.h5 --component module --nmodes 2 --interface 2000 -q >/dev/null
echo "$0: wrote $out/decks and $out/rollup.h5"
