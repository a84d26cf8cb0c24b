#!/usr/bin/env bash
# Paper Fig. 5: lateral pressure P of eq. (6) on the retaining wall against its displacement,
# for every variant of a retaining-wall run, with the Rankine passive value of eq. (2) (in
# eq. (6) units for this box, see docs/results.md) marked. A variant run with `--ensemble N`
# (its folder holds ensemble_series.csv) is drawn as its members' mean curve with a translucent
# +- 1 sd band, and its ensemble.csv row joins OUT_DIR/fig5_ensemble.csv.
# Usage: scripts/plot_fig5.sh OUT_DIR [WALL]   (OUT_DIR holds summary.json and one folder per variant)
set -euo pipefail
dir=${1:-out/retaining_wall}
wall=${2:-gamma}
fail() { echo "plot_fig5.sh: $*" >&2; exit 1; }
# What is missing is said here, before gnuplot would stumble on it.
[ -d "$dir" ] || fail "$dir is not a folder (usage: scripts/plot_fig5.sh OUT_DIR [WALL])"
shopt -s nullglob # no variant folder: an empty list, not the pattern itself
variants=()
for v in "$dir"/*/series.csv; do
  case $(basename "$(dirname "$v")") in pack_[0-9]*) ;; *) variants+=("$v") ;; esac
done
[ ${#variants[@]} -gt 0 ] || fail "no variant series under $dir (no $dir/<variant>/series.csv:" \
  "give the output folder of a scene with [[variants]], e.g. out/retaining_wall of" \
  "rolldem run examples/retaining_wall.toml)"
command -v gnuplot >/dev/null || fail "gnuplot not found (apt-get install gnuplot-nox)"
# The Rankine mark: from the run's summary.json (written with the saved pack's report).
json() { [ -f "$dir/summary.json" ] && sed -n "s/.*\"$1\": \([-0-9.eE+]*\).*/\1/p" "$dir/summary.json"; }
rankine=$(json rankine_passive_eq6 || true)
phi=$(json rankine_friction_angle_deg || true)
rankine_mark=""
if [ -n "$rankine" ] && [ -n "$phi" ]; then
  rankine_mark="set arrow from graph 0, first $rankine to graph 1, first $rankine nohead dt 2 lw 2 lc rgb \"#555555\"
set label sprintf(\"Rankine passive, phi = %g deg: %.2f N/m\", $phi, $rankine) at graph 0.55, first $rankine offset 0,0.8 tc rgb \"#555555\""
else
  echo "plot_fig5.sh: no rankine_passive_eq6 in $dir/summary.json: drawn without the Rankine mark" >&2
fi
plots=()
i=0
colors=("#1f77b4" "#d62728" "#2ca02c" "#9467bd")
rm -f "$dir/fig5_ensemble.csv"
for v in "${variants[@]}"; do
  vdir=$(dirname "$v")
  name=$(basename "$vdir") # (pack_<k>: ensemble members' own deposits, not pushes, left out above)
  c=${colors[$((i % 4))]}
  if [ -f "$vdir/ensemble_series.csv" ] && [ -f "$vdir/ensemble.csv" ]; then
    # variant,model,psi_deg,wall_speed,packs,...: the legend says it in words.
    # (psi = 0 has no rolling resistance whatever model the material names.)
    words=$(awk -F, 'NR == 2 { m = $3 == 0 ? "no" : ($2 == "cdt" ? "CDT" : ($2 == "epsd" ? "EPSD" : "no"));
      printf "psi = %g deg, %s rolling resistance: mean +- sd of %d %s", $3, m, $5,
             $10 == "independent" ? "deposits" : "jittered packs" }' "$vdir/ensemble.csv")
    plots+=("\"$vdir/ensemble_series.csv\" using \"disp\":(column(\"P_mean\")-column(\"P_sd\")):(column(\"P_mean\")+column(\"P_sd\")) with filledcurves fs transparent solid 0.25 noborder lc rgb \"$c\" notitle")
    plots+=("\"$vdir/ensemble_series.csv\" using \"disp\":\"P_mean\" with lines lw 2 lc rgb \"$c\" title \"$words ($name)\" noenhanced")
    [ -f "$dir/fig5_ensemble.csv" ] || head -n 1 "$vdir/ensemble.csv" > "$dir/fig5_ensemble.csv"
    tail -n +2 "$vdir/ensemble.csv" >> "$dir/fig5_ensemble.csv"
  else
    plots+=("\"$v\" using \"$wall.disp\":\"$wall.P\" with lines lw 2 lc rgb \"$c\" title \"$name\" noenhanced")
  fi
  i=$((i + 1))
done
plot_cmd=$(IFS=,; echo "${plots[*]}")
gnuplot <<GP
set terminal pngcairo size 1000,650 font "DejaVu Sans,12"
set output "$dir/fig5_pressure.png"
set datafile separator ","
set key top left
set grid
set xlabel "wall displacement [m]"
set ylabel "P = sum F_x / h_c  [N/m]  (eq. 6)"
set title "Passive lateral pressure on the retaining wall"
$rankine_mark
plot $plot_cmd
GP
echo "wrote $dir/fig5_pressure.png"
[ ! -f "$dir/fig5_ensemble.csv" ] || echo "wrote $dir/fig5_ensemble.csv"
