#!/usr/bin/env bash
# Re-record the golden summaries from the CLI's own summary.json files. Only for a change that is meant to
# move results: commit the new goldens with a message saying what moved, by how much and why.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cargo run --release -q -p ashev-cli -- run scenarios/*.yaml --formats none --out "$out" -q
for summary in "$out"/*/*/summary.json; do
    variant=$(basename "$(dirname "$summary")")
    scenario=$(basename "$(dirname "$(dirname "$summary")")")
    mkdir -p "tests/golden/$scenario"
    cp "$summary" "tests/golden/$scenario/$variant.json"
done
git status --short tests/golden
