#!/usr/bin/env bash
# Moves the Python test pins forward on purpose: resolves the newest versions of tests/python/requirements.in
# in a fresh venv, writes the exact set (every package, dependencies included) to
# tests/python/requirements.txt, and runs the Python suite (tests/python/suite.sh) with it. The Rust
# extension must build (cargo). Review `git diff tests/python/requirements.txt` and commit it with the
# outcome: an upgrade is a commit of its own. If the suite fails, the new pins stay written, for the fix;
# `git checkout tests/python/requirements.txt` goes back.
# Usage: bash tests/python/upgrade-pins.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
venv=target/py-upgrade-venv
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.in
out=tests/python/requirements.txt
{
    echo "# The exact Python environment of the tests: tests/python/suite.sh installs these versions and"
    echo "# refuses a venv that differs. Written by tests/python/upgrade-pins.sh from requirements.in on"
    echo "# $(date -u +%Y-%m-%d) with $("$venv/bin/python" --version); do not edit by hand."
    "$venv/bin/python" -m pip freeze --all --exclude pip --exclude setuptools
} > "$out.tmp"
mv "$out.tmp" "$out"
rm -rf "$venv"
echo "== pins written to $out:"
git --no-pager diff --stat -- "$out" || true
bash tests/python/suite.sh "$out"
echo "== the Python suite passed with the new pins: commit $out"
