#!/usr/bin/env bash
# ewdls-gen build on MPI (docs/generator.md, "On a cluster"): the mobility samples a
# job of 2 ranks computes (1 and 2 OpenMP threads per rank) are bitwise those of the
# serial program; a job whose worker rank is killed ends with only correct samples in
# the cache, and a rerun on that cache completes it, bitwise.  The work: shard 0/3 of
# the self-part samples of the draft preset (1750 pair solves, 10 s on one thread; the
# smoke preset's 200, 0.3 s with solver v4, could end before the kill below): a shard run
# stops after the pair stages, so it compares exactly what MPI distributes (the
# database's reductions run on rank 0 from samples stored by index, as in the serial
# program).  Skips (77) when ewdls-gen is built without MPI or mpirun is missing.
# As root, OpenMPI's mpirun needs OMPI_ALLOW_RUN_AS_ROOT=1 and
# OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; --oversubscribe lets 2 ranks x 2 threads share 2 cores.
# Usage: mpi.sh BIN_DIR SOURCE_DIR
set -u
bin=$1
source "$(dirname "$0")/common.bash"
gen="$bin/ewdls-gen"
if ! command -v mpirun >/dev/null || ! ldd "$gen" 2>/dev/null | grep -q libmpi; then
  echo "skipped: ewdls-gen built without MPI (EWDLS_MPI=OFF) or no mpirun"
  exit 77
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=(mpirun --oversubscribe -n 2)
printf 'single_sphere = no\ng1 = no\ng2 = yes\n' >"$tmp/self.scene"
args=(build --scene "$tmp/self.scene" --accuracy draft --shard 0/3)

same() { # same FILE_A FILE_B DATASET: bitwise equal data
  h5dump -d "$3" -b LE -o "$tmp/x.bin" "$1" >/dev/null 2>&1 && h5dump -d "$3" -b LE -o "$tmp/y.bin" "$2" >/dev/null 2>&1 &&
    cmp -s "$tmp/x.bin" "$tmp/y.bin"
}
rows() { # rows CACHE: one line per sample, its key (6 doubles) then its value (36), as hex words (exact)
  h5dump -d /cache/key -b LE -o "$tmp/k.bin" "$1" >/dev/null 2>&1 && h5dump -d /cache/mu -b LE -o "$tmp/m.bin" "$1" >/dev/null 2>&1 &&
    paste -d' ' <(od -An -v -tx8 -w48 "$tmp/k.bin") <(od -An -v -tx8 -w288 "$tmp/m.bin")
}

"$gen" "${args[@]}" --cache "$tmp/serial.h5" 2>/dev/null && ok || ko "serial shard run"
n=$(rows "$tmp/serial.h5" | wc -l)
[ "$n" -gt 100 ] && ok || ko "serial shard holds $n samples"
for th in 1 2; do
  "${mpi[@]}" "$gen" "${args[@]}" --threads $th --cache "$tmp/mpi$th.h5" 2>"$tmp/mpi$th.log" && ok ||
    ko "mpirun -n 2 --threads $th: $(tail -3 "$tmp/mpi$th.log")"
  for d in /cache/key /cache/mu; do
    same "$tmp/serial.h5" "$tmp/mpi$th.h5" $d && ok || ko "$d: 2 ranks x $th threads differ from the serial program"
  done
done
# Every command but build refuses a job of several ranks (it would run N times).
out=$("${mpi[@]}" "$gen" mobility --z1 2 2>"$tmp/err"); rc=$?
[ "$rc" -ne 0 ] && [ -z "$out" ] && grep -q "only 'build'" "$tmp/err" && ok || ko "mobility on 2 ranks: rc=$rc"

# Kill the worker rank (rank 1) half a second after the first progress line of the pair
# solves (the first chunk is done; the "time" lines of gen/steps.h come before any
# solve, so they are not the sign), before the first periodic checkpoint (2 s,
# samples.c): the job ends (non-zero), and rank 0 saves what it has on mpirun's SIGTERM;
# every sample there is the serial one.
"${mpi[@]}" "$gen" "${args[@]}" --cache "$tmp/killed.h5" 2>"$tmp/killed.log" &
job=$!
for _ in $(seq 1 600); do grep -q "ewdls-gen: self part [0-9]" "$tmp/killed.log" && break; sleep 0.05; done
sleep 0.5
w=""
for p in $(pgrep -P "$job" -x ewdls-gen) $(pgrep -x ewdls-gen); do
  tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=1 && grep -q "$tmp/killed.h5" "/proc/$p/cmdline" 2>/dev/null && w=$p && break
done
[ -n "$w" ] && kill -KILL "$w"
wait "$job"; rc=$?
if [ -n "$w" ] && [ "$rc" -ne 0 ]; then
  ok
  rows "$tmp/serial.h5" >"$tmp/serial.rows"
  rows "$tmp/killed.h5" >"$tmp/killed.rows"
  k=$(wc -l <"$tmp/killed.rows")
  [ "$k" -gt 0 ] && ok || ko "no samples in the cache after a rank died"
  [ -z "$(grep -vxFf "$tmp/serial.rows" "$tmp/killed.rows")" ] && ok || ko "a saved sample differs from the serial one"
  [ "$k" -lt "$n" ] || echo "note: the job had finished its samples when the worker was killed"
  grep -q "the finished samples are saved" "$tmp/killed.log" && ok || ko "rank 0 did not report its save: $(tail -2 "$tmp/killed.log")"
  echo "note: the worker was killed with $k of $n samples saved"
  # the rerun on that cache computes the rest; the result is the serial cache, bitwise
  "${mpi[@]}" "$gen" "${args[@]}" --cache "$tmp/killed.h5" 2>"$tmp/rerun.log" && ok || ko "rerun after the kill"
  for d in /cache/key /cache/mu; do
    same "$tmp/serial.h5" "$tmp/killed.h5" $d && ok || ko "$d: the continued run differs from the serial program"
  done
else
  echo "note: the job ended before its worker could be killed (rc=$rc); fault not exercised"
fi
finish
