#!/usr/bin/env bash
# jobs/examples/calibration-small.yaml on the real DEM, from the paper's Table 1 (k 2e7, μ 15°): the
# calibration must move towards the full-size calibrated law (io/materials/laws/ottawa_f65_leap.yaml,
# k 5.535e7, μ 12.01°). Measured: it ends at k 5.35e7, μ 12.9°, objective 10.7 → 0.15. Held to: the
# best objective at most a quarter of the start's, and the distance to the calibrated (k, μ), in the
# campaign's own normalised coordinates (ln k over ln(1e8/5e6), μ over 30°), at most half the start's
# (measured: 0.032 against 0.354). Usage: calibration_small_test.sh SGF_MC SOURCE_DIR MPIEXEC
set -euo pipefail
sgf=$1 src=$2 mpiexec=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$mpiexec" -n 2 "$sgf" "$src/jobs/examples/calibration-small.yaml" --output "$work/c.h5" > "$work/run.txt"
history="$work/c-calibration/history.csv"
test -s "$history" || { echo "no $history"; cat "$work/run.txt"; exit 1; }
law="$src/io/materials/laws/ottawa_f65_leap.yaml"
k_cal=$(sed -n 's/^ *k_per_m: *//p' "$law")
mu_cal=$(sed -n 's/^ *friction_deg: *//p' "$law")
awk -F, -v kc="$k_cal" -v mc="$mu_cal" '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  {
    k = $col["k_per_m"]; mu = $col["friction_deg"]; f = $col["objective"]
    d = sqrt((log(k / kc) / log(20)) ^ 2 + ((mu - mc) / 30) ^ 2)
    if (NR == 2) { f0 = f; d0 = d }
    if (best == "" || f < best) { best = f; dbest = d; kb = k; mb = mu }
  }
  END {
    printf "start: objective %.3g, distance %.3g; best: k %.4g, mu %.3g, objective %.3g, distance %.3g\n",
           f0, d0, kb, mb, best, dbest
    if (!(best <= 0.25 * f0)) { print "the objective did not fall to a quarter"; exit 1 }
    if (!(dbest <= 0.5 * d0)) { print "the calibration did not move halfway towards the calibrated law"; exit 1 }
  }' "$history"
echo "calibration-small moves towards ottawa_f65_leap: ok"
