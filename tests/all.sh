#!/usr/bin/env bash
# Every test of the project, from a clean clone: the Rust workspace (core physics, scenarios, CLI) and a
# build of the Python extension crate. Fails loudly on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== cargo test (core, CLI)"
cargo test --workspace --exclude ashev-py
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
cargo test -p ashev-cli --test report_browser -- --ignored
echo "== cargo build -p ashev-py (the Python extension must build)"
cargo build -p ashev-py
echo "== Python: a fresh venv, the wheel installed with the README's command, then pytest tests/python"
# The wheel is built by maturin as pip's PEP 517 backend (a release build: the first one takes a few
# minutes, later ones reuse target/release). numpy is the module's one dependency; pytest runs the suite,
# pandas and mypy let the to_pandas and typing tests run instead of being skipped; matplotlib draws
# Result.plot (tests/python/test_report.py); dask and distributed run the sweep on a LocalCluster of two
# worker processes (tests/python/test_sweep.py); pymoo is examples/optimise.py's NSGA-II
# (tests/python/test_optimise.py); jsonschema and pyyaml check the shipped scenarios against
# `ashev schema` (tests/python/test_schema.py); mcap and mcap-ros2-support read the MCAP files (CDR).
py_env=target/py-test-venv
rm -rf "$py_env"
python3 -m venv "$py_env"
"$py_env/bin/python" -m pip install --quiet --disable-pip-version-check numpy pytest mypy pandas mcap mcap-ros2-support dask distributed matplotlib pymoo jsonschema pyyaml
"$py_env/bin/python" -m pip install --disable-pip-version-check --no-cache-dir ./crates/ashev-py
echo "== Python: the abi3 wheel built by maturin, installed into a fresh venv with no cargo on PATH"
# What a user without Rust does (README, Python): install the built wheel. The install runs with every
# PATH entry that holds `cargo` removed, so a wheel that needed a build would fail here instead of
# silently downloading a toolchain; then the module runs a shipped scenario from outside the repository.
"$py_env/bin/python" -m pip install --quiet --disable-pip-version-check "maturin>=1,<2"
rm -rf target/wheels-ci
"$py_env/bin/maturin" build --release -m crates/ashev-py/Cargo.toml --out target/wheels-ci
wheel=$(ls target/wheels-ci/ashev-*-abi3-*.whl)
no_cargo_path=""
IFS=: read -ra path_dirs <<< "$PATH"
for d in "${path_dirs[@]}"; do
    [ -n "$d" ] && [ ! -x "$d/cargo" ] && no_cargo_path="${no_cargo_path:+$no_cargo_path:}$d"
done
wheel_env="$PWD/target/py-wheel-venv"
rm -rf "$wheel_env"
python3 -m venv "$wheel_env"
if env PATH="$wheel_env/bin:$no_cargo_path" sh -c 'command -v cargo' >/dev/null; then
    echo "error: cargo is still on the stripped PATH" >&2
    exit 1
fi
env -u CARGO -u RUSTUP_HOME PATH="$wheel_env/bin:$no_cargo_path" \
    "$wheel_env/bin/python" -m pip install --quiet --disable-pip-version-check --only-binary :all: "$wheel"
(cd "$(mktemp -d)" && env PATH="$wheel_env/bin:$no_cargo_path" "$wheel_env/bin/python" -c \
    'import ashev; r = ashev.run("builtin:ride_bump", "active", record=False); print("wheel ok:", ashev.__version__, r.summary["ride"]["bounce_acc_rms_m_per_s2"])')
py_rc=0
"$py_env/bin/python" -m pytest tests/python -q || py_rc=$?
if [ "$py_rc" -eq 5 ]; then
    echo "error: pytest collected no Python tests (exit code 5)" >&2
    exit 1
elif [ "$py_rc" -ne 0 ]; then
    echo "error: the Python tests failed (pytest exit code $py_rc)" >&2
    exit "$py_rc"
fi
echo "== all tests passed"
