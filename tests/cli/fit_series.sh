#!/usr/bin/env bash
# ewdls-query fit-series on scans written here from `ewdls-query gamma` at a known phi
# (the shipped database), converted to laboratory units in awk with the formulas typed
# out again (docs/derivations/experiment.md eq. 3-4):
#   d = 2a, q = (Q d)/d, D0 = k_B T/(6 pi eta a), Gamma [1/s] = Gamma [D0/d^2] D0/d^2,
# with Gamma_err = 1 % of Gamma.  Checked: phi (and a with --fit-radius) recovered, the
# rows of `ewdls-query fit`'s shape (status column, comments) give the same fit, --kd
# equals --kappa, stdin, --residuals, --plot, and the bad-input contract (one line on
# stderr naming the argument or FILE:LINE, exit 2, nothing on stdout).
# Usage: fit_series.sh BIN_DIR SOURCE_DIR
set -u
q=$1/ewdls-query
source "$(dirname "$0")/common.bash"
check() { if eval "$1"; then ok; else ko "$1"; fi; }

# the scene: a = 100 nm, T = 293.15 K, eta = 1.0 mPa s, kd = 2.6 (kappa = 0.013 1/nm),
# Q_perp d = 3 (Q_perp = 0.015 1/nm), Q_par d = 1 .. 10, phi = 0.1
$q gamma --kd 2.6 --qperp 3 --qpar 1:10:0.5 --phi 0.1 --format csv >"$tmp/g.csv" || ko "gamma"
lab='BEGIN { OFS = ","; pi = 3.14159265358979323846; a = 100e-9; d = 2 * a; kT = 1.380649e-23 * 293.15;
             D0 = kT / (6 * pi * 1.0e-3 * a); r = D0 / (d * d) }'
# columns by their header names (gamma's CSV carries kd and phi too)
hdr='NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i }'
awk -F, "$lab $hdr"' NR == 1 { print "qpar,Gamma,Gamma_err"; next }
  { g = $c["Gamma"] * r; printf "%.15g,%.15g,%.15g\n", $c["qpar"] / (d * 1e9), g, 0.01 * g }' "$tmp/g.csv" >"$tmp/scan.csv"
# the same points as `ewdls-query fit` rows: file, angle, status, Gamma, Gamma_err, A, ..., qpar, qperp;
# two failed fits (empty Gamma) and a comment in between
awk -F, "$lab $hdr"' NR == 1 { print "# a measurement series"; print "file,angle,status,Gamma,Gamma_err,A,B2,qpar,qperp"; next }
  { g = $c["Gamma"] * r; printf "run%d.ASC,%d,ok,%.15g,%.15g,0.9,0.001,%.15g,0.015\n", NR, 20 + NR, g, 0.01 * g, $c["qpar"] / (d * 1e9)
    if (NR == 4) print "blank.ASC,30,no-decay,,,,,0.02,0.015" }
  END { print "# end"; print "dust.ASC,99,fit-failed,,,,,0.03,0.015" }' "$tmp/g.csv" >"$tmp/fit.csv"

