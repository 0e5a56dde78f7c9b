#!/usr/bin/env bash
# Robustness stages of the test command (issue 13), run by scripts/test.sh after pytest, or on
# their own (after `cargo build --release`, `sealdrag package` and the .venv of test.sh):
#
#   bash scripts/robust.sh [fuzz] [valgrind] [asan]     (default: all three)
#
#   fuzz      each cargo-fuzz target (fuzz/) for FUZZ_SECONDS (default 30) when nightly Rust
#             and cargo-fuzz are present (one process, one core); says so and skips when they
#             are not. The corpus grows
#             in target/fuzz-corpus/<target>; the small committed seeds are fuzz/seeds/<target>.
#   valgrind  memcheck of an fmpy run of both FMUs (python_tests/valgrind_fmpy_run.py), with
#             CPython suppressions; fails on any error whose stack holds our library.
#   asan      the cdylib built with AddressSanitizer (nightly; the cargo-fuzz build's when
#             cargo-fuzz is present, else a build of its own in target/asan) and driven by a C
#             harness (scripts/asan_harness.c) through a sliding stroke, discards and state
#             calls; fails on any report. Skipped, saying so, without nightly.
#
# System dependencies through scripts/sysdeps.sh (ensure NAME FINDER PACKAGE...).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
LOGDIR="$ROOT/target/test-logs"
mkdir -p "$LOGDIR"
# shellcheck source=sysdeps.sh
source "$ROOT/scripts/sysdeps.sh"
FUZZ_SECONDS=${FUZZ_SECONDS:-30}
STAGES=("$@")
[ ${#STAGES[@]} -eq 0 ] && STAGES=(fuzz valgrind asan)
say() { printf '  robust: %s\n' "$*"; }
die() { echo "robust.sh: FAILED: $*"; exit 1; }

run_fuzz() {
  local found
  if ! found=$(find_cargo_fuzz); then
    say "fuzzing SKIPPED: nightly Rust with cargo-fuzz not found ($found); install with: rustup toolchain install nightly && cargo install cargo-fuzz"
    return 0
  fi
  say "fuzzing with $found, ${FUZZ_SECONDS} s per target"
  (cd fuzz && cargo +nightly fuzz build -O) >"$LOGDIR/fuzz-build.log" 2>&1 ||
    die "cargo fuzz build (log: $LOGDIR/fuzz-build.log)"
  local t
  for t in fmi_sequence state_blob set_inputs fmi3_state_blob; do
    mkdir -p "target/fuzz-corpus/$t"
    (cd fuzz && cargo +nightly fuzz run -O "$t" "$ROOT/target/fuzz-corpus/$t" "seeds/$t" -- \
      -max_total_time="$FUZZ_SECONDS" -timeout=20 -rss_limit_mb=2048 \
      -print_final_stats=1) >"$LOGDIR/fuzz-$t.log" 2>&1 ||
      die "fuzz target $t found a failure (log: $LOGDIR/fuzz-$t.log; input in fuzz/artifacts/$t/)"
    say "$t: $(grep -E '^stat::number_of_executed_units' "$LOGDIR/fuzz-$t.log" | awk '{print $2}') runs, corpus $(find "target/fuzz-corpus/$t" -type f | wc -l) inputs, 0 failures"
  done
}

run_valgrind() {
  ensure valgrind "find_program valgrind" valgrind || die "system package valgrind"
  [ -x .venv/bin/python ] || die "no .venv (run scripts/test.sh, which creates it)"
  [ -f target/fmu/SealDrag.fmu ] || die "no target/fmu/SealDrag.fmu (run sealdrag package)"
  local xml="$LOGDIR/valgrind-fmpy.xml"
  say "valgrind memcheck of an fmpy run (python_tests/valgrind_fmpy_run.py)"
  PYTHONMALLOC=malloc valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite \
    --suppressions="$ROOT/scripts/valgrind-python.supp" --xml=yes --xml-file="$xml" \
    .venv/bin/python python_tests/valgrind_fmpy_run.py target/fmu >"$LOGDIR/valgrind-fmpy.log" 2>&1 ||
    die "the fmpy run under valgrind failed (log: $LOGDIR/valgrind-fmpy.log)"
  grep -q "valgrind fmpy run: done" "$LOGDIR/valgrind-fmpy.log" || die "the fmpy run did not finish"
  .venv/bin/python scripts/valgrind_ours.py "$xml" || die "valgrind: errors in our library ($xml)"
}

run_asan() {
  local found
  if ! found=$(find_nightly_asan); then
    say "AddressSanitizer SKIPPED: nightly Rust with the ASan runtime not found ($found)"
    return 0
  fi
  ensure "C compiler with AddressSanitizer" find_cc_asan gcc || die "system package gcc"
  local so
  if find_cargo_fuzz >/dev/null; then
    # cargo fuzz builds the library with -Zsanitizer=address already (as a dependency of the
    # fuzz targets, cdylib included): reuse it rather than a second nightly build of everything.
    say "AddressSanitizer: the cdylib of the cargo-fuzz build ($found)"
    (cd fuzz && cargo +nightly fuzz build -O) >"$LOGDIR/asan-build.log" 2>&1 ||
      die "cargo fuzz build (log: $LOGDIR/asan-build.log)"
    so=fuzz/target/x86_64-unknown-linux-gnu/release/deps/libsealdrag.so
  else
    say "AddressSanitizer build of the cdylib ($found)"
    RUSTFLAGS="-Zsanitizer=address" cargo +nightly build --release --lib --no-default-features \
      --target x86_64-unknown-linux-gnu --target-dir target/asan >"$LOGDIR/asan-build.log" 2>&1 ||
      die "ASan build (log: $LOGDIR/asan-build.log)"
    so=target/asan/x86_64-unknown-linux-gnu/release/libsealdrag.so
  fi
  [ -f "$so" ] || die "no ASan-instrumented $so"
  mkdir -p target/asan
  gcc -fsanitize=address -g -O1 -o target/asan/harness scripts/asan_harness.c -ldl ||
    die "compile scripts/asan_harness.c"
  local g_seal g_hyd
  # The GUIDs are content GUIDs that build.rs writes into the packaged modelDescription
  # (the committed templates hold a placeholder): read them from the FMUs.
  local fmu_guid='import re, sys, zipfile; print(re.search(r"guid=\"([^\"]*)\"", zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml").decode())[1])'
  [ -f target/fmu/SealDrag.fmu ] && [ -f target/fmu/BrakeHydraulics.fmu ] ||
    die "no target/fmu/*.fmu for the GUIDs (run sealdrag package)"
  g_seal=$(python3 -c "$fmu_guid" target/fmu/SealDrag.fmu) || die "GUID of SealDrag.fmu"
  g_hyd=$(python3 -c "$fmu_guid" target/fmu/BrakeHydraulics.fmu) || die "GUID of BrakeHydraulics.fmu"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1 ./target/asan/harness "$so" "$g_seal" "$g_hyd" \
    >"$LOGDIR/asan-harness.log" 2>&1 || die "ASan harness (log: $LOGDIR/asan-harness.log)"
  if grep -q "ERROR: AddressSanitizer\|ERROR: LeakSanitizer" "$LOGDIR/asan-harness.log"; then
    die "AddressSanitizer reports (log: $LOGDIR/asan-harness.log)"
  fi
  say "ASan harness: $(tail -1 "$LOGDIR/asan-harness.log"), 0 reports"
}

for s in "${STAGES[@]}"; do
  case "$s" in
    fuzz) run_fuzz ;;
    valgrind) run_valgrind ;;
    asan) run_asan ;;
    *) die "unknown stage $s (fuzz, valgrind, asan)" ;;
  esac
done
