#!/usr/bin/env bash
# The user's one command: set up .venv (requirements.txt and the vbi package, editable, so
# .venv/bin/vbi works), build dist/VehicleBridge.fmu, simulate the paper's example 2 case 3
# (writes out/ex2_case3.csv, .json and .png). Idempotent. Arguments go to `vbi cases`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_venv.sh
python3 scripts/build_fmu.py
if [ "$#" -eq 0 ]; then set -- ex2_case3; fi
.venv/bin/vbi cases --out out "$@"
