#!/usr/bin/env bash
# The Python half of tests/all.sh: the wheel built and installed into fresh venvs that hold exactly the
# pinned versions of tests/python/requirements.txt (the only place those versions are written), then
# pytest tests/python. Fails loudly, and refuses a venv whose installed versions differ from the pins.
# Usage: bash tests/python/suite.sh [PINS_FILE]   (default tests/python/requirements.txt)
set -euo pipefail
cd "$(dirname "$0")/../.."
pins="$(realpath "${1:-tests/python/requirements.txt}")"
check_pins="$PWD/tests/python/check_pins.py"
# The build backend (maturin) that `pip install ./crates/ashev-py` installs into pip's isolated build
# environment is constrained to the same pins: pip passes PIP_CONSTRAINT on to the build environment's
# own install. (crates/ashev-py/pyproject.toml sets `locked = true`: the wheel is built from Cargo.lock.)
export PIP_CONSTRAINT="$pins"
export PIP_DISABLE_PIP_VERSION_CHECK=1

echo "== Python: a fresh venv with the pinned test tools ($pins), the wheel installed with the README's command"
# The wheel is built by maturin as pip's PEP 517 backend (a release build: the first one takes a few
# minutes, later ones reuse target/release). What each pinned tool is for: tests/python/requirements.in.
py_env=target/py-test-venv
rm -rf "$py_env"
python3 -m venv "$py_env"
"$py_env/bin/python" -m pip install --quiet --no-deps -r "$pins"
"$py_env/bin/python" -m pip check
"$py_env/bin/python" -m pip install --no-cache-dir ./crates/ashev-py
"$py_env/bin/python" "$check_pins" "$pins"
echo "== Python: the abi3 wheel built by maturin, installed into a fresh venv with no cargo on PATH"
# What a user without Rust does (README, Python): install the built wheel. The install runs with every
# PATH entry that holds `cargo` removed, so a wheel that needed a build would fail here instead of
# silently downloading a toolchain; then the module runs a shipped scenario from outside the repository.
rm -rf target/wheels-ci
"$py_env/bin/maturin" build --release --locked -m crates/ashev-py/Cargo.toml --out target/wheels-ci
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
    "$wheel_env/bin/python" -m pip install --quiet --only-binary :all: "$wheel"
"$wheel_env/bin/python" "$check_pins" "$pins"
(cd "$(mktemp -d)" && env PATH="$wheel_env/bin:$no_cargo_path" "$wheel_env/bin/python" -c \
    'import ashev; r = ashev.run("builtin:ride_bump", "active", record=False); print("wheel ok:", ashev.__version__, r.summary["ride"]["bounce_acc_rms_m_per_s2"])')
echo "== the wheel's ashev command (no cargo on PATH) is the cargo binary: same summaries, same exit codes"
# The console script runs the CLI's own library (crates/ashev-py/src/cli.rs), so its results are the
# cargo binary's byte for byte; bad input exits 2 in both.
cargo build --locked -p ashev-cli
cli_dir="$(mktemp -d)"
(cd "$cli_dir" && env PATH="$wheel_env/bin:$no_cargo_path" ashev run builtin:bumpy_ece --out wheel --formats none -q)
"$PWD/target/debug/ashev" run builtin:bumpy_ece --out "$cli_dir/cargo" --formats none -q
for f in "$cli_dir"/cargo/bumpy_ece/*/summary.json; do
    cmp "$f" "$cli_dir/wheel/bumpy_ece/$(basename "$(dirname "$f")")/summary.json"
done
rc_wheel=0; env PATH="$wheel_env/bin:$no_cargo_path" ashev run "$cli_dir/missing.yaml" --out "$cli_dir/x" 2>/dev/null || rc_wheel=$?
rc_cargo=0; "$PWD/target/debug/ashev" run "$cli_dir/missing.yaml" --out "$cli_dir/x" 2>/dev/null || rc_cargo=$?
if [ "$rc_wheel" -ne 2 ] || [ "$rc_cargo" -ne 2 ]; then
    echo "error: bad input exits $rc_wheel from the wheel's ashev and $rc_cargo from cargo's (both should be 2)" >&2
    exit 1
fi
diff <(env PATH="$wheel_env/bin:$no_cargo_path" ashev --help) <("$PWD/target/debug/ashev" --help)
rm -rf "$cli_dir"
py_rc=0
"$py_env/bin/python" -m pytest tests/python -q || py_rc=$?
if [ "$py_rc" -eq 5 ]; then
    echo "error: pytest collected no Python tests (exit code 5)" >&2
    exit 1
elif [ "$py_rc" -ne 0 ]; then
    echo "error: the Python tests failed (pytest exit code $py_rc)" >&2
    exit "$py_rc"
fi
