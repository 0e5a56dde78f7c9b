#!/usr/bin/env bash
# Run the FMI layer's unit tests under Miri to catch undefined behaviour. Not part of CI /
# scripts/test.sh. Without arguments: the tests that do not step the seal (a seal step under
# Miri takes tens of minutes; 2026-12-13: these five pass, ~3 s once built). Pass test names
# (e.g. `bash scripts/miri.sh fmi2`) for others.
set -euo pipefail
cd "$(dirname "$0")/.."
rustup +nightly component add miri rust-src >/dev/null
cargo +nightly miri setup >/dev/null
# FMU-state handles are integers turned into pointers (looked up, never dereferenced).
if [ $# -eq 0 ]; then
  set -- freed_stale null_logger a_panicking wrong_guid model_failure_is_discard
fi
MIRIFLAGS="${MIRIFLAGS:-} -Zmiri-permissive-provenance" cargo +nightly miri test --lib -- "$@"
