#!/usr/bin/env bash
# Installs what the tests need and is missing, and checks each: Mesa's drivers (Vulkan
# through lavapipe for the rendering tests, GL through EGL and llvmpipe for the GL fallback's
# test), Debian's Chromium for the browser tests, Debian's Neovim for the language server's
# editor test, the wasm32 target and wasm-bindgen-cli of exactly the lock file's version.
# Debian packages need root, or sudo.
set -euo pipefail
cd "$(dirname "$0")/.."

apt_install() {
    local sudo=""
    if [ "$(id -u)" != 0 ]; then
        command -v sudo >/dev/null 2>&1 || { echo "error: installing $* needs root or sudo" >&2; exit 2; }
        sudo="sudo"
    fi
    echo "prerequisites: installing $*"
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get update -qq
    $sudo apt-get install -y -qq "$@" >/dev/null
}

need=()
ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1 || need+=(mesa-vulkan-drivers)
ls /usr/share/glvnd/egl_vendor.d/*mesa*.json >/dev/null 2>&1 || need+=(libegl-mesa0 libgl1-mesa-dri libegl1)
command -v chromium >/dev/null 2>&1 || need+=(chromium)
command -v nvim >/dev/null 2>&1 || need+=(neovim)
if [ ${#need[@]} -gt 0 ]; then
    apt_install "${need[@]}"
fi

rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
bindgen=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$bindgen" ]; then
    echo "prerequisites: installing wasm-bindgen-cli $bindgen"
    # Not --locked: its lock file names versions this registry may not have. --force: cargo
    # may remember an install whose binary is gone.
    cargo install --quiet --force wasm-bindgen-cli --version "$bindgen"
fi

# Each checked, so that a failed install says what is missing here, not in a test.
ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1 || { echo "error: no Vulkan driver after installing" >&2; exit 2; }
command -v chromium >/dev/null 2>&1 || { echo "error: no chromium after installing" >&2; exit 2; }
command -v nvim >/dev/null 2>&1 || { echo "error: no nvim after installing" >&2; exit 2; }
wasm-bindgen --version >/dev/null 2>&1 || { echo "error: no wasm-bindgen after installing" >&2; exit 2; }
echo "prerequisites: ready"
