#!/usr/bin/env bash
# A wasm-pack build of the crate (--target web, out-name skeg), skipped when its stamp says
# nothing changed (scripts/wasm-stamp.sh): `npm start` and `npm test` on a warm tree then
# spend no time on wasm-bindgen and wasm-opt.
#   scripts/build-wasm.sh [OUT_DIR --release|--dev [-- CARGO_ARGS…]]
#   OUT_DIR: relative to rust/ (as wasm-pack's --out-dir) or absolute; no arguments: the
#   release build into rust/pkg (npm run build:wasm, prestart).
# Also used by build:wasm:dev (pkg --dev -- --features panic-hook) and bench/build-nosimd.sh.
# SKEG_WASM_FORCE=1 builds even when up to date.
# Prints "[wasm] up to date (DIR)" or "[wasm] building DIR (why)".
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/wasm-stamp.sh
# wasm-opt from the npm package binaryen (TOOLCHAIN.md), in or out of an npm script.
export PATH="$PWD/node_modules/.bin:$PATH"

[ $# -gt 0 ] || set -- pkg --release
[ $# -ge 2 ] || { echo "usage: scripts/build-wasm.sh [OUT_DIR --release|--dev [-- CARGO_ARGS…]]" >&2; exit 2; }
out=$1
profile=$2
shift 2
case $profile in --release | --dev | --profiling) ;; *) echo "[wasm] unknown profile '$profile'" >&2; exit 2 ;; esac
if [ $# -gt 0 ]; then
  [ "$1" = "--" ] || { echo "[wasm] expected -- before the cargo arguments, got '$1'" >&2; exit 2; }
  shift
fi
case $out in /*) dir=$out ;; *) dir=rust/$out ;; esac

args=(build rust --target web "$profile" --out-dir "$out" --out-name skeg --no-pack)
if [ $# -gt 0 ]; then args+=(-- "$@"); fi
inputs=$(wasm_inputs "wasm-pack ${args[*]}" "$(cd rust && rustc -V)" "$(tool_version wasm-pack)" \
  "$(tool_version wasm-bindgen)" "$(tool_version wasm-opt)")

if wasm_skip wasm "$dir" "$inputs" "wasm-pack ${args[*]}"; then exit 0; fi
wasm-pack "${args[@]}"
wasm_built wasm "$dir" "$inputs"
