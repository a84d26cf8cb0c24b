#!/usr/bin/env bash
# scripts/plot_fig5.sh on folders it cannot plot: each stops before gnuplot with its own message
# and exit status 1, writing nothing (an empty folder, a run without [[variants]], no folder);
# and, where gnuplot is installed, a hand-made variant series without summary.json is drawn
# without the Rankine mark.
#   bash tests/test_plot_fig5.sh SOURCE_DIR
set -euo pipefail
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect DIR MESSAGE: plot_fig5.sh DIR exits 1 with MESSAGE on stderr, nothing from gnuplot.
expect() {
  local status=0
  bash "$src/scripts/plot_fig5.sh" "$1" > "$tmp/out.log" 2> "$tmp/err.log" || status=$?
  [ "$status" = 1 ] || { cat "$tmp/err.log"; fail "$1: exit status $status, not 1"; }
  grep -qF "$2" "$tmp/err.log" || { cat "$tmp/err.log"; fail "$1: no \"$2\""; }
  ! grep -qi 'gnuplot>\|line [0-9]*:' "$tmp/err.log" || { cat "$tmp/err.log"; fail "$1: gnuplot ran"; }
  [ ! -s "$tmp/out.log" ] || { cat "$tmp/out.log"; fail "$1: wrote to stdout"; }
}

mkdir "$tmp/empty"
expect "$tmp/empty" "plot_fig5.sh: no variant series under $tmp/empty"
[ -z "$(ls -A "$tmp/empty")" ] || fail "files written into the empty folder: $(ls -A "$tmp/empty")"

# A run without variants: its own series.csv and summary.json, no <variant>/series.csv (the
# ensemble members' pack_<k> folders are not variants).
mkdir -p "$tmp/novariants/pack_1"
printf 'time,gamma.disp,gamma.P\n0,0,0\n' > "$tmp/novariants/series.csv"
cp "$tmp/novariants/series.csv" "$tmp/novariants/pack_1/series.csv"
echo '{ "scene": "box", "rankine_passive_eq6": 10, "rankine_friction_angle_deg": 30 }' \
  > "$tmp/novariants/summary.json"
expect "$tmp/novariants" "plot_fig5.sh: no variant series under $tmp/novariants"

expect "$tmp/missing" "plot_fig5.sh: $tmp/missing is not a folder"

if command -v gnuplot > /dev/null; then
  mkdir -p "$tmp/variants/a"
  printf 'time,gamma.disp,gamma.P\n0,0,0\n1,0.001,5\n2,0.002,8\n' > "$tmp/variants/a/series.csv"
  bash "$src/scripts/plot_fig5.sh" "$tmp/variants" > "$tmp/out.log" 2> "$tmp/err.log" ||
    { cat "$tmp/err.log"; fail "a variant without summary.json was not drawn"; }
  grep -q 'drawn without the Rankine mark' "$tmp/err.log" || { cat "$tmp/err.log"; fail "no note"; }
  [ -s "$tmp/variants/fig5_pressure.png" ] || fail "no fig5_pressure.png"
fi
echo "plot_fig5: ok"
