#!/usr/bin/env bash
# Error against run time of the generator's accuracy presets (generator issue;
# results in docs/accuracy.md).  For each preset it builds, from scratch (no cache),
#   the Table 1 scene (G2 at every kd; the table compares kd = 0.2, 1, 5), and
#   a small H2_dist scene (kd = 20, Q_par d = 0.5, 2, Q_perp d = 0, 2),
# times each build, then prints values, stored error estimates and actual errors
# against the highest preset given, and draws error vs time.  Run on demand (hours
# with "high"; smoke + draft + standard take ~15 min on 2 cores).
# usage: bench_accuracy.sh BIN_DIR BENCH_DIR OUT_DIR [PRESET...]   (default: smoke draft standard high)
set -eu
bin=$1; bench=$2; out=$3; shift 3
presets=("$@"); [ ${#presets[@]} -gt 0 ] || presets=(smoke draft standard high)
mkdir -p "$out"
printf '# bench_accuracy.sh H2 scene\nsingle_sphere = no\ng1 = no\nh2_kd = 20\nh2_qperp = 0,2\nh2_qpar = 0.5,2\n' >"$out/h2.scene"
g=(); h=()
for p in "${presets[@]}"; do
  for s in table1 h2; do
    scene=$s; [ $s = h2 ] && scene="$out/h2.scene"
    t0=$(date +%s.%N)
    "$bin/ewdls-gen" build --scene "$scene" --accuracy "$p" --threads 2 --out "$out/$s-$p.h5" 2>"$out/$s-$p.log"
    t=$(echo "$(date +%s.%N) - $t0" | bc)
    echo "$s $p: $t s" >&2
    [ $s = table1 ] && g+=("$p=$t=$out/$s-$p.h5") || h+=("$p=$t=$out/$s-$p.h5")
  done
done
"$bench/bench_accuracy" "$out/accuracy.svg" "${g[@]}" -- "${h[@]}"
