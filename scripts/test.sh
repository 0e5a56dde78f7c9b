#!/usr/bin/env bash
# All tests, Rust and Python, on a fresh machine: the README's test command. `.ci/run` calls
# exactly this. Fails on the first failing stage; the last line says what passed.
#
#   bash scripts/test.sh
#
# Stages: system packages (detected exactly, installed when missing: scripts/sysdeps.sh) -> win64
# toolchain, wine, libtbb12 -> zig cross-build tools, LLVM binutils, qemu-user -> cargo fmt --check -> cargo clippy -> cargo doc (-D warnings) ->
# cargo build --release ->
# sealdrag package --ssp (target/fmu/*.fmu with linux64, win64 and darwin64; target/fmu/fmi3/
# with the five FMI 3.0 platforms; BrakeDrag.ssp) -> Python venv
# with the pinned python_tests/requirements.txt -> the sealdrag Python package (pip install
# ./python) -> cargo test --release -> pytest python_tests ->
# robustness (scripts/robust.sh: cargo-fuzz 30 s per target, valgrind of an fmpy run, ASan C
# harness).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
LOGDIR="$ROOT/target/test-logs"
mkdir -p "$LOGDIR"
T0=$(date +%s)
stage() { printf '\n==> [%4ds] %s\n' "$(( $(date +%s) - T0 ))" "$*"; }
fail() { echo; echo "test.sh: FAILED at stage: $* (after $(( $(date +%s) - T0 )) s)"; exit 1; }

# --- system packages -------------------------------------------------------------------------
# Each dependency is detected by the file or module its consumer loads (scripts/sysdeps.sh) and
# installed by name when missing; the self-test of that detection runs first.
# shellcheck source=sysdeps.sh
source "$ROOT/scripts/sysdeps.sh"
stage "system packages (detection self-test, then detection)"
bash "$ROOT/scripts/test_sysdeps.sh" || fail "scripts/test_sysdeps.sh (dependency detection)"
# libclang + clang's builtin headers: bindgen in the build of the `fmi` importer crate (tests/).
ensure libclang find_libclang libclang-dev || fail "system package libclang-dev"
ensure "clang builtin headers" find_clang_builtin_headers libclang-dev || fail "system package libclang-dev"
# python3 -m venv with ensurepip: the pytest environment.
ensure "python3 venv" find_python_venv python3-venv || fail "system package python3-venv"

# --- win64 binary, wine, SSP masters (issue 14) ----------------------------------------------
# The win64 DLL is cross-built with mingw-w64 by `sealdrag package` (below) when the Rust target
# and the linker are there; python_tests/test_win64.py runs it under wine against linux64, and
# test_ssp.py runs BrakeDrag.ssp in libcosim and ecos (libtbb12). When all of them are installed
# here, SEALDRAG_REQUIRE_WIN64=1 turns those tests' skips into failures; when one cannot be
# installed, the run goes on and says which checks are skipped.
stage "win64 toolchain, wine, libtbb12 (issue 14)"
WIN64_OK=1
ensure "mingw-w64 (x86_64)" find_mingw_w64 gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 mingw-w64-x86-64-dev || WIN64_OK=0
ensure "wine (64-bit)" find_wine64 wine wine64 || WIN64_OK=0
ensure libtbb12 find_libtbb12 libtbb12 || WIN64_OK=0
if found=$(find_rust_target x86_64-pc-windows-gnu); then
  echo "  rust target x86_64-pc-windows-gnu: $found"
elif rustup target add x86_64-pc-windows-gnu && found=$(find_rust_target x86_64-pc-windows-gnu); then
  echo "  rust target x86_64-pc-windows-gnu: $found (installed)"
else
  echo "  rust target x86_64-pc-windows-gnu: missing (rustup target add failed)"
  WIN64_OK=0
fi
# Skips pytest may report (python_tests/conftest.py fails the run on any other, and on a run
# in which every test skipped): none when everything is installed; else only the win64, wine
# and ecos checks, by the reasons they give.
if [ "$WIN64_OK" -eq 1 ]; then
  export SEALDRAG_REQUIRE_WIN64=1
  export SEALDRAG_ALLOWED_SKIPS=""
else
  echo "  NOTE: a win64 dependency is missing: the FMUs carry linux64 only and the win64/wine/ecos checks skip"
  export SEALDRAG_ALLOWED_SKIPS="is not installed|carries no binaries/win64|ecospy does not import"
fi

