#!/usr/bin/env bash
# Runs the reference suite with the current build and compares it with results/reference/:
# exits 1 on a soundness violation, on lost components, completeness or proofs, or on a
# median time ratio above the tolerance (default 1.25; cases under 5 ms are not timed).
# Usage: scripts/regress.sh [TOLERANCE] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
tol="${1:-1.25}"
out="${2:-target/regress}"
cargo build --release
target/release/cagebench run scenarios/suites/reference.toml --out "$out" --force
target/release/cagebench compare results/reference "$out" --time-tolerance "$tol"
