#!/usr/bin/env bash
# ewdls-gen build reports the wall and CPU time of every step on stderr (gen/steps.h,
# docs/accuracy.md §5 "Where the time goes"): the mobility stages (cache lookup, solve,
# cache saves), the steps between them (distinct-part plan, H2 integrals, s2_dist), the
# kd stages, the writing of each group and the commit, then the total and the time no
# step covered.  A stage's final cache save runs in the background (gen/samples.h): its
# own line says so and does not count towards the total; the wait for it does.  Checked on a small scene with every stage (smoke preset: seconds):
#  - every expected step has exactly one line "ewdls-gen: time STEP: wall W s, cpu C s"
#    with W, C >= 0 (finite numbers), and stdout stays empty;
#  - the steps add up: the sum of the printed step walls (the background lines left out)
#    equals the printed total minus the printed "outside the steps" to the printed
#    rounding (0.5 ms per number), and the outside part is not negative (how small it
#    is, is a timing: on a loaded machine a 0.06 s run's start and end exceeded 5 % of it,
#    so that belongs to the step report's users, not to a test);
#  - a rerun of the distinct part alone from the full cache solves nothing and still
#    reports each of its steps.
# Usage: step_times.sh BIN_DIR SOURCE_DIR
set -u
bin=$1
source "$(dirname "$0")/common.bash"
gen="$bin/ewdls-gen"
printf 'g1_kd = 1.9:2.3:0.1\ng2 = yes\nh2_kd = 40,50\nh2_qperp = 0,1\nh2_qpar = 1,2\n' >"$tmp/all.scene"
args=(build --scene "$tmp/all.scene" --accuracy smoke --threads 2 --cache "$tmp/c.h5")

steps=("cache load" "self part: rules" "self part: cache lookup" "self part: solve" "self part: final cache save (in the background)" "self part: waiting for its final cache save"
       "self part: Delta sums" "distinct part: plan" "distinct part: cache lookup" "distinct part: solve"
       "distinct part: final cache save (in the background)" "distinct part: waiting for its final cache save" "distinct part: H2 integrals (both orders)" "s2_dist" "g1+moments" "g2"
       "write: open, provenance" "write /single_sphere (computed here)" "write /g1, /structure, /moments"
       "write /self, /g2" "write /h2" "write: commit (flush, fsync, read back, rename)" "total")
check_log() { # LOG STDOUT STEP...: the checks above on one run's stderr
  local log=$1 out=$2 s n
  shift 2
  [ ! -s "$out" ] && ok || ko "stdout not empty: $(head -3 "$out")"
  for s in "$@"; do
    n=$(grep -c -F "ewdls-gen: time $s: wall " "$log")
    [ "$n" = 1 ] && ok || ko "step '$s': $n lines in $(grep 'time ' "$log")"
  done
  # every time line: two non-negative numbers
  awk '/^ewdls-gen: time / && !/outside the steps/ {
         if (!match($0, /: wall [0-9]+\.[0-9]+ s, cpu [0-9]+\.[0-9]+ s$/)) bad++ }
       END { exit bad > 0 }' "$log" && ok || ko "malformed time lines: $(grep 'time ' "$log")"
  # sum of the steps = total - outside, to 0.5 ms of rounding per printed number
  awk '/^ewdls-gen: time / { w = $0; sub(/.*: wall /, "", w); sub(/ s.*/, "", w)
         if ($0 ~ /time total:/) total = w; else if ($0 ~ /outside the steps/) outside = w
         else if ($0 !~ /\(in the background\)/) { sum += w; n++ } }
       END { tol = 0.0005 * (n + 2); d = sum - (total - outside); if (d < 0) d = -d
             exit !(n > 0 && d <= tol && outside >= -tol) }' "$log" &&
    ok || ko "steps do not add up: $(grep 'time ' "$log")"
}
"$gen" "${args[@]}" --out "$tmp/a.h5" >"$tmp/a.out" 2>"$tmp/a.log" && ok || ko "build: $(tail -3 "$tmp/a.log")"
check_log "$tmp/a.log" "$tmp/a.out" "${steps[@]}"
grep -q "time self part: periodic cache saves" "$tmp/a.log" || grep -q "time distinct part: periodic cache saves" "$tmp/a.log" ||
  echo "note: no periodic save in this short run (the first comes 2 s into a stage)"
# the distinct part alone from the full cache: nothing solved, every step still reported
printf 'single_sphere = no\ng1 = no\nh2_kd = 40,50\nh2_qperp = 0,1\nh2_qpar = 1,2\n' >"$tmp/h2.scene"
"$gen" build --scene "$tmp/h2.scene" --accuracy smoke --threads 2 --cache "$tmp/c.h5" --out "$tmp/b.h5" >"$tmp/b.out" \
  2>"$tmp/b.log" && ok || ko "rebuild: $(tail -3 "$tmp/b.log")"
check_log "$tmp/b.log" "$tmp/b.out" "cache load" "distinct part: plan" "distinct part: cache lookup" "distinct part: solve" \
  "distinct part: final cache save (in the background)" "distinct part: waiting for its final cache save" "distinct part: H2 integrals (both orders)" "s2_dist" "write: open, provenance" \
  "write /h2" "write: commit (flush, fsync, read back, rename)" "total"
grep -q "(0 mobility samples computed" "$tmp/b.log" && ok || ko "rebuild solved samples: $(tail -1 "$tmp/b.log")"
finish
