#!/usr/bin/env bash
# Builds the wasm core, its JS glue, the TypeScript library and the web app.
# Each step is incremental (cargo, and timestamps for the rest).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
# Tools cargo installs (wasm-bindgen) live under CARGO_HOME when it is set.
if [ -n "${CARGO_HOME:-}" ]; then export PATH="$CARGO_HOME/bin:$PATH"; fi
say() { echo "build: $*" >&2; }

say "wasm core (release)"
cargo build --quiet --release --target wasm32-unknown-unknown -p tuft-wasm
wasm=target/wasm32-unknown-unknown/release/tuft_wasm.wasm
pkg=web/src/core/pkg
if [ ! -f "$pkg/tuft_wasm_bg.wasm" ] || [ "$wasm" -nt "$pkg/tuft_wasm_bg.wasm" ]; then
  say "wasm-bindgen glue"
  wasm-bindgen --target web --out-dir "$pkg" "$wasm"
  # Binaryen from npm (Debian's 108 miscompiles this module; see ../shared/docs/toolchain.md).
  say "wasm-opt -O3"
  node_modules/.bin/wasm-opt -O3 "$pkg/tuft_wasm_bg.wasm" -o "$pkg/tuft_wasm_bg.wasm"
fi

say "stylesheet module"
node scripts/gen-styles.mjs

say "TypeScript library (build/lib): the package's Node and browser entries, the CLI's core and <tuft-picker>"
node node_modules/typescript/bin/tsc -p tsconfig.lib.json
rm -rf build/lib/core/pkg && mkdir -p build/lib/core/pkg
cp "$pkg"/tuft_wasm.js "$pkg"/tuft_wasm.d.ts "$pkg"/tuft_wasm_bg.wasm "$pkg"/tuft_wasm_bg.wasm.d.ts build/lib/core/pkg/
# The worker is referenced by URL (new Worker(new URL(...))), which tsc leaves alone.
sed -i 's#core\.worker\.ts#core.worker.js#' build/lib/worker/CoreClient.js

say "type-check and bundle the web app (dist/)"
node node_modules/typescript/bin/tsc -p tsconfig.json --noEmit
node node_modules/vite/bin/vite.js build --logLevel warn
