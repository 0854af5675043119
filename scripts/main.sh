#!/usr/bin/env bash
# The user's one command: set up .venv, build dist/VehicleBridge.fmu, simulate the paper's
# example 2 case 3 (writes out/ex2_case3.csv and out/ex2_case3.png). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_venv.sh
python3 scripts/build_fmu.py
.venv/bin/python scripts/run_example.py "$@"
