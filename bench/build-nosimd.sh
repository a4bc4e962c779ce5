#!/usr/bin/env bash
# Builds the WASM module without simd128 into /tmp/skeg-nosimd (separate target dir, so the
# normal build is not invalidated), for bench/metaballs.bench.ts's with/without comparison.
# Skipped when up to date (scripts/build-wasm.sh; RUSTFLAGS is part of its stamp).
set -euo pipefail
cd "$(dirname "$0")/.."
CARGO_TARGET_DIR=/tmp/skeg-nosimd-target RUSTFLAGS="-C target-feature=-simd128" \
  PATH="$PWD/node_modules/.bin:$PATH" \
  bash scripts/build-wasm.sh /tmp/skeg-nosimd --release
