#!/usr/bin/env bash
# Regenerates results/reference/ from scenarios/suites/reference.toml. Never edit the
# reference by hand: run this script on a quiet machine and commit its output.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
target/release/cagebench run scenarios/suites/reference.toml --out results/reference --force
target/release/cagebench table methods results/reference > results/reference/methods.md
echo "results/reference regenerated at commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
