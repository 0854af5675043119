#!/usr/bin/env bash
# Debian packages that the Python importers of tests/python/test_importers.py need at run time:
#   libtbb12  ecospy's libecosc.so and ecos binary link libtbb.so.12 (not in the wheel);
#   unzip     ecospy (fmi4c) unpacks an FMU by running `unzip -o FMU -d DIR`.
# Idempotent and quiet: apt-get runs only when something is missing (then it needs root, or
# sudo, and Debian's package repositories). Prints nothing when all is there.
set -euo pipefail

LDCONFIG="$(command -v ldconfig || echo /sbin/ldconfig)"

# grep without -q reads all of ldconfig's output: with -q it may exit first, and pipefail
# would then report ldconfig's SIGPIPE as "not found".
has_tbb() { "$LDCONFIG" -p 2>/dev/null | grep 'libtbb\.so\.12 ' >/dev/null; }

missing=()
has_tbb || missing+=(libtbb12)
command -v unzip >/dev/null 2>&1 || missing+=(unzip)
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install_system_deps: installing ${missing[*]}"
SUDO=()
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        SUDO=(sudo)
    else
        echo "install_system_deps: not root and no sudo; install ${missing[*]} by hand" >&2
        exit 1
    fi
fi
export DEBIAN_FRONTEND=noninteractive
# Install straight away when the package lists are there; otherwise fetch them once and retry.
# apt's output is shown only when it fails.
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
apt_install() { "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >"$log" 2>&1; }
if ! apt_install; then
    if ! { "${SUDO[@]}" apt-get update -qq >"$log" 2>&1 && apt_install; }; then
        cat "$log" >&2
        echo "install_system_deps: apt-get failed for ${missing[*]}" >&2
        exit 1
    fi
fi
if ! has_tbb; then
    echo "install_system_deps: libtbb.so.12 still not found after apt-get install libtbb12" >&2
    exit 1
fi