common="--scan qpar --kappa 0.013 --qperp 0.015 --temperature 293.15 --viscosity 1.0"
out=$($q fit-series "$tmp/scan.csv" $common --radius 100 --format csv)
check "[ \"\$(echo \"\$out\" | head -1)\" = 'phi,phi_err,phi_lo,phi_hi,radius_nm,radius_err_nm,radius_lo_nm,radius_hi_nm,corr,chi2_dof,n,kd,phi_table_err,radius_table_err_nm' ]"
# phi = 0.1 back: gamma prints 12 digits (relative 5e-13 per value), amplified by at most
# |Gamma/(phi Gamma2)| ~ 10 in phi: 5e-12; 1e-9 leaves 200 x.  n = 19, fixed radius.
check "echo \"\$out\" | tail -1 | awk -F, '{ d = \$1 - 0.1; exit !(d*d < 1e-18 && \$5 == 100 && \$6 == 0 && \$11 == 19 && \$10 < 1e-12) }'"
# the 95 % interval of an unscaled fit: phi +- 1.959964 phi_err (normal quantile)
check "echo \"\$out\" | tail -1 | awk -F, '{ d = (\$4 - \$3) / (2 * 1.959964 * \$2) - 1; exit !(d*d < 1e-16) }'"
# the fit-shaped file: same points, same numbers (byte for byte)
check "[ \"\$($q fit-series "$tmp/fit.csv" $common --radius 100 --format csv)\" = \"\$out\" ]"
# stdin
check "[ \"\$($q fit-series - $common --radius 100 --format csv <"$tmp/scan.csv")\" = \"\$out\" ]"
# --kd 2.6 at a = 100 nm is kappa = 0.013 1/nm: the same numbers except chi2_dof (~1e-20,
# pure rounding noise of kappa = kd/(2a) against 0.013) and the table-error columns 13-14,
# whose last printed digit (12 significant digits) that rounding can move: equal to one
# unit of that digit, at most 1e-11 relative (measured: 1.5e-12)
kdout=$($q fit-series "$tmp/scan.csv" --scan qpar --kd 2.6 --qperp 0.015 --temperature 293.15 --viscosity 1.0 --radius 100 --format csv)
check "[ \"\$(echo \"\$kdout\" | cut -d, -f1-9,11-12)\" = \"\$(echo \"\$out\" | cut -d, -f1-9,11-12)\" ]"
check "paste -d, <(echo \"\$kdout\" | tail -1 | cut -d, -f13-14) <(echo \"\$out\" | tail -1 | cut -d, -f13-14) | awk -F, '{ for (i = 1; i <= 2; i++) { d = \$i - \$(i + 2); if (d * d > 1e-22 * \$(i + 2) * \$(i + 2)) exit 1 } }'"
# --fit-radius from 90 nm: a = 100 nm back (data rounding moves it by ~1e-10 nm; 1e-6 nm
# allowed), phi = 0.1, corr between -1 and 0 (a larger radius and a larger phi both slow Gamma)
out=$($q fit-series "$tmp/scan.csv" $common --radius 90 --fit-radius --format csv --plot "$tmp/fit.svg")
check "echo \"\$out\" | tail -1 | awk -F, '{ d = \$1 - 0.1; e = \$5 - 100; exit !(d*d < 1e-18 && e*e < 1e-12 && \$9 < 0 && \$9 > -1 && \$6 > 0) }'"
check "grep -q '<svg' $tmp/fit.svg"
$q fit-series "$tmp/scan.csv" $common --radius 100 --plot "$tmp/fit.png" >/dev/null
check "[ \"\$(head -c 4 $tmp/fit.png | tail -c 3)\" = PNG ]"
# --residuals: one row per point, residuals ~ 0 (noiseless data)
res=$($q fit-series "$tmp/scan.csv" $common --radius 100 --residuals --format csv)
check "[ \$(echo \"\$res\" | tail -n +2 | wc -l) -eq 19 ]"
check "echo \"\$res\" | tail -n +2 | awk -F, '{ if (\$6*\$6 > 1e-16) bad = 1 } END { exit bad }'"
check "$q fit-series "$tmp/scan.csv" $common --radius 100 --format json | grep -q '\"corr\": null'"
# a Q_perp scan: Q_par d = 6 fixed, Q_perp d = 0 .. 8
$q gamma --kd 2.6 --qpar 6 --qperp 0:8:0.5 --phi 0.05 --format csv >"$tmp/gz.csv"
awk -F, "$lab $hdr"' NR == 1 { print "q,Gamma,Gamma_err"; next } { g = $c["Gamma"] * r; printf "%.15g,%.15g,%.15g\n", $c["qperp"] / (d * 1e9), g, 0.02 * g }' \
  "$tmp/gz.csv" >"$tmp/scanz.csv"
check "$q fit-series "$tmp/scanz.csv" --scan qperp --kappa 0.013 --qpar 0.03 --temperature 293.15 --viscosity 1.0 --radius 100 --format csv | tail -1 | awk -F, '{ d = \$1 - 0.05; exit !(d*d < 1e-18) }'"

