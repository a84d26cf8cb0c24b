#!/usr/bin/env bash
# Packs of other sizes from a retaining-wall pack, for the step's working-set experiment
# (docs/results.md, "Speed, part 4"): the same spheres and contacts, so the same code path.
#   bash bench/scale_pack.sh tile K PACK OUT   K copies side by side along y (the box 0.01 m deep
#                                              becomes 0.01 K m; its back wall moves with it)
#   bash bench/scale_pack.sh cut X PACK OUT    only the spheres with x < X, renumbered
# With `tile`, OUT.toml beside OUT is the scene with the back wall at y = 0.01 K. A checksum line
# (scene/pack_io: it covers the rows) is dropped: the new pack's rows differ.
set -euo pipefail
mode=$1 arg=$2 pack=$3 out=$4
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
case $mode in
tile)
  awk -F, -v OFS=, -v k="$arg" '
    /^# checksum/ { next }
    /^# particles/ { n = $0; sub(/.*particles /, "", n); print "# particles " n * k; next }
    /^# wall back/ { print "# wall back 0 " 0.01 * k " 0"; next }
    /^#/ || /^id,/ { print; next }
    { row[++m] = $0 }
    END {
      for (c = 0; c < k; ++c)
        for (r = 1; r <= m; ++r) {
          split(row[r], f, ",")
          f[1] += c * m
          f[6] = sprintf("%.17g", f[6] + 0.01 * c)
          line = f[1]
          for (q = 2; q <= 13; ++q) line = line OFS f[q]
          print line
        }
    }' "$pack" > "$out"
  sed "s/^point = \[0.0, 0.01, 0.0\]/point = [0.0, $(awk -v k="$arg" 'BEGIN { print 0.01 * k }'), 0.0]/" \
    "$here/examples/retaining_wall.toml" > "$out.toml"
  ;;
cut)
  awk -F, -v OFS=, -v x="$arg" '
    /^# checksum/ { next }
    /^#/ && !/^# particles/ { head[++h] = $0; next }
    /^# particles/ { next }
    /^id,/ { cols = $0; next }
    $5 + 0 < x + 0 { $1 = m + 0; row[++m] = $0 }
    END {
      for (i = 1; i <= h; ++i) print head[i]
      print "# particles " m
      print cols
      for (r = 1; r <= m; ++r) print row[r]
    }' "$pack" > "$out"
  ;;
*)
  echo "usage: scale_pack.sh tile K PACK OUT | cut X PACK OUT" >&2
  exit 2
  ;;
esac
