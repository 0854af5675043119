#!/usr/bin/env bash
# Debian packages that the Python importers of tests/python/test_importers.py need at run time:
#   libtbb12  ecospy's libecosc.so and ecos binary link libtbb.so.12 (not in the wheel);
#   unzip     ecospy (fmi4c) unpacks an FMU by running `unzip -o FMU -d DIR`.
# and the cross toolchain of the win64 and aarch64-linux binaries (scripts/build_fmu.py) with
# the runners of their tests (tests/python/test_cross_binaries.py):
#   rustc-web, cargo-web, rust-web-src  Debian's Rust with the matching std sources (cargo
#                 -Zbuild-std rebuilds std for each target; rustup cannot add targets here,
#                 the Rust distribution server being out of reach). The native build keeps the
#                 project's own rustup toolchain: these go to /usr/bin, behind ~/.cargo/bin.
#   gcc-mingw-w64-x86-64                the win64 linker (and x86_64-w64-mingw32-objdump)
#   gcc-aarch64-linux-gnu, libc6-dev-arm64-cross  the aarch64 linker and C library
#   qemu-user-static                    runs the aarch64 test driver (qemu-aarch64-static)
#   wine64                              runs the win64 test driver (Wine 8.0 in bookworm)
# Idempotent and quiet: apt-get runs only when something is missing (then it needs root, or
# sudo, and Debian's package repositories). Prints nothing when all is there.
#
# Usage: bash scripts/install_system_deps.sh [--build]
#   --build  only what building the three binaries needs (the Rust packages and the two
#            linkers; scripts/main.sh), not the test runners and importer libraries
set -euo pipefail
BUILD_ONLY=0
[ "${1:-}" = "--build" ] && BUILD_ONLY=1

LDCONFIG="$(command -v ldconfig || echo /sbin/ldconfig)"

# grep without -q reads all of ldconfig's output: with -q it may exit first, and pipefail
# would then report ldconfig's SIGPIPE as "not found".
has_tbb() { "$LDCONFIG" -p 2>/dev/null | grep 'libtbb\.so\.12 ' >/dev/null; }

# One version of the three Rust packages, pinned: rustc-web and rust-web-src must be exactly
# the same version (std sources of another version fail with "unknown lang item"), and
# -Zbuild-std, being unstable, may change from one version to the next; this is the version
# the cross builds and their tests were run with. When Debian's archive no longer has it (a
# security update replaces it), apt-get fails below: set the version that
# `apt-cache madison rustc-web` lists, and run the tests.
RUST_WEB_VERSION=1.96.0+dfsg1-1~deb12u2

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep '^install ok installed$' >/dev/null; }
version_of() { dpkg-query -W -f='${Version}' "$1" 2>/dev/null || true; }

missing=()
for p in rustc-web cargo-web rust-web-src; do
    installed "$p" && [ "$(version_of "$p")" = "$RUST_WEB_VERSION" ] || missing+=("$p=$RUST_WEB_VERSION")
done
for p in gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu libc6-dev-arm64-cross; do
    installed "$p" || missing+=("$p")
done
if [ "$BUILD_ONLY" -eq 0 ]; then
    has_tbb || missing+=(libtbb12)
    command -v unzip >/dev/null 2>&1 || missing+=(unzip)
    for p in qemu-user-static wine64; do
        installed "$p" || missing+=("$p")
    done
fi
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
# --allow-downgrades: a newer rustc-web than the pinned one is replaced by the pinned one.
apt_install() { "${SUDO[@]}" apt-get install -y -qq --no-install-recommends --allow-downgrades "${missing[@]}" >"$log" 2>&1; }
if ! apt_install; then
    if ! { "${SUDO[@]}" apt-get update -qq >"$log" 2>&1 && apt_install; }; then
        cat "$log" >&2
        echo "install_system_deps: apt-get failed for ${missing[*]}" >&2
        if grep -q "Version '$RUST_WEB_VERSION' for '.*' was not found" "$log"; then
            echo "install_system_deps: Debian no longer has rustc-web $RUST_WEB_VERSION;" \
                "set RUST_WEB_VERSION in $0 to one that \`apt-cache madison rustc-web\` lists" >&2
        fi
        exit 1
    fi
fi
if [ "$BUILD_ONLY" -eq 0 ] && ! has_tbb; then
    echo "install_system_deps: libtbb.so.12 still not found after apt-get install libtbb12" >&2
    exit 1
fi
if [ "$(/usr/bin/rustc --version 2>/dev/null | cut -d' ' -f2)" != "${RUST_WEB_VERSION%%+*}" ]; then
    echo "install_system_deps: /usr/bin/rustc is not ${RUST_WEB_VERSION%%+*} after installing rustc-web" >&2
    exit 1
fi
