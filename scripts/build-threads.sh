#!/usr/bin/env bash
# The threaded WASM build (npm run build:wasm:threads) into rust/pkg-threads: shared memory and
# atomics, so that several Web Workers (or Node worker threads) instantiate the one module on
# one memory and mesh the slabs of a frame at once (RawBody.polygonizeBegin / meshPart).
#
# Needs the pinned nightly toolchain with rust-src and the wasm32 target (std is rebuilt with
# atomics: -Z build-std); scripts/setup.sh installs them. Without them this prints why and
# exits 0: everything else works single-threaded, and the tests of the threaded build say
# they were skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/nightly.sh
if ! nightly_ready; then
  echo "[build-threads] skipped: $NIGHTLY_MISSING" >&2
  rm -rf rust/pkg-threads
  exit 0
fi
FLAGS="-C target-feature=+simd128,+atomics,+bulk-memory,+mutable-globals"
# Shared, imported memory (up to 1 GiB) and the TLS exports wasm-bindgen's thread start uses.
for arg in --shared-memory --max-memory=1073741824 --import-memory --export=__wasm_init_tls --export=__tls_size --export=__tls_align --export=__tls_base; do
  FLAGS="$FLAGS -C link-arg=$arg"
done
# Its own target dir: different flags would otherwise rebuild the default build each time.
RUSTFLAGS="$FLAGS" cargo "+$NIGHTLY" build --manifest-path rust/Cargo.toml --release --target wasm32-unknown-unknown \
  --target-dir rust/target/threads -Z build-std=panic_abort,std
WASM=rust/target/threads/wasm32-unknown-unknown/release/skeg.wasm
wasm-bindgen --target web --out-dir rust/pkg-threads --out-name skeg "$WASM"
# wasm-opt from the npm package binaryen (see TOOLCHAIN.md), with threads enabled.
if command -v wasm-opt >/dev/null; then
  wasm-opt -O3 --enable-threads --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals \
    rust/pkg-threads/skeg_bg.wasm -o rust/pkg-threads/skeg_bg.wasm
fi
echo "[build-threads] rust/pkg-threads ($(wc -c < rust/pkg-threads/skeg_bg.wasm) bytes)"
