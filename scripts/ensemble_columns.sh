# Sourced by the scripts that read `rolldem run --ensemble`'s ensemble.csv (a header and one row).
# ensemble_columns FILE "NAME ...": that row's named columns, space-separated; fails on a missing one.
ensemble_columns() {
  awk -F, -v want="$2" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    NR == 2 { n = split(want, w, " "); for (k = 1; k <= n; k++) {
      if (!(w[k] in c)) { print "no column " w[k] " in " FILENAME > "/dev/stderr"; exit 1 }
      printf "%s%s", $c[w[k]], k < n ? " " : "\n" } }' "$1"
}
