#!/usr/bin/env bash
# Where MPI may not be (docs/mpi.md): no MPI or Open MPI symbol, defined or referenced, in the
# given binaries and libraries (the kernels, the MPI-free parallel library; in a build without
# ROLLDEM_MPI the rolldem executable too), and no libmpi among an executable's libraries.
set -euo pipefail
status=0
for f in "$@"; do
  n=$(nm "$f" 2>/dev/null | grep -cE ' (P?MPI_[A-Za-z_]+|ompi_[a-z_]+)$' || true)
  if [ "$n" != 0 ]; then
    echo "$f: $n MPI symbols:"; nm "$f" | grep -E ' (P?MPI_[A-Za-z_]+|ompi_[a-z_]+)$' | head -5
    status=1
  fi
  if [ -x "$f" ] && ldd "$f" 2>/dev/null | grep -q libmpi; then
    echo "$f links libmpi"; status=1
  fi
  [ "$status" = 0 ] && echo "$f: no MPI symbol"
done
exit $status
