#!/usr/bin/env bash
# Builds the web viewer: the library for wasm32 (WebGPU) as a cdylib, then its JavaScript
# bindings, into OUT_DIR (default web/pkg). The wasm build has its own target folder, so it
# never waits on the native build's lock.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-web/pkg}"
target_dir="${TIDEGRAPH_WASM_TARGET_DIR:-target/wasm}"
want=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
    echo "error: the wasm32 target is missing: rustup target add wasm32-unknown-unknown" >&2
    exit 2
fi
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
    echo "error: wasm-bindgen $want is needed (found: ${have:-none}): cargo install wasm-bindgen-cli --version $want" >&2
    exit 2
fi
# No debug info: a third the size, and the browser compiles it faster.
CARGO_PROFILE_RELEASE_DEBUG=false cargo rustc --release --lib --crate-type cdylib --target wasm32-unknown-unknown --no-default-features \
    --target-dir "$target_dir"
wasm-bindgen --target web --no-typescript --out-dir "$out" \
    "$target_dir/wasm32-unknown-unknown/release/tidegraph.wasm"
