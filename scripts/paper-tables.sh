#!/usr/bin/env bash
# Regenerates the paper's tables and figures under results/: runs the suites, then writes
# every table (markdown and LaTeX) and figure from the CSVs alone.
# Usage: scripts/paper-tables.sh [--force]   (--force replaces earlier results)
set -euo pipefail
cd "$(dirname "$0")/.."
force="${1:-}"
cargo build --release
bin=target/release/cagebench
mkdir -p results/tables results/figures

run() { # suite folder
    if [ "$force" = "--force" ]; then
        "$bin" run "scenarios/suites/$1.toml" --out "results/$2" --force
    else
        "$bin" run "scenarios/suites/$1.toml" --out "results/$2" --resume
    fi
}

run paper-table1 t1
run paper-table2 t2
run methods methods
run delta-completeness delta
run volume-convergence volume
run passages passages

for fmt in markdown latex; do
    ext=md; [ "$fmt" = latex ] && ext=tex
    "$bin" table table1 results/t1 --format "$fmt" > "results/tables/table1.$ext"
    "$bin" table table2 results/t2 --format "$fmt" > "results/tables/table2.$ext"
    "$bin" table methods results/methods --format "$fmt" > "results/tables/methods.$ext"
    "$bin" table delta results/delta --format "$fmt" > "results/tables/delta.$ext"
    "$bin" table volume results/volume --format "$fmt" > "results/tables/volume.$ext"
    "$bin" table passages results/passages --format "$fmt" > "results/tables/passages.$ext"
done
"$bin" plot time-eps results/t1 --out results/figures/time-eps.svg
"$bin" plot components-eps results/t1 --out results/figures/components-eps.svg
"$bin" plot volume-eps results/t2 --out results/figures/volume-eps.svg
"$bin" plot delta results/delta --out results/figures/delta.svg
"$bin" plot time-completeness results/methods --out results/figures/time-completeness.svg
"$bin" plot volume-refine results/volume --out results/figures/volume-refine.svg
"$bin" plot volume-time results/volume --out results/figures/volume-time.svg
"$bin" plot passages results/passages --out results/figures/passages.svg
cat results/tables/table1.md
echo "tables in results/tables, figures in results/figures"
