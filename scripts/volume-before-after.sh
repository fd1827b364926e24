#!/usr/bin/env bash
# Issue 16: the volume stage before (main at c0ec9fc) and after (this tree), in one run:
# each case alternates the two binaries, one thread, and reports the medians of build ms and
# volume ms and each bounded component's ratio upper / lower.
# Usage: scripts/volume-before-after.sh BEFORE_BINARY [REPEATS [BEFORE_LABEL]] > results/volume/before-after.md
#   BEFORE_LABEL names the before side in the table (default "main c0ec9fc").
#   BEFORE_BINARY: a release build of main at c0ec9fc, e.g.
#     git worktree add /tmp/main-c0ec9fc c0ec9fc &&
#     CARGO_TARGET_DIR=/tmp/main-c0ec9fc/target cargo build --release --manifest-path /tmp/main-c0ec9fc/Cargo.toml
#     -> /tmp/main-c0ec9fc/target/release/cagebench
# The large cases (maze:size=24, the closed ring with R = 0.05) run once each.
set -euo pipefail
cd "$(dirname "$0")/.."
before="${1:?usage: $0 BEFORE_BINARY [REPEATS]}"
repeats="${2:-3}"
export BEFORE_LABEL="${3:-main c0ec9fc}"
after=target/release/cagebench
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cases=(
  "paper:R=4 --mode tight --eps-frac 0.30|$repeats"
  "paper:R=4 --mode paper --eps-frac 0.30|$repeats"
  "maze:size=24|1"
  "ring:gaps=0,R=0.05|1"
)
echo "| case | code | runs | build ms | volume ms | volume / build | components: upper / lower [lower, upper] |"
echo "|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  args="${c%%|*}"; n="${c##*|}"
  for k in $(seq 1 "$n"); do
    for side in before after; do
      bin="$before"; [ "$side" = after ] && bin="$after"
      # shellcheck disable=SC2086
      "$bin" solve $args --threads 1 --json > "$tmp/$side.$k.json"
    done
  done
  for side in before after; do
    python3 - "$tmp" "$side" "$n" "$args" <<'PY'
import json, os, statistics, sys
tmp, side, n, args = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
runs = [json.load(open(f"{tmp}/{side}.{k}.json")) for k in range(1, n + 1)]
b = statistics.median(r["timing_ms"]["build"] for r in runs)
v = statistics.median(r["timing_ms"]["volume"] for r in runs)
comps = []
for c in sorted(runs[0]["components"], key=lambda c: c["probes"][0]):
    if c["bounded"] and c["volume_lower"] is not None:
        lo, up = c["volume_lower"], c["volume_upper"]
        ratio = f"{up / lo:.3f}" if lo > 0 else "inf"
        comps.append(f"{c['probes'][0]}: {ratio} [{lo:.4g}, {up:.4g}]")
code = os.environ["BEFORE_LABEL"] if side == "before" else "this branch"
print(f"| `solve {args}` | {code} | {n} | {b:.1f} | {v:.1f} | {v / b:.1f} | {'; '.join(comps)} |")
PY
  done
done
