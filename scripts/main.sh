#!/usr/bin/env bash
# The main job: install, build, and run the paper's experiments with their figures.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
bash scripts/build.sh
./build/app/rolldem run examples/rolling_sphere.toml --out out/rolling_sphere
bash scripts/plot_fig1.sh out/rolling_sphere
