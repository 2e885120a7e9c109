#!/usr/bin/env bash
# value_moves.sh OLD.h5 NEW.h5: how far the stored values of two databases (or scene files) differ,
# point by point (docs/accuracy.md §5, §7): per data set of NEW that is not an error estimate, the
# points, how many are bitwise equal, the largest |new - old| and the largest |new - old|/|old|
# (points with old = 0 left out of the latter).  The estimates: err_ratios.sh.  Needs h5dump
# (hdf5-tools), od and awk.
set -euo pipefail
old=$1 new=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| data set | points | bitwise equal | largest abs. change | largest rel. change |"
echo "|---|---|---|---|---|"
for d in $(h5ls -r "$new" | awk '$2 == "Dataset" && $1 !~ /_err$/ { print $1 }'); do
  h5dump -d "$d" -b LE -o "$tmp/a.bin" "$old" >/dev/null 2>&1 || continue # not in OLD
  h5dump -d "$d" -b LE -o "$tmp/b.bin" "$new" >/dev/null
  paste -d' ' <(od -An -v -tx8 -w8 "$tmp/a.bin") <(od -An -v -tx8 -w8 "$tmp/b.bin") \
    <(od -An -v -tf8 -w8 "$tmp/a.bin") <(od -An -v -tf8 -w8 "$tmp/b.bin") |
    awk -v d="$d" '{ n++; if ($1 == $2) eq++; a = $4 - $3; if (a < 0) a = -a; if (a > mx) mx = a
                     if ($3 != 0) { r = a / ($3 < 0 ? -$3 : $3); if (r > mr) mr = r } }
                   END { printf "| %s | %d | %d | %.3g | %.3g |\n", d, n, eq, mx, mr }'
done