# --- aarch64-linux and darwin binaries, qemu-user (issue 24) ----------------------------------
# `sealdrag package` cross-builds aarch64-linux, x86_64-darwin and aarch64-darwin with
# cargo-zigbuild when its tools (target/tools/, scripts/zig-requirements.txt), the Rust targets
# and the LLVM binutils are here; tests/fmi_package.rs reads every binary's exports and needed
# libraries, python_tests/test_aarch64.py runs aarch64-linux under qemu-user against linux64.
# When all are installed, SEALDRAG_REQUIRE_ZIG=1 turns their skips into failures.
stage "zig cross-build tools, LLVM binutils, qemu-user (issue 24)"
ZIG_OK=1
ensure "LLVM binutils" find_llvm_binutils llvm || ZIG_OK=0
ensure "qemu-aarch64 + aarch64 glibc" find_qemu_aarch64 qemu-user libc6-arm64-cross || ZIG_OK=0
if found=$(find_zig_tools); then
  echo "  zig tools: $found"
elif install_zig_tools && found=$(find_zig_tools); then
  echo "  zig tools: $found (installed from scripts/zig-requirements.txt)"
else
  echo "  zig tools: missing (pip install -r scripts/zig-requirements.txt failed)"
  ZIG_OK=0
fi
export PATH="$ROOT/target/tools/bin:$PATH"
for t in aarch64-unknown-linux-gnu x86_64-apple-darwin aarch64-apple-darwin; do
  if found=$(find_rust_target "$t"); then
    echo "  rust target $t: $found"
  elif rustup target add "$t" && found=$(find_rust_target "$t"); then
    echo "  rust target $t: $found (installed)"
  else
    echo "  rust target $t: missing (rustup target add failed)"
    ZIG_OK=0
  fi
done
if [ "$ZIG_OK" -eq 1 ]; then
  export SEALDRAG_REQUIRE_ZIG=1
else
  echo "  NOTE: a zig cross-build dependency is missing: the FMUs carry no aarch64/darwin binaries and the qemu checks skip"
  SEALDRAG_ALLOWED_SKIPS="${SEALDRAG_ALLOWED_SKIPS:+$SEALDRAG_ALLOWED_SKIPS|}is not installed|carries no binaries/aarch64-linux"
  export SEALDRAG_ALLOWED_SKIPS
fi

# --- Rust: format, lints, build, package -----------------------------------------------------
stage "cargo fmt --check"
cargo fmt --check || fail "cargo fmt --check (run cargo fmt)"
# python/ is its own workspace (the PyO3 bindings, issue 15): checked by its manifest, in the
# root's target dir so it reuses the root's compiled dependencies.
cargo fmt --check --manifest-path python/Cargo.toml || fail "cargo fmt --check python/ (run cargo fmt there)"
stage "cargo clippy --all-targets -- -D warnings"
cargo clippy --all-targets -- -D warnings || fail "cargo clippy"
CARGO_TARGET_DIR="$ROOT/target" cargo clippy --manifest-path python/Cargo.toml --all-targets -- -D warnings ||
  fail "cargo clippy python/"
# rustdoc checks the intra-doc links; it also reads a bare unit bracket such as [m] as one.
stage "cargo doc --no-deps --lib (RUSTDOCFLAGS=-D warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --lib ||
  fail "cargo doc: a broken intra-doc link or an unescaped [unit] (run RUSTDOCFLAGS=\"-D warnings\" cargo doc --no-deps --lib; write units as \\[m\\])"
stage "cargo build --release"
cargo build --release || fail "cargo build --release"

stage "sealdrag package"
./target/release/sealdrag package --ssp || fail "sealdrag package"
ls -l target/fmu 2>/dev/null || true
if [ "${SEALDRAG_REQUIRE_WIN64:-0}" = 1 ]; then
  for f in target/fmu/SealDrag.fmu target/fmu/BrakeHydraulics.fmu; do
    python3 -c 'import sys, zipfile; sys.exit(not any(n.startswith("binaries/win64/") for n in zipfile.ZipFile(sys.argv[1]).namelist()))' "$f" || fail "sealdrag package: $f carries no binaries/win64"
  done
fi
if [ "${SEALDRAG_REQUIRE_ZIG:-0}" = 1 ]; then
  for f in target/fmu/fmi3/SealDrag.fmu target/fmu/fmi3/BrakeHydraulics.fmu; do
    for p in aarch64-linux x86_64-darwin aarch64-darwin; do
      python3 -c 'import sys, zipfile; sys.exit(not any(n.startswith("binaries/" + sys.argv[2] + "/") for n in zipfile.ZipFile(sys.argv[1]).namelist()))' "$f" "$p" ||
        fail "sealdrag package: $f carries no binaries/$p"
    done
  done
fi

# --- Python environment ----------------------------------------------------------------------
stage "python venv (.venv) with python_tests/requirements.txt"
REQ=python_tests/requirements.txt
STAMP=.venv/.requirements.sha256
WANT=$( (python3 --version; cat "$REQ") | sha256sum | cut -d' ' -f1)
if [ ! -x .venv/bin/python ] || [ "$(cat "$STAMP" 2>/dev/null)" != "$WANT" ]; then
  rm -rf .venv
  python3 -m venv .venv || fail "python3 -m venv .venv"
  .venv/bin/python -m pip install -q --disable-pip-version-check -r "$REQ" || fail "pip install -r $REQ"
  echo "$WANT" >"$STAMP"
