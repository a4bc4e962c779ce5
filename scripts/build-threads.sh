#!/usr/bin/env bash
# The threaded WASM build (npm run build:wasm:threads) into rust/pkg-threads: shared memory and
# atomics, so that several Web Workers (or Node worker threads) instantiate the one module on
# one memory and mesh the slabs of a frame at once (RawBody.polygonizeBegin / meshPart).
#
# Needs the pinned nightly toolchain with rust-src and the wasm32 target (std is rebuilt with
# atomics: -Z build-std); scripts/setup.sh installs them. The threaded build is expected
# everywhere: without the toolchain, or when the build fails, this exits 1 and so fails
# pretest. SKEG_NO_THREADS=1 is the one opt-out (a machine that cannot have the nightly):
# this then builds nothing and the threaded tests are skipped, which the test run prints at
# its top. Skipped when its stamp says nothing changed (scripts/wasm-stamp.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/nightly.sh
source scripts/wasm-stamp.sh
# wasm-opt from the npm package binaryen (TOOLCHAIN.md), in or out of an npm script.
export PATH="$PWD/node_modules/.bin:$PATH"
OUT=rust/pkg-threads

if [ "${SKEG_NO_THREADS:-}" = 1 ]; then
  echo "[build-threads] SKEG_NO_THREADS=1: no threaded build; its tests will be skipped" >&2
  exit 0
fi
if ! nightly_ready; then
  echo "[build-threads] error: the threaded build cannot run: $NIGHTLY_MISSING." >&2
  echo "[build-threads] To run without it (its tests skipped), set SKEG_NO_THREADS=1." >&2
  exit 1
fi
# Never a stale module when a build fails: the tests then fail on its absence.
trap 'status=$?; [ $status -eq 0 ] || { rm -rf "$OUT"; echo "[build-threads] error: the threaded build failed (exit $status); see above" >&2; }' EXIT

FLAGS="-C target-feature=+simd128,+atomics,+bulk-memory,+mutable-globals"
# Shared, imported memory (up to 1 GiB) and the TLS exports wasm-bindgen's thread start uses.
for arg in --shared-memory --max-memory=1073741824 --import-memory --export=__wasm_init_tls --export=__tls_size --export=__tls_align --export=__tls_base; do
  FLAGS="$FLAGS -C link-arg=$arg"
done
OPT=(-O3 --enable-threads --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals)

inputs=$(wasm_inputs "threads $FLAGS" "wasm-opt ${OPT[*]}" "$(rustup run "$NIGHTLY" rustc -V)" \
  "$(tool_version wasm-bindgen)" "$(tool_version wasm-opt)")
if wasm_skip build-threads "$OUT" "$inputs" "$NIGHTLY"; then exit 0; fi
# Its own target dir: different flags would otherwise rebuild the default build each time.
RUSTFLAGS="$FLAGS" cargo "+$NIGHTLY" build --manifest-path rust/Cargo.toml --release --target wasm32-unknown-unknown \
  --target-dir rust/target/threads -Z build-std=panic_abort,std
WASM=rust/target/threads/wasm32-unknown-unknown/release/skeg.wasm
wasm-bindgen --target web --out-dir "$OUT" --out-name skeg "$WASM"
# wasm-opt from the npm package binaryen (see TOOLCHAIN.md), with threads enabled.
if command -v wasm-opt >/dev/null; then
  wasm-opt "${OPT[@]}" "$OUT/skeg_bg.wasm" -o "$OUT/skeg_bg.wasm"
fi
wasm_built build-threads "$OUT" "$inputs"
