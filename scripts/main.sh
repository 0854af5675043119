#!/usr/bin/env bash
# The user's one command: set up .venv (requirements.txt and the vbi package, editable, so
# .venv/bin/vbi works), the cross toolchain, build dist/VehicleBridge.fmu (linux64, win64,
# aarch64-linux), simulate the paper's example 2 case 3
# (writes out/ex2_case3.csv, .json and .png). Idempotent. Arguments go to `vbi cases`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_venv.sh
# The cross toolchain of the win64 and aarch64-linux binaries (Debian packages; needs root or
# sudo). Without it the FMU carries linux64 alone, and build_fmu.py says what is missing.
if ! bash scripts/install_system_deps.sh --build; then
    echo "main: the cross toolchain could not be installed; building linux64 only" >&2
fi
python3 scripts/build_fmu.py
if [ "$#" -eq 0 ]; then set -- ex2_case3; fi
.venv/bin/vbi cases --out out "$@"
