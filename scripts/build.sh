#!/usr/bin/env bash
# Builds the wasm core, its JS glue, the TypeScript library and the web app.
# Each step is incremental (cargo, and timestamps for the rest).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
say() { echo "build: $*" >&2; }

say "wasm core (release)"
cargo build --quiet --release --target wasm32-unknown-unknown -p tuft-wasm
wasm=target/wasm32-unknown-unknown/release/tuft_wasm.wasm
pkg=web/src/core/pkg
if [ ! -f "$pkg/tuft_wasm_bg.wasm" ] || [ "$wasm" -nt "$pkg/tuft_wasm_bg.wasm" ]; then
  say "wasm-bindgen glue"
  wasm-bindgen --target web --out-dir "$pkg" "$wasm"
fi

say "TypeScript library (build/lib) for Node and the command line"
node node_modules/typescript/bin/tsc -p tsconfig.lib.json
rm -rf build/lib/pkg && cp -r "$pkg" build/lib/pkg

say "type-check and bundle the web app (dist/)"
node node_modules/typescript/bin/tsc -p tsconfig.json --noEmit
node node_modules/vite/bin/vite.js build --logLevel warn
