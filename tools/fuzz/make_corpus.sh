#!/usr/bin/env bash
# Seed corpus of the fuzz targets (tools/fuzz/README.md), drawn from data/ into OUT/<target>/:
#   bulk_data       every shipped deck; a deck that INCLUDEs a file gets it after a 0x01 byte,
#                   its INCLUDE line renamed to inc.bdf (the target writes that part beside it)
#   scenario        every shipped scenario
#   force_history   every force history the shipped scenarios name
#   <target>        the hand-made seeds in tools/fuzz/seeds/<target>, for any target
#   results_reader  a few encoded files (the byte layout of targets/results_reader.cpp)
#   tools/fuzz/make_corpus.sh OUT
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:?usage: make_corpus.sh OUT}
mkdir -p "$out"/{bulk_data,scenario,force_history,results_reader}

n=0
while IFS= read -r deck; do
  n=$((n + 1))
  seed="$out/bulk_data/$n-$(basename "$deck")"
  include=$(sed -n "s/^ *INCLUDE *['\"]\{0,1\}\([^'\"]*\)['\"]\{0,1\} *$/\1/Ip" "$deck" | head -1)
  if [ -n "$include" ] && [ -f "$(dirname "$deck")/$include" ]; then
    sed "s/^ *INCLUDE .*/INCLUDE 'inc.bdf'/I" "$deck" > "$seed"
    printf '\001' >> "$seed"
    cat "$(dirname "$deck")/$include" >> "$seed"
  else
    cp "$deck" "$seed"
  fi
done < <(find "$root/data/decks" -name '*.bdf' -size -64k | sort)

cp "$root"/data/scenarios/*.toml "$out/scenario/"

for dir in "$root"/tools/fuzz/seeds/*/; do
  mkdir -p "$out/$(basename "$dir")"
  cp "$dir"* "$out/$(basename "$dir")/"
done
n=0
grep -ho '"\(step\|triangle\|half-sine\|csv\):[^"]*"' "$root"/data/scenarios/*.toml | sort -u |
  while IFS= read -r spec; do
    n=$((n + 1))
    printf '%s' "${spec//\"/}" > "$out/force_history/scenario-$n"
  done

# Item bytes: kind (0 float dataset, 1 integer dataset, 2-3 attribute), path depth and names
# (0 time, 1 loads, 2 grids, 3 array1, 4 force), rank and dims, a units flag and string, values;
# an attribute: its object (1 the root), a name (1, then 2 units_time), a type (0 string), text.
one='\077\360\000\000\000\000\000\000' # 1.0, big-endian bytes
printf "\000\000\000\001\003\001\001s$one$one$one" > "$out/results_reader/time"
printf "\000\000\000\001\002\000$one$one\000\002\001\004\002\002\002\003\000$one$one$one$one$one$one\002\001\001\002\000\001s" > "$out/results_reader/loads"
printf "\001\000\000\001\002\000$one$one" > "$out/results_reader/integer_time"
