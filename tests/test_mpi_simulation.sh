#!/usr/bin/env bash
# Simulations decomposed over MPI ranks against one rank (tests/mpi_simulation.cpp), oversubscribed
# on a small machine: the falling box (324 spheres, CDT and EPSD, walls) on 2 ranks and, with a
# small skin that rebuilds every ~30 steps and migrates dozens of spheres over 10,000 steps, on 4; a 1,500-sphere pile falling
# into a box (CDT, friction) on 2 and 4 ranks. Each run checks ownership, count and mass after
# every build, every cross-rank pair's two copies bit for bit every 10 steps, and the final state
# against one rank within round-off. At the end each writes a checkpoint (the whole form), reads it
# on one rank and on as many ranks (the state bit for bit, every contact history by its pair of
# ids) and runs both 200 steps on (within round-off); then a list build between two steps with the
# cuts rebalanced first (dozens of particles change rank): every contact history by its pair of ids
# bit for bit before and after. About 20 s.
set -euo pipefail
bin=$1
mpirun=${2:-mpirun}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 \
  OMP_WAIT_POLICY=passive OMP_PROC_BIND=false OMPI_MCA_btl_vader_single_copy_mechanism=none \
  OMPI_MCA_rmaps_base_oversubscribe=1 KOKKOS_DISABLE_WARNINGS=1
fail() { echo "mpi_simulation: $*"; exit 1; }

check() { # ranks, expected grid, at least this many migrated, mpi_simulation arguments...
  local ranks=$1 grid=$2 min_moved=$3
  shift 3
  out=$("$mpirun" -np "$ranks" "$bin" "$@" 2>&1) || fail "-np $ranks $*: $out"
  echo "$out"
  grep -q "grid $grid," <<< "$out" || fail "-np $ranks $*: expected grid $grid"
  local moved
  moved=$(sed -n 's/.*migrated \([0-9]*\),.*/\1/p' <<< "$out")
  [ "${moved:-0}" -ge "$min_moved" ] || fail "-np $ranks $*: migrated $moved < $min_moved"
  [ "$(tail -n 1 <<< "$out")" = ok ] || fail "-np $ranks $*: not ok"
}
check 2 "2 x 1 x 1" 0 box 500
check 4 "2 x 2 x 1" 20 box 10000 --skin 0.05
check 2 "2 x 1 x 1" 1 pile 3000
check 4 "4 x 1 x 1" 1 pile 3000 --skin 0.1
# Periodic along x and y (issue 34): 2 ranks along x (the far rank is the neighbour on both
# sides) with one along y (its own pairs wrap), 4 along x, and 2 x 2: spheres cross the faces
# and change rank there; within round-off of one rank, unwrapped, over 1,000 steps (the thrown
# gas is chaotic: by 3,000 steps one ulp moved on one rank drifts 5e-6 r_min, as N ranks do).
periodic() { # ranks, grid text, arguments...
  local ranks=$1 grid=$2 wraps
  shift 2
  check "$ranks" "$grid" 1 periodic "$@"
  wraps=$(sed -n 's/^periodic: \([0-9]*\) face crossings.*/\1/p' <<< "$out")
  [ "${wraps:-0}" -ge 10 ] || fail "-np $ranks periodic $*: only ${wraps:-0} face crossings"
}
periodic 2 "2 x 1 x 1" 1000 --grid 2 1 1
periodic 4 "4 x 1 x 1" 1000 --grid 4 1 1 --skin 0.1
periodic 4 "2 x 2 x 1" 1000 --grid 2 2 1
# Past the pile's collapse (chaotic: no reference), where most spheres touch: the checkpoint
# check with about a thousand contact histories.
check 2 "2 x 1 x 1" 1 pile 9000 --no-reference
check 4 "4 x 1 x 1" 1 pile 9000 --no-reference --skin 0.1
# Rebalancing: the pile cut across gravity (1 x 1 x N) piles up on the lower ranks as it falls
# (without: the most loaded of 4 ranks ends with 1.54 times the mean); with rebalance_above 0.05
# the cuts follow it down, within round-off of one rank all the same.
rebalance() { # ranks, grid text, most-loaded ratio bound, arguments...
  local ranks=$1 grid=$2 bound=$3 times ratio
  shift 3
  check "$ranks" "$grid" 1 "$@"
  times=$(sed -n 's/.*rebalanced \([0-9]*\) times.*/\1/p' <<< "$out")
  ratio=$(sed -n 's/.* owns \([0-9.]*\) of the mean.*/\1/p' <<< "$out")
  awk -v t="${times:-0}" -v r="${ratio:-9}" -v b="$bound" 'BEGIN { exit !(t >= 1 && r <= b) }' ||
    fail "-np $ranks $*: rebalanced ${times:-0} times, most loaded ${ratio:-?} of the mean (bound $bound)"
}
rebalance 2 "1 x 1 x 2" 1.05 pile 4000 --grid 1 1 2 --rebalance 0.05
rebalance 4 "1 x 1 x 4" 1.15 pile 4000 --grid 1 1 4 --rebalance 0.05
echo "mpi_simulation: all passed"
