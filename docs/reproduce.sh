#!/usr/bin/env bash
# Reproduce the figures of docs/REPRODUCTION.md: the 8-run table of the study's two disturbances
# ({conventional, HEV} x {passive, active}) and the findings table of tests/findings.rs (docs/MODEL.md §14).
# Usage: bash docs/reproduce.sh [OUT]   (OUT defaults to /tmp/ashev_study)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-/tmp/ashev_study}"

echo "# ashev reproduction, $(date -u +%Y-%m-%d), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (working tree modified)')"
echo
cargo build --release -q -p ashev-cli
echo '$ target/release/ashev run scenarios/bumpy_ece.yaml scenarios/random_80.yaml --out' "$out"
target/release/ashev run scenarios/bumpy_ece.yaml scenarios/random_80.yaml --out "$out"
echo
# The findings: each test asserts one finding; findings_table prints the measured figures.
cargo test --release -q -p ashev-core --test findings -- --include-ignored --nocapture --test-threads=1 2>&1 \
  | awk '/^## Findings as measured/{on=1} on&&/^ok$/{on=0; next} (on && !/^[.]+$/) || /^test result|FAILED|panicked/'
