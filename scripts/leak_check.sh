#!/usr/bin/env bash
# Leak check of the real shared library: N cycles of instantiate / setup / enter / exit /
# 10 doSteps / getReal / get+serialize+deserialize+set FMU state / free, run under
# valgrind --leak-check=full (exit status 1 on any leak or memory error).
# Then memory per instance for nSpans = 3, 30, 300 (elementsPerSpan = 20), without valgrind.
# Usage: bash scripts/leak_check.sh [N]   (default 1000: 26.5 s under valgrind here; 10,000 ~ 4.5 min)
set -euo pipefail
cd "$(dirname "$0")/.."
N="${1:-1000}"
cargo build --release --lib
LIB="$PWD/${CARGO_TARGET_DIR:-target}/release/libvehicle_bridge.so"
[[ "${CARGO_TARGET_DIR:-}" = /* ]] && LIB="$CARGO_TARGET_DIR/release/libvehicle_bridge.so"
GUID=$(grep -o 'guid="[^"]*"' modelDescription/modelDescription.xml | head -1 | cut -d'"' -f2)
BIN=$(mktemp -d)/leak_check
gcc -O2 -Wall -Werror -Itests/c -o "$BIN" scripts/leak_check.c -ldl
echo "== valgrind, $N cycles"
# The suppressions: memory reachable once per process or thread, not per instance (see there).
SUPP="--suppressions=$PWD/scripts/leak_check.supp"
time valgrind --leak-check=full --show-leak-kinds=all --errors-for-leak-kinds=all "$SUPP" \
    --error-exitcode=1 "$BIN" "$LIB" "$GUID" "$N"
echo "== valgrind, $((N / 20)) cycles of a slot build (resources/build.toml: 3 vehicles)"
cargo build --release --bin gen_model_description
SLOTS=$(mktemp -d)
printf 'vehicles = 3\n' >"$SLOTS/build.toml"
"${CARGO_TARGET_DIR:-target}/release/gen_model_description" --vehicles 3 --sensors 4 "$SLOTS/md.xml"
SLOT_GUID=$(grep -o 'guid="[^"]*"' "$SLOTS/md.xml" | head -1 | cut -d'"' -f2)
vr_of() { grep -o "name=\"$1\" valueReference=\"[0-9]*\"" "$SLOTS/md.xml" | grep -o '[0-9]*"$' | tr -d '"'; }
LEAK_VRS="$(vr_of 'vehicle\[1\].a0'),$(vr_of 'vehicle\[1\].x'),$(vr_of 'solver.modalIntegration')"
echo "slot build $SLOT_GUID, a0 and x at $LEAK_VRS"
LEAK_RESOURCES="file://$SLOTS" LEAK_VRS="$LEAK_VRS" valgrind --leak-check=full --show-leak-kinds=all \
    --errors-for-leak-kinds=all "$SUPP" --error-exitcode=1 "$BIN" "$LIB" "$SLOT_GUID" "$((N / 20))"
echo "== memory per instance (RSS growth with 20 live instances, one 10 ms step each)"
for spans in 3 30 300; do
    "$BIN" "$LIB" "$GUID" 0 "$spans" 20 20
done
