# Sourced by the LIGGGHTS scripts (compare_liggghts.sh, liggghts_ensemble.sh).
# prepare_liggghts TAG DIR TARGET...: installs LIGGGHTS if it is missing (Debian package
# liggghts), builds the rolldem targets the script runs (in $build), and sets $work to DIR made
# absolute: LIGGGHTS runs inside it and is given paths in it.
prepare_liggghts() {
  local tag=$1
  work=$2
  shift 2
  if ! command -v liggghts >/dev/null; then
    echo "[$tag] installing LIGGGHTS (Debian package liggghts)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq liggghts >/dev/null
  fi
  cmake --build "$build" --target "$@" >/dev/null
  mkdir -p "$work"
  work=$(cd "$work" && pwd)
}
