#!/usr/bin/env bash
# Every test of the project, from a clean clone: the Rust workspace (core physics, scenarios, CLI) from the
# committed Cargo.lock (--locked), the report in a browser, a build of the Python extension crate, the
# Python suite with the pinned test tools (tests/python/suite.sh), then the documentation site
# (docs/site/build.sh). Fails loudly on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== cargo test (core, CLI)"
cargo test --locked --workspace --exclude ashev-py
echo "== the report in a real browser (Debian's chromium, installed here when missing)"
if ! command -v chromium >/dev/null 2>&1; then
    sudo_cmd=""
    [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    if ! command -v apt-get >/dev/null 2>&1; then
        echo "error: chromium is missing and apt-get is not available to install it" >&2
        exit 1
    fi
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq chromium >/dev/null
fi
cargo test --locked -p ashev-cli --test report_browser -- --ignored
echo "== cargo build -p ashev-py (the Python extension must build)"
cargo build --locked -p ashev-py
bash tests/python/suite.sh
echo "== the documentation site (Sphinx + MyST from the pinned venv the Python suite left; broken links are errors)"
bash docs/site/build.sh target/py-test-venv/bin/python
echo "== all tests passed"
