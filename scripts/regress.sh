#!/usr/bin/env bash
# Runs the reference suite with the current build and compares it with results/reference/:
# exits 1 on a soundness violation, on lost components, completeness or proofs; 3 when
# nothing could be compared. Time ratios (cases under 5 ms are not timed) are advisory unless
# --time-gate is given: results/reference was measured on one machine, and a slower or loaded
# machine would otherwise fail on time alone.
# Usage: scripts/regress.sh [TOLERANCE] [OUT_DIR] [extra compare flags, e.g. --time-gate]
set -euo pipefail
cd "$(dirname "$0")/.."
tol="${1:-1.25}"
out="${2:-${CARGO_TARGET_DIR:-target}/regress}"
shift $(( $# > 2 ? 2 : $# ))
cargo build --release
bin="${CARGO_TARGET_DIR:-target}/release/cagebench"
"$bin" run scenarios/suites/reference.toml --out "$out" --force
"$bin" compare results/reference "$out" --time-tolerance "$tol" "$@"
