# Shared by the benchmark scripts (sourced): the load before a run and one measured run.

load() { awk '{printf "%s/%s/%s", $1, $2, $3}' /proc/loadavg; } # 1/5/15 min

measure() { # measure LOG CMD...: CMD under /usr/bin/time -v; prints "wall_s rss_mb exit_status"
  local log=$1
  shift
  local rc=0
  /usr/bin/time -v "$@" >"$log.out" 2>"$log.err" || rc=$?
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/{print $2}' "$log.err" |
    awk -F: '{ if (NF == 3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
  rss=$(awk -F': ' '/Maximum resident set size/{printf "%.0f", $2/1024}' "$log.err")
  echo "${wall:-0} ${rss:-0} $rc"
}
