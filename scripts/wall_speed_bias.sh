#!/usr/bin/env bash
# What the wall speed costs the headline figure: for every ensemble row of OUT_DIR/fig5_ensemble.csv
# (the main job's), the measured wall-speed study of the same scene and variant (TABLE, written by
# scripts/check_quasistatic.sh with ENSEMBLE=N as its OUT/wall_speed.csv and collected in
# docs/wall_speed.csv): the mean peak at each measured speed, each halving's change against the
# ensembles' sd, the speed below which every halving changes the mean peak by less than its sd
# (the larger of the two speeds' sd), and the bias of the run's speed against the slowest one.
# A speed whose members peak at the study's push end on average (>= 95 % of its distance) is
# marked: its "peak" is P where the study stopped, not a maximum.
# Without fig5_ensemble.csv (the full job's default of one pack), the same for each single push
# of OUT_DIR (a variant folder with summary.json and series.csv): its speed read off its series
# (the moved wall's last two rows, past the ramp in a whole push), its model off its kernel's name.
# Prints what was measured, or says that nothing was: it computes no new pushes.
#   bash scripts/wall_speed_bias.sh OUT_DIR [TABLE=docs/wall_speed.csv]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=$1
table=${2:-$here/docs/wall_speed.csv}
[ -f "$dir/summary.json" ] || { echo "wall speed: no $dir/summary.json (no run there)"; exit 0; }
scene=$(sed -n 's/.*"scene": "\([^"]*\)".*/\1/p' "$dir/summary.json")
[ -f "$table" ] || { echo "wall speed: no measured table $table"; exit 0; }
runs=$dir/fig5_ensemble.csv
if [ ! -f "$runs" ]; then
  # The single pushes as rows of the same columns (packs 1; psi_deg 0 for rolling "none", else -).
  runs=$(mktemp)
  trap 'rm -f "$runs"' EXIT
  echo "variant,model,psi_deg,wall_speed,packs,peak_mean,peak_sd,peak_displacement_mean" > "$runs"
  for vdir in "$dir"/*/; do
    vdir=${vdir%/}
    case $(basename "$vdir") in pack_[0-9]* | member_[0-9]*) continue ;; esac
    [ -f "$vdir/summary.json" ] && [ -f "$vdir/series.csv" ] || continue
    rolling=$(sed -n 's/.*"kernel": "[^"]*rolling=\([a-z]*\).*/\1/p' "$vdir/summary.json")
    peak=$(sed -n 's/.*"peak_pressure": \([^,]*\),*/\1/p' "$vdir/summary.json")
    at=$(sed -n 's/.*"peak_displacement": \([^,]*\),*/\1/p' "$vdir/summary.json")
    # The moved wall: the *.disp column that ends largest (displacements count along the push).
    v=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "t") t = i; if ($i ~ /\.disp$/) c[++n] = i } next }
      { t0 = t1; t1 = $t; for (k = 1; k <= n; k++) { d0[k] = d1[k]; d1[k] = $c[k] } }
      END { for (k = 1; k <= n; k++) if (d1[k] > best) { best = d1[k]; m = k }
            if (t && m && NR > 2 && t1 > t0) printf "%.4g", (d1[m] - d0[m]) / (t1 - t0) }' "$vdir/series.csv")
    [ -n "$rolling" ] && [ -n "$peak" ] && [ -n "$v" ] || continue
    psi=-; [ "$rolling" = none ] && psi=0
    echo "$(basename "$vdir"),$rolling,$psi,$v,1,$peak,0,$at" >> "$runs"
  done
  if [ "$(wc -l < "$runs")" -le 1 ]; then
    echo "wall speed: no $dir/fig5_ensemble.csv (no ensemble run) and no single pushes in $dir"
    exit 0
  fi
  echo "wall speed: no ensemble run; the single pushes of $dir (one pack each: the study's sd is their spread too)"
fi
# fig5_ensemble.csv: variant,model,psi_deg,wall_speed,packs,peak_mean,...
# table: scene,variant,model,wall_speed,packs,members,distance,peak_mean,peak_sd,peak_displacement_mean,study
awk -F, -v scene="$scene" '
  FNR == 1 { next }
  FILENAME == ARGV[1] { if ($1 == scene) { key = $2 SUBSEP $3; if (!($2 in first)) first[$2] = key; n[key]++; V[key, n[key]] = $4 + 0
                        M[key, n[key]] = $8; S[key, n[key]] = $9; X[key, n[key]] = $10; D[key, n[key]] = $7; P[key] = $5; K[key] = $6; st[key] = $11 }
                        next }
  {
    # psi = 0: no rolling resistance, whatever model the row names (the table names that of the scene).
    variant = $1; model = $3 == 0 ? "none" : $2; key = variant SUBSEP $2; v = $4 + 0
    if (model == "none" && !(key in n) && variant in first) key = first[variant]
    printf "wall speed, %s (%s) at V = %g m/s: ", variant, model == "none" ? "no rolling resistance" : toupper(model), v
    if (!(key in n)) { printf "not measured on %s (scripts/check_quasistatic.sh, docs/results.md)\n", scene; next }
    # The rows in falling speed.
    m = n[key]
    for (i = 1; i <= m; i++) o[i] = i
    for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (V[key, o[j]] > V[key, o[i]]) { t = o[i]; o[i] = o[j]; o[j] = t }
    printf "measured on %d %s packs per speed (study %s):", P[key], K[key], st[key]
    at = 0
    for (i = 1; i <= m; i++) {
      r = o[i]; printf " %g m/s %.1f +- %.1f%s;", V[key, r], M[key, r], S[key, r],
                       (X[key, r] >= 0.95 * D[key, r] ? " (at the push'"'"'s end)" : "")
      if (V[key, r] == v) at = r
    }
    printf "\n"
    # Halving i: from speed o[i] to o[i + 1], its change in units of the larger of their sd.
    for (i = 1; i < m; i++) {
      a = o[i]; b = o[i + 1]; sd = S[key, a] > S[key, b] ? S[key, a] : S[key, b]
      d = M[key, b] - M[key, a]; z[i] = d / sd
      printf "  %g -> %g m/s: %+.1f %% (%+.1f sd)\n", V[key, a], V[key, b], 100 * d / M[key, a], z[i]
    }
    # Converged at the largest speed from which every halving stays within the sd.
    conv = ""
    for (i = m - 1; i >= 1 && z[i] < 1 && z[i] > -1; i--) conv = i
    slow = o[m]
    if (m < 2) printf "  only %g m/s measured: no halving to judge convergence by\n", V[key, slow]
    else if (conv == "") printf "  not converged down to %g m/s: the last halving changes the mean peak by more than its sd\n", V[key, slow]
    else printf "  converged at and below %g m/s (every halving from there on changes the mean peak by less than its sd)\n", V[key, o[conv]]
    if (at != 0 && X[key, at] >= 0.95 * D[key, at])
      printf "  (at %g m/s the members peak at %.2f mm on average of a %.2f mm push: most still rise at its end, so that mean is of P there)\n",
             v, 1e3 * X[key, at], 1e3 * D[key, at]
    if (at == 0) printf "  the run'"'"'s speed was not measured: its bias is unknown\n"
    else if (at != slow) {
      d = M[key, at] - M[key, slow]; sd = sqrt(S[key, at] ^ 2 + S[key, slow] ^ 2)
      printf "  bias of V = %g m/s against %g m/s: %+.1f %% of the mean peak (%+.1f sd of the difference)\n",
             v, V[key, slow], 100 * d / M[key, slow], d / sd
    }
  }' "$table" "$runs"
