#!/usr/bin/env bash
# Mutation testing of the certificate code. Runs cargo-mutants with .cargo/mutants.toml,
# which selects only the functions that grant certificates (slice partition and shrink,
# blocked edges and covered triangles, cross-slice overlaps and their skips, hole removal,
# query location and verdicts, the witness segment rule, the cells FULL label, the McCarthy
# coverage test and collision radius; the config lists them and what is left out), and
# judges every mutant by the fast soundness suite alone (`--test soundness`, built with the
# `mutants` profile of Cargo.toml: release code, incremental, no debug info). Results go to
# mutants.out/ (the previous run moves to mutants.out.old/); the counts of caught, missed,
# unviable and timed-out mutants from mutants.out/outcomes.json are printed at the end.
#
# Time, measured on the 2-core machine: the unmutated baseline builds once (about 4.5 min),
# then each mutant costs an incremental build (5-35 s) and one suite run (10-40 s). A 1/16
# round-robin sample (`--shard K/16 --sharding round-robin`, 93-94 mutants) took 45-50 min; the
# whole set (about 1500 mutants) would take about 14 h. Results and the argument for every
# survivor so far: results/mutants/survivors.md. The test timeout per mutant is 4 x
# the baseline suite time, at least 60 s (config); `--timeout SECONDS` overrides it.
#
# Usage: scripts/mutants.sh [CARGO-MUTANTS ARGS...]   (all arguments go to cargo mutants)
#   scripts/mutants.sh --list                  # the selected mutants; nothing is built
#   scripts/mutants.sh --shard 1/8             # one eighth of them
#   scripts/mutants.sh -j 2                    # two build directories in parallel
#   scripts/mutants.sh -E 'union_depth'        # leave out matching mutants
#   scripts/mutants.sh --iterate               # skip mutants caught by an earlier run
# Narrow the selection with -E / -e only: -F / -f are added to the config's filters, so
# they cannot select a subset.
# Exit status: that of cargo mutants (0 all caught, 2 some missed, 3 some timed out, 4 the
# unmutated baseline failed).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo-mutants >/dev/null 2>&1; then
    echo "mutants.sh: cargo-mutants is not installed (cargo install cargo-mutants --locked)" >&2
    exit 1
fi

# Where mutants.out goes: the repository root unless -o/--output or CARGO_MUTANTS_OUTPUT says
# otherwise (only used to find outcomes.json afterwards).
out_parent="${CARGO_MUTANTS_OUTPUT:-.}"
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
    case "${args[i]}" in
        -o | --output) out_parent="${args[i + 1]:-.}" ;;
        --output=*) out_parent="${args[i]#--output=}" ;;
    esac
done
outcomes="$out_parent/mutants.out/outcomes.json"

# Only an outcomes.json written by this run is summarised (--list and the like write none).
marker="$(mktemp)"
trap 'rm -f "$marker"' EXIT

rc=0
cargo mutants "$@" || rc=$?

if [ -f "$outcomes" ] && [ "$outcomes" -nt "$marker" ]; then
    echo
    echo "mutants.sh: $outcomes"
    if command -v jq >/dev/null 2>&1; then
        jq -r '"total \(.total_mutants)  caught \(.caught)  missed \(.missed)  unviable \(.unviable)  timeout \(.timeout)"' "$outcomes"
    else
        python3 -c 'import json, sys
o = json.load(open(sys.argv[1]))
print("total {total_mutants}  caught {caught}  missed {missed}  unviable {unviable}  timeout {timeout}".format(**o))' "$outcomes"
    fi
    if [ -s "$out_parent/mutants.out/missed.txt" ]; then
        echo "missed mutants: $out_parent/mutants.out/missed.txt"
    fi
fi
exit "$rc"
