#!/usr/bin/env bash
# Accuracy against cost of every integration choice (docs/integration.md):
# runs build/bench/IntegrationBench (the flagship fold, the Kane spin-up and
# the torque-driven swing, each against RK-Merson 1e-9) and plots the tip
# history's RMS error against the realize(Acceleration) count, one panel per
# case, with gnuplot. Writes docs/images/integration-cost.png (whole or not
# at all) and keeps the bench's table in build/integration-cost.csv.
#   usage: scripts/plot-integration-cost.sh   (after scripts/setup.sh)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${FLEXFOLD_BUILD_DIR:-$here/build}
bench="$BUILD_DIR/bench/IntegrationBench"
[ -x "$bench" ] || { echo "plot-integration-cost: $bench not built (scripts/setup.sh)" >&2; exit 1; }
csv="$BUILD_DIR/integration-cost.csv"
"$bench" --csv "$csv.tmp"
mv "$csv.tmp" "$csv"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# One data file per (case, choice): realizations, rms error [%].
awk -F, -v dir="$work" 'NR > 1 && $5 == 1 {
    label = ($2 == "generalized-alpha") ? sprintf("gen-alpha rho %s", $3) : $2;
    f = dir "/" $1 "__" label ".dat"; gsub(/ /, "_", f);
    printf "%s %s %s\n", $8, 100 * $9, $4 > f }' "$csv"
out="$here/docs/images/integration-cost.png"
{
  echo "set terminal pngcairo size 1500,480 font ',10'"
  echo "set output '$work/plot.png'"
  echo "set multiplot layout 1,3"
  echo "set logscale xy; set grid; set key top right font ',8'"
  echo "set xlabel 'realize(Acceleration) calls'; set ylabel 'tip RMS error, % of peak'"
  for c in fold spinup swing; do
    echo "set title '$c'"
    files=$(ls "$work"/${c}__*.dat 2>/dev/null || true)
    [ -n "$files" ] || { echo "plot-integration-cost: no data for $c" >&2; exit 1; }
    line="plot"
    for f in $files; do
      label=$(basename "$f" .dat | sed -e "s/^${c}__//" -e 's/_/ /g')
      line="$line '$f' using 1:2 with linespoints title '$label',"
    done
    echo "${line%,}"
  done
  echo "unset multiplot"
} > "$work/plot.gp"
gnuplot "$work/plot.gp"
cp "$work/plot.png" "$out.tmp"
mv "$out.tmp" "$out"
echo "plot-integration-cost: wrote $out (table: $csv)"
