#!/usr/bin/env bash
# Checks the built cdylib: its SONAME is libknotwork.so.<major>, and its exported symbols are
# exactly abi/symbols.txt (all kw_*). After an intended ABI change, regenerate the list with
#   scripts/check-abi.sh --bless
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
lib="${CARGO_TARGET_DIR:-$root/target}/release/libknotwork.so"
[ -f "$lib" ] || (cd "$root" && cargo build --release --lib --quiet)
major="$(grep -m1 '^version' "$root/Cargo.toml" | sed -E 's/.*"([0-9]+)\..*/\1/')"

soname="$(readelf -d "$lib" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')"
if [ "$soname" != "libknotwork.so.$major" ]; then
  echo "FAIL: SONAME is '$soname', expected libknotwork.so.$major" >&2
  exit 1
fi

actual="$(nm -D --defined-only --format=posix "$lib" | awk '{print $1}' | sort)"
if [ "${1:-}" = "--bless" ]; then
  printf '%s\n' "$actual" > "$root/abi/symbols.txt"
  echo "abi/symbols.txt updated"
  exit 0
fi
if echo "$actual" | grep -v '^kw_' >/dev/null; then
  echo "FAIL: non-kw_ symbols exported:" >&2
  echo "$actual" | grep -v '^kw_' >&2
  exit 1
fi
if ! diff -u "$root/abi/symbols.txt" <(printf '%s\n' "$actual"); then
  echo "FAIL: exported symbols differ from abi/symbols.txt (see diff above)" >&2
  exit 1
fi
echo "ABI check passed: SONAME $soname, $(echo "$actual" | wc -l) kw_* symbols as listed"
