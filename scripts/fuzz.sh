#!/usr/bin/env bash
# Coverage-guided fuzzing of the FMU's C API with cargo-fuzz (libFuzzer, AddressSanitizer,
# debug assertions): the targets in fuzz/fuzz_targets/, each started from its committed seed
# corpus fuzz/seeds/<target>/ and run for a bounded time. A crash stops the script with its
# reproducer in fuzz/artifacts/<target>/ (replay: cargo fuzz run -a <target> <file>).
#
# Usage: bash scripts/fuzz.sh [seconds per target (default 60)] [target ...]
#
# cargo-fuzz passes -Z flags (-Zsanitizer=address) that only nightly rustc accepts;
# RUSTC_BOOTSTRAP=1 lets the stable toolchain accept them (its sanitizer runtimes ship with
# rust-std). The corpus grown during a run goes to a temporary folder, not into git.
# FUZZ_LOGS=DIR keeps each target's libFuzzer log as DIR/<target>.log (for the figures of a
# long run: executions, edges, corpus, peak RSS); without it the logs go with the folder.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-60}"
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(deserialize_state parameters call_sequence slot_build)
CARGO_FUZZ_VERSION=0.13.2

if ! cargo fuzz --version 2>/dev/null | grep -q "$CARGO_FUZZ_VERSION"; then
    echo "fuzz: installing cargo-fuzz $CARGO_FUZZ_VERSION"
    cargo install --quiet --locked cargo-fuzz --version "$CARGO_FUZZ_VERSION"
fi
export RUSTC_BOOTSTRAP=1
echo "fuzz: building the targets"
(cd fuzz && cargo fuzz build -a)

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
for t in "${TARGETS[@]}"; do
    mkdir -p "$WORK/$t"
    log="${FUZZ_LOGS:-$WORK}/$t.log"
    mkdir -p "$(dirname "$log")"
    echo "fuzz: $t for ${SECONDS_PER_TARGET} s"
    # -rss_limit_mb: an input that makes the FMU allocate GBs is a bug (reported as a crash).
    # -timeout: one input running > 30 s (a hang) is a bug too.
    if ! (cd fuzz && cargo fuzz run -a "$t" "$WORK/$t" "seeds/$t" -- \
            -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -timeout=30 \
            -print_final_stats=1) >"$log" 2>&1; then
        tail -n 60 "$log"
        echo "fuzz: $t FAILED; reproducer in fuzz/artifacts/$t/" >&2
        exit 1
    fi
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
    rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    units=$(find "$WORK/$t" -type f | wc -l)
    echo "fuzz: $t ok: $runs executions in ${SECONDS_PER_TARGET} s, coverage $cov edges, corpus +$units inputs, peak RSS $rss MB"
done
