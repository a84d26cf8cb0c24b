#!/usr/bin/env bash
# Paper Fig. 1: distance s(t) of the rolling spheres (psi = 5, 15, 25 deg) from series.csv,
# with the exact solution beside each, plus a table of stopping time and distance.
# Usage: scripts/plot_fig1.sh OUT_DIR   (the folder of a rolling_sphere run)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dir=${1:-out/rolling_sphere}
csv="$dir/series.csv"

# Stopping time: v(t) is linear in the rolling phase, so extrapolate the last two rows with
# v > 1e-4 m/s to v = 0 (the output interval would otherwise quantise it); after the stop only a
# decaying micro-oscillation of the tangential spring (< 1e-5 m/s) remains.
awk -F, "$(cat "$here/exact_rolling.awk")"'
  NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  { for (k = 5; k <= 25; k += 10) {
      v = $col["psi" k ".vx"]; x = $col["psi" k ".x"]
      if (!(k in stop) && NR > 3 && v < 1e-4) stop[k] = ta[k] + va[k] * (ta[k] - tb[k]) / (vb[k] - va[k])
      tb[k] = ta[k]; vb[k] = va[k]; ta[k] = $1; va[k] = v
      last_x[k] = x } }
  END {
    printf "| psi [deg] | stop time [s] | exact [s] | rel. error | distance [m] | exact [m] | rel. error |\n"
    printf "|---|---|---|---|---|---|---|\n"
    for (k = 5; k <= 25; k += 10) {
      exact(k, 30, 1.0, 9.81)
      printf "| %d | %.5f | %.5f | %.1e | %.6f | %.6f | %.1e |\n", k, stop[k], EX_T, (stop[k]-EX_T)/EX_T, last_x[k], EX_S, (last_x[k]-EX_S)/EX_S
    } }' "$csv" | tee "$dir/fig1_table.md"

gnuplot <<GP
set terminal pngcairo size 1000,650 font "DejaVu Sans,12"
set output "$dir/fig1_rolling_distance.png"
set datafile separator ","
set key top left
set xlabel "t [s]"
set ylabel "s [m]"
set title "Rolling sphere (r = 0.01 m, v0 = 1 m/s, friction 30 deg): distance travelled"
set grid
g = 9.81; mu = tan(30*pi/180); v0 = 1.0
t1(mr) = v0/(g*(mu + 2.5*(mu - mr)))
v1(mr) = v0 - mu*g*t1(mr)
s1(mr) = v0*t1(mr) - 0.5*mu*g*t1(mr)**2
ar(mr) = g*mr/1.4
ts(mr) = t1(mr) + v1(mr)/ar(mr)
s(t, mr) = t < t1(mr) ? v0*t - 0.5*mu*g*t**2 : (t < ts(mr) ? s1(mr) + v1(mr)*(t - t1(mr)) - 0.5*ar(mr)*(t - t1(mr))**2 : s1(mr) + v1(mr)**2/(2*ar(mr)))
set xrange [0:1.5]
set samples 600
plot "$csv" using 1:"psi5.x"  every 20 with points pt 7 ps 0.8 lc rgb "#1f77b4" title "rolldem, psi = 5 deg", \
     s(x, tan(5*pi/180))  with lines lw 2 dt 2 lc rgb "#1f77b4" title "exact, psi = 5 deg", \
     "$csv" using 1:"psi15.x" every 20 with points pt 5 ps 0.8 lc rgb "#d62728" title "rolldem, psi = 15 deg", \
     s(x, tan(15*pi/180)) with lines lw 2 dt 2 lc rgb "#d62728" title "exact, psi = 15 deg", \
     "$csv" using 1:"psi25.x" every 20 with points pt 9 ps 0.9 lc rgb "#2ca02c" title "rolldem, psi = 25 deg", \
     s(x, tan(25*pi/180)) with lines lw 2 dt 2 lc rgb "#2ca02c" title "exact, psi = 25 deg"
GP
echo "wrote $dir/fig1_rolling_distance.png"
