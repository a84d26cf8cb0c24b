#!/usr/bin/env bash
# For a machine with an NVIDIA GPU (issue 28): builds rolldem for CUDA if needed and runs, into
# one folder (default out/gpu/), what tells whether rolldem is right and fast there:
#   1. ctest of the CUDA build (every kernel test runs on Serial, OpenMP and CUDA)  -> ctest.log
#   2. rolldem validate --backend cuda (every exact-answer case)      -> validate/validate.json
#   3. the retaining wall's pack on CUDA, then rolldem bench backends on its push: Serial, OpenMP
#      and CUDA side by side, ns per particle-step and the largest deviation from Serial
#                                                                     -> backends/backends.csv
#   4. the quick main job's retaining wall on CUDA, and its Fig. 5      -> quick/
#   5. throughput against size: the push on packs of 10^4 ... 10^7 spheres (bench/scale_pack.sh
#      copies of the pack side by side), particle-steps per second    -> throughput.csv, .png
# Nothing here needs the network: Kokkos comes from ../shared/kokkos/ (scripts/check_cuda_build.sh).
#   bash scripts/gpu_run.sh [OUT]      KOKKOS_CUDA_ARCH (default HOPPER90), SIZES, STEPS
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/gpu}
build=${ROLLDEM_CUDA_BUILD_DIR:-$here/build-cuda}
# Sizes: cutX keeps the spheres with x < X of the 27,359-sphere pack (cut0.075: about 10^4);
# K puts K copies side by side (1, 4, 37, 365: 2.7e4, 1.1e5, 1.0e6, 1.0e7 spheres).
sizes=${SIZES:-"cut0.075 1 4 37 365"}
steps=${STEPS:-200}
command -v nvidia-smi >/dev/null && nvidia-smi -L || echo "[gpu] note: no nvidia-smi"
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Every precision for the GPU run (the compile check builds double only), native host code.
ROLLDEM_CUDA_BUILD_DIR=$build bash "$here/scripts/check_cuda_build.sh" -DROLLDEM_ENABLE_TESTS=ON \
  -DROLLDEM_PRECISIONS="double;mixed;float" -DROLLDEM_NATIVE=ON
rolldem=$build/app/rolldem
"$rolldem" --version | tee "$out/version.txt"
grep -q "cuda" "$out/version.txt" || { echo "[gpu] this rolldem has no CUDA backend"; exit 1; }

echo "[gpu] 1. ctest"
(cd "$build" && ctest --output-on-failure -LE slow) > "$out/ctest.log" 2>&1 ||
  { tail -30 "$out/ctest.log"; echo "[gpu] ctest failed (the rest still runs)"; }

echo "[gpu] 2. validate on CUDA"
"$rolldem" validate --backend cuda --out "$out/validate" | tee "$out/validate.log" ||
  echo "[gpu] validate: a case is out of its tolerance (see validate.log)"

echo "[gpu] 3. the pack, then bench backends on its push"
"$rolldem" run "$here/examples/retaining_wall.toml" --shared-only --backend cuda \
  --out "$out/retaining_wall" --quiet
"$rolldem" bench backends "$here/examples/retaining_wall.toml" --pack "$out/retaining_wall/pack.csv" \
  --variant psi30 --steps 1000 --out "$out/backends" | tee "$out/backends.log"

echo "[gpu] 4. the quick retaining wall on CUDA"
"$rolldem" run "$here/examples/retaining_wall.toml" --quick --backend cuda --out "$out/quick" --quiet
bash "$here/scripts/plot_fig5.sh" "$out/quick" > /dev/null

echo "[gpu] 5. throughput against size"
echo "size,particles,backend,ns_per_particle_step,particle_steps_per_second" > "$out/throughput.csv"
for k in $sizes; do
  pack=$out/pack_$k.csv
  case $k in
  cut*)
    bash "$here/bench/scale_pack.sh" cut "${k#cut}" "$out/retaining_wall/pack.csv" "$pack"
    scene=$here/examples/retaining_wall.toml ;;
  *)
    bash "$here/bench/scale_pack.sh" tile "$k" "$out/retaining_wall/pack.csv" "$pack"
    scene=$pack.toml ;;
  esac
  for backend in cuda openmp; do
    case $k in cut*) ;; *) [ "$backend" = openmp ] && [ "$k" -gt 37 ] && continue ;; esac # CPU: hours
    line=$("$build/bench/bench_push" "$scene" "$pack" --backend "$backend" --steps "$steps" \
      --warmup 20 --no-triad | tee -a "$out/throughput.log" | awk '/^  total/ { print $2 }')
    n=$(sed -n 's/^# particles //p' "$pack")
    awk -v k="$k" -v n="$n" -v b="$backend" -v ns="$line" \
      'BEGIN { printf "%s,%d,%s,%s,%.4g\n", k, n, b, ns, 1e9 / ns }' >> "$out/throughput.csv"
  done
done
gnuplot <<GP
set terminal pngcairo size 900,600 font "DejaVu Sans,12"
set output "$out/throughput.png"
set datafile separator ","
set logscale xy
set grid
set key top left
set xlabel "spheres"
set ylabel "particle-steps per second"
set title "rolldem: the retaining wall's push against its size"
plot "< grep ',cuda,' $out/throughput.csv" using 2:5 with linespoints lw 2 title "CUDA", \
     "< grep ',openmp,' $out/throughput.csv" using 2:5 with linespoints lw 2 title "OpenMP (all cores)", \
     1e9 with lines dt 2 lc rgb "#555555" title "target 10^9 (issue 28)"
GP
echo "[gpu] done: $out (throughput.csv, throughput.png, backends/backends.csv, validate/, quick/)"
