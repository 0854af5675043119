#!/usr/bin/env bash
# Creates .venv (if missing) and installs requirements.txt into it, only when requirements.txt
# changed since the last successful install (its SHA-256 is stamped in .venv/requirements.sha256).
# Idempotent: a second run with nothing changed does no network access.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON="${PYTHON:-python3}"
VENV=.venv
STAMP="$VENV/requirements.sha256"

if [ ! -x "$VENV/bin/python" ]; then
    echo "setup_venv: creating $VENV with $("$PYTHON" --version)"
    "$PYTHON" -m venv "$VENV"
fi

want="$(sha256sum requirements.txt | cut -d' ' -f1)"
have="$(cat "$STAMP" 2>/dev/null || true)"
if [ "$want" != "$have" ]; then
    echo "setup_venv: installing requirements.txt"
    "$VENV/bin/python" -m pip install --disable-pip-version-check --quiet -r requirements.txt
    echo "$want" > "$STAMP"
else
    echo "setup_venv: $VENV up to date"
fi

# The vbi package (pyproject.toml, python/vbi/), editable, so .venv/bin/vbi runs this checkout's
# code: again only when pyproject.toml or the checkout's place changed (stamp), or vbi is missing.
PKG_STAMP="$VENV/vbi-package.sha256"
want="$(sha256sum pyproject.toml | cut -d' ' -f1) $(pwd)"
have="$(cat "$PKG_STAMP" 2>/dev/null || true)"
if [ "$want" != "$have" ] || [ ! -x "$VENV/bin/vbi" ]; then
    echo "setup_venv: installing the vbi package (editable)"
    "$VENV/bin/python" -m pip install --disable-pip-version-check --quiet \
        --no-build-isolation --no-deps -e .
    echo "$want" > "$PKG_STAMP"
else
    echo "setup_venv: vbi package up to date"
fi
