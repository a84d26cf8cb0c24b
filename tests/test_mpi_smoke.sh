#!/usr/bin/env bash
# The MPI layer under mpirun (tests/mpi_smoke.cpp): 1, 2 and 4 ranks (oversubscribed on a small
# machine) start, decompose a 2,304-sphere pile, exchange ghosts and check them, move every
# sphere by up to half the interaction range and migrate the leavers with every field (each rank
# then holds exactly the spheres in its sub-domain, every field bit for bit); a grid that is
# not the rank count and a sub-domain thinner than the interaction range are refused with exit
# status 2 before any exchange. Given the rolldem binary and the source tree, also: `rolldem run`
# of a scene whose [parallel] ranks_grid is not the rank count is refused (exit 2, at the key's
# line, nothing written), and on one rank under mpirun it is an ordinary rolldem. About 10 s.
set -euo pipefail
bin=$1
mpirun=${2:-mpirun}
rolldem=${3:-} # with the source tree ($4): `rolldem run` under mpirun -np 2 refuses to start
src=${4:-}
# Open MPI refuses to run as root without these; one thread per rank; no single-copy transfers
# (containers often forbid the ptrace they need).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 \
  OMP_WAIT_POLICY=passive OMP_PROC_BIND=false OMPI_MCA_btl_vader_single_copy_mechanism=none \
  OMPI_MCA_rmaps_base_oversubscribe=1
fail() { echo "mpi_smoke: $*"; exit 1; }

check_run() { # ranks, expected grid line
  local out
  out=$("$mpirun" -np "$1" "$bin") || fail "-np $1 failed: $out"
  echo "$out"
  grep -q "^grid $2, 2304 particles" <<< "$out" || fail "-np $1: expected grid $2"
  [ "$(grep -c '^rank [0-9]*: owned [0-9]*, ghosts [0-9]*, neighbours [0-9]*$' <<< "$out")" = "$1" ] \
    || fail "-np $1: expected $1 rank lines"
  [ "$(grep -c '^migration: rank [0-9]*: left [0-9]*, arrived [0-9]*, owned [0-9]*$' <<< "$out")" = "$1" ] \
    || fail "-np $1: expected $1 migration lines"
  if [ "$1" -gt 1 ]; then # particles did cross the cuts
    grep -q '^migration: rank [0-9]*: left [1-9]' <<< "$out" || fail "-np $1: nobody migrated"
  fi
  [ "$(tail -n 1 <<< "$out")" = ok ] || fail "-np $1: not ok"
}
check_run 1 "1 x 1 x 1"
check_run 2 "2 x 1 x 1"
check_run 4 "2 x 2 x 1"

check_refused() { # expected message, mpirun arguments...
  local expect=$1 status=0 out
  shift
  out=$("$mpirun" "$@" 2>&1) || status=$?
  [ "$status" = 2 ] || fail "$*: exit status $status, expected 2: $out"
  grep -qF -- "$expect" <<< "$out" || fail "$*: message: $out"
  grep -q '^rank [0-9]*: owned' <<< "$out" && fail "$*: ran past the decomposition: $out"
  echo "refused as expected: $(grep -F -- "$expect" <<< "$out" | head -n 1)"
}
check_refused "--grid: 3 x 1 x 1 makes 3 sub-domains but the run has 2 ranks" \
  -np 2 "$bin" --grid 3 1 1
check_refused "are thinner than the interaction range 0.03 m" -np 2 "$bin" --grid 1 1 2 --range 0.03

if [ -n "$rolldem" ]; then
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  # A scene's ranks_grid that is not the rank count: refused before any step, nothing written,
  # no scratch folder of the other rank left behind.
  before=$(find /tmp -maxdepth 1 -name 'rolldem-rank-*' | wc -l)
  { cat "$src/examples/rolling_sphere.toml"; printf '\n[parallel]\nranks_grid = [3, 1, 1]\n'; } \
    > "$work/grid.toml"
  check_refused "grid.toml:" -np 2 "$rolldem" run "$work/grid.toml" --out "$work/out" --quiet
  check_refused "parallel.ranks_grid: 3 x 1 x 1 makes 3 sub-domains but the run has 2 ranks" \
    -np 2 "$rolldem" run "$work/grid.toml" --out "$work/out" --quiet
  [ ! -e "$work/out" ] || fail "rolldem run on 2 ranks wrote $work/out"
  [ "$(find /tmp -maxdepth 1 -name 'rolldem-rank-*' | wc -l)" = "$before" ] || fail "a scratch folder was left"
  # One rank under mpirun is an ordinary run.
  "$mpirun" -np 1 "$rolldem" --version | grep -q '^MPI: ' || fail "mpirun -np 1 rolldem --version"
fi
echo "mpi_smoke: ok"
