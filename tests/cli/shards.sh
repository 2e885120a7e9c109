#!/usr/bin/env bash
# The mobility-sample cache and shards (generator issue): a rerun with unchanged
# hydrodynamics computes no sample; the shards of a run, merged, give exactly the
# unsharded run's cache, and a build from the merged cache is bitwise the unsharded
# database.  A tiny distinct-part scene at the smoke preset (~7000 configurations).
# Usage: shards.sh BIN_DIR SOURCE_DIR
set -u
bin=$1
source "$(dirname "$0")/common.bash"
gen="$bin/ewdls-gen"
scene="$tmp/tiny.scene"
printf '# one kd slice, two Q_perp, two Q_par\nsingle_sphere = no\ng1 = no\nh2_kd = 20\nh2_qperp = 0,1\nh2_qpar = 1,2\n' >"$scene"
args=(build --scene "$scene" --accuracy smoke)

same() { # same FILE_A FILE_B DATASET: bitwise equal data
  h5dump -d "$3" -b LE -o "$tmp/x.bin" "$1" >/dev/null 2>&1 && h5dump -d "$3" -b LE -o "$tmp/y.bin" "$2" >/dev/null 2>&1 &&
    cmp -s "$tmp/x.bin" "$tmp/y.bin"
}

"$gen" "${args[@]}" --threads 2 --out "$tmp/full.h5" --cache "$tmp/full.cache.h5" 2>"$tmp/full.log" && ok || ko "unsharded run"
n=$(sed -n 's/.*(\([0-9]*\) mobility samples computed.*/\1/p' "$tmp/full.log")
[ -n "$n" ] && [ "$n" -gt 1000 ] && ok || ko "unsharded run computed '$n' samples"

# A rerun with the cache computes nothing and writes the same tables.
"$gen" "${args[@]}" --threads 1 --out "$tmp/again.h5" --cache "$tmp/full.cache.h5" 2>"$tmp/again.log" && ok || ko "rerun"
grep -q "(0 mobility samples computed, $n reused)" "$tmp/again.log" && ok || ko "rerun recomputed samples: $(tail -1 "$tmp/again.log")"
for d in /h2/H_par /h2/H_perp /h2/H_I /h2/H_R /h2/S2_dist /h2/H_par_err /h2/H_R_err; do
  same "$tmp/full.h5" "$tmp/again.h5" "$d" && ok || ko "$d differs after a cached rerun"
done

# Two shards (one with 1 thread, one with 2), merged.
"$gen" "${args[@]}" --threads 1 --shard 0/2 --cache "$tmp/s0.h5" 2>/dev/null && ok || ko "shard 0/2"
"$gen" "${args[@]}" --threads 2 --shard 1/2 --cache "$tmp/s1.h5" 2>/dev/null && ok || ko "shard 1/2"
"$gen" merge --out "$tmp/merged.h5" "$tmp/s1.h5" "$tmp/s0.h5" 2>/dev/null && ok || ko "merge"
for d in /cache/key /cache/mu; do
  same "$tmp/full.cache.h5" "$tmp/merged.h5" "$d" && ok || ko "$d: merged shards differ from the unsharded cache"
done
"$gen" "${args[@]}" --threads 2 --out "$tmp/sharded.h5" --cache "$tmp/merged.h5" 2>"$tmp/sharded.log" && ok || ko "build from merged"
grep -q "(0 mobility samples computed" "$tmp/sharded.log" && ok || ko "build from the merged cache computed samples"
for d in /h2/H_par /h2/H_perp /h2/H_I /h2/H_R /h2/H_perp_err; do
  same "$tmp/full.h5" "$tmp/sharded.h5" "$d" && ok || ko "$d differs between the sharded and the unsharded run"
done

# Bad input: exit 2, one line, nothing on stdout.
for bad in "--shard 2/2" "--shard 0/0" "--shard x" "--shard 1/2"; do
  out=$("$gen" "${args[@]}" $bad --out "$tmp/b.h5" 2>"$tmp/err"); rc=$?
  [ "$rc" -eq 2 ] && [ -z "$out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "--shard" "$tmp/err" && ok ||
    ko "$bad: rc=$rc $(cat "$tmp/err")"
done
out=$("$gen" merge --out "$tmp/m2.h5" "$tmp/full.h5" 2>"$tmp/err"); rc=$?
[ "$rc" -eq 2 ] && [ -z "$out" ] && grep -q "not a mobility cache" "$tmp/err" && ok || ko "merge of a database: rc=$rc $(cat "$tmp/err")"
out=$("$gen" merge --out "$tmp/m2.h5" 2>"$tmp/err"); rc=$?
[ "$rc" -eq 2 ] && [ -z "$out" ] && ok || ko "merge without inputs: rc=$rc"
printf 'h2_kd = 1\nh2_qpar = 1\n' >"$tmp/half.scene"
out=$("$gen" build --scene "$tmp/half.scene" --out "$tmp/b.h5" 2>"$tmp/err"); rc=$?
[ "$rc" -eq 2 ] && [ -z "$out" ] && grep -q "go together" "$tmp/err" && ok || ko "incomplete h2 scene: rc=$rc $(cat "$tmp/err")"
printf 'h2_kd = 1\nbogus = 3\n' >"$tmp/bad.scene"
out=$("$gen" build --scene "$tmp/bad.scene" --out "$tmp/b.h5" 2>"$tmp/err"); rc=$?
[ "$rc" -eq 2 ] && grep -q "line 2" "$tmp/err" && ok || ko "unknown scene key: rc=$rc $(cat "$tmp/err")"
finish