fi
.venv/bin/python -c 'import fmpy, pytest, fmu_manipulation_toolbox; from libcosimpy.CosimExecution import CosimExecution' ||
  fail "python test dependencies do not import"

# --- the sealdrag Python package (issue 15): PyO3 bindings built by maturin ------------------
# `pip install ./python` as a user runs it, with the pinned maturin of the requirements (no
# build isolation: nothing fetched twice) and the root's target dir (its release build of the
# library and dependencies is reused; only the bindings compile). Reinstalled every run, so
# the tests see the current library. maturin's build backend runs `maturin` from PATH.
stage "sealdrag Python package (pip install ./python)"
PATH="$ROOT/.venv/bin:$PATH" CARGO_TARGET_DIR="$ROOT/target" .venv/bin/python -m pip install -q --disable-pip-version-check \
  --no-build-isolation --no-deps --force-reinstall ./python || fail "pip install ./python"
.venv/bin/python -c 'import sealdrag; sealdrag.param_names()' || fail "the sealdrag Python package does not import"

# --- tests -----------------------------------------------------------------------------------
stage "cargo test --release --no-fail-fast"
set +e
cargo test --release --no-fail-fast 2>&1 | tee "$LOGDIR/cargo-test.log"
CARGO_RC=${PIPESTATUS[0]}
set -e
# a failing cargo test does not stop the run: pytest still runs, so one CI run reports both

stage "pytest python_tests"
rm -f "$LOGDIR/pytest.xml"
set +e
.venv/bin/python -m pytest python_tests -rs --durations=8 -p no:cacheprovider --junitxml="$LOGDIR/pytest.xml"
PYTEST_RC=$?
set -e
# exit 5 = no tests collected: never a pass
[ "$PYTEST_RC" -eq 5 ] && fail "pytest collected no tests"
if [ ! -s "$LOGDIR/pytest.xml" ]; then
  [ "$CARGO_RC" -eq 0 ] || echo "test.sh: cargo test --release failed too (exit $CARGO_RC)"
  fail "pytest python_tests (exit $PYTEST_RC, no report: crashed?)"
fi

# --- robustness (issue 13): fuzzing, valgrind, AddressSanitizer -----------------------------
# A separate block: scripts/robust.sh runs each cargo-fuzz target for FUZZ_SECONDS (30) when
# nightly Rust and cargo-fuzz are present (it says so when they are not), valgrind memcheck of
# an fmpy run of both FMUs (0 errors with our library in the stack), and the cdylib built with
# AddressSanitizer driven by a C harness (0 reports). Its system dependencies go through
# scripts/sysdeps.sh like the ones above. Like pytest, a failure here is reported at the end.
stage "robustness: fuzzing, valgrind memcheck, AddressSanitizer (scripts/robust.sh)"
set +e
bash scripts/robust.sh 2>&1 | tee "$LOGDIR/robust.log"
ROBUST_RC=${PIPESTATUS[0]}
set -e

# --- summary ---------------------------------------------------------------------------------
read -r C_PASS C_FAIL C_IGN < <(awk '/^test result:/ {p+=$4; f+=$6; i+=$8} END {print p+0, f+0, i+0}' "$LOGDIR/cargo-test.log")
read -r P_TESTS P_FAIL P_ERR P_SKIP < <(.venv/bin/python - "$LOGDIR/pytest.xml" <<'EOF'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
s = r if r.tag == "testsuite" else r.find("testsuite")
print(s.get("tests"), s.get("failures"), s.get("errors"), s.get("skipped"))
EOF
)
P_PASS=$((P_TESTS - P_FAIL - P_ERR - P_SKIP))
echo
echo "cargo test: $C_PASS passed, $C_FAIL failed, $C_IGN ignored (exit $CARGO_RC); pytest: $P_PASS passed, $((P_FAIL + P_ERR)) failed, $P_SKIP skipped (exit $PYTEST_RC); $(( $(date +%s) - T0 )) s"
[ "$CARGO_RC" -eq 0 ] || fail "cargo test --release"
[ "$PYTEST_RC" -eq 0 ] || fail "pytest python_tests"
[ "$ROBUST_RC" -eq 0 ] || fail "scripts/robust.sh (fuzzing, valgrind, AddressSanitizer; log: $LOGDIR/robust.log)"
[ "$((C_PASS + P_PASS))" -gt 0 ] || fail "no test ran"
echo "total: $((C_PASS + P_PASS)) passed, $((C_FAIL + P_FAIL + P_ERR)) failed, $((C_IGN + P_SKIP)) skipped"