# ---- bad input: exit 2, one line on stderr naming the argument or FILE:LINE, no stdout ----
bad() { # bad 'pattern' args...
  local pat=$1
  shift
  "$q" fit-series "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$pat" "$tmp/err"; then ok; else
    ko "fit-series $* (rc $rc): $(cat "$tmp/err")"; fi
}
printf 'qpar,Gamma\n0.01,300\n0.02,600\n' >"$tmp/nocol.csv"
bad "no column 'Gamma_err'" "$tmp/nocol.csv" $common --radius 100
printf 'qpar,Gamma,Gamma_err\n0.01,300,3\n0.02,abc,6\n0.03,900,9\n' >"$tmp/nan.csv"
bad "nan.csv:3: column Gamma: 'abc'" "$tmp/nan.csv" $common --radius 100
printf 'qpar,Gamma,Gamma_err\n0.01,300,3\n0.02,600,-6\n0.03,900,9\n' >"$tmp/neg.csv"
bad "neg.csv:3: Gamma_err" "$tmp/neg.csv" $common --radius 100
printf 'qpar,Gamma,Gamma_err\n0.01,300,3\n0.2,600,6\n0.03,900,9\n' >"$tmp/far.csv"   # Q_par d = 40 > 20
bad "far.csv:3: qpar d (q = 0.2 1/nm): 40 is outside the stored grid" "$tmp/far.csv" $common --radius 100
# with the radius free a point is out only if no radius fits it with the others: Q_par d >= 0.2
# needs a >= 100 nm at q = 1e-3 1/nm, Q_par d <= 20 needs a <= 50 nm at q = 0.2 1/nm; alone,
# q = 1e-4 1/nm needs a >= 1000 nm, where kd = 26 is off the kd grid
printf 'qpar,Gamma,Gamma_err\n0.001,300,3\n0.2,600,6\n0.03,900,9\n' >"$tmp/far2.csv"
printf 'qpar,Gamma,Gamma_err\n0.01,300,3\n0.0001,600,6\n0.03,900,9\n' >"$tmp/far3.csv"
bad "far3.csv:3: q = 0.0001 1/nm: no radius keeps this point, --kappa and --qperp" "$tmp/far3.csv" $common --radius 100 --fit-radius
bad "far2.csv:3: q = 0.2 1/nm: no radius keeps this point and the ones before it" "$tmp/far2.csv" $common --radius 100 --fit-radius
# valid input whose chi2(a) minimum is at the edge of the search range (far.csv needs a <= 50 nm):
# a failed fit, exit 1, one line, no stdout
$q fit-series "$tmp/far.csv" $common --radius 100 --fit-radius >"$tmp/out" 2>"$tmp/err"
rc=$?
check "[ $rc -eq 1 ] && [ ! -s $tmp/out ] && [ \$(wc -l <$tmp/err) -eq 1 ] && grep -q 'lies at the edge' $tmp/err"
printf 'qpar,Gamma,Gamma_err\n0.01,300,3\n' >"$tmp/one.csv"
bad "1 usable point for 1 parameter" "$tmp/one.csv" $common --radius 100
head -3 "$tmp/scan.csv" >"$tmp/two.csv"
bad "2 usable points for 2 parameters" "$tmp/two.csv" $common --radius 100 --fit-radius
printf 'qpar,Gamma,Gamma_err\n0.01,300,3,7\n' >"$tmp/fields.csv"
bad "fields.csv:2: 4 fields" "$tmp/fields.csv" $common --radius 100
printf '# only a comment\n' >"$tmp/empty.csv"
bad "no header line" "$tmp/empty.csv" $common --radius 100
bad "cannot open" "$tmp/none.csv" $common --radius 100
bad "FILE: required" $common --radius 100
bad "unexpected second input" "$tmp/scan.csv" "$tmp/scan.csv" $common --radius 100
bad "\-\-scan: 'qz'" "$tmp/scan.csv" --scan qz --kappa 0.013 --qperp 0.015 --temperature 293.15 --viscosity 1 --radius 100
bad "\-\-qperp: required" "$tmp/scan.csv" --scan qpar --kappa 0.013 --temperature 293.15 --viscosity 1 --radius 100
bad "\-\-qpar: not with --scan qpar" "$tmp/scan.csv" $common --qpar 0.1 --radius 100
bad "\-\-kappa: give exactly one" "$tmp/scan.csv" $common --kd 2.6 --radius 100
bad "\-\-radius: required" "$tmp/scan.csv" $common
bad "\-\-radius: -5 must be positive" "$tmp/scan.csv" $common --radius -5
bad "\-\-kappa: kd = 2 kappa a: 26 is outside" "$tmp/scan.csv" --scan qpar --kappa 0.13 --qperp 0.015 --temperature 293.15 --viscosity 1 --radius 100
bad "\-\-plot: .*must end in .svg or .png" "$tmp/scan.csv" $common --radius 100 --plot "$tmp/x.pdf"
bad "\-\-format" "$tmp/scan.csv" $common --radius 100 --format xml
finish
