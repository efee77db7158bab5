#!/usr/bin/env bash
# Runs every test: formatting and lints, cargo tests (with the header drift check), the
# exported-symbol and SONAME check, install into a prefix, the C/C++ suite with ctest
# (ABI, sanitizers, valgrind, Open CASCADE cross-checks), and the Python tests.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
"$root/scripts/deps.sh" test
export RUST_BACKTRACE=0

step() { printf '\n=== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy"
cargo clippy --quiet --all-targets -- -D warnings
step "cargo clippy without the parallel feature (the single-threaded build)"
cargo clippy --quiet --no-default-features --all-targets -- -D warnings
step "cargo test (unit, property, doc and header drift tests)"
cargo test --quiet
step "release build + ABI check"
cargo build --quiet --release --lib --examples
scripts/check-abi.sh

build="${KNOTWORK_BUILD_DIR:-$root/build}"
prefix="$build/prefix"
step "install into $prefix"
rm -rf "$prefix"
scripts/install.sh "$prefix"

step "cpp-tests: cmake + ctest"
cmake -S cpp-tests -B "$build/cpp" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build/cpp" -j "$(nproc)"
ctest --test-dir "$build/cpp" --output-on-failure -j "$(nproc)"

step "Python tests"
python3 -m pytest bindings/python/tests -q
