#!/usr/bin/env bash
# err_ratios.sh OLD.h5 NEW.h5: how the stored error estimates of two databases compare,
# point by point (docs/accuracy.md §5): per _err data set the points, how many are bitwise
# equal, how many grew or shrank by more than 1 %, the largest and smallest ratio new/old
# (points with an old estimate of 0 left out).  Needs h5dump (hdf5-tools), od and awk.
set -euo pipefail
old=$1 new=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| data set | points | equal | grew by > 1 % | shrank by > 1 % | largest ratio new/old | smallest |"
echo "|---|---|---|---|---|---|---|"
for d in $(h5ls -r "$new" | awk '$2 == "Dataset" && $1 ~ /_err$/ { print $1 }'); do
  h5dump -d "$d" -b LE -o "$tmp/a.bin" "$old" >/dev/null && h5dump -d "$d" -b LE -o "$tmp/b.bin" "$new" >/dev/null
  # %a-exact comparison for "equal": od prints the 64-bit words in hex; the ratios from the doubles
  paste -d' ' <(od -An -v -tx8 -w8 "$tmp/a.bin") <(od -An -v -tx8 -w8 "$tmp/b.bin") \
    <(od -An -v -tf8 -w8 "$tmp/a.bin") <(od -An -v -tf8 -w8 "$tmp/b.bin") |
    awk -v d="$d" '{ n++; if ($1 == $2) eq++; if ($3 > 0) { r = $4 / $3; k++
                       if (r > 1.01) g++; if (r < 0.99) s++
                       if (k == 1 || r > hi) hi = r; if (k == 1 || r < lo) lo = r } }
                   END { printf "| %s | %d | %d | %d | %d | %.3g | %.3g |\n", d, n, eq, g, s, hi, lo }'
done
