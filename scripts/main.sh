#!/usr/bin/env bash
# The user's one command: set up .venv (requirements.txt and the vbi package, editable, so
# .venv/bin/vbi works), build dist/VehicleBridge.fmu for this machine (linux64), simulate the
# paper's example 2 case 3 (writes out/ex2_case3.csv, .json and .png) and print its peaks.
# Idempotent. Arguments go to `vbi cases`, except:
#
#   --all-platforms   after the result, install the cross toolchain (Debian packages; root or
#                     sudo) and rebuild the FMU with all three binaries (linux64, win64,
#                     aarch64-linux); the same as `python3 scripts/build_fmu.py --platforms all`
#                     once the toolchain is there (release profile). It takes minutes more, so it
#                     is not the default.
set -euo pipefail
cd "$(dirname "$0")/.."
ALL_PLATFORMS=0
CASES=()
for arg in "$@"; do
    if [ "$arg" = "--all-platforms" ]; then ALL_PLATFORMS=1; else CASES+=("$arg"); fi
done
[ ${#CASES[@]} -eq 0 ] && CASES=(ex2_case3)

# The .venv (downloads and unpacking) is set up while the library compiles (CPU): the first
# result comes after the longer of the two, not after both.
mkdir -p target
bash scripts/setup_venv.sh >target/setup_venv.log 2>&1 &
VENV_PID=$!
# The library with the `ci` profile (Cargo.toml): the release profile's code generation
# without thin LTO and one codegen unit. It builds in 96 s instead of 130 s from a fresh clone
# and steps as fast (example 2 through the C ABI: 3.23-3.26 µs against 3.21-3.23 µs,
# `cargo bench --bench fmu_step` with VBI_FMU_LIB set to each, alternated); the FMU of
# `python3 scripts/build_fmu.py` and of the test command is the release build.
python3 scripts/build_fmu.py --platforms linux64 --profile ci
if ! wait "$VENV_PID"; then
    cat target/setup_venv.log >&2
    echo "main.sh: setting up .venv failed (log above, target/setup_venv.log)" >&2
    exit 1
fi
cat target/setup_venv.log
.venv/bin/vbi cases --out out "${CASES[@]}"

if [ "$ALL_PLATFORMS" = 1 ]; then
    bash scripts/install_system_deps.sh --build
    python3 scripts/build_fmu.py --platforms all
fi
