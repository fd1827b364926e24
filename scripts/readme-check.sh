#!/usr/bin/env bash
# Runs every command of README.md's shell blocks that is quick enough for CI, as written
# (`cargo run --release -- ARGS` through the built binary), from a clean copy of the tracked
# files, and fails on the first that exits non-zero. Skipped, and listed: the test commands,
# scripts/, cargo bench, the Slurm lines and anything marked `# slow` in the README. A line whose
# comment says `expect exit N` must exit with N.
# Usage: scripts/readme-check.sh [--all]   (--all runs the slow ones too)
set -euo pipefail
cd "$(dirname "$0")/.."
all="${1:-}"
root="$PWD"
target="${CARGO_TARGET_DIR:-$root/target}"
case "$target" in /*) ;; *) target="$root/$target" ;; esac
cargo build --release --quiet
bin="$target/release/cagebench"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
git ls-files -z | xargs -0 -I{} cp --parents {} "$work"
cd "$work"
# The shell blocks' lines, continuation lines joined.
cmds="$(awk '/^```sh/{f=1;next} /^```/{f=0} f' "$root/README.md" | sed -e :a -e '/\\$/N; s/\\\n//; ta')"
ran=0; skipped=0
while IFS= read -r line; do
    [ -z "$line" ] && continue
    cmd="${line%%#*}"                     # drop the trailing comment
    cmd="$(echo "$cmd" | sed 's/[[:space:]]*$//')"
    if [[ "$line" == *"# slow"* && "$all" != "--all" ]] \
        || [[ "$line" == *"needs the Slurm"* ]] \
        || [[ "$cmd" == "cargo test"* || "$cmd" == scripts/* || "$cmd" == sbatch* \
        || "$cmd" == "cargo bench"* || "$cmd" == "cargo install"* || "$cmd" == *CAGEBENCH_LONG* ]]; then
        echo "skip: $cmd"; skipped=$((skipped + 1)); continue
    fi
    run="${cmd//target\/release\/cagebench/@BIN@}"
    run="${run//cargo run --release -- /@BIN@ }"
    run="${run//@BIN@/$bin}"
    want=0
    if [[ "$line" =~ expect\ exit\ ([0-9]+) ]]; then want="${BASH_REMATCH[1]}"; fi
    echo "run:  $cmd"
    set +e
    bash -c "$run" > "$work/.out" 2> "$work/.err"
    got=$?
    set -e
    if [ "$got" != "$want" ]; then
        echo "FAILED (exit $got, expected $want): $cmd"; tail -5 "$work/.err"; exit 1
    fi
    ran=$((ran + 1))
done <<< "$cmds"
echo "README check: $ran command(s) ran, $skipped skipped"
