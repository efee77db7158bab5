#!/usr/bin/env bash
# The main job on bundled data: builds an exact NURBS circle, a random cubic and the bundled
# curve (examples/data/wing_section.curve), evaluates them and writes CSV samples to
# demo-output/ (or the directory given as $1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/deps.sh" demo
cd "$root"
cargo run --quiet --release --example demo -- "${1:-demo-output}"
