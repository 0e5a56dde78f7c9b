# Sourced by the scripts that compare `sealdrag assess` runs (free_pad_gaps.sh,
# step_convergence.sh): the executable (the release build, or $SEALDRAG), a scratch folder
# `$out` removed on exit, and `run NAME ARGS...`, which writes `$out/NAME.json` from
# `sealdrag assess --backend in-process --json --samples 0 ARGS...`.
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=${SEALDRAG:-$ROOT/target/release/sealdrag}
[[ -x "$BIN" ]] || { echo "no $BIN: run 'cargo build --release' first" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {
  local name=$1
  shift
  echo "  $name: sealdrag assess --backend in-process $*" >&2
  "$BIN" assess --backend in-process --json --samples 0 "$@" --out "$out/$name" \
    >"$out/$name.json"
}
