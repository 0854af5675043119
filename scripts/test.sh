#!/usr/bin/env bash
# The whole test suite (what .ci/run runs); stops at the first failure. Each phase's wall time
# is printed when it ends, and all of them at the end (CI's budget is 45 min on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."

TIMES=()
PHASE=""
phase() {
    if [ -n "$PHASE" ]; then
        TIMES+=("$(printf '%5d s  %s' $((SECONDS - PHASE_START)) "$PHASE")")
        echo "== [$((SECONDS - PHASE_START)) s] $PHASE"
    fi
    PHASE="$1"
    PHASE_START=$SECONDS
    [ -n "$PHASE" ] && echo "== $PHASE"
    return 0
}
report() {
    phase ""
    echo "== wall time per phase"
    printf '%s\n' "${TIMES[@]}"
    echo "$(printf '%5d s' "$SECONDS")  total"
}
trap report EXIT

phase "set-up: .venv and system packages"
bash scripts/setup_venv.sh
bash scripts/install_system_deps.sh  # libtbb12 (+ unzip) for ecospy, the cross toolchain; only when missing
phase "cargo fmt --check"
cargo fmt --all --check
cargo fmt --check --manifest-path fuzz/Cargo.toml
phase "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
cargo clippy --manifest-path fuzz/Cargo.toml --all-targets -- -D warnings
phase "cargo test --profile ci --workspace"
cargo test --profile ci --workspace  # the release code without LTO (Cargo.toml, profile.ci)
phase "benchmarks, quick mode (they print; nothing is asserted on time)"
cargo build --profile ci --lib  # the cdylib that benches/fmu_step.rs opens
cargo bench --profile ci --bench step_time --bench fmu_step --bench modal --bench floor -- --quick
phase "build the FMU for linux64, win64, aarch64-linux"
python3 scripts/build_fmu.py --platforms all  # none may be missing
phase "leak check of the shared library under valgrind"
bash scripts/leak_check.sh 3000
phase "fuzzing, 45 s per target"
bash scripts/fuzz.sh 45
phase "pytest tests/python"
.venv/bin/python -m pytest tests/python -q --durations=15
