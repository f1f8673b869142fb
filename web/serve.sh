#!/usr/bin/env bash
# Builds the web viewer and serves the repository on 127.0.0.1 (graphs, shaders and assets
# are fetched from it as they are on disk). Usage: web/serve.sh [PORT]
set -euo pipefail
cd "$(dirname "$0")/.."
port="${1:-8765}"
web/build.sh web/pkg
echo "open http://127.0.0.1:$port/web/?graph=graphs/water.ron  (Chromium on Linux: --enable-unsafe-webgpu)"
exec python3 -m http.server "$port" --bind 127.0.0.1
