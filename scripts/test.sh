#!/usr/bin/env bash
# The whole test suite (what .ci/run runs); stops at the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_venv.sh
bash scripts/install_system_deps.sh  # libtbb12 (+ unzip) for ecospy, the cross toolchain; only when missing
echo "== cargo fmt --check"
cargo fmt --all --check
cargo fmt --check --manifest-path fuzz/Cargo.toml
echo "== cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
cargo clippy --manifest-path fuzz/Cargo.toml --all-targets -- -D warnings
echo "== cargo test --release --workspace"
cargo test --release --workspace
echo "== build the FMU"
python3 scripts/build_fmu.py --platforms all  # linux64, win64, aarch64-linux: none may be missing
echo "== leak check of the shared library under valgrind"
bash scripts/leak_check.sh 10000
echo "== fuzzing, 60 s per target"
bash scripts/fuzz.sh 60
echo "== pytest tests/python"
.venv/bin/python -m pytest tests/python -q
