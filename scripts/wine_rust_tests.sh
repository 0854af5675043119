#!/usr/bin/env bash
# The FMI 2.0 calling-sequence matrix and the bad-input suite (tests/fmi_call_matrix.rs,
# tests/fmi_bad_input.rs: they need no Python) compiled for x86_64-pc-windows-gnu and run under
# Wine, so that the Windows build of the C API (its state machine, argument checks, and panics
# caught at the C boundary, which unwind differently on Windows) is tested case by case. They
# call the exported functions of the same code linked into the test program, compiled for the
# same target with the same compiler as VehicleBridge.dll; the DLL itself runs the paper's cases
# and the driver's checks in tests/python/test_cross_binaries.py.
#
# Toolchain as in scripts/build_fmu.py (Debian's Rust with -Zbuild-std; see there why), runner
# Wine with the test-only bcryptprimitives shim (tests/c/wine_bcryptprimitives.c: Wine 8.0 lacks
# ProcessPrng, which Rust's std imports) on the DLL search path. Needs
# scripts/install_system_deps.sh. Usage: bash scripts/wine_rust_tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."

WINE=/usr/lib/wine/wine64
TRIPLE=x86_64-pc-windows-gnu
for tool in /usr/bin/cargo /usr/bin/rustc x86_64-w64-mingw32-gcc "$WINE"; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "wine_rust_tests: $tool not found; bash scripts/install_system_deps.sh installs it" >&2
        exit 1
    fi
done

TARGET_DIR="$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
x86_64-w64-mingw32-gcc -O2 -Wall -Werror -shared -o "$work/bcryptprimitives.dll" \
    tests/c/wine_bcryptprimitives.c -lbcrypt

export WINEPREFIX="$work/wineprefix" WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="
# WINEPATH: extra folders of the Windows PATH, where the loader looks for DLLs last.
export WINEPATH="Z:${work//\//\\}"
# rustup's settings must not reach Debian's cargo (it would pick rustup's rustc).
unset RUSTUP_TOOLCHAIN RUSTC_WRAPPER RUSTDOC CARGO
export RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR="$TARGET_DIR/cross"
export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc
export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER="$WINE"
"$WINE" cmd /c exit >/dev/null 2>&1  # creates the prefix (~15 s), outside the tests' timing
/usr/bin/cargo test --release --target "$TRIPLE" -Zbuild-std=std,panic_unwind \
    --test fmi_call_matrix --test fmi_bad_input
