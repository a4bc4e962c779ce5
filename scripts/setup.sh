#!/usr/bin/env bash
# Installs what the build and the tests need and is missing; fast (a few checks) when all is
# present. Idempotent. Called by the npm scripts (prestart, pretest, prebench, build).
#   scripts/setup.sh            Rust wasm32 target, wasm-pack, wasm-bindgen-cli (pinned), and
#                               the pinned nightly with rust-src for the threaded build
#                               (warns when it cannot be installed: the threaded build, and so
#                               npm test, then fails unless SKEG_NO_THREADS=1 opts out)
#   scripts/setup.sh --browser  the same, plus a Chromium for the browser tests
# Each check is a version query (~0.1 s in all when everything is present).
# Versions are pinned here and must match rust/Cargo.toml (wasm-bindgen "=0.2.130").
set -euo pipefail

WASM_PACK_VERSION=0.15.1
WASM_BINDGEN_VERSION=0.2.130

say() { printf '[setup] %s\n' "$*"; }
die() { printf '[setup] error: %s\n' "$*" >&2; exit 1; }

export PATH="$HOME/.cargo/bin:$PATH"
command -v cargo >/dev/null || die "cargo not found: install Rust with rustup (https://rustup.rs), then rerun"
command -v rustup >/dev/null || die "rustup not found: the wasm32 target is installed through rustup"

if rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "wasm32-unknown-unknown target: present"
else
  say "installing the wasm32-unknown-unknown Rust target"
  rustup target add wasm32-unknown-unknown
fi

version_of() { "$1" --version 2>/dev/null | awk '{print $2}'; }

if [ "$(version_of wasm-pack)" = "$WASM_PACK_VERSION" ]; then
  say "wasm-pack $WASM_PACK_VERSION: present"
else
  say "installing wasm-pack $WASM_PACK_VERSION (cargo install --locked, ~2 min)"
  cargo install --locked wasm-pack --version "$WASM_PACK_VERSION"
fi

if [ "$(version_of wasm-bindgen)" = "$WASM_BINDGEN_VERSION" ]; then
  say "wasm-bindgen-cli $WASM_BINDGEN_VERSION: present"
else
  # Not --locked: its lockfile wants a crate version the registry lacks (TOOLCHAIN.md).
  say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (cargo install, ~4 min)"
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

# The threaded build's nightly (scripts/nightly.sh). `npm start` does not need it, so a
# failure here only warns; scripts/build-threads.sh then fails pretest and prebench, unless
# SKEG_NO_THREADS=1 says to go without it.
source "$(dirname "$0")/nightly.sh"
if [ "${SKEG_NO_THREADS:-}" = 1 ]; then
  say "SKEG_NO_THREADS=1: no nightly for the threaded build (its tests are skipped)"
elif nightly_ready; then
  say "$NIGHTLY (threaded build) with rust-src and wasm32: present"
else
  if ! nightly_find; then
    say "installing $NIGHTLY_PINNED for the threaded build (rustup, minimal profile)"
    rustup toolchain install "$NIGHTLY_PINNED" --profile minimal || true
  fi
  if nightly_find; then
    say "adding rust-src and the wasm32 target to $NIGHTLY (threaded build)"
    rustup component add rust-src --toolchain "$NIGHTLY" || true
    rustup target add wasm32-unknown-unknown --toolchain "$NIGHTLY" || true
  fi
  if nightly_ready; then
    say "$NIGHTLY (threaded build): ready"
  else
    say "warning: $NIGHTLY_MISSING: the threaded build (npm test, npm run bench) will fail; set SKEG_NO_THREADS=1 to go without it"
  fi
fi

if [ "${1:-}" = "--browser" ]; then
  if [ -n "${SKEG_CHROME_PATH:-}" ]; then
    [ -x "$SKEG_CHROME_PATH" ] || die "SKEG_CHROME_PATH=$SKEG_CHROME_PATH is not an executable file"
    say "Chromium: SKEG_CHROME_PATH=$SKEG_CHROME_PATH"
  elif command -v chromium >/dev/null; then
    say "Chromium: $(command -v chromium)"
  elif [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    say "installing Debian's chromium package for the browser tests (~30 s)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
    say "Chromium: $(command -v chromium)"
  else
    die "no Chromium found: install one (Debian: apt-get install chromium) or set SKEG_CHROME_PATH to its executable"
  fi
fi
