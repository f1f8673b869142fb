#!/usr/bin/env bash
# The tests, on a machine that has only Rust: installs what they need and is missing
# (tools/prerequisites.sh), then runs every test. Arguments go to `cargo test`.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/prerequisites.sh
cargo test --release "$@"
