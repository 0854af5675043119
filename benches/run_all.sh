#!/usr/bin/env bash
# Runs the Rust step-time bench and the OpenSeesPy peer, printing both tables.
#   benches/run_all.sh            full run (~10 min on 2 cores)
#   benches/run_all.sh --quick    smoke run
# Sets up its own venv for openseespy (idempotent): $VENV, default <repo>/target/venv-bench
# (inside the git-ignored target/).
set -euo pipefail
cd "$(dirname "$0")/.."
QUICK=()
[[ "${1:-}" == "--quick" ]] && QUICK=(--quick)
OPENSEESPY_VERSION=3.7.1.2   # last openseespy for Python 3.11 (3.8.0.0 needs Python >= 3.12)
VENV="${VENV:-$PWD/target/venv-bench}"
PYTHON="${PYTHON:-python3}"

# openseespy needs libblas3/liblapack3 from Debian.
if ! ldconfig -p | grep -q 'libblas.so.3'; then
  if command -v apt-get >/dev/null && [[ $(id -u) == 0 ]]; then
    apt-get install -y libblas3 liblapack3 >/dev/null 2>&1 || { apt-get update >/dev/null && apt-get install -y libblas3 liblapack3 >/dev/null; }
  else
    echo "run_all.sh: libblas3 is missing (apt-get install libblas3 liblapack3)" >&2; exit 1
  fi
fi
if ! "$VENV/bin/python" -c "import openseespy.opensees" >/dev/null 2>&1 \
   || [[ "$("$VENV/bin/pip" show openseespy 2>/dev/null | sed -n 's/^Version: //p')" != "$OPENSEESPY_VERSION" ]]; then
  "$PYTHON" -m venv "$VENV"
  "$VENV/bin/pip" install -q "openseespy==$OPENSEESPY_VERSION"
fi

echo "## machine"
grep -m1 "model name" /proc/cpuinfo
echo "cores: $(nproc)"
echo "load before: $(uptime)"
echo
echo "## cargo bench --bench step_time -- ${QUICK[*]}"
cargo bench --bench step_time -- "${QUICK[@]}"
echo
echo "## $VENV/bin/python benches/opensees_peer.py ${QUICK[*]}"
"$VENV/bin/python" benches/opensees_peer.py "${QUICK[@]}" 2>&1 | grep -v '^Process 0 Terminating' | sed '/^$/d'
echo
echo "load after: $(uptime)"
