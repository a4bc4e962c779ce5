#!/usr/bin/env bash
# Builds the WASM module without simd128 into /tmp/skeg-nosimd (separate target dir, so the
# normal build is not invalidated), for bench/metaballs.bench.ts's with/without comparison.
set -euo pipefail
cd "$(dirname "$0")/.."
CARGO_TARGET_DIR=/tmp/skeg-nosimd-target RUSTFLAGS="-C target-feature=-simd128" \
  PATH="$PWD/node_modules/.bin:$PATH" \
  wasm-pack build rust --target web --release --out-dir /tmp/skeg-nosimd --out-name skeg --no-pack
