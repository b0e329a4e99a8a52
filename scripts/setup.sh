#!/usr/bin/env bash
# Install what building drumline needs on Debian/Ubuntu: SUNDIALS, libclang for
# bindgen (with its stddef.h: without libclang-common-14-dev, sundials-sys silently falls
# back to building its bundled SUNDIALS), pkg-config, valgrind (memory checks of the
# SUNDIALS bindings, scripts/valgrind.sh), a font for the PNG figures (fonts-dejavu-core) and
# a Rust toolchain.
# Idempotent and non-interactive: safe to run again, in CI, without a terminal.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive

packages=(libsundials-dev libclang-dev libclang-common-14-dev pkg-config valgrind fonts-dejavu-core)
# The Python package's tests (scripts/test.sh) make a virtual environment: Debian's python3
# has no venv module without python3-venv.
if ! python3 -c "import venv, ensurepip" >/dev/null 2>&1; then
    packages+=(python3-venv)
fi

as_root() {
    if [ "$(id -u)" -eq 0 ]; then
        "$@"
    elif command -v sudo >/dev/null 2>&1; then
        sudo -E "$@"
    else
        echo "setup.sh: need root (or sudo) to run: $*" >&2
        exit 1
    fi
}

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
if [ "${#missing[@]}" -gt 0 ]; then
    echo "setup.sh: installing ${missing[*]}"
    as_root apt-get update
    as_root apt-get install -y --no-install-recommends "${missing[@]}"
fi

# Rust: use the one on PATH, or a previous rustup install, or install rustup (stable).
if ! command -v cargo >/dev/null 2>&1; then
    if [ -x "$HOME/.cargo/bin/cargo" ]; then
        export PATH="$HOME/.cargo/bin:$PATH"
    else
        echo "setup.sh: installing Rust (rustup, stable, minimal profile)"
        if ! command -v curl >/dev/null 2>&1; then
            as_root apt-get update
            as_root apt-get install -y --no-install-recommends curl ca-certificates
        fi
        curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs |
            sh -s -- -y --profile minimal --default-toolchain stable
        export PATH="$HOME/.cargo/bin:$PATH"
    fi
fi
cargo --version
