#!/usr/bin/env bash
# The nightly job's guarantees: an interrupted run (SIGTERM) leaves no file under the
# final name and no temporary file; --resume continues from the checkpoint; the
# resumed result, computed with another thread count, is bitwise the same as an
# uninterrupted run.  The checkpoint is the mobility-sample cache FILE.ckpt.h5.  Uses the "smoke" preset (seconds per height).
# Usage: resume.sh BIN_DIR SOURCE_DIR
set -u
bin=$1
source "$(dirname "$0")/common.bash"
gen="$bin/ewdls-gen"
args=(build --scene table1 --accuracy smoke)

"$gen" "${args[@]}" --threads 2 --out "$tmp/a.h5" 2>/dev/null && ok || ko "uninterrupted run"

"$gen" "${args[@]}" --threads 1 --out "$tmp/b.h5" 2>/dev/null &
pid=$!
# Interrupt once the first checkpoint (the mobility-sample cache, saved every 10 s) exists.
for _ in $(seq 1 1200); do
  [ -f "$tmp/b.h5.ckpt.h5" ] && break
  sleep 0.1
done
kill -TERM "$pid" 2>/dev/null
wait "$pid"; rc=$?
if [ "$rc" -ne 0 ]; then
  ok
  [ ! -e "$tmp/b.h5" ] && ok || ko "a file exists under the final name after the interruption"
  [ -z "$(ls "$tmp" | grep 'b.h5.tmp')" ] && ok || ko "temporary file left behind: $(ls "$tmp")"
  [ -s "$tmp/b.h5.ckpt.h5" ] && ok || ko "no checkpoint after the interruption"
else
  echo "note: the run finished before it could be interrupted; resume not exercised"
fi
"$gen" "${args[@]}" --threads 2 --out "$tmp/b.h5" --resume 2>"$tmp/resume.log" && ok || ko "resumed run"
if [ "$rc" -ne 0 ]; then grep -q "mobility samples from the cache" "$tmp/resume.log" && ok || ko "resume did not reuse the checkpoint"; fi
[ ! -e "$tmp/b.h5.ckpt.h5" ] && ok || ko "checkpoint left after a complete run"

for d in /self/Delta_par /self/Delta_perp /self/Delta_par_err /self/Delta_perp_err /g2/G2_perp /g2/G2_par \
         /g2/G2_perp_err /g1/G1_perp; do
  a=$(h5dump -d "$d" "$tmp/a.h5" | tail -n +2 | md5sum)
  b=$(h5dump -d "$d" "$tmp/b.h5" | tail -n +2 | md5sum)
  [ "$a" = "$b" ] && ok || ko "$d differs between the uninterrupted and the resumed run"
done

# A checkpoint that is not a mobility cache is refused.
cp "$tmp/a.h5" "$tmp/c.h5.ckpt.h5"
"$gen" "${args[@]}" --out "$tmp/c.h5" --resume >/dev/null 2>"$tmp/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q -- "--resume" "$tmp/err" && ok || ko "foreign checkpoint accepted (rc=$rc)"
[ ! -e "$tmp/c.h5" ] && ok || ko "a database was written from a foreign checkpoint"

finish
