#!/usr/bin/env bash
# One idempotent set-up for `npm start` and `npm test`: installs what is
# missing, skips what is done. `--test` adds what the tests need (Chromium).
set -euo pipefail
cd "$(dirname "$0")/.."

want_test=0
[ "${1:-}" = "--test" ] && want_test=1
say() { echo "setup: $*" >&2; }

# Rust toolchain and the wasm target.
if ! command -v cargo >/dev/null 2>&1; then
  [ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
fi
# Tools cargo installs (wasm-bindgen) live under CARGO_HOME when it is set.
if [ -n "${CARGO_HOME:-}" ]; then export PATH="$CARGO_HOME/bin:$PATH"; fi
command -v cargo >/dev/null 2>&1 || { say "error: Rust (cargo) is not installed; install it with rustup"; exit 1; }
if rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "wasm32 target: present"
else
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi
# rustfmt and clippy (the format and lint checks of npm test); in rustup's default profile.
for c in rustfmt clippy; do
  if rustup component list --installed 2>/dev/null | grep -q "^$c"; then
    say "$c: present"
  else
    say "adding the $c component"
    rustup component add "$c"
  fi
done

# wasm-bindgen CLI pinned to the crate version in Cargo.lock.
if [ ! -f Cargo.lock ]; then cargo generate-lockfile; fi
wb_version=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/,""); print; exit}' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" = "$wb_version" ]; then
  say "wasm-bindgen CLI $wb_version: present"
else
  # A debug build of the CLI takes about a minute on two cores (release: ~10) and
  # writes byte-identical glue; the CLI runs for well under a second per build.
  say "installing wasm-bindgen CLI $wb_version (debug build from source, about a minute)"
  cargo install --debug wasm-bindgen-cli --version "$wb_version" --bin wasm-bindgen --force
fi

# npm dependencies: reinstall when package-lock.json is newer than node_modules.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm dependencies"
  npm ci --no-audit --no-fund --loglevel=error
  touch node_modules/.package-lock.json
else
  say "npm dependencies: present"
fi

if [ "$want_test" = 1 ]; then
  # Pixar's usd-core: the tests open every USD file Tuft writes with it.
  if python3 -c "import pxr.Usd" >/dev/null 2>&1; then
    say "usd-core: present"
  else
    say "installing Pixar's usd-core (PyPI) for the USD tests"
    python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore "usd-core==26.11"
  fi
  # PyAlembic (PyPI's alembic3d wheel): the tests read every .abc Tuft writes with it.
  if python3 -c "import alembic3d" >/dev/null 2>&1; then
    say "alembic3d (PyAlembic): present"
  else
    say "installing PyAlembic (PyPI's alembic3d) for the Alembic tests"
    python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore "alembic3d==1.8.12.1"
  fi
  # cargo-fuzz for the bounded fuzz runs of every reader.
  if cargo fuzz --version >/dev/null 2>&1; then
    say "cargo-fuzz: present"
  else
    say "installing cargo-fuzz (builds from source, about a minute)"
    cargo install cargo-fuzz --version 0.13.1
  fi
  if [ -x /usr/bin/chromium ]; then
    say "chromium: present"
  else
    say "installing Debian's chromium for the browser tests"
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium >/dev/null
  fi
fi
