#!/usr/bin/env bash
# bench_query.sh: wall-clock time from process start to exit of ewdls-query lookups
# against `h5dump -A` reading the attributes of the same database, best of N runs.
# Run on demand (make bench, or by hand); never a ctest.
#
# Usage: tests/bench/bench_query.sh [BIN_DIR] [N]     (default build/bin, N = 5)
# Environment: EWDLS_DB the database (default tables/ewdls.h5); EWDLS_H2_DB a database
# with an /h2 group for gamma and scene (default: EWDLS_DB if it has one, else a
# synthetic database on the /h2 grid of the shipped scene, written by
# `test_scene --make-db FILE shipped` from the build's tests directory).
#
# Requirements checked (issue 5): a 10-point query within a few (here: 5) times
# `h5dump -A`; a 10000-point scan at most 3 times the same query with 10 points.
# With strace on PATH the table also shows how many bytes each process read from the
# database file (a G query must not read the Q grids).
set -u
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
bin=${1:-$src/build/bin}
runs=${2:-5}
q=$bin/ewdls-query
db=${EWDLS_DB:-$src/tables/ewdls.h5}
for need in "$q" "$(command -v h5dump)"; do
  if [ ! -x "$need" ]; then
    echo "bench_query: $need missing (build first; h5dump: apt-get install hdf5-tools)" >&2
    exit 2
  fi
done
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

h2db=${EWDLS_H2_DB:-}
if [ -z "$h2db" ]; then
  if h5dump -n "$db" 2>/dev/null | grep -q ' /h2/H_par$'; then
    h2db=$db
  elif [ -x "$bin/../tests/test_scene" ] && "$bin/../tests/test_scene" --make-db "$scratch/h2.h5" shipped; then
    h2db=$scratch/h2.h5
  fi
fi

now_ns() { date +%s%N; }
# best_ms CMD...: the shortest of $runs wall-clock times in ms (stdout discarded)
best_ms() {
  local best= t0 t1 dt i
  for ((i = 0; i < runs; i++)); do
    t0=$(now_ns)
    "$@" >/dev/null 2>"$scratch/err" || { echo "FAILED"; return; }
    t1=$(now_ns)
    dt=$(((t1 - t0) / 1000))
    if [ -z "$best" ] || [ "$dt" -lt "$best" ]; then best=$dt; fi
  done
  awk -v us="$best" 'BEGIN { printf "%.1f", us / 1000 }'
}
# bytes_read FILE CMD...: bytes the process read from FILE (strace -y), or "-"
bytes_read() {
  local file=$1
  shift
  if ! command -v strace >/dev/null; then echo "-"; return; fi
  strace -f -y -e trace=read,pread64 -o "$scratch/trace" "$@" >/dev/null 2>&1
  awk -v f="$(readlink -f "$file")" 'index($0, "<" f ">") { sub(/.*= /, ""); s += $0 } END { printf "%d", s }' "$scratch/trace"
}

LAB="--lambda 632.8 --n-glass 1.736 --n-solvent 1.33 --alpha-i 62 --radius 100 --temperature 293.15 --viscosity 1.0016 --phi 0.1"
# name | points | database | command (run with the database appended as --db)
cases=(
  "startup (--version)|0|-|$q --version"
  "h5dump -A|0|$db|h5dump -A $db"
  "info|0|$db|$q info --db $db"
  "g|10|$db|$q g --kd 0.1:1:0.1 --db $db"
  "dsb --kd|10|$db|$q dsb --phi 0.1 --kd 0.1:1:0.1 --db $db"
  "s2|10|$db|$q s2 --kd 1 --qperp 1 --qpar 1:10:1 --db $db"
  "s2|10000|$db|$q s2 --kd 1 --qperp 1 --qpar 0.2:19.998:0.00198 --db $db"
)
if [ -n "$h2db" ]; then
  if "$q" gamma --help >/dev/null 2>&1; then
    cases+=("gamma|10|$h2db|$q gamma --kd 1 --qperp 1 --qpar 1:5.5:0.5 --phi 0.1 --db $h2db"
      "gamma|10000|$h2db|$q gamma --kd 1 --qperp 1 --qpar 0.2:5.1998:0.0005 --phi 0.1 --db $h2db")
  fi
  # s2 takes S2_dist from /h2 when the database has it (query/cmd_s2.c), by quadrature if not
  if [ "$h2db" != "$db" ]; then
    cases+=("s2 (/h2)|10|$h2db|$q s2 --kd 1 --qperp 1 --qpar 1:10:1 --db $h2db"
      "s2 (/h2)|10000|$h2db|$q s2 --kd 1 --qperp 1 --qpar 0.2:19.998:0.00198 --db $h2db")
  fi
  cases+=("scene|10|$h2db|$q scene $LAB --theta 30:120:10 --alpha-r 10 --db $h2db"
    "scene|10000|$h2db|$q scene $LAB --theta 20.008:100:0.008 --alpha-r 10 --db $h2db")
fi

echo "ewdls-query timing, best of $runs runs, wall clock from process start to exit"
echo "machine: $(nproc) cores, $(uname -m); database: $db; /h2 database: ${h2db:-none}"
printf "%-22s %7s %11s %10s %12s\n" "query" "points" "best [ms]" "x h5dump" "bytes read"
declare -A ms
ref=
for c in "${cases[@]}"; do
  IFS='|' read -r name pts file cmd <<<"$c"
  # shellcheck disable=SC2086 # word splitting of the command line is intended
  t=$(best_ms $cmd)
  [ "$name" = "h5dump -A" ] && ref=$t
  ms["$name|$pts"]=$t
  ratio=$(awk -v t="$t" -v r="${ref:-0}" 'BEGIN { if (r > 0 && t + 0 == t) printf "%.1f", t / r; else printf "-" }')
  if [ "$file" = "-" ]; then by="-"; else by=$(bytes_read "$file" $cmd); fi
  printf "%-22s %7s %11s %10s %12s\n" "$name" "$pts" "$t" "$ratio" "$by"
done

echo
echo "requirements (10 points <= 5 x h5dump -A; 10000 points <= 3 x 10 points):"
for name in g "dsb --kd" s2 "s2 (/h2)" gamma scene; do
  t10=${ms["$name|10"]:-}
  case "$t10" in "" | FAILED) continue ;; esac
  awk -v n="$name" -v t="$t10" -v r="$ref" 'BEGIN { printf "  %-10s 10 points: %6.1fx h5dump -A  %s\n", n, t / r, t <= 5 * r ? "ok" : "SLOW" }'
  t1e4=${ms["$name|10000"]:-}
  case "$t1e4" in "" | FAILED) continue ;; esac
  awk -v n="$name" -v t="$t1e4" -v r="$t10" 'BEGIN { printf "  %-10s 10000 points: %6.1fx 10 points  %s\n", n, t / r, t <= 3 * r ? "ok" : "SLOW" }'
done
