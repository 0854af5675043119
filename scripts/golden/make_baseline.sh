#!/usr/bin/env bash
# Reproduces the golden baseline tests/golden/ from scratch.
#
# THE BASELINE IS THAT OF COMMIT 6d2e968 (main before the restructure) AND MUST BE PRODUCED BY
# IT. This script sees to that itself, from any later checkout: it makes a temporary
# `git worktree` at 6d2e968, builds and runs everything there, and writes the CSVs into
# tests/golden/ of the checkout this script is in (or $GOLDEN_OUT). The checkout it is run from
# is never built; only its scripts/golden/ files are used.
#
#   bash scripts/golden/make_baseline.sh
#
# Steps (in the worktree at 6d2e968):
#   1. python3 scripts/build_fmu.py --out dist/golden/VehicleBridge.fmu   (cargo build --release --lib)
#   2. bash scripts/setup_venv.sh                                          (.venv with fmpy)
#   3. copies the five paper scenarios (scenarios/ex*_case*.toml) to tests/golden/scenarios/
#   4. .venv/bin/python scripts/golden/fmu_runs.py --fmu FMU --out tests/golden   -> fmu_*.csv
#   5. scripts/golden/fryba_dump.rs copied to src/bin/golden_fryba_dump.rs, then
#      cargo run --release --bin golden_fryba_dump -- tests/golden     -> fryba_*.csv, physics_*.csv
#   6. fmu_runs.py --check tests/golden with the same FMU (must pass with 0 difference)
#   7. tests/golden/MANIFEST.txt: commit, toolchain, fmpy/numpy versions, SHA-256 of the FMU and
#      of every CSV
#
# Environment (all optional):
#   GOLDEN_OUT        output directory (default: <this checkout>/tests/golden)
#   GOLDEN_WORKTREE   worktree to use: an existing one (must be at 6d2e968, tracked files
#                     unmodified) is reused and left in place; otherwise one is created there
#                     (default: a new temporary directory) and removed at the end
#   KEEP_WORKTREE=1   do not remove the worktree this script created
#   GOLDEN_PYTHON     a Python with fmpy and numpy to use instead of the worktree's .venv
#                     (then step 2 is skipped)
#   CARGO_TARGET_DIR  honoured (default: <worktree>/target)
set -euo pipefail

BASE=6d2e968
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(git -C "$HERE" rev-parse --show-toplevel)"
OUT="${GOLDEN_OUT:-$REPO/tests/golden}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
BASE_FULL="$(git -C "$REPO" rev-parse --verify "$BASE^{commit}")"

created=0
tmp_parent=""
if [ -n "${GOLDEN_WORKTREE:-}" ] && [ -e "$GOLDEN_WORKTREE/.git" ]; then
    WT="$(cd "$GOLDEN_WORKTREE" && pwd)"
    echo "make_baseline: reusing worktree $WT"
else
    if [ -n "${GOLDEN_WORKTREE:-}" ]; then
        WT="$GOLDEN_WORKTREE"
    else
        tmp_parent="$(mktemp -d /tmp/golden-baseline.XXXXXX)"
        WT="$tmp_parent/src"
    fi
    git -C "$REPO" worktree add --detach "$WT" "$BASE_FULL"
    created=1
fi
cleanup() {
    if [ "$created" = 1 ] && [ "${KEEP_WORKTREE:-0}" != 1 ]; then
        git -C "$REPO" worktree remove --force "$WT" || true
        if [ -n "$tmp_parent" ]; then rmdir "$tmp_parent" || true; fi
    fi
}
trap cleanup EXIT

if [ "$(git -C "$WT" rev-parse HEAD)" != "$BASE_FULL" ]; then
    echo "make_baseline: $WT is at $(git -C "$WT" rev-parse HEAD), not $BASE_FULL" >&2
    exit 1
fi
if [ -n "$(git -C "$WT" status --porcelain --untracked-files=no)" ]; then
    echo "make_baseline: tracked files of $WT are modified; the baseline needs $BASE as is" >&2
    exit 1
fi

export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$WT/target}"
cd "$WT"

# 1. the FMU of the default build
FMU="$WT/dist/golden/VehicleBridge.fmu"
python3 scripts/build_fmu.py --out "$FMU"

# 2. Python with fmpy
if [ -n "${GOLDEN_PYTHON:-}" ]; then
    PY="$GOLDEN_PYTHON"
else
    bash scripts/setup_venv.sh
    PY="$WT/.venv/bin/python"
fi

# 3. the scenario definitions of the paper cases as of 6d2e968
rm -f "$OUT"/fmu_*.csv "$OUT"/fryba_*.csv "$OUT"/physics_*.csv "$OUT"/MANIFEST.txt
rm -rf "$OUT/scenarios"
mkdir -p "$OUT/scenarios"
cp scenarios/ex1_case1.toml scenarios/ex1_case2.toml scenarios/ex2_case1.toml \
   scenarios/ex2_case2.toml scenarios/ex2_case3.toml "$OUT/scenarios/"

# 4. FMU runs
"$PY" "$HERE/fmu_runs.py" --fmu "$FMU" --out "$OUT"

# 5. Fryba runs and the paper cases through the Rust physics
cp "$HERE/fryba_dump.rs" src/bin/golden_fryba_dump.rs
cargo run --release --bin golden_fryba_dump -- "$OUT"

# 6. self-check: the same FMU reproduces its own baseline
"$PY" "$HERE/fmu_runs.py" --fmu "$FMU" --check "$OUT"

# 7. manifest
{
    echo "golden baseline produced by scripts/golden/make_baseline.sh"
    echo "commit: $BASE_FULL"
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "rustc: $(rustc -V)"
    echo "cargo: $(cargo -V)"
    echo "python: $("$PY" -c 'import sys, fmpy, numpy; print(sys.version.split()[0], "fmpy", fmpy.__version__, "numpy", numpy.__version__)')"
    echo "fmu: $(sha256sum "$FMU" | cut -d' ' -f1)  VehicleBridge.fmu ($(stat -c %s "$FMU") bytes)"
    echo
    echo "sha256 of the files:"
    (cd "$OUT" && sha256sum scenarios/*.toml fmu_*.csv fryba_*.csv physics_*.csv)
} > "$OUT/MANIFEST.txt"
echo "make_baseline: done; $(ls "$OUT"/*.csv | wc -l) CSVs in $OUT ($(du -sh "$OUT" | cut -f1))"
